// spec_content_json: the spec's values as one JSON document (oomdp/spec.h).
#include <nlohmann/json.hpp>

#include "oomdp/spec.h"

namespace lfgen::oomdp {

namespace {

Json requirement_json(const Requirement& r) {
  Json j{{"ref", r.ref.str()}, {"min", r.min}};
  if (!r.of.cls.empty()) j["of"] = r.of.str();  // a relation: at least of + min
  return j;
}

}  // namespace

Json spec_content_json(const Spec& spec) {
  Json j = Json::object();
  j["domain"] = spec.domain;
  j["target"] = spec.target;
  Json x = Json::object();
  for (const auto& [ref, v] : spec.lf_gen.discretization) x[ref.str()] = v;
  j["lf_gen"] = Json{{"max_cardinality", spec.lf_gen.max_cardinality}, {"discretization", x}};
  const CurriculumSpec& c = spec.curriculum;
  Json requirements = Json::object();
  for (const auto& [goal, req] : c.requirements) {
    Json any = Json::array();
    for (const auto& all : req.any_of) {
      Json list = Json::array();
      for (const auto& r : all) list.push_back(requirement_json(r));
      any.push_back(std::move(list));
    }
    requirements[goal] = std::move(any);
  }
  Json non_decreasing = Json::array();
  for (const auto& ref : c.non_decreasing) non_decreasing.push_back(ref.str());
  j["curriculum"] = Json{{"requirements", requirements},   {"non_decreasing", non_decreasing},
                         {"unique_goals", c.unique_goals}, {"candidates", c.candidates},
                         {"beam_width", c.beam_width},     {"depth", c.depth},
                         {"source_steps", c.source_steps}, {"target_steps", c.target_steps}};
  Json env = Json::object();
  for (const auto& [fidelity, options] : spec.env_options) {
    Json o = Json::object();
    for (const auto& [name, v] : options) o[name] = v;
    env[fidelity] = std::move(o);
  }
  j["env"] = std::move(env);
  // Only when present, so that the content of a spec without one is what it always was.
  if (spec.lf_dynamics) j["lf_dynamics"] = Json::parse(spec.lf_dynamics->source);
  return j;
}

}  // namespace lfgen::oomdp
