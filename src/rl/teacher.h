// TaskTeacher: the HF teacher's task sampler (TSCL, Matiisen et al. 2017, its "window"
// variant): one training run whose episodes each draw their task from a set (source tasks and
// the target, the target last) by learning progress. No libtorch here; the trainer drives it
// (rl/train.h, TrainTask::mix) from the envs of its batch (rl/teacher_env.h).
//
// Learning progress of a task: the absolute slope of an ordinary least-squares line through its
// last `window` training successes (0 or 1, against the episode's index among the task's
// episodes), in success per episode; 0 until the task has ended `window` episodes. A task
// learnt or out of reach has a flat window and is drawn little; one being learnt, often.
//
// A draw, among the tasks still drawable (a source task whose HF steps, its running episodes
// counted at their episode limit, would pass `cap` with one more episode is no longer drawn; the
// target always is): with probability epsilon uniform (the exploration floor: every drawable task
// has at least epsilon / drawable), else in proportion to a score: the task's learning progress
// where measured, the largest measured progress where the task has no full window yet (untried
// tasks are tried), and the prior weights (teacher_lf: the LF ranking; teacher_uniform: equal)
// while no drawable task shows any progress, as at the start.
//
// Deterministic in its seed: draw k reads Rng(derive_seed(seed, k)), so the whole state is
// counters and windows, which to_json/load_json round-trip exactly (a checkpointed run resumes
// bit for bit). draw(), step(), end_episode() and drop_episode() allocate nothing.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "base/json.h"

namespace lfgen::rl {

struct TeacherConfig {
  int window = 40;            // episodes per task in its learning-progress slope (>= 2)
  double epsilon = 0.2;       // share of uniform draws, in [0, 1]
  long long cap = 0;          // most HF steps of any source task; 0: no cap (the target has none)
  std::vector<double> prior;  // a weight > 0 per task (target last); empty: uniform
  std::uint64_t seed = 0;

  // config.json's form (the seed is the run's: not written).
  Json to_json() const;
};

// One task's counters, as teacher.json reports them.
struct TeacherTaskStats {
  long long draws = 0;     // episodes drawn (started)
  long long episodes = 0;  // episodes ended (dropped ones not counted)
  long long successes = 0;
  long long steps = 0;  // HF env steps taken in the task's episodes
};

class TaskTeacher {
 public:
  TaskTeacher() = default;
  // `max_episode_steps`: each task's episode limit (target last), at least one task. Throws
  // lfgen::Error for a config out of range, or a cap below a source task's episode limit (that
  // task could never be drawn).
  TaskTeacher(TeacherConfig config, std::vector<int> max_episode_steps);

  int num_tasks() const { return static_cast<int>(max_steps_.size()); }
  int target() const { return num_tasks() - 1; }
  const TeacherConfig& config() const { return c_; }

  // The task of an episode about to start; books its episode limit against the task's cap.
  int draw();
  // One env step of a running episode of `task`.
  void step(int task) { ++stats_[task].steps; }
  // An episode of `task` ended after `length` steps.
  void end_episode(int task, bool success, int length);
  // A running episode of `task` was dropped after `length` steps (its batch was replaced).
  void drop_episode(int task, int length);

  // |slope| of the task's window (0 until it is full).
  double learning_progress(int task) const { return progress_[task]; }
  // Whether `task` may be drawn now.
  bool drawable(int task) const;
  // The probabilities the next draw uses (one per task; 0 for a capped one).
  std::span<const double> probabilities() {
    compute_probabilities();
    return probs_;
  }
  const TeacherTaskStats& stats(int task) const { return stats_[task]; }
  long long total_draws() const { return draws_; }

  // The whole state (counters, windows), exactly; load_json needs a teacher of the same tasks.
  Json to_json() const;
  void load_json(const Json& j);
  // teacher.json: the config, and per task (named by `names`, target last) its counters, its
  // learning progress, its prior and whether it is capped now.
  Json report(const std::vector<std::string>& names) const;

 private:
  void compute_probabilities();
  void update_progress(int task);

  TeacherConfig c_;
  std::vector<int> max_steps_;
  std::vector<TeacherTaskStats> stats_;
  std::vector<long long> booked_;      // steps of ended episodes + limits of running ones
  std::vector<unsigned char> window_;  // tasks x window successes, a ring per task
  std::vector<double> progress_;
  std::vector<double> probs_;
  long long draws_ = 0;
};

}  // namespace lfgen::rl
