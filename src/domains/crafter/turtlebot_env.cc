#include "domains/crafter/turtlebot_env.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/json_parse.h"
#include "base/quote.h"
#include "env/canvas.h"

namespace lfgen::domains::crafter {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRobotGrid = 0.05;  // m, the fallback's grid of robot positions

bool is_item(Kind k) {
  return k >= Kind::kTree;
}

double json_number(const Json& j, const std::string& what) {
  if (!j.is_number() || !std::isfinite(j.get<double>())) {
    throw Error("crafter_turtlebot layout: " + what + " must be a finite number (metres or " +
                "radians), got " + json_excerpt(j));
  }
  return j.get<double>();
}

// Number of lattice positions lo + gap * i that fit in [lo, hi].
int lattice_count(double lo, double hi, double gap) {
  if (hi < lo) return 0;
  return static_cast<int>(std::floor((hi - lo) / gap + 1e-9)) + 1;
}

}  // namespace

env::EnvInfo TurtlebotEnv::info() {
  env::EnvInfo i;
  i.name = kName;
  i.doc =
      "crafter HF: kinematic TurtleBot, 20 exact beams (83 floats), 5 actions; see "
      "turtlebot_env.h";
  i.options = shared_options(600);
  i.options.push_back({"wall_penalty", -10.0, "reward of a forward move into the wall"});
  i.options.push_back({"reach", 0.45, "m: how far an item may be to be in front"});
  const env::EnvInfo meta = i;  // name and options, for resolve_options
  i.make = [meta](const oomdp::Task& task,
                  const env::EnvOptions& options) -> std::unique_ptr<env::Env> {
    const auto resolved = env::resolve_options(meta, options);
    return std::make_unique<TurtlebotEnv>(read_task(task, kSizeLimits, kName), resolved,
                                          options.layout, options.role);
  };
  return i;
}

TurtlebotEnv::TurtlebotEnv(const CrafterTask& task, const std::map<std::string, double>& options,
                           const Json& layout, env::TaskRole role)
    : task_(task),
      rewards_(read_rewards(options, role, kName)),
      max_steps_(read_max_steps(options, kName)),
      w_(task.width),
      h_(task.height),
      reach_(options.at("reach")),
      obs_space_(env::Space::discrete(1)),
      act_space_(env::Space::discrete(kNumActions)) {
  if (!(reach_ > 0.0 && reach_ <= 10.0)) {
    throw Error(fmt::format("{}: option reach = {} must be in (0, 10] m", kName, reach_));
  }
  std::vector<float> high(kObsSize, 1.0F);
  for (int i = kBeams * kSlotsPerBeam; i < kObsSize; ++i) high[i] = kInventoryHigh;
  obs_space_ = env::Space::box({kObsSize}, std::vector<float>(kObsSize, 0.0F), std::move(high));

  // The reference packing: does the task fit, and where may the robot then stand?
  const int nx = lattice_count(kWallGap, w_ - kWallGap, kItemGap);
  const int ny = lattice_count(kWallGap, h_ - kWallGap, kItemGap);
  lattice_slots_ = nx * ny;
  if (task_.items() <= lattice_slots_) {
    Layout l;
    robot_spots_ = 0;
    const int gx = static_cast<int>(std::floor(w_ / kRobotGrid)),
              gy = static_cast<int>(std::floor(h_ / kRobotGrid));
    for (int s = 0; s < task_.items(); ++s) {
      const int column = s % nx, row = s / nx;
      l.cx[s] = kWallGap + kItemGap * column;
      l.cy[s] = kWallGap + kItemGap * row;
    }
    for (int j = 0; j < gy; ++j) {
      for (int i = 0; i < gx; ++i) {
        const double x = (i + 0.5) * kRobotGrid, y = (j + 0.5) * kRobotGrid;
        bool ok = true;
        for (int s = 0; s < task_.items() && ok; ++s) {
          const double dx = x - l.cx[s], dy = y - l.cy[s];
          ok = dx * dx + dy * dy >= kRobotGap * kRobotGap;
        }
        robot_spots_ += ok;
      }
    }
  }
  if (task_.items() > lattice_slots_ || robot_spots_ == 0) {
    throw Error(fmt::format(
        "{}: {} items ({} trees, {} rocks, {} tables) cannot be placed in a {} x {} m arena: "
        "centres must be {} m apart, {} m from the walls and {} m from the robot, and this size "
        "holds at most {}{}; use a larger arena or fewer items",
        kName, task_.items(), task_.trees, task_.rocks, task_.tables, w_, h_, kItemGap, kWallGap,
        kRobotGap, lattice_slots_,
        task_.items() <= lattice_slots_ ? " with no room left for the robot" : ""));
  }
  if (!layout.is_null()) {
    fixed_layout_ = parse_layout(layout);
    fixed_ = true;
  }
}

