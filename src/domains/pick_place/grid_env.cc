#include "domains/pick_place/grid_env.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "env/canvas.h"

namespace lfgen::domains::pick_place {
namespace {

constexpr int kDelta[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
constexpr float kPositionHigh = (GridEnv::kMaxSide - 1) * static_cast<float>(kCellSize);

}  // namespace

env::EnvInfo GridEnv::info() {
  env::EnvInfo i;
  i.name = kName;
  i.doc =
      "pick-and-place LF: 3D gridworld of 5 cm cells, 7 actions, 17 floats (goals last); see "
      "grid_env.h";
  i.options = {{"max_steps", 50.0, "episode limit in steps (truncation)"},
               {"step_reward", -1.0, "reward of a step that does not reach the goal"},
               {"goal_reward", 1000.0, "reward of the step that reaches the goal (terminates)"}};
  const env::EnvInfo meta = i;  // name and options, for resolve_options
  i.make = [meta](const oomdp::Task& task,
                  const env::EnvOptions& options) -> std::unique_ptr<env::Env> {
    const auto resolved = env::resolve_options(meta, options);
    return std::make_unique<GridEnv>(read_task(task, kSizeLimits, kName), resolved, options.layout);
  };
  // Every task that reads and whose layout parses builds: cheaper than make (no env state).
  i.can_build = [meta](const oomdp::Task& task, const env::EnvOptions& options, std::string* why) {
    try {
      const auto resolved = env::resolve_options(meta, options);
      const PickPlaceTask t = read_task(task, kSizeLimits, kName);
      read_max_steps(resolved, kName);
      read_reward(resolved, "step_reward", kName);
      read_reward(resolved, "goal_reward", kName);
      if (!options.layout.is_null()) GridEnv(t, resolved, options.layout);
      return true;
    } catch (const Error& e) {
      if (why) *why = e.what();
      return false;
    }
  };
  i.goal_holds_at_reset = [meta](const oomdp::Task& task, const env::EnvOptions& options) {
    try {
      return GridEnv(read_task(task, kSizeLimits, kName), env::resolve_options(meta, options),
                     Json())
          .goal_holds_at_every_reset();
    } catch (const Error&) {
      return false;  // not buildable: can_build says why
    }
  };
  return i;
}

bool GridEnv::goal_holds_at_every_reset() const {
  if (task_.goal == Goal::kPick) return false;
  const int free_cells = nx_ * ny_ * nz_ - (num_distractor_cells_ > 0 ? 1 : 0);
  return free_cells == 1;
}

GridEnv::GridEnv(const PickPlaceTask& task, const std::map<std::string, double>& options,
                 const Json& layout)
    : task_(task),
      nx_(static_cast<int>(task.length)),
      ny_(static_cast<int>(task.width)),
      nz_(static_cast<int>(task.height)),
      max_steps_(read_max_steps(options, kName)),
      step_reward_(read_reward(options, "step_reward", kName)),
      goal_reward_(read_reward(options, "goal_reward", kName)),
      obs_space_(env::Space::discrete(1)),
      act_space_(env::Space::discrete(kNumActions)) {
  LFGEN_CHECK(nx_ >= 1 && nx_ <= kMaxSide && ny_ >= 1 && ny_ <= kMaxSide && nz_ >= 1 &&
              nz_ <= kMaxSide);
  std::vector<float> high(kObsSize, kPositionHigh);
  high[kClosed] = high[kHeld] = 1.0F;
  obs_space_ = env::Space::box({kObsSize}, std::vector<float>(kObsSize, 0.0F), std::move(high));
  if (task_.objects == 2) find_distractor_cells();
  if (!layout.is_null()) {
    fixed_layout_ = parse_layout(layout);
    fixed_ = true;
  }
}

void GridEnv::find_distractor_cells() {
  // A floor cell qualifies when another floor cell is left for the cube and the workspace minus
  // that cell is connected (a breadth-first search per candidate, once per env).
  const int floor = nx_ * ny_, cells = floor * nz_;
  if (floor < 2) return;
  std::array<std::int16_t, kMaxSide * kMaxSide * kMaxSide> queue{};
  std::array<std::uint8_t, kMaxSide * kMaxSide * kMaxSide> seen{};
  for (int c = 0; c < floor; ++c) {
    std::fill(seen.begin(), seen.end(), 0);
    seen[c] = 1;
    const int start = c == 0 ? 1 : 0;
    int head = 0, tail = 0, reached = 1;
    queue[tail++] = static_cast<std::int16_t>(start);
    seen[start] = 1;
    while (head < tail) {
      const Cell at = cell(queue[head++]);
      for (const auto& d : kDelta) {
        const Cell nb{at.x + d[0], at.y + d[1], at.z + d[2]};
        if (!inside(nb) || seen[index(nb)]) continue;
        seen[index(nb)] = 1;
        queue[tail++] = static_cast<std::int16_t>(index(nb));
        ++reached;
      }
    }
    if (reached == cells - 1) distractor_cells_[num_distractor_cells_++] = std::int16_t(c);
  }
}

GridEnv::Layout GridEnv::parse_layout(const Json& j) const {
  const std::string where = std::string(kName) + " layout: ";
  if (!j.is_object()) throw Error(where + "must be a JSON object, got " + j.dump());
  for (const auto& [key, value] : j.items()) {
    if (key != "effector" && key != "object" && key != "target" && key != "distractor") {
      throw Error(where + "unknown key '" + key +
                  "'; valid keys: effector, object, target, distractor");
    }
  }
  auto read_cell = [&](const char* key) {
    if (!j.contains(key)) throw Error(where + "needs \"" + key + "\": [x, y, z]");
    const Json& p = j.at(key);
    if (!p.is_array() || p.size() != 3) {
      throw Error(where + key + " must be [x, y, z] (cells)" +
                  (std::string(key) == "object" ? " or \"held\"" : "") + ", got " + p.dump());
    }
    int v[3];
    for (int i = 0; i < 3; ++i) {
      if (!p[i].is_number() || !std::isfinite(p[i].get<double>()) ||
          std::floor(p[i].get<double>()) != p[i].get<double>()) {
        throw Error(where + key + " must hold integers (cells), got " + p.dump());
      }
      v[i] = static_cast<int>(p[i].get<double>());
    }
    const Cell c{v[0], v[1], v[2]};
    if (!inside(c)) {
      throw Error(
          fmt::format("{}{} ({}, {}, {}) is outside the {} x {} x {} workspace (x in 0..{}, "
                      "y in 0..{}, z in 0..{})",
                      where, key, c.x, c.y, c.z, nx_, ny_, nz_, nx_ - 1, ny_ - 1, nz_ - 1));
    }
    return c;
  };
  Layout l;
  l.effector = read_cell("effector");
  l.held = j.contains("object") && j.at("object") == "held";
  l.object = l.held ? l.effector : read_cell("object");
  l.target = read_cell("target");
  if (l.object.z != 0 && !l.held) {
    throw Error(where + "the object must start on the floor (z = 0), or be \"held\"");
  }
  const bool wants = task_.objects == 2 && nx_ * ny_ > 1;
  const bool given = j.contains("distractor") && !j.at("distractor").is_null();
  if (wants && !given) {
    throw Error(where + "this task has 2 objects: give \"distractor\": [x, y, 0]");
  }
  if (!wants && given) {
    throw Error(where +
                (task_.objects == 1 ? "a 1-object task has no distractor"
                                    : "a 1 x 1 floor has no cell for the distractor") +
                "; drop \"distractor\" or set it to null");
  }
  if (given) {
    l.distractor = read_cell("distractor");
    l.has_distractor = true;
    if (l.distractor.z != 0) throw Error(where + "the distractor must stand on the floor (z = 0)");
    for (const auto& [what, c] : {std::pair{"effector", l.effector}, std::pair{"object", l.object},
                                  std::pair{"target", l.target}}) {
      if (c == l.distractor) throw Error(where + what + " is on the distractor's cell");
    }
  }
  return l;
}

int GridEnv::draw_except(Rng& rng, int n, const int* skip, int skips) {
  int k = static_cast<int>(rng.below(static_cast<std::uint64_t>(n - skips)));
  for (int i = 0; i < skips; ++i) k += k >= skip[i];
  return k;
}

void GridEnv::reset(std::uint64_t seed, std::span<float> obs) {
  LFGEN_CHECK(static_cast<int>(obs.size()) == kObsSize);
  if (fixed_) {
    effector_ = fixed_layout_.effector;
    object_ = fixed_layout_.object;
    target_ = fixed_layout_.target;
    distractor_ = fixed_layout_.distractor;
    has_distractor_ = fixed_layout_.has_distractor;
    closed_ = held_ = fixed_layout_.held;
  } else {
    closed_ = held_ = false;
    Rng rng(seed);
    const int floor = nx_ * ny_, cells = floor * nz_;
    has_distractor_ = num_distractor_cells_ > 0;
    int skip[2] = {0, 0}, skips = 0;
    if (has_distractor_) {
      const int d = distractor_cells_[rng.below(static_cast<std::uint64_t>(num_distractor_cells_))];
      distractor_ = cell(d);
      skip[skips++] = d;
    }
    const int o = draw_except(rng, floor, skip, skips);
    object_ = cell(o);
    // `skip` sorted ascending: the distractor's and the cube's indices.
    skip[skips++] = o;
    if (skips == 2 && skip[0] > skip[1]) std::swap(skip[0], skip[1]);
    // The target: on the floor with probability 0.3, else on a uniform layer (the floor too).
    const bool on_floor = rng.uniform() < kFloorTargetProbability;
    const int layer = on_floor ? 0 : static_cast<int>(rng.below(static_cast<std::uint64_t>(nz_)));
    if (layer > 0) {
      target_ =
          cell(layer * floor + static_cast<int>(rng.below(static_cast<std::uint64_t>(floor))));
    } else {
      target_ = floor > skips ? cell(draw_except(rng, floor, skip, skips)) : object_;
    }
    effector_ = cells > skips ? cell(draw_except(rng, cells, skip, skips)) : object_;
    if (held_start_drawn(seed, held_start_)) {
      object_ = effector_;
      closed_ = held_ = true;
    }
  }
  start_ = object_;
  steps_ = 0;
  done_ = false;
  write_obs(obs);
}

void GridEnv::set_held_start(double probability) {
  held_start_ = check_held_start(probability, kName);
}

bool GridEnv::is_success(std::span<const float> achieved, std::span<const float> desired) const {
  LFGEN_CHECK(achieved.size() >= kGoalSize && desired.size() >= kGoalSize);
  constexpr float kHalf = 0.5F * static_cast<float>(kCellSize);
  if (task_.goal == Goal::kPick) return achieved[2] >= desired[2] - kHalf;
  for (int i = 0; i < kGoalSize; ++i) {
    if (!(std::abs(achieved[i] - desired[i]) < kHalf)) return false;
  }
  return true;
}

float GridEnv::compute_reward(std::span<const float> achieved,
                              std::span<const float> desired) const {
  return is_success(achieved, desired) ? goal_reward_ : step_reward_;
}

env::StepResult GridEnv::step(std::span<const float> action, std::span<float> obs) {
  LFGEN_CHECK(static_cast<int>(obs.size()) == kObsSize);
  check_step(kName, done_, act_space_, action);
  ++steps_;
  const int a = static_cast<int>(action[0]);
  if (a == kToggle) {
    if (!closed_) {
      closed_ = true;
      held_ = effector_ == object_;
    } else {
      closed_ = false;
      if (held_) {
        held_ = false;
        // Falls straight down to the floor or onto the distractor.
        while (object_.z > 0 && !blocked({object_.x, object_.y, object_.z - 1})) --object_.z;
      }
    }
  } else {
    const Cell next{effector_.x + kDelta[a][0], effector_.y + kDelta[a][1],
                    effector_.z + kDelta[a][2]};
    if (inside(next) && !blocked(next)) {
      effector_ = next;
      if (held_) object_ = next;
    }
  }
  write_obs(obs);
  const auto achieved = obs.subspan(kAchieved, kGoalSize);
  const auto desired = obs.subspan(kDesired, kGoalSize);
  env::StepResult r;
  r.success = is_success(achieved, desired);
  r.reward = compute_reward(achieved, desired);
  r.terminated = r.success;
  r.truncated = !r.terminated && steps_ >= max_steps_;
  done_ = r.terminated || r.truncated;
  return r;
}

void GridEnv::write_obs(std::span<float> obs) const {
  const float s = static_cast<float>(kCellSize);
  auto put = [&obs, s](int at, int x, int y, int z) {
    obs[at] = static_cast<float>(x) * s;
    obs[at + 1] = static_cast<float>(y) * s;
    obs[at + 2] = static_cast<float>(z) * s;
  };
  put(kEffectorPos, effector_.x, effector_.y, effector_.z);
  put(kObjectPos, object_.x, object_.y, object_.z);
  put(kTargetPos, target_.x, target_.y, target_.z);
  obs[kClosed] = closed_ ? 1.0F : 0.0F;
  obs[kHeld] = held_ ? 1.0F : 0.0F;
  switch (task_.goal) {
    case Goal::kReach:
      put(kAchieved, effector_.x, effector_.y, effector_.z);
      put(kDesired, object_.x, object_.y, object_.z);
      break;
    case Goal::kPick:
      // Only a held cube's height counts (grid_env.h).
      put(kAchieved, object_.x, object_.y, held_ ? object_.z : 0);
      put(kDesired, start_.x, start_.y, 1);  // one cell up: a held start's cube may start higher
      break;
    case Goal::kPickAndPlace:
      put(kAchieved, object_.x, object_.y, object_.z);
      put(kDesired, target_.x, target_.y, target_.z);
      break;
  }
}

namespace {
Json cell_json(int x, int y, int z) {
  return Json::array({x, y, z});
}
}  // namespace

Json GridEnv::layout_json() const {
  Json j;
  j["effector"] = cell_json(effector_.x, effector_.y, effector_.z);
  j["object"] = held_ ? Json("held") : cell_json(object_.x, object_.y, object_.z);
  j["target"] = cell_json(target_.x, target_.y, target_.z);
  j["distractor"] =
      has_distractor_ ? cell_json(distractor_.x, distractor_.y, distractor_.z) : Json(nullptr);
  return j;
}

Json GridEnv::state_json() const {
  Json j = layout_json();
  j["object"] = cell_json(object_.x, object_.y, object_.z);  // cells, held or not
  j["steps"] = steps_;
  j["gripper"] = closed_ ? "closed" : "open";
  j["held"] = held_;
  j["done"] = done_;
  return j;
}

TwoViews GridEnv::views() const {
  return {0.0, double(nx_), 0.0, double(ny_), 0.0, double(nz_), 1.0};
}

void GridEnv::draw(env::Canvas& canvas, bool /*beams*/) const {
  const TwoViews v = views();
  const env::Color grid{0.8, 0.8, 0.8}, border{0.3, 0.3, 0.3}, cube{0.2, 0.6, 0.9},
      distractor{0.85, 0.55, 0.2}, target{0.2, 0.8, 0.3, 0.5}, open{0.9, 0.2, 0.2},
      closed{0.5, 0.05, 0.05};
  // Cell grids of both views, then the workspace's outline.
  for (int x = 0; x < nx_; ++x) {
    for (int y = 0; y < ny_; ++y) v.stroke_box(canvas, x + 0.5, y + 0.5, 0.5, 0.5, 0.5, 0.5, grid);
    for (int z = 0; z < nz_; ++z) v.stroke_box(canvas, x + 0.5, 0.5, z + 0.5, 0.5, 0.5, 0.5, grid);
  }
  v.stroke_box(canvas, nx_ / 2.0, ny_ / 2.0, nz_ / 2.0, nx_ / 2.0, ny_ / 2.0, nz_ / 2.0, border,
               2.0);
  auto centre = [](const Cell& c, double* p) {
    p[0] = c.x + 0.5;
    p[1] = c.y + 0.5;
    p[2] = c.z + 0.5;
  };
  double p[3];
  centre(target_, p);
  v.fill_box(canvas, p[0], p[1], p[2], 0.45, 0.45, 0.45, target);
  if (has_distractor_) {
    centre(distractor_, p);
    v.fill_box(canvas, p[0], p[1], p[2], 0.4, 0.4, 0.4, distractor);
  }
  centre(object_, p);
  v.fill_box(canvas, p[0], p[1], p[2], 0.35, 0.35, 0.35, cube);
  centre(effector_, p);
  v.fill_disc(canvas, p[0], p[1], p[2], 0.22, closed_ ? closed : open);
  v.captions(canvas);
}

}  // namespace lfgen::domains::pick_place
