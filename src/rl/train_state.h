// The trainer's counters (internal to src/rl/train.cc): what a checkpoint holds besides the
// agent, and their JSON form inside checkpoint.bin.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/json.h"
#include "rl/train.h"

namespace lfgen::rl::training {

// The trainer's counters: everything besides the agent that a resumed run needs.
struct State {
  int task = 0;               // the task being trained (== tasks.size() when done)
  bool started = false;       // begin_task() was called for `task`
  long long task_budget = 0;  // the task's budget, fixed when it began
  long long task_steps = 0;
  long long task_episodes = 0;  // episodes the stop criterion has seen
  long long segment = 0;        // segments of `task` completed
  long long total_steps = 0;
  std::optional<long long> reached;  // the task's steps to threshold, once the criterion held
  long long next_eval = 0;           // task step of the next evaluation (evaluated task only)
  long long last_eval = -1;          // task step of the last evaluation
  double eval_success = 0.0;         // its success rate (the criterion's policy)
  double wall_before = 0.0;          // wall seconds of earlier sessions
  std::vector<TaskResult> done;      // finished tasks
  std::uintmax_t curve_bytes = 0;
  std::uintmax_t eval_bytes = 0;
  Json criterion = Json(nullptr);  // CriterionTracker::to_json at the checkpoint
  Json teacher = Json(nullptr);    // TaskTeacher::to_json (a task with a mix); else null

  // Clears the counters of the task being trained (at its start and after it ends).
  void reset_task() {
    task_budget = 0;
    task_steps = 0;
    task_episodes = 0;
    segment = 0;
    reached.reset();
    next_eval = 0;
    last_eval = -1;
    eval_success = 0.0;
    criterion = Json(nullptr);
  }

  Json to_json() const {
    Json j = Json::object();
    j["task"] = task;
    j["started"] = started;
    j["task_budget"] = task_budget;
    j["task_steps"] = task_steps;
    j["task_episodes"] = task_episodes;
    j["segment"] = segment;
    j["total_steps"] = total_steps;
    j["reached"] = reached ? Json(*reached) : Json(nullptr);
    j["next_eval"] = next_eval;
    j["last_eval"] = last_eval;
    j["eval_success"] = eval_success;
    j["wall_before"] = wall_before;
    TrainResult r;
    r.tasks = done;
    j["done"] = r.to_json()["tasks"];
    j["curve_bytes"] = curve_bytes;
    j["eval_bytes"] = eval_bytes;
    j["criterion"] = criterion;
    if (!teacher.is_null()) j["teacher"] = teacher;  // absent without one: the bytes as before
    return j;
  }

  static State from_json(const Json& j) {
    State s;
    s.task = j.at("task").get<int>();
    s.started = j.at("started").get<bool>();
    s.task_budget = j.at("task_budget").get<long long>();
    s.task_steps = j.at("task_steps").get<long long>();
    s.task_episodes = j.at("task_episodes").get<long long>();
    s.segment = j.at("segment").get<long long>();
    s.total_steps = j.at("total_steps").get<long long>();
    if (!j.at("reached").is_null()) s.reached = j.at("reached").get<long long>();
    s.next_eval = j.at("next_eval").get<long long>();
    s.last_eval = j.at("last_eval").get<long long>();
    // Absent from checkpoints written before the evaluation criterion existed.
    s.eval_success = j.value("eval_success", 0.0);
    s.wall_before = j.at("wall_before").get<double>();
    Json r = Json::object();
    r["tasks"] = j.at("done");
    r["total_steps"] = 0;
    r["total_steps_to_threshold"] = nullptr;
    r["final_success_rate"] = 0.0;
    r["wall_seconds"] = 0.0;
    r["finished"] = false;
    s.done = TrainResult::from_json(r).tasks;
    s.curve_bytes = j.at("curve_bytes").get<std::uintmax_t>();
    s.eval_bytes = j.at("eval_bytes").get<std::uintmax_t>();
    s.criterion = j.at("criterion");
    s.teacher = j.value("teacher", Json(nullptr));
    return s;
  }
};

}  // namespace lfgen::rl::training
