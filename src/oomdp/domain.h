// The OOMDP description of a domain (paper, Section II-C): classes, each with parameters and
// their ranges, the goals a task may have, and the registered env that serves each fidelity.
// Immutable values with equality and a JSON form; nothing here changes during an episode.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "base/json.h"

#include "oomdp/range.h"

namespace lfgen::oomdp {

enum class Fidelity { kLow, kHigh };
// "lf" / "hf"; parse_fidelity throws lfgen::Error on anything else.
const char* fidelity_name(Fidelity f);
Fidelity parse_fidelity(const std::string& s);

// One parameter of a class: its name (as in the spec, e.g. "width"), its range and its unit
// ("m", "cells", or "" for counts).
struct Parameter {
  std::string name;
  Range range;
  std::string unit;
  bool operator==(const Parameter&) const = default;
};

// A class of objects (e.g. "wall", "tree") and its parameters, in spec order.
struct ObjectClass {
  std::string name;
  std::vector<Parameter> parameters;

  // nullptr when the class has no parameter of that name.
  const Parameter* find(const std::string& param) const;
  bool operator==(const ObjectClass&) const = default;
};

// A domain at one fidelity. `envs` names the registered env for each fidelity ("lf", "hf").
class Domain {
 public:
  Domain() = default;
  Domain(std::string name, std::map<std::string, std::string> envs, std::vector<std::string> goals,
         std::vector<ObjectClass> classes);

  const std::string& name() const { return name_; }
  const std::map<std::string, std::string>& envs() const { return envs_; }
  // Name of the env serving fidelity f; throws lfgen::Error when the spec names none.
  const std::string& env_name(Fidelity f) const;
  const std::vector<std::string>& goals() const { return goals_; }
  bool has_goal(const std::string& goal) const;
  const std::vector<ObjectClass>& classes() const { return classes_; }
  // nullptr when there is no class of that name.
  const ObjectClass* find_class(const std::string& name) const;
  // Throws lfgen::Error naming the valid classes / parameters.
  const ObjectClass& get_class(const std::string& name) const;
  const Parameter& get_parameter(const std::string& cls, const std::string& param) const;

  bool operator==(const Domain&) const = default;

 private:
  std::string name_;
  std::map<std::string, std::string> envs_;
  std::vector<std::string> goals_;
  std::vector<ObjectClass> classes_;
};

// JSON: {"name", "envs": {"lf", "hf"}, "goals": [..],
//        "classes": {CLASS: {PARAM: {range json..., "unit": ".."}}}}
// Classes and parameters keep the spec's order (Json is insertion-ordered).
void to_json(Json& j, const Domain& d);
Domain domain_from_json(const Json& j);

// "class.param", e.g. {"wall", "width"}.
struct ParamRef {
  std::string cls;
  std::string param;
  std::string str() const { return cls + "." + param; }
  bool operator==(const ParamRef&) const = default;
  auto operator<=>(const ParamRef&) const = default;  // NOLINT(modernize-use-nullptr): tidy 14 bug
};

}  // namespace lfgen::oomdp
