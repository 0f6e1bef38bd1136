#include "curriculum/curriculum.h"

#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"

namespace lfgen::curriculum {

std::vector<oomdp::Task> Curriculum::sources() const {
  if (tasks.empty()) return {};
  return {tasks.begin(), tasks.end() - 1};
}

Json curriculum_json(const Curriculum& c) {
  Json j = Json::object();
  j["fidelity"] = c.fidelity;
  j["tasks"] = Json::array();
  for (const auto& t : c.tasks) j["tasks"].push_back(t);
  return j;
}

Curriculum curriculum_from_json(const Json& j) {
  if (!j.is_object() || !j.contains("tasks") || !j.at("tasks").is_array()) {
    throw Error("a curriculum must be {\"fidelity\": \"lf\"|\"hf\", \"tasks\": [TASK, ...]}");
  }
  Curriculum c;
  c.fidelity = j.value("fidelity", std::string());
  for (const auto& t : j.at("tasks")) c.tasks.push_back(oomdp::task_from_json(t));
  if (c.tasks.empty()) throw Error("a curriculum needs at least one task (the target)");
  return c;
}

Curriculum load_curriculum(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("cannot read curriculum file '{}': check the path", path));
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return curriculum_from_json(Json::parse(ss.str()));
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("curriculum file '{}' is not valid JSON: {}", path, e.what()));
  } catch (const Error& e) {
    throw Error(fmt::format("curriculum file '{}': {}", path, e.what()));
  }
}

}  // namespace lfgen::curriculum