TurtlebotEnv::Layout TurtlebotEnv::parse_layout(const Json& j) const {
  const std::string who = std::string(kName) + " layout";
  if (!j.is_object()) throw Error(who + ": must be a JSON object, got " + json_excerpt(j));
  for (const auto& [key, value] : j.items()) {
    if (key != "agent" && key != "trees" && key != "rocks" && key != "tables") {
      throw Error(who + ": unknown key " + quote(key) +
                  "; valid keys: agent, trees, rocks, tables");
    }
  }
  Layout l;
  const std::pair<Kind, int> kinds[] = {
      {Kind::kTree, task_.trees}, {Kind::kRock, task_.rocks}, {Kind::kTable, task_.tables}};
  for (const auto& [kind, count] : kinds) {
    const char* key = layout_key(kind);
    const Json empty = Json::array();
    const Json& list = j.contains(key) ? j.at(key) : empty;
    if (!list.is_array() || static_cast<int>(list.size()) != count) {
      throw Error(
          fmt::format("{}: '{}' must list {} centres [x, y] in metres (the task's count), "
                      "got {}",
                      who, key, count, json_excerpt(list)));
    }
    for (const auto& p : list) {
      if (!p.is_array() || p.size() != 2) {
        throw Error(
            fmt::format("{}: each of '{}' must be [x, y], got {}", who, key, json_excerpt(p)));
      }
      const double x = json_number(p[0], key), y = json_number(p[1], key);
      if (x - kItemHalf < 0 || x + kItemHalf > w_ || y - kItemHalf < 0 || y + kItemHalf > h_) {
        throw Error(
            fmt::format("{}: the {} square at ({}, {}) does not lie inside the {} x {} m "
                        "arena (centres need {} m from the walls)",
                        who, key, x, y, w_, h_, kItemHalf));
      }
      for (int s = 0; s < l.n; ++s) {
        if (std::abs(x - l.cx[s]) < 2 * kItemHalf && std::abs(y - l.cy[s]) < 2 * kItemHalf) {
          throw Error(fmt::format("{}: items at ({}, {}) and ({}, {}) overlap", who, x, y, l.cx[s],
                                  l.cy[s]));
        }
      }
      l.kind[l.n] = kind;
      l.cx[l.n] = x;
      l.cy[l.n] = y;
      ++l.n;
    }
  }
  if (!j.contains("agent") || !j.at("agent").is_object()) {
    throw Error(who + ": needs \"agent\": {\"x\": X, \"y\": Y, \"heading\": RADIANS}");
  }
  const Json& a = j.at("agent");
  for (const char* k : {"x", "y", "heading"}) {
    if (!a.contains(k)) throw Error(who + ": agent lacks '" + k + "'");
  }
  l.x = json_number(a.at("x"), "agent.x");
  l.y = json_number(a.at("y"), "agent.y");
  l.heading = json_number(a.at("heading"), "agent.heading");
  if (l.x < 0 || l.x > w_ || l.y < 0 || l.y > h_) {
    throw Error(fmt::format("{}: the agent at ({}, {}) is outside the {} x {} m arena", who, l.x,
                            l.y, w_, h_));
  }
  for (int s = 0; s < l.n; ++s) {
    if (std::abs(l.x - l.cx[s]) <= kItemHalf && std::abs(l.y - l.cy[s]) <= kItemHalf) {
      throw Error(fmt::format("{}: the agent at ({}, {}) is inside the item at ({}, {})", who, l.x,
                              l.y, l.cx[s], l.cy[s]));
    }
  }
  return l;
}

