#include "oomdp/domain.h"

#include <algorithm>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/quote.h"

namespace lfgen::oomdp {

namespace {

template <typename T, typename F>
std::string join_names(const std::vector<T>& items, F name) {
  std::string s;
  for (const auto& x : items) {
    if (!s.empty()) s += ", ";
    s += escape(name(x));
  }
  return s;
}

}  // namespace

const char* fidelity_name(Fidelity f) {
  return f == Fidelity::kLow ? "lf" : "hf";
}

Fidelity parse_fidelity(const std::string& s) {
  if (s == "lf") return Fidelity::kLow;
  if (s == "hf") return Fidelity::kHigh;
  throw Error(fmt::format("unknown fidelity {}: use lf or hf", quote(s)));
}

const Parameter* ObjectClass::find(const std::string& param) const {
  for (const auto& p : parameters) {
    if (p.name == param) return &p;
  }
  return nullptr;
}

Domain::Domain(std::string name, std::map<std::string, std::string> envs,
               std::vector<std::string> goals, std::vector<ObjectClass> classes)
    : name_(std::move(name)),
      envs_(std::move(envs)),
      goals_(std::move(goals)),
      classes_(std::move(classes)) {}

const std::string& Domain::env_name(Fidelity f) const {
  auto it = envs_.find(fidelity_name(f));
  if (it == envs_.end()) {
    throw Error(fmt::format("domain {} names no env for fidelity {}: add it under envs:",
                            quote(name_), fidelity_name(f)));
  }
  return it->second;
}

bool Domain::has_goal(const std::string& goal) const {
  return std::find(goals_.begin(), goals_.end(), goal) != goals_.end();
}

const ObjectClass* Domain::find_class(const std::string& name) const {
  for (const auto& c : classes_) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

const ObjectClass& Domain::get_class(const std::string& name) const {
  if (const auto* c = find_class(name)) return *c;
  throw Error(fmt::format("unknown class {}; the classes are: {}", quote(name),
                          join_names(classes_, [](const ObjectClass& c) { return c.name; })));
}

const Parameter& Domain::get_parameter(const std::string& cls, const std::string& param) const {
  const auto& c = get_class(cls);
  if (const auto* p = c.find(param)) return *p;
  throw Error(fmt::format("class {} has no parameter {}; its parameters are: {}", quote(cls),
                          quote(param),
                          join_names(c.parameters, [](const Parameter& p) { return p.name; })));
}

void to_json(Json& j, const Domain& d) {
  j = Json::object();
  j["name"] = d.name();
  j["envs"] = Json::object();
  for (const auto& [k, v] : d.envs()) j["envs"][k] = v;
  j["goals"] = d.goals();
  Json classes = Json::object();
  for (const auto& c : d.classes()) {
    Json params = Json::object();
    for (const auto& p : c.parameters) {
      Json pj = p.range;
      if (!p.unit.empty()) pj["unit"] = p.unit;
      params[p.name] = pj;
    }
    classes[c.name] = params;
  }
  j["classes"] = classes;
}

Domain domain_from_json(const Json& j) {
  try {
    std::map<std::string, std::string> envs;
    if (j.contains("envs")) {
      for (const auto& [k, v] : j.at("envs").items()) envs[k] = v.get<std::string>();
    }
    std::vector<ObjectClass> classes;
    for (const auto& [cname, params] : j.at("classes").items()) {
      ObjectClass c{cname, {}};
      for (const auto& [pname, pj] : params.items()) {
        c.parameters.push_back({pname, range_from_json(pj), pj.value("unit", std::string())});
      }
      classes.push_back(std::move(c));
    }
    return {j.value("name", std::string()), std::move(envs),
            j.at("goals").get<std::vector<std::string>>(), std::move(classes)};
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("malformed domain JSON: ") + escape(e.what(), 400));
  }
}

}  // namespace lfgen::oomdp
