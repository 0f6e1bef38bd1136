// The teacher conditions' tasks and prior (see teacher_plan.h).
#include "experiment/teacher_plan.h"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/json_parse.h"
#include "base/quote.h"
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

curriculum::Curriculum teacher_tasks(const Json& search, int m, const oomdp::Task& lf_target) {
  curriculum::Curriculum c{"lf", top_source_tasks(search, m)};
  c.tasks.push_back(lf_target);
  return c;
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

void make_teacher_run(StageRun& run, const TeacherKeys& keys, Condition condition,
                      long long default_cap) {
  auto mix = std::make_shared<rl::TaskMix>();
  mix->sources.assign(std::make_move_iterator(run.tasks.begin()),
                      std::make_move_iterator(run.tasks.end() - 1));
  mix->teacher =
      teacher_config(keys, condition, static_cast<int>(mix->sources.size()), default_cap);
  rl::TrainTask target = std::move(run.tasks.back());
  target.mix = std::move(mix);
  run.tasks = {std::move(target)};
}

void add_teacher_report(const std::string& run_dir, const std::string& label, Json& entry,
                        std::string& md) {
  const std::filesystem::path file = std::filesystem::path(run_dir) / "teacher.json";
  if (!std::filesystem::exists(file)) return;
  const Json report = parse_json(read_file(file.string()), quote(file.string()));
  long long source_steps = 0;
  std::string line;
  for (const auto& t : report.at("tasks")) {
    const bool target = t.at("target").get<bool>();
    if (!target) source_steps += t.at("steps").get<long long>();
    line += fmt::format("{}{}: {} draws, {} HF steps", line.empty() ? "" : "; ",
                        target ? std::string("target") : t.at("task").get<std::string>(),
                        t.at("draws").get<long long>(), t.at("steps").get<long long>());
  }
  entry["source_steps_hf"] = source_steps;
  entry["teacher"] = report;
  if (md.empty()) {
    md = "\nHF teacher (draws and HF steps per task; every step counts in its time to threshold):";
  }
  md += fmt::format("\n{}: {}.", label, line);
}

}  // namespace lfgen::experiment