bool TurtlebotEnv::place_random(Rng& rng, Layout* l) const {
  const double lox = kWallGap, hix = w_ - kWallGap, loy = kWallGap, hiy = h_ - kWallGap;
  const std::pair<Kind, int> kinds[] = {
      {Kind::kTree, task_.trees}, {Kind::kRock, task_.rocks}, {Kind::kTable, task_.tables}};
  l->n = 0;
  for (const auto& [kind, count] : kinds) {
    for (int i = 0; i < count; ++i) {
      bool placed = false;
      for (int t = 0; t < 256 && !placed; ++t) {
        const double x = rng.uniform(lox, hix), y = rng.uniform(loy, hiy);
        placed = true;
        for (int s = 0; s < l->n && placed; ++s) {
          const double dx = x - l->cx[s], dy = y - l->cy[s];
          placed = dx * dx + dy * dy >= kItemGap * kItemGap;
        }
        if (placed) {
          l->kind[l->n] = kind;
          l->cx[l->n] = x;
          l->cy[l->n] = y;
          ++l->n;
        }
      }
      if (!placed) return false;
    }
  }
  for (int t = 0; t < 256; ++t) {
    const double x = rng.uniform(0.0, w_), y = rng.uniform(0.0, h_);
    bool ok = true;
    for (int s = 0; s < l->n && ok; ++s) {
      const double dx = x - l->cx[s], dy = y - l->cy[s];
      ok = dx * dx + dy * dy >= kRobotGap * kRobotGap;
    }
    if (ok) {
      l->x = x;
      l->y = y;
      l->heading = rng.uniform(0.0, 2 * kPi);
      return true;
    }
  }
  return false;
}

void TurtlebotEnv::place_fallback(Rng& rng, Layout* l) const {
  // Buildable tasks fit the lattice; a lattice row holds at least one item.
  const int nx = std::max(1, lattice_count(kWallGap, w_ - kWallGap, kItemGap));
  const std::pair<Kind, int> kinds[] = {
      {Kind::kTree, task_.trees}, {Kind::kRock, task_.rocks}, {Kind::kTable, task_.tables}};
  l->n = 0;
  for (const auto& [kind, count] : kinds) {
    for (int i = 0; i < count; ++i, ++l->n) {
      l->kind[l->n] = kind;
      const int column = l->n % nx, row = l->n / nx;
      l->cx[l->n] = kWallGap + kItemGap * column;
      l->cy[l->n] = kWallGap + kItemGap * row;
    }
  }
  long long k = static_cast<long long>(rng.below(robot_spots_));
  const int gx = static_cast<int>(std::floor(w_ / kRobotGrid)),
            gy = static_cast<int>(std::floor(h_ / kRobotGrid));
  for (int j = 0; j < gy; ++j) {
    for (int i = 0; i < gx; ++i) {
      const double x = (i + 0.5) * kRobotGrid, y = (j + 0.5) * kRobotGrid;
      bool ok = true;
      for (int s = 0; s < l->n && ok; ++s) {
        const double dx = x - l->cx[s], dy = y - l->cy[s];
        ok = dx * dx + dy * dy >= kRobotGap * kRobotGap;
      }
      if (ok && k-- == 0) {
        l->x = x;
        l->y = y;
        l->heading = rng.uniform(0.0, 2 * kPi);
        return;
      }
    }
  }
  LFGEN_CHECK(false);
}

void TurtlebotEnv::set_heading0(double heading0) {
  heading0_ = heading0;
  turn_ = 0;
  for (int m = 0; m < kAngles; ++m) {
    const double a = heading0 + m * (kPi / 90.0);
    cos_[m] = std::cos(a);
    sin_[m] = std::sin(a);
    // Rays parallel to an axis: a huge finite inverse keeps the slab test free of 0 * inf.
    inv_cos_[m] = cos_[m] != 0.0 ? 1.0 / cos_[m] : 1e300;
    inv_sin_[m] = sin_[m] != 0.0 ? 1.0 / sin_[m] : 1e300;
  }
}

void TurtlebotEnv::apply(const Layout& l) {
  n_ = l.n;
  for (int s = 0; s < l.n; ++s) {
    kind_[s] = l.kind[s];
    cx_[s] = l.cx[s];
    cy_[s] = l.cy[s];
  }
  x_ = l.x;
  y_ = l.y;
  set_heading0(l.heading);
}

void TurtlebotEnv::reset(std::uint64_t seed, std::span<float> obs) {
  LFGEN_CHECK(static_cast<int>(obs.size()) == kObsSize);
  if (fixed_) {
    apply(fixed_layout_);
  } else {
    Rng rng(seed);
    Layout l;
    bool placed = false;
    for (int attempt = 0; attempt < 64 && !placed; ++attempt) placed = place_random(rng, &l);
    if (!placed) place_fallback(rng, &l);
    apply(l);
  }
  inv_.reset(task_);
  steps_ = 0;
  done_ = false;
  beams_valid_ = false;
  write_obs(obs);
}

