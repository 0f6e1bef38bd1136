// The environment interface. An Env is built from an immutable oomdp::Task (plus options) by
// the registry and owns only its episode state. Observations are written into a caller's float
// buffer of observation_space().flat_size() floats; actions are read from a buffer of
// action_space().flat_size() floats (a Discrete action is one float holding the index).
// reset() and step() allocate nothing.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "base/json.h"
#include "env/space.h"

namespace lfgen::env {

class Canvas;

// The part of the world a picture of the env shows, in the env's own units.
struct WorldBox {
  double x0 = 0.0, y0 = 0.0, x1 = 1.0, y1 = 1.0;
};

// What one step returns. `terminated`: the episode reached a terminal state (goal reached);
// `truncated`: it was cut at the episode limit. `success`: the task's goal holds.
struct StepResult {
  float reward = 0.0F;
  bool terminated = false;
  bool truncated = false;
  bool success = false;
  bool done() const { return terminated || truncated; }
};

class Env {
 public:
  virtual ~Env() = default;

  virtual const Space& observation_space() const = 0;
  virtual const Space& action_space() const = 0;

  // Starts an episode whose every random draw comes from `seed`; writes the first observation.
  virtual void reset(std::uint64_t seed, std::span<float> obs) = 0;
  // Applies `action` (must be inside action_space(), else lfgen::Error) and writes the next
  // observation. Stepping after the episode ended is an error (lfgen::Error).
  virtual StepResult step(std::span<const float> action, std::span<float> obs) = 0;

  // Steps taken in the current episode and the episode limit (truncation).
  virtual int episode_steps() const = 0;
  virtual int max_episode_steps() const = 0;

  // The episode's state for traces and tests (agent pose, inventory, item positions, ...), as
  // JSON. Not for hot paths: it allocates.
  virtual Json state_json() const = 0;
  // The current layout (item positions and the agent's pose) in the form that the env's
  // "layout" option accepts, so that an exact scenario can be replayed.
  virtual Json layout_json() const = 0;
  // Draws the current state (arena, items, agent, optionally beams) onto a canvas that shows
  // world_box().
  virtual void draw(Canvas& canvas, bool beams) const = 0;
  // The box a picture should show (the arena and its walls).
  virtual WorldBox world_box() const { return {}; }

  // An exploration aid for training episodes: the probability that an episode starts with the
  // task's object already in the gripper (the HER paper's aid for pick-and-place: Andrychowicz
  // et al. 2017, sec. 4.1, start half of the training episodes with the box grasped). Only the
  // trainer's training envs get it (rl/train.h, HerConfig::held_start); evaluations, rollouts
  // and every other use see the task as defined. Applies from the next reset. An env without a
  // held start (has_held_start() false) ignores it; the trainer refuses such a config first.
  virtual bool has_held_start() const { return false; }
  virtual void set_held_start(double /*probability*/) {}
};

}  // namespace lfgen::env
