// The teacher conditions' tasks and prior (see teacher_plan.h).
#include "experiment/teacher_plan.h"

#include <algorithm>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "curriculum/beam_search.h"

namespace lfgen::experiment {

std::vector<oomdp::Task> top_source_tasks(const Json& search, int m) {
  std::vector<curriculum::SearchNode> nodes;
  try {
    for (const auto& n : search.at("search").at("nodes")) {
      curriculum::SearchNode node = curriculum::node_from_json(n);
      if (!node.sources.empty()) nodes.push_back(std::move(node));
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("a search's curriculum.json has no readable search.nodes (") +
                e.what() + "): delete it to redo that seed's search");
  }
  std::stable_sort(nodes.begin(), nodes.end(), curriculum::ranks_before);
  std::vector<oomdp::Task> out;
  for (const auto& n : nodes) {
    if (static_cast<int>(out.size()) >= m) break;
    const oomdp::Task& t = n.sources.back();
    if (std::find(out.begin(), out.end(), t) == out.end()) out.push_back(t);
  }
  return out;
}

rl::TeacherConfig teacher_config(const TeacherKeys& keys, Condition condition, int sources,
                                 long long default_cap) {
  rl::TeacherConfig c;
  c.window = keys.window;
  c.epsilon = keys.epsilon;
  c.cap = keys.cap.value_or(default_cap);
  for (int r = 0; r < sources; ++r) {
    c.prior.push_back(condition == Condition::kTeacherLf ? static_cast<double>(sources - r) : 1.0);
  }
  c.prior.push_back(1.0);  // the target
  return c;
}

std::string teacher_line(const Json& report) {
  std::string line;
  for (const auto& t : report.at("tasks")) {
    line += fmt::format(
        "{}{}: {} draws, {} HF steps", line.empty() ? "" : "; ",
        t.at("target").get<bool>() ? std::string("target") : t.at("task").get<std::string>(),
        t.at("draws").get<long long>(), t.at("steps").get<long long>());
  }
  return line;
}

}  // namespace lfgen::experiment
