// The template domain's two envs (see template.h). Read this file top to bottom as a recipe.
#include "domains/template/template.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/json_parse.h"
#include "base/quote.h"
#include "base/random.h"
#include "env/canvas.h"
#include "env/env.h"
#include "env/registry.h"

namespace lfgen::domains::template_domain {
namespace {

constexpr double kCell = 0.1;  // m per LF cell (the spec's X)

// Step 1: read the task *by class*, never by object name, so that users may name objects
// freely, and refuse what the env cannot build with an lfgen::Error that says how to mend it.
double read_length(const oomdp::Task& task, const std::string& env, double lo, double hi,
                   bool integral) {
  if (task.goal() != "reach_end") {
    throw Error(env + ": unknown goal " + quote(task.goal()) + "; this env knows: reach_end");
  }
  const oomdp::Object* corridor = task.first_of_class("corridor");
  if (!corridor) throw Error(env + ": the task needs an object of class corridor");
  const double length = corridor->get("length");
  if (!(length >= lo && length <= hi) || (integral && std::floor(length) != length)) {
    throw Error(fmt::format("{}: corridor length {} must be {} in [{}, {}]", env, length,
                            integral ? "an integer" : "a number", lo, hi));
  }
  return length;
}

// Step 2: the env. Immutable description (length, spaces, options) set once in the
// constructor; the episode state is a few numbers; reset() and step() allocate nothing.
class CorridorEnv final : public env::Env {
 public:
  // `cells`: LF (positions are integer cells) or HF (metres).
  CorridorEnv(double length, bool cells, int max_steps, const Json& layout)
      : length_(length),
        cells_(cells),
        max_steps_(max_steps),
        obs_space_(env::Space::box({1}, 0.0F, 2.0F)),
        act_space_(env::Space::discrete(2)) {
    // Step 3: a fixed layout (optional) replaces random placement, for exact replays.
    if (!layout.is_null()) {
      if (!layout.is_object() || !layout.contains("x") || !layout.at("x").is_number()) {
        throw Error("template layout: expected {\"x\": START}, got " + json_excerpt(layout));
      }
      fixed_x_ = layout.at("x").get<double>();
      if (!(fixed_x_ >= 0 && fixed_x_ <= end()) || (cells_ && std::floor(fixed_x_) != fixed_x_)) {
        throw Error(
            fmt::format("template layout: x = {} must be a position in [0, {}]", fixed_x_, end()));
      }
    }
  }

  const env::Space& observation_space() const override { return obs_space_; }
  const env::Space& action_space() const override { return act_space_; }

  // Step 4: every random draw comes from the seed (lfgen::Rng, never <random>).
  void reset(std::uint64_t seed, std::span<float> obs) override {
    Rng rng(seed);
    if (fixed_x_ >= 0) {
      x_ = fixed_x_;
    } else if (cells_) {
      x_ = static_cast<double>(rng.below(static_cast<std::uint64_t>(length_) / 2));
    } else {
      x_ = rng.uniform(0.0, length_ / 2);
    }
    steps_ = 0;
    done_ = false;
    write_obs(obs);
  }

  // Step 5: refuse actions outside the space and steps after the end, with lfgen::Error.
  env::StepResult step(std::span<const float> action, std::span<float> obs) override {
    if (done_) throw Error("template: step() after the episode ended; call reset() first");
    if (!act_space_.contains(action)) {
      throw Error("template: action outside the action space " + act_space_.describe());
    }
    ++steps_;
    const double move = cells_ ? 1.0 : 0.1;
    x_ = std::clamp(x_ + (action[0] == 1.0F ? move : -move), 0.0, end());
    env::StepResult r;
    r.success = cells_ ? x_ == end() : x_ >= length_ - 0.05;
    r.terminated = r.success;
    r.reward = r.success ? 10.0F : -1.0F;
    r.truncated = !r.terminated && steps_ >= max_steps_;
    done_ = r.done();
    write_obs(obs);
    return r;
  }

  int episode_steps() const override { return steps_; }
  int max_episode_steps() const override { return max_steps_; }
  Json state_json() const override { return {{"steps", steps_}, {"agent", {{"x", x_}}}}; }
  Json layout_json() const override { return {{"x", x_}}; }
  env::WorldBox world_box() const override { return {-0.5, -0.5, end() + 0.5, 0.5}; }
  void draw(env::Canvas& canvas, bool /*beams*/) const override {
    canvas.fill_rect(-0.05, -0.05, end() + 0.1, 0.1, {0.8, 0.8, 0.8});
    canvas.fill_circle(end(), 0, 0.08, {0.1, 0.6, 0.1});
    canvas.fill_circle(x_, 0, 0.06, {0.1, 0.3, 0.85});
  }

 private:
  double end() const { return cells_ ? length_ - 1 : length_; }
  void write_obs(std::span<float> obs) const {
    const double to_go = (end() - x_) * (cells_ ? kCell : 1.0);
    obs[0] = static_cast<float>(std::clamp(to_go, 0.0, 2.0));
  }

  double length_;  // cells (LF) or metres (HF)
  bool cells_;
  int max_steps_;
  double fixed_x_ = -1;
  env::Space obs_space_, act_space_;
  // Episode state.
  double x_ = 0;
  int steps_ = 0;
  bool done_ = true;
};

// Step 6: the registry entry: name, doc, declared options (a misspelt option is refused),
// make and can_build. can_build here simply tries to build.
env::EnvInfo corridor_info(const std::string& name, bool cells, double lo, double hi,
                           int max_steps) {
  env::EnvInfo info;
  info.name = name;
  info.doc = cells ? "template LF: a corridor of cells" : "template HF: a corridor in metres";
  info.options = {{"max_steps", double(max_steps), "episode limit in steps"}};
  env::EnvInfo meta = info;
  info.make = [meta, cells, lo, hi](const oomdp::Task& task, const env::EnvOptions& options) {
    const auto opts = env::resolve_options(meta, options);
    const double steps = opts.at("max_steps");
    if (!(steps >= 1 && std::floor(steps) == steps)) {
      throw Error(meta.name + ": option max_steps must be an integer >= 1");
    }
    return std::unique_ptr<env::Env>(
        std::make_unique<CorridorEnv>(read_length(task, meta.name, lo, hi, cells), cells,
                                      static_cast<int>(steps), options.layout));
  };
  // can_build is left empty: Registry::add derives it from make.
  return info;
}

}  // namespace

void register_envs(env::Registry& registry) {
  registry.add(corridor_info("template_line", true, 2, 40, 50));
  registry.add(corridor_info("template_track", false, 0.2, 4.0, 100));
}

}  // namespace lfgen::domains::template_domain
