#include "lfgen/affine_map.h"

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"

namespace lfgen {

void AffineMap::set(const std::string& object, const std::string& param, Affine a) {
  entries_[object][param] = a;
}

const Affine& AffineMap::get(const std::string& object, const std::string& param) const {
  auto o = entries_.find(object);
  if (o != entries_.end()) {
    auto p = o->second.find(param);
    if (p != o->second.end()) return p->second;
  }
  throw Error(
      fmt::format("the mapping has no entry for {}.{}: the task's objects must be those "
                  "of the spec's target task",
                  object, param));
}

oomdp::Task AffineMap::to_hf(const oomdp::Task& lf_task) const {
  std::vector<oomdp::Object> objects = lf_task.objects();
  for (auto& o : objects) {
    for (auto& [param, v] : o.values) {
      const Affine& a = get(o.name, param);
      v = a.k * v + a.l;
      // Keep integral results exact (k = 1, l = 0 for counts; no 0.30000000000000004 for k = X).
      const double r = std::round(v * 1e9) / 1e9;
      if (std::fabs(r - v) < 1e-9) v = r;
    }
  }
  return {lf_task.goal(), std::move(objects)};
}

oomdp::Task AffineMap::to_lf(const oomdp::Task& hf_task, const oomdp::Domain& lf_domain) const {
  std::vector<oomdp::Object> objects = hf_task.objects();
  for (auto& o : objects) {
    for (auto& [param, v] : o.values) {
      const Affine& a = get(o.name, param);
      const auto& range = lf_domain.get_parameter(o.cls, param).range;
      const double lf = (v - a.l) / a.k;
      // Round half away from zero after removing floating-point dust (0.75 / 0.25 = 2.9999...).
      v = range.clamp(std::round(std::round(lf * 1e9) / 1e9));
    }
  }
  return {hf_task.goal(), std::move(objects)};
}

void to_json(Json& j, const AffineMap& m) {
  j = Json::object();
  for (const auto& [obj, params] : m.entries()) {
    Json pj = Json::object();
    for (const auto& [p, a] : params)
      pj[p] = Json{{"k", oomdp::number_json(a.k)}, {"l", oomdp::number_json(a.l)}};
    j[obj] = pj;
  }
}

AffineMap affine_map_from_json(const Json& j) {
  AffineMap m;
  try {
    for (const auto& [obj, params] : j.items()) {
      for (const auto& [p, a] : params.items()) {
        m.set(obj, p, {a.at("k").get<double>(), a.at("l").get<double>()});
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(
        std::string("malformed mapping JSON (want {OBJECT: {PARAM: {\"k\": K, \"l\": L}}}): ") +
        e.what());
  }
  return m;
}

}  // namespace lfgen
