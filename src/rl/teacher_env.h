// TeacherEnv: one env slot of the HF teacher's batch (rl/teacher.h, TrainTask::mix in
// rl/train.h). It holds one env of every task of the set, built once per batch, and at each
// episode's reset plays the task the teacher draws: one VecEnv, one agent, one replay, mixed
// tasks, nothing rebuilt or allocated per step. It tells the teacher every step and episode end
// of the task it plays, and the trainer which task its last ended episode played.
//
// For goal-conditioned tasks (HER) it is a GoalEnv whose relabelling rewards are, per stored
// episode, those of the task the episode played (GoalEnv::ended_episode_task, task_goal_env).
// Internal to the trainer; no libtorch here.
#pragma once

#include <algorithm>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "base/error.h"
#include "env/env.h"
#include "env/goal_env.h"
#include "rl/teacher.h"

namespace lfgen::rl::training {

// What the trainer asks of a slot, whatever its env kind.
class TeacherSlot {
 public:
  virtual ~TeacherSlot() = default;
  // The task of the running episode (-1 when none runs) and of the last ended one.
  virtual int current_task() const = 0;
  virtual int ended_task() const = 0;
  // The running episode is dropped (its batch is being replaced): its booking is released.
  virtual void drop_running() = 0;
};

template <class Base>
class TeacherEnvOf : public Base, public TeacherSlot {
 public:
  // `envs`: one per task of the teacher (target last), all with the spaces of the first.
  TeacherEnvOf(std::vector<std::unique_ptr<env::Env>> envs, TaskTeacher* teacher)
      : envs_(std::move(envs)), teacher_(teacher) {
    LFGEN_CHECK(teacher_ != nullptr && static_cast<int>(envs_.size()) == teacher_->num_tasks());
    for (const auto& e : envs_) {
      limit_ = std::max(limit_, e->max_episode_steps());
      if (!(e->observation_space() == envs_[0]->observation_space()) ||
          !(e->action_space() == envs_[0]->action_space())) {
        throw Error("the teacher's tasks have envs of other spaces (" +
                    e->observation_space().describe() + " / " + e->action_space().describe() +
                    " against " + envs_[0]->observation_space().describe() + " / " +
                    envs_[0]->action_space().describe() +
                    "): a policy carries only between tasks of one fidelity");
      }
    }
  }

  int current_task() const override { return running_ ? current_ : -1; }
  int ended_task() const override { return ended_; }
  void drop_running() override {
    if (running_) teacher_->drop_episode(current_, envs_[current_]->episode_steps());
    running_ = false;
  }

  const env::Space& observation_space() const override { return envs_[0]->observation_space(); }
  const env::Space& action_space() const override { return envs_[0]->action_space(); }
  void reset(std::uint64_t seed, std::span<float> obs) override {
    drop_running();
    current_ = teacher_->draw();
    running_ = true;
    envs_[current_]->reset(seed, obs);
  }
  env::StepResult step(std::span<const float> action, std::span<float> obs) override {
    const env::StepResult r = envs_[current_]->step(action, obs);
    teacher_->step(current_);
    if (r.done()) {
      teacher_->end_episode(current_, r.success, envs_[current_]->episode_steps());
      ended_ = current_;
      running_ = false;
    }
    return r;
  }
  int episode_steps() const override { return envs_[current_]->episode_steps(); }
  int max_episode_steps() const override { return limit_; }
  Json state_json() const override { return envs_[current_]->state_json(); }
  Json layout_json() const override { return envs_[current_]->layout_json(); }
  void draw(env::Canvas& canvas, bool beams) const override {
    envs_[current_]->draw(canvas, beams);
  }
  env::WorldBox world_box() const override { return envs_[current_]->world_box(); }
  bool has_held_start() const override {
    return std::all_of(envs_.begin(), envs_.end(),
                       [](const auto& e) { return e->has_held_start(); });
  }
  void set_held_start(double probability) override {
    for (auto& e : envs_) e->set_held_start(probability);
  }

 protected:
  std::vector<std::unique_ptr<env::Env>> envs_;
  TaskTeacher* teacher_;
  int limit_ = 0;
  int current_ = 0;
  int ended_ = 0;
  bool running_ = false;
};

class TeacherEnv final : public TeacherEnvOf<env::Env> {
 public:
  using TeacherEnvOf<env::Env>::TeacherEnvOf;
};

// The goal-conditioned form: every task's env is a GoalEnv with one goal layout.
class TeacherGoalEnv final : public TeacherEnvOf<env::GoalEnv> {
 public:
  TeacherGoalEnv(std::vector<std::unique_ptr<env::Env>> envs, TaskTeacher* teacher)
      : TeacherEnvOf<env::GoalEnv>(std::move(envs), teacher) {
    for (const auto& e : envs_) {
      const env::GoalEnv* g = env::as_goal_env(*e);
      LFGEN_CHECK(g != nullptr);
      const env::GoalLayout a = g->goal_layout(), b = goal(0).goal_layout();
      if (a.achieved_offset != b.achieved_offset || a.desired_offset != b.desired_offset ||
          a.size != b.size || g->terminates_on_success() != goal(0).terminates_on_success()) {
        throw Error(
            "the teacher's tasks place their goals differently in the observation: a hindsight "
            "agent relabels one layout; give it tasks of one env");
      }
    }
  }
  env::GoalLayout goal_layout() const override { return goal(0).goal_layout(); }
  float compute_reward(std::span<const float> achieved,
                       std::span<const float> desired) const override {
    return goal(current_).compute_reward(achieved, desired);
  }
  bool is_success(std::span<const float> achieved, std::span<const float> desired) const override {
    return goal(current_).is_success(achieved, desired);
  }
  bool terminates_on_success() const override { return goal(0).terminates_on_success(); }
  int ended_episode_task() const override { return ended_; }
  const env::GoalEnv& task_goal_env(int task) const override { return goal(task); }

 private:
  const env::GoalEnv& goal(int task) const { return *env::as_goal_env(*envs_[task]); }
};

// The slot env for `envs` (one per task): goal-conditioned when the first one is; `slot`
// receives its TeacherSlot.
inline std::unique_ptr<env::Env> make_teacher_env(std::vector<std::unique_ptr<env::Env>> envs,
                                                  TaskTeacher* teacher, TeacherSlot** slot) {
  if (env::as_goal_env(*envs.front()) != nullptr) {
    auto e = std::make_unique<TeacherGoalEnv>(std::move(envs), teacher);
    *slot = e.get();
    return e;
  }
  auto e = std::make_unique<TeacherEnv>(std::move(envs), teacher);
  *slot = e.get();
  return e;
}

}  // namespace lfgen::rl::training
