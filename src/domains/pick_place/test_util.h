// Test helpers of the pick-and-place domain: tasks written inline, envs with fixed layouts, and
// the scripted policies that show every goal can be reached in both fidelities.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "domains/pick_place/grid_env.h"
#include "domains/pick_place/panda_arm.h"
#include "domains/pick_place/panda_env.h"
#include "env/registry.h"
#include "oomdp/task.h"

namespace lfgen::domains::pick_place::testing {

inline oomdp::Task pick_place_task(const std::string& goal, double length, double width,
                                   double height, int objects = 1) {
  return oomdp::Task(
      goal, {{"workspace", "wall", {{"length", length}, {"width", width}, {"height", height}}},
             {"cubes", "object", {{"count", double(objects)}}}});
}

inline std::unique_ptr<env::Env> make(const std::string& name, const oomdp::Task& task,
                                      const Json& layout = nullptr,
                                      std::map<std::string, double> values = {}) {
  env::EnvOptions o;
  o.values = std::move(values);
  o.layout = layout;
  return env::make_env(name, task, o);
}

// Steps the LF env with one action; returns the result, writes the observation.
inline env::StepResult act(env::Env& e, int a, std::vector<float>& obs) {
  const float x[1] = {static_cast<float>(a)};
  return e.step(x, obs);
}

// The LF cell an observation's position triple [i, i + 3) names.
inline std::array<int, 3> cell_at(const std::vector<float>& obs, int i) {
  std::array<int, 3> c{};
  for (int k = 0; k < 3; ++k) c[k] = static_cast<int>(std::lround(obs[i + k] / kCellSize));
  return c;
}

// The LF scripted policy: shortest paths (breadth-first, around the distractor) to the cube,
// grasp, then up one cell (pick) or along a shortest path to the target (pick_and_place). It
// reads the observation and the env's state (for the distractor, which is not observed).
class GridScript {
 public:
  GridScript(Goal goal, int nx, int ny, int nz) : goal_(goal), n_{nx, ny, nz} {}

  int action(const std::vector<float>& obs, const Json& state) const {
    const auto e = cell_at(obs, 0), o = cell_at(obs, 3), t = cell_at(obs, 6);
    const bool held = obs[10] > 0.5F;
    std::array<int, 3> d{-1, -1, -1};
    if (!state["distractor"].is_null()) {
      for (int k = 0; k < 3; ++k) d[k] = state["distractor"][k].get<int>();
    }
    if (!held) {
      if (e != o) return step_towards(e, o, d);
      return GridEnv::kToggle;  // opens a closed empty gripper first, then closes on the cube
    }
    if (goal_ == Goal::kPick) return GridEnv::kPlusZ;
    return step_towards(e, t, d);
  }

 private:
  // First action of a shortest path from a to b avoiding cell d.
  int step_towards(std::array<int, 3> a, std::array<int, 3> b, std::array<int, 3> d) const {
    static constexpr int kDelta[6][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                         {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    const int cells = n_[0] * n_[1] * n_[2];
    auto idx = [&](const std::array<int, 3>& c) { return c[0] + n_[0] * (c[1] + n_[1] * c[2]); };
    std::vector<int> first(cells, -1), queue;
    std::vector<char> seen(cells, 0);
    seen[idx(a)] = 1;
    queue.push_back(idx(a));
    for (std::size_t h = 0; h < queue.size(); ++h) {
      const int i = queue[h];
      const std::array<int, 3> c{i % n_[0], (i / n_[0]) % n_[1], i / (n_[0] * n_[1])};
      if (c == b) return first[i];
      for (int k = 0; k < 6; ++k) {
        const std::array<int, 3> nb{c[0] + kDelta[k][0], c[1] + kDelta[k][1], c[2] + kDelta[k][2]};
        if (nb[0] < 0 || nb[0] >= n_[0] || nb[1] < 0 || nb[1] >= n_[1] || nb[2] < 0 ||
            nb[2] >= n_[2] || nb == d || seen[idx(nb)]) {
          continue;
        }
        seen[idx(nb)] = 1;
        first[idx(nb)] = first[i] < 0 ? k : first[i];
        queue.push_back(idx(nb));
      }
    }
    return -1;  // unreachable: the placement rules forbid it
  }

  Goal goal_;
  std::array<int, 3> n_;
};

// The HF scripted controller: above the cube, descend, close, lift, carry, lower, open. It
// reads only the observation (effector, finger width, cube, desired goal). A target up in the
// air is held there (opening would drop the cube); one at table height is let go.
class PandaScript {
 public:
  explicit PandaScript(Goal goal) : goal_(goal) {}

  std::array<float, 4> action(const std::vector<float>& obs) {
    const float* p = obs.data() + PandaEnv::kEffectorPos;
    const float* o = obs.data() + PandaEnv::kObjectPos;
    const float* goal = obs.data() + PandaEnv::kDesired;
    double to[3];
    float grip = 1.0F;  // open
    if (goal_ == Goal::kReach) phase_ = kReach;
    switch (phase_) {
      case kReach:
        set(to, o[0], o[1], o[2] + 0.03);
        break;
      case kAbove:
        set(to, o[0], o[1], o[2] + 0.08);
        if (std::hypot(p[0] - o[0], p[1] - o[1]) < 0.01 && std::abs(p[2] - to[2]) < 0.03) {
          phase_ = kDescend;
        }
        break;
      case kDescend:
        set(to, o[0], o[1], o[2]);
        if (dist(p, o) < 0.01) phase_ = kClose;
        // Knocked aside (a finger landed on the distractor): up again, and down from above.
        if (std::hypot(p[0] - o[0], p[1] - o[1]) > 0.015) phase_ = kAbove;
        break;
      case kClose:
        set(to, o[0], o[1], o[2]);
        grip = -1.0F;
        if (++closing_ >= 3) phase_ = kCarry;
        break;
      case kCarry:
        grip = -1.0F;
        if (goal_ == Goal::kPick) {
          set(to, p[0], p[1], o[2] + 0.1);
        } else {
          set(to, goal[0], goal[1], goal[2]);
          if (goal[2] < 0.03 && dist(o, goal) < 0.01) phase_ = kRelease;
        }
        break;
      case kRelease:
        set(to, goal[0], goal[1], goal[2]);
        break;
    }
    std::array<float, 4> a{};
    for (int i = 0; i < 3; ++i) {
      a[i] = static_cast<float>(std::clamp((to[i] - p[i]) / PandaArm::kMoveScale, -1.0, 1.0));
    }
    a[3] = grip;
    return a;
  }

 private:
  enum Phase { kReach, kAbove, kDescend, kClose, kCarry, kRelease };
  static void set(double* to, double x, double y, double z) {
    to[0] = x;
    to[1] = y;
    to[2] = z;
  }
  static double dist(const float* a, const float* b) {
    return std::sqrt(std::pow(a[0] - b[0], 2) + std::pow(a[1] - b[1], 2) +
                     std::pow(a[2] - b[2], 2));
  }
  Goal goal_;
  Phase phase_ = kAbove;
  int closing_ = 0;
};

}  // namespace lfgen::domains::pick_place::testing
