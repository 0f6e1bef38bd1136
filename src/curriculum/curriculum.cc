#include "curriculum/curriculum.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/json_parse.h"
#include "base/quote.h"

namespace lfgen::curriculum {

std::vector<oomdp::Task> Curriculum::sources() const {
  if (tasks.empty()) return {};
  return {tasks.begin(), tasks.end() - 1};
}

std::string fidelity_problem(const Curriculum& c, oomdp::Fidelity used) {
  if (c.fidelity.empty() || c.fidelity == oomdp::fidelity_name(used)) return "";
  return fmt::format("it is an {} curriculum (\"fidelity\": \"{}\"), not an {} one",
                     c.fidelity == "lf" ? "LF" : "HF", c.fidelity,
                     used == oomdp::Fidelity::kLow ? "LF" : "HF");
}

Json curriculum_json(const Curriculum& c) {
  Json j = Json::object();
  if (!c.fidelity.empty()) j["fidelity"] = c.fidelity;
  j["tasks"] = Json::array();
  for (const auto& t : c.tasks) j["tasks"].push_back(t);
  return j;
}

Curriculum curriculum_from_json(const Json& j) {
  if (!j.is_object() || !j.contains("tasks") || !j.at("tasks").is_array()) {
    throw Error("a curriculum must be {\"fidelity\": \"lf\"|\"hf\", \"tasks\": [TASK, ...]}");
  }
  if (j.at("tasks").size() > static_cast<std::size_t>(kMaxCurriculumTasks)) {
    throw Error(fmt::format("a curriculum of {} tasks is longer than the {} lfgen trains along",
                            j.at("tasks").size(), kMaxCurriculumTasks));
  }
  Curriculum c;
  if (j.contains("fidelity")) {
    const Json& f = j.at("fidelity");
    if (!f.is_string() || (f != "lf" && f != "hf")) {
      throw Error("a curriculum's \"fidelity\" is " + json_excerpt(f, 60) +
                  "; valid: \"lf\", \"hf\" (the fidelity its tasks are in), or leave it out");
    }
    c.fidelity = f.get<std::string>();
  }
  for (std::size_t i = 0; i < j.at("tasks").size(); ++i) {
    try {
      c.tasks.push_back(oomdp::task_from_json(j.at("tasks")[i]));
    } catch (const Error& e) {
      throw Error(fmt::format("tasks[{}]: {}", i, e.what()));
    }
  }
  if (c.tasks.empty()) throw Error("a curriculum needs at least one task (the target)");
  return c;
}

Curriculum parse_curriculum(std::string_view json_text, const std::string& name) {
  const std::string what = "curriculum file " + quote(name);
  const Json j = parse_json(json_text, what, oomdp::kTaskJsonLimits);
  try {
    return curriculum_from_json(j);
  } catch (const Error& e) {
    throw Error(what + ": " + e.what());
  }
}

Curriculum load_curriculum(const std::string& path) {
  return parse_curriculum(read_file(path, kMaxInputFileBytes), path);
}

}  // namespace lfgen::curriculum
