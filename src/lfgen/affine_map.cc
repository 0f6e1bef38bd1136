#include "lfgen/affine_map.h"

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/json_parse.h"
#include "base/quote.h"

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
      fmt::format("the mapping has no entry for {}: the task's objects must be those "
                  "of the spec's target task",
                  quote(object + "." + param)));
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
  const std::string want = " (want {OBJECT: {PARAM: {\"k\": K, \"l\": L}}})";
  if (!j.is_object()) throw Error("malformed mapping JSON: not an object" + want);
  AffineMap m;
  for (const auto& [obj, params] : j.items()) {
    if (!params.is_object()) {
      throw Error("malformed mapping JSON: " + quote(obj) + " is not an object" + want);
    }
    for (const auto& [p, a] : params.items()) {
      const std::string where = quote(obj + "." + p);
      if (!a.is_object() || !a.contains("k") || !a.contains("l") || !a.at("k").is_number() ||
          !a.at("l").is_number()) {
        throw Error("malformed mapping JSON: " + where + " needs numbers \"k\" and \"l\"" + want);
      }
      for (const auto& [key, value] : a.items()) {
        if (key != "k" && key != "l") {
          throw Error("malformed mapping JSON: " + where + " has the key " + quote(key) +
                      ", which a map does not have; valid: \"k\", \"l\" (HF = k * LF + l)");
        }
      }
      const Affine f{a.at("k").get<double>(), a.at("l").get<double>()};
      // k = 0 maps every LF value to l: to_lf would divide by it.
      if (!std::isfinite(f.k) || !std::isfinite(f.l) || f.k == 0.0) {
        throw Error("malformed mapping JSON: " + where +
                    " needs a finite, non-zero k and a finite l");
      }
      m.set(obj, p, f);
    }
  }
  return m;
}

AffineMap parse_affine_map(std::string_view json_text, const std::string& name) {
  const std::string what = "mapping file " + quote(name);
  const Json j = parse_json(json_text, what, kMappingJsonLimits);
  try {
    return affine_map_from_json(j);
  } catch (const Error& e) {
    throw Error(what + ": " + e.what());
  }
}

}  // namespace lfgen