void TurtlebotEnv::cast(int m, double* dist, Kind* kind) const {
  const double c = cos_[m], s = sin_[m], ic = inv_cos_[m], is = inv_sin_[m];
  // The four wall segments: the robot is inside the closed arena, so the exit is the nearer of
  // the x and y walls the ray points at.
  double d = kInf;
  if (c > 0) {
    d = (w_ - x_) * ic;
  } else if (c < 0) {
    d = -x_ * ic;
  }
  if (s > 0) {
    d = std::min(d, (h_ - y_) * is);
  } else if (s < 0) {
    d = std::min(d, -y_ * is);
  }
  d = std::max(d, 0.0);
  Kind k = Kind::kWall;
  // Item squares: slab test; the robot is never inside one, so a hit has t_near >= 0.
  for (int j = 0; j < n_; ++j) {
    double tx0 = (cx_[j] - kItemHalf - x_) * ic, tx1 = (cx_[j] + kItemHalf - x_) * ic;
    double ty0 = (cy_[j] - kItemHalf - y_) * is, ty1 = (cy_[j] + kItemHalf - y_) * is;
    if (tx0 > tx1) std::swap(tx0, tx1);
    if (ty0 > ty1) std::swap(ty0, ty1);
    const double tn = std::max(tx0, ty0), tf = std::min(tx1, ty1);
    if (tn <= tf && tn >= 0.0 && tn < d) {
      d = tn;
      k = kind_[j];
    }
  }
  *dist = d;
  *kind = k;
}

void TurtlebotEnv::cast_beams() {
  const int base = kTurnStep * turn_;
  for (int i = 0; i < kBeams; ++i) {
    int m = base + kBeamStep * i;
    if (m >= kAngles) m -= kAngles;
    cast(m, &beam_dist_[i], &beam_kind_[i]);
  }
  beams_valid_ = true;
}

void TurtlebotEnv::write_obs(std::span<float> obs) {
  if (!beams_valid_) cast_beams();
  std::fill(obs.begin(), obs.end(), 0.0F);
  for (int i = 0; i < kBeams; ++i) {
    const double d = beam_dist_[i];
    if (d < kMaxRange) {
      const double p = std::clamp(1.0 - d / kMaxRange, 0.0, 1.0);
      obs[i * kSlotsPerBeam + static_cast<int>(beam_kind_[i]) - 1] = static_cast<float>(p);
    }
  }
  inv_.write(obs.data() + kBeams * kSlotsPerBeam);
}

int TurtlebotEnv::in_front() const {
  static const double kCos2 = std::cos(kPi / 9) * std::cos(kPi / 9);
  const int m = kTurnStep * turn_;
  const double c = cos_[m], s = sin_[m];
  int best = -1;
  double best_d2 = kInf;
  for (int j = 0; j < n_; ++j) {
    const double dx = cx_[j] - x_, dy = cy_[j] - y_;
    const double d2 = dx * dx + dy * dy;
    if (d2 > reach_ * reach_ || d2 >= best_d2) continue;
    const double dot = dx * c + dy * s;  // |d| cos(angle to the heading)
    if (dot > 0 && dot * dot >= kCos2 * d2) {
      best = j;
      best_d2 = d2;
    }
  }
  return best;
}

