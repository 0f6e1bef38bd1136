#include "lfgen/lf_gen.h"

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/quote.h"

namespace lfgen {

LfGenResult lf_gen(const oomdp::Domain& hf_domain, const oomdp::Task& hf_target,
                   const oomdp::LfGenConfig& config) {
  if (config.max_cardinality < 1) {
    throw Error(
        fmt::format("max_cardinality must be a positive integer, not {}", config.max_cardinality));
  }
  auto needs_x = [&](const oomdp::Parameter& p) {
    return p.range.cardinality() > config.max_cardinality;
  };
  auto x_of = [&](const std::string& cls, const oomdp::Parameter& p) {
    auto it = config.discretization.find({cls, p.name});
    if (it == config.discretization.end()) {
      throw Error(
          fmt::format("{}.{} has cardinality {} > n = {} and needs a discretization "
                      "constant X: add lf_gen.discretization.{}.{}",
                      escape(cls), escape(p.name), p.range.cardinality(), config.max_cardinality,
                      escape(cls), escape(p.name)));
    }
    if (const std::string why = oomdp::discretization_problem(p.range, it->second); !why.empty()) {
      throw Error(fmt::format("{}.{}: {}", escape(cls), escape(p.name), why));
    }
    return it->second;
  };

  // Line 1: an LF class for each HF class; each parameter keeps its range or is discretized.
  std::vector<oomdp::ObjectClass> lf_classes;
  for (const auto& c : hf_domain.classes()) {
    oomdp::ObjectClass lc{c.name, {}};
    for (const auto& p : c.parameters) {
      if (!needs_x(p)) {
        lc.parameters.push_back(p);
        continue;
      }
      lc.parameters.push_back(
          {p.name, oomdp::discretized_range(p.range, x_of(c.name, p)), "cells"});
    }
    lf_classes.push_back(std::move(lc));
  }
  oomdp::Domain lf_domain(hf_domain.name(), hf_domain.envs(), hf_domain.goals(), lf_classes);

  // Lines 2-15: an LF object for each HF object, its values and the mapping.
  std::vector<oomdp::Object> lf_objects;
  AffineMap mapping;
  for (const auto& o : hf_target.objects()) {
    const oomdp::ObjectClass& hc = hf_domain.get_class(o.cls);
    const oomdp::ObjectClass& lc = lf_domain.get_class(o.cls);
    oomdp::Object lo{o.name, o.cls, {}};
    for (const auto& p : hc.parameters) {
      const double v = o.get(p.name);
      if (!needs_x(p)) {
        lo.values.emplace_back(p.name, v);
        mapping.set(o.name, p.name, {1.0, 0.0});
      } else {
        const double x = x_of(o.cls, p);
        lo.values.emplace_back(p.name, lc.find(p.name)->range.clamp(oomdp::lf_cell(v, x)));
        mapping.set(o.name, p.name, {x, 0.0});
      }
    }
    lf_objects.push_back(std::move(lo));
  }
  return {std::move(lf_domain), oomdp::Task(hf_target.goal(), std::move(lf_objects)),
          std::move(mapping)};
}

LfGenResult lf_gen(const oomdp::Spec& spec) {
  return lf_gen(spec.domain, spec.target, spec.lf_gen);
}

Json generate_document(const oomdp::Spec& spec, const LfGenResult& result) {
  Json lf = result.lf_domain;
  lf.erase("name");
  lf["target"] = result.lf_target;
  Json hf = spec.domain;
  hf.erase("name");
  hf["target"] = spec.target;
  Json doc = Json::object();
  doc["domain"] = spec.domain.name();
  doc["lf"] = lf;
  doc["hf"] = hf;
  doc["mapping"] = result.mapping;
  return doc;
}

}  // namespace lfgen
