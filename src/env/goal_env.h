// Goal-conditioned envs, for hindsight experience replay (HER). A GoalEnv is an Env whose flat
// observation holds an achieved goal and a desired goal, and whose reward and success are pure
// functions of the two: an agent can relabel a stored transition with another desired goal and
// recompute its reward without a simulator. The env's own step() returns exactly
// compute_reward() of the goals it wrote into the observation, and StepResult::success is
// is_success() of them.
//
// Find one with as_goal_env(env) (nullptr for an env that is not goal-conditioned).
#pragma once

#include <span>

#include "env/env.h"

namespace lfgen::env {

// Where the goals sit in the flat observation: the achieved goal is the floats
// [achieved_offset, achieved_offset + size), the desired goal [desired_offset, ... + size).
struct GoalLayout {
  int achieved_offset = 0;
  int desired_offset = 0;
  int size = 0;
};

class GoalEnv : public Env {
 public:
  virtual GoalLayout goal_layout() const = 0;
  // The reward of a step whose observation holds these goals (`size` floats each). Pure: it
  // reads only its arguments and the env's constant task and options, so it may be called from
  // any thread, at any time, on goals of any episode of this env. Allocates nothing.
  virtual float compute_reward(std::span<const float> achieved,
                               std::span<const float> desired) const = 0;
  // Whether the task's goal holds for these goals; pure like compute_reward.
  virtual bool is_success(std::span<const float> achieved,
                          std::span<const float> desired) const = 0;
  // Whether an episode ends (terminated) at the step where is_success() holds. False (the
  // default): episodes run to their limit, as panda-gym's; an agent then bootstraps through
  // every transition. True (pick_place_grid): a transition whose goals hold, real or relabelled,
  // is the episode's last under that goal, and a hindsight agent's target stops there.
  virtual bool terminates_on_success() const { return false; }

  // An env that plays several tasks in turn (the HF teacher's, rl/teacher_env.h) says which of
  // them its last ended episode played, and whose rewards relabel that task's transitions: a
  // hindsight agent stores the index with the episode. An env of one task: 0, and itself.
  virtual int ended_episode_task() const { return 0; }
  virtual const GoalEnv& task_goal_env(int /*task*/) const { return *this; }
};

inline GoalEnv* as_goal_env(Env& env) {
  return dynamic_cast<GoalEnv*>(&env);
}
inline const GoalEnv* as_goal_env(const Env& env) {
  return dynamic_cast<const GoalEnv*>(&env);
}

}  // namespace lfgen::env