env::StepResult TurtlebotEnv::step(std::span<const float> action, std::span<float> obs) {
  LFGEN_CHECK(static_cast<int>(obs.size()) == kObsSize);
  check_step(kName, done_, act_space_, action);
  ++steps_;
  env::StepResult r;
  r.reward = rewards_.step;
  switch (static_cast<int>(action[0])) {
    case kForward: {
      if (!beams_valid_) cast_beams();
      // Beam 0 runs along the heading: its first hit decides whether the 0.25 m segment is free.
      const double d = beam_dist_[0];
      if (is_item(beam_kind_[0]) && d <= kStepLength) break;  // an item blocks the move
      if (beam_kind_[0] == Kind::kWall && d < kStepLength) {  // the move would leave the arena
        r.reward = rewards_.wall;
        break;
      }
      const int m = kTurnStep * turn_;
      x_ = std::clamp(x_ + kStepLength * cos_[m], 0.0, w_);
      y_ = std::clamp(y_ + kStepLength * sin_[m], 0.0, h_);
      beams_valid_ = false;
      break;
    }
    case kTurnLeft:
      turn_ = turn_ == 17 ? 0 : turn_ + 1;
      beams_valid_ = false;
      break;
    case kTurnRight:
      turn_ = turn_ == 0 ? 17 : turn_ - 1;
      beams_valid_ = false;
      break;
    case kBreak: {
      const int j = in_front();
      if (j >= 0 && (kind_[j] == Kind::kTree || kind_[j] == Kind::kRock)) {
        const Kind k = kind_[j];
        --n_;
        kind_[j] = kind_[n_];
        cx_[j] = cx_[n_];
        cy_[j] = cy_[n_];
        beams_valid_ = false;
        if (inv_.on_break(k, task_) && rewards_.source_task) r.reward = rewards_.break_bonus;
      }
      break;
    }
    case kCraft: {
      const int j = in_front();
      if (j >= 0 && kind_[j] == Kind::kTable) inv_.craft();
      break;
    }
  }
  const bool facing = task_.goal == Goal::kNavigate && in_front() >= 0;
  r.success = inv_.goal_met(task_, facing);
  if (r.success) {
    r.reward = rewards_.goal;
    r.terminated = true;
  }
  r.truncated = !r.terminated && steps_ >= max_steps_;
  done_ = r.terminated || r.truncated;
  write_obs(obs);
  return r;
}

double TurtlebotEnv::heading() const {
  if (turn_ == 0) return heading0_;
  const double h = std::fmod(heading0_ + turn_ * (kPi / 9), 2 * kPi);
  return h < 0 ? h + 2 * kPi : h;
}

Json TurtlebotEnv::layout_json() const {
  Json j;
  j["agent"] = {{"x", x_}, {"y", y_}, {"heading", heading()}};
  for (Kind k : {Kind::kTree, Kind::kRock, Kind::kTable}) {
    Json list = Json::array();
    for (int s = 0; s < n_; ++s) {
      if (kind_[s] == k) list.push_back({cx_[s], cy_[s]});
    }
    j[layout_key(k)] = std::move(list);
  }
  return j;
}

Json TurtlebotEnv::state_json() const {
  Json j;
  j["steps"] = steps_;
  Json l = layout_json();
  j["agent"] = l["agent"];
  j["inventory"] = inv_.to_json();
  for (Kind k : {Kind::kTree, Kind::kRock, Kind::kTable}) j[layout_key(k)] = l[layout_key(k)];
  j["done"] = done_;
  return j;
}

env::WorldBox TurtlebotEnv::world_box() const {
  return {-0.1, -0.1, w_ + 0.1, h_ + 0.1};
}

void TurtlebotEnv::draw(env::Canvas& canvas, bool beams) const {
  const env::Color floor{0.96, 0.95, 0.9}, wall{0.35, 0.35, 0.38}, tree{0.13, 0.55, 0.13},
      rock{0.55, 0.55, 0.6}, table{0.6, 0.4, 0.2}, robot{0.1, 0.3, 0.85}, beam{0.9, 0.2, 0.2, 0.6};
  canvas.fill_rect(0, 0, w_, h_, floor);
  for (int s = 0; s < n_; ++s) {
    const env::Color c = kind_[s] == Kind::kTree ? tree : kind_[s] == Kind::kRock ? rock : table;
    canvas.fill_rect(cx_[s] - kItemHalf, cy_[s] - kItemHalf, 2 * kItemHalf, 2 * kItemHalf, c);
  }
  canvas.stroke_rect(0, 0, w_, h_, wall, 6.0);
  if (beams) {
    TurtlebotEnv copy = *this;  // beams may be stale; a copy keeps draw() const
    if (!copy.beams_valid_) copy.cast_beams();
    for (int i = 0; i < kBeams; ++i) {
      int m = kTurnStep * turn_ + kBeamStep * i;
      if (m >= kAngles) m -= kAngles;
      const double d = std::min(copy.beam_dist_[i], kMaxRange);
      canvas.line(x_, y_, x_ + d * cos_[m], y_ + d * sin_[m], beam, i == 0 ? 2.5 : 1.0);
    }
  }
  const int m = kTurnStep * turn_;
  canvas.fill_circle(x_, y_, 0.09, robot);
  canvas.line(x_, y_, x_ + 0.14 * cos_[m], y_ + 0.14 * sin_[m], env::Color{1, 1, 1}, 3.0);
}

}  // namespace lfgen::domains::crafter
