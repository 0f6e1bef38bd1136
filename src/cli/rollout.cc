// lfgen rollout --spec SPEC --fidelity lf|hf [--task T.json] [--layout L.json] [--steps N]
//               [--seed S] [--actions 0,3,4,...] [--trace]
// Steps the fidelity's env on a task, with a uniformly random policy or the given actions
// (played in order, repeated if --steps asks for more), resetting when an episode ends (episode
// k is seeded with derive_seed(seed, k)). --trace prints one JSON line per step; the last line
// is always a JSON summary with steps_per_second.
#include <chrono>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/quote.h"
#include "base/random.h"
#include "cli/command.h"
#include "cli/env_setup.h"

namespace lfgen::cli {
namespace {

struct RolloutArgs {
  EnvRequest request;
  long long steps = -1;
  std::uint64_t seed = 0;
  std::string actions;
  bool trace = false;
};

std::vector<float> parse_actions(const std::string& text) {
  std::vector<float> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      const float a = std::stof(item, &used);
      if (used != item.size()) throw std::invalid_argument(item);
      out.push_back(a);
    } catch (const std::exception&) {
      throw Error("--actions: " + quote(item) + " is not a number; give e.g. --actions 0,3,4");
    }
  }
  if (out.empty()) throw Error("--actions: give at least one action, e.g. --actions 0,3,4");
  return out;
}

void run_rollout(const RolloutArgs& args) {
  BuiltEnv built = build_env(args.request);
  env::Env& env = *built.env;
  const env::Space& as = env.action_space();
  if (!as.is_discrete()) throw Error("lfgen rollout drives discrete-action envs only");
  std::vector<float> actions;
  if (!args.actions.empty()) actions = parse_actions(args.actions);
  long long steps = args.steps;
  if (steps < 0) steps = actions.empty() ? 1000 : static_cast<long long>(actions.size());

  std::vector<float> obs(env.observation_space().flat_size());
  Rng policy(derive_seed(args.seed, 0xA11CE));
  long long episode = 0;
  env.reset(derive_seed(args.seed, episode), obs);
  double ep_return = 0.0, sum_return = 0.0, sum_length = 0.0;
  long long finished = 0, successes = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (long long t = 0; t < steps; ++t) {
    const float a =
        actions.empty() ? static_cast<float>(policy.below(as.n())) : actions[t % actions.size()];
    const float act[1] = {a};
    const env::StepResult r = env.step(act, obs);
    ep_return += r.reward;
    if (args.trace) {
      Json line{{"step", t},
                {"episode", episode},
                {"action", a},
                {"observation", obs},
                {"reward", r.reward},
                {"terminated", r.terminated},
                {"truncated", r.truncated},
                {"success", r.success}};
      const Json state = env.state_json();
      for (const char* key : {"agent", "inventory"}) {
        if (state.contains(key)) line[key] = state[key];
      }
      std::cout << line.dump() << "\n";
    }
    if (r.done()) {
      ++finished;
      successes += r.success;
      sum_return += ep_return;
      sum_length += env.episode_steps();
      ep_return = 0.0;
      env.reset(derive_seed(args.seed, ++episode), obs);
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Json summary{{"env", built.env_name},
               {"fidelity", args.request.fidelity},
               {"task", built.task.describe()},
               {"source_task", built.source_task},
               {"seed", args.seed},
               {"policy", actions.empty() ? "random" : "actions"},
               {"steps", steps},
               {"episodes_finished", finished},
               {"successes", successes},
               {"mean_return", finished ? sum_return / finished : 0.0},
               {"mean_length", finished ? sum_length / finished : 0.0},
               {"seconds", seconds},
               {"steps_per_second", seconds > 0 ? steps / seconds : 0.0}};
  std::cout << summary.dump() << std::endl;
}

void setup_rollout(CLI::App& app) {
  auto* cmd = app.add_subcommand("rollout", "step an env (random policy by default), print JSON");
  auto args = std::make_shared<RolloutArgs>();
  add_env_request_options(*cmd, args->request);
  cmd->add_option("--steps", args->steps,
                  "steps to take (default 1000, or the number of --actions)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", args->seed, "seed of the episodes and of the random policy");
  cmd->add_option("--actions", args->actions, "actions to play, comma-separated, e.g. 0,3,4");
  cmd->add_flag("--trace", args->trace, "print one JSON line per step");
  cmd->callback([args] { run_rollout(*args); });
}

}  // namespace

LFGEN_COMMAND("rollout", setup_rollout);

}  // namespace lfgen::cli
