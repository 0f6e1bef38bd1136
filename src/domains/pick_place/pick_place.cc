#include "domains/pick_place/pick_place.h"

#include <cmath>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/random.h"
#include "domains/pick_place/grid_env.h"
#include "domains/pick_place/panda_env.h"
#include "env/canvas.h"

namespace lfgen::domains::pick_place {
namespace {

bool is_integer(double v) {
  return std::isfinite(v) && std::floor(v) == v;
}

}  // namespace

Goal parse_goal(const std::string& goal, const std::string& env) {
  try {
    return kGoals.parse(goal);
  } catch (const Error& e) {
    throw Error(env + ": " + e.what());
  }
}

PickPlaceTask read_task(const oomdp::Task& task, const SizeLimits& limits, const std::string& env) {
  PickPlaceTask t;
  t.goal = parse_goal(task.goal(), env);
  static const std::map<std::string, std::set<std::string>> kClasses = {
      {"wall", {"length", "width", "height"}}, {"object", {"count"}}};
  int walls = 0;
  for (const auto& o : task.objects()) {
    auto it = kClasses.find(o.cls);
    if (it == kClasses.end()) {
      throw Error(fmt::format(
          "{}: object '{}' has class '{}', which the pick-and-place envs do not know; known "
          "classes: wall, object",
          env, o.name, o.cls));
    }
    for (const auto& [param, value] : o.values) {
      if (!it->second.count(param)) {
        throw Error(fmt::format("{}: object '{}' (class {}) has parameter '{}', unknown here", env,
                                o.name, o.cls, param));
      }
    }
    for (const auto& param : it->second) {
      if (!o.has(param)) {
        throw Error(fmt::format("{}: object '{}' (class {}) lacks parameter '{}'", env, o.name,
                                o.cls, param));
      }
    }
    walls += o.cls == "wall";
  }
  if (walls != 1) {
    throw Error(fmt::format(
        "{}: a pick-and-place task needs exactly one object of class wall (the workspace), this "
        "one has {}",
        env, walls));
  }
  const oomdp::Object& ws = *task.first_of_class("wall");
  for (const char* p : {"length", "width", "height"}) {
    const double v = ws.get(p);
    const bool ok =
        std::isfinite(v) && v >= limits.lo && v <= limits.hi && (!limits.integral || is_integer(v));
    if (!ok) {
      throw Error(fmt::format("{}: {}.{} = {} is out of range; it must be {} in [{}, {}] {}", env,
                              ws.name, p, v, limits.integral ? "an integer" : "a number", limits.lo,
                              limits.hi, limits.unit));
    }
  }
  t.length = ws.get("length");
  t.width = ws.get("width");
  t.height = ws.get("height");
  const double n = task.class_total("object", "count");
  if (!is_integer(n) || n < 1 || n > kMaxObjects) {
    throw Error(fmt::format(
        "{}: object.count (total over the objects of class object) = {} is not allowed; it must "
        "be 1 (the cube to place) or 2 (with a distractor)",
        env, n));
  }
  t.objects = static_cast<int>(n);
  return t;
}

double check_held_start(double probability, const char* env) {
  if (!(probability >= 0.0 && probability <= 1.0)) {
    throw Error(fmt::format("{}: held start probability {} is outside [0, 1]", env, probability));
  }
  return probability;
}

bool held_start_drawn(std::uint64_t seed, double probability) {
  constexpr std::uint64_t kHeldStartStream = 0x48454c44;  // "HELD"
  return probability > 0.0 && Rng(derive_seed(seed, kHeldStartStream)).uniform() < probability;
}

int read_max_steps(const std::map<std::string, double>& options, const std::string& env) {
  const double v = options.at("max_steps");
  if (!is_integer(v) || v < 1 || v > 1e9) {
    throw Error(fmt::format("{}: option max_steps = {} must be an integer in 1..1e9", env, v));
  }
  return static_cast<int>(v);
}

float read_reward(const std::map<std::string, double>& options, const char* key,
                  const std::string& env) {
  const double v = options.at(key);
  if (!std::isfinite(v))
    throw Error(fmt::format("{}: option {} must be a finite number", env, key));
  return static_cast<float>(v);
}

void check_step(const char* env, bool done, const env::Space& space,
                std::span<const float> action) {
  if (done) throw Error(std::string(env) + ": step() after the episode ended; call reset() first");
  if (static_cast<int>(action.size()) != space.flat_size() || !space.contains(action)) {
    std::string shown;
    for (std::size_t i = 0; i < action.size() && i < 8; ++i) {
      shown += (i ? ", " : "") + fmt::format("{}", action[i]);
    }
    throw Error(fmt::format("{}: action [{}] ({} floats) is outside the action space {}", env,
                            shown, action.size(), space.describe()));
  }
}

env::WorldBox TwoViews::world_box() const {
  const double margin = 0.04 * (x1 - x0 + y1 - y0);
  const double top = std::max(y1 - y0, z1 - z0);
  return {x0 - margin, std::min(y0, z0) - margin, x0 + 2 * (x1 - x0) + gap + margin,
          std::min(y0, z0) + top + 3 * margin};
}

void TwoViews::fill_box(env::Canvas& c, double cx, double cy, double cz, double hx, double hy,
                        double hz, const env::Color& color) const {
  c.fill_rect(cx - hx, cy - hy, 2 * hx, 2 * hy, color);
  c.fill_rect(cx - hx + side_dx(), cz - hz - z0 + y0, 2 * hx, 2 * hz, color);
}

void TwoViews::stroke_box(env::Canvas& c, double cx, double cy, double cz, double hx, double hy,
                          double hz, const env::Color& color, double line_px) const {
  c.stroke_rect(cx - hx, cy - hy, 2 * hx, 2 * hy, color, line_px);
  c.stroke_rect(cx - hx + side_dx(), cz - hz - z0 + y0, 2 * hx, 2 * hz, color, line_px);
}

void TwoViews::fill_disc(env::Canvas& c, double cx, double cy, double cz, double r,
                         const env::Color& color) const {
  c.fill_circle(cx, cy, r, color);
  c.fill_circle(cx + side_dx(), cz - z0 + y0, r, color);
}

void TwoViews::line(env::Canvas& c, const double a[3], const double b[3], const env::Color& color,
                    double line_px) const {
  c.line(a[0], a[1], b[0], b[1], color, line_px);
  c.line(a[0] + side_dx(), a[2] - z0 + y0, b[0] + side_dx(), b[2] - z0 + y0, color, line_px);
}

void TwoViews::captions(env::Canvas& c) const {
  const env::Color ink{0.2, 0.2, 0.2};
  const double top = y0 + std::max(y1 - y0, z1 - z0) + 0.05 * (x1 - x0 + y1 - y0);
  c.text(x0, top, "top (x right, y up)", ink, 13.0);
  c.text(x0 + side_dx(), top, "side (x right, z up)", ink, 13.0);
}

void register_envs(env::Registry& registry) {
  registry.add(GridEnv::info());
  registry.add(PandaEnv::info());
}

}  // namespace lfgen::domains::pick_place
