// lfgen rollout --spec SPEC --fidelity lf|hf [--task T.json] [--layout L.json] [--steps N]
//               [--seed S] [--actions 0,3,4,...] [--trace] [--role source|target]
// lfgen rollout --policy RUN_DIR [--stochastic] [--steps N] [--seed S] [--trace]
// Steps the fidelity's env on a task, with a uniformly random policy or the given actions
// (played in order, repeated if --steps asks for more), resetting when an episode ends (episode
// k is seeded with derive_seed(seed, k)). A Discrete env's actions are indices, comma-separated
// (--actions 0,3,4); a Box env's are vectors, semicolon-separated, each comma-separated
// (--actions "0,0,-1,1;0,0,1,-1"); the random policy draws a Box action uniformly inside its
// bounds. --policy plays a trained run's policy (rl/run_policy.h) in the env of the run's last
// task, greedy, or with --stochastic as it explored in training (its random stream seeded from
// --seed), the episodes seeded as above, so `lfgen render --policy` shows the same episodes.
// --trace prints one JSON line per step; the first step of each episode carries "reset": the
// episode's seed, the task's role, layout_json() and state_json() at reset (a declared env's
// counters), so that the episode can be rebuilt from the trace alone. The last line is always a
// JSON summary with steps_per_second. --role source|target runs the task in that role.
#include <algorithm>
#include <chrono>
#include <functional>
#include <iostream>
#include <span>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/quote.h"
#include "base/random.h"
#include "cli/command.h"
#include "cli/env_setup.h"
#include "oomdp/spec.h"
#ifdef LFGEN_WITH_TORCH
#include "rl/run_policy.h"
#endif

namespace lfgen::cli {
namespace {

struct RolloutArgs {
  EnvRequest request;
  long long steps = -1;
  std::uint64_t seed = 0;
  std::string actions;
  bool trace = false;
  std::string policy;  // a run directory: play its policy
  bool stochastic = false;
};

std::vector<float> parse_numbers(const std::string& text, char sep, const char* example) {
  std::vector<float> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, sep)) {
    try {
      std::size_t used = 0;
      const float a = std::stof(item, &used);
      if (used != item.size()) throw std::invalid_argument(item);
      out.push_back(a);
    } catch (const std::exception&) {
      throw Error("--actions: " + quote(item) + " is not a number; give e.g. --actions " + example);
    }
  }
  return out;
}

// The actions to play, flat: one float each (Discrete) or flat_size floats each (Box).
std::vector<float> parse_actions(const std::string& text, const env::Space& space) {
  if (space.is_discrete()) {
    std::vector<float> out = parse_numbers(text, ',', "0,3,4");
    if (out.empty()) throw Error("--actions: give at least one action, e.g. --actions 0,3,4");
    return out;
  }
  const int n = space.flat_size();
  std::vector<float> out;
  std::stringstream ss(text);
  std::string vector;
  const char* example = "\"0,0,-1,1;0,0,1,-1\" (vectors separated by ';')";
  while (std::getline(ss, vector, ';')) {
    const std::vector<float> v = parse_numbers(vector, ',', example);
    if (static_cast<int>(v.size()) != n) {
      throw Error("--actions: '" + vector + "' has " + std::to_string(v.size()) +
                  " numbers; this env's actions are " + space.describe() + ", so give " +
                  std::to_string(n) + " per action, e.g. --actions " + example);
    }
    out.insert(out.end(), v.begin(), v.end());
  }
  if (out.empty()) throw Error(std::string("--actions: give at least one action, e.g. ") + example);
  return out;
}

// The env the rollout steps, and what the summary says of it.
struct RolloutEnv {
  std::unique_ptr<env::Env> env;
  Json about;  // env, task, source_task; the fidelity (--spec) or the run (--policy)
};

// The policy a rollout plays: a trained agent, or nothing (random or given actions).
using Policy = std::function<void(std::span<const float> obs, std::span<float> action)>;

RolloutEnv request_env(const RolloutArgs& args) {
  if (args.request.spec_path.empty() || args.request.fidelity.empty()) {
    throw Error("rollout needs --spec and --fidelity (or --policy RUN_DIR)");
  }
  if (args.stochastic) throw Error("rollout --stochastic samples a policy: give --policy RUN_DIR");
  BuiltEnv built = build_env(args.request);
  return {std::move(built.env), Json{{"env", built.env_name},
                                     {"fidelity", args.request.fidelity},
                                     {"task", built.task.describe()},
                                     {"source_task", built.source_task}}};
}

void run_rollout(const RolloutArgs& args) {
  RolloutEnv chosen;
  Policy play;
#ifdef LFGEN_WITH_TORCH
  rl::RunPolicy run;
#endif
  if (!args.policy.empty()) {
    if (names_an_env(args.request) || !args.actions.empty()) {
      throw Error(
          "rollout --policy plays the run's own task in its own env: leave out --spec, "
          "--fidelity, --task, --layout, --role and --actions");
    }
#ifdef LFGEN_WITH_TORCH
    run = rl::load_run_policy(args.policy);
    run.agent->reseed(args.seed);
    chosen.env = run.request.make();
    chosen.about = Json{{"env", run.request.env},
                        {"task", run.request.task.describe()},
                        {"source_task", run.request.options.role == env::TaskRole::kSource},
                        {"run", args.policy},
                        {"final_policy", run.finished}};
    play = [&run, greedy = !args.stochastic](std::span<const float> obs, std::span<float> a) {
      run.agent->act(obs, a, greedy);
    };
#else
    throw Error("rollout --policy needs the RL agents: rebuild with -DLFGEN_WITH_TORCH=ON");
#endif
  } else {
    chosen = request_env(args);
  }
  env::Env& env = *chosen.env;
  const env::Space& as = env.action_space();
  const int dim = as.flat_size();
  std::vector<float> actions;
  if (!args.actions.empty()) actions = parse_actions(args.actions, as);
  const long long given = static_cast<long long>(actions.size()) / dim;
  long long steps = args.steps;
  if (steps < 0) steps = actions.empty() ? 1000 : given;
  // The bound train's budgets have: --steps 2^63 would run until killed.
  if (const std::string why = oomdp::step_budget_problem(steps); !why.empty()) {
    throw Error("--steps: " + why);
  }
  std::vector<float> act(dim);

  std::vector<float> obs(env.observation_space().flat_size());
  Rng policy(derive_seed(args.seed, 0xA11CE));
  long long episode = 0;
  const std::string role = chosen.about.value("source_task", false) ? "source" : "target";
  // What the trace's next step line carries of the reset before it.
  Json reset_record;
  const auto reset = [&] {
    const std::uint64_t seed = derive_seed(args.seed, episode);
    env.reset(seed, obs);
    if (args.trace) {
      reset_record = Json{{"seed", seed},
                          {"role", role},
                          {"layout", env.layout_json()},
                          {"state", env.state_json()}};
    }
  };
  reset();
  double ep_return = 0.0, sum_return = 0.0, sum_length = 0.0;
  long long finished = 0, successes = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (long long t = 0; t < steps; ++t) {
    if (play) {
      play(obs, act);
    } else if (!actions.empty()) {
      const auto from = actions.begin() + (t % given) * dim;
      std::copy(from, from + dim, act.begin());
    } else if (as.is_discrete()) {
      act[0] = static_cast<float>(policy.below(as.n()));
    } else {
      for (int i = 0; i < dim; ++i) act[i] = float(policy.uniform(as.low()[i], as.high()[i]));
    }
    const env::StepResult r = env.step(act, obs);
    ep_return += r.reward;
    if (args.trace) {
      Json line{{"step", t},
                {"episode", episode},
                {"action", as.is_discrete() ? Json(act[0]) : Json(act)},
                {"observation", obs},
                {"reward", r.reward},
                {"terminated", r.terminated},
                {"truncated", r.truncated},
                {"success", r.success}};
      const Json state = env.state_json();
      for (const char* key :
           {"agent", "inventory", "counters", "effector", "object", "gripper", "held"}) {
        if (state.contains(key)) line[key] = state[key];
      }
      if (!reset_record.is_null()) line["reset"] = std::move(reset_record);
      reset_record = Json();
      std::cout << line.dump() << "\n";
    }
    if (r.done()) {
      ++finished;
      successes += r.success;
      sum_return += ep_return;
      sum_length += env.episode_steps();
      ep_return = 0.0;
      ++episode;
      reset();
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Json summary = chosen.about;
  summary.update(Json{{"seed", args.seed},
                      {"policy", play              ? (args.stochastic ? "stochastic" : "greedy")
                                 : actions.empty() ? "random"
                                                   : "actions"},
                      {"steps", steps},
                      {"episodes_finished", finished},
                      {"successes", successes},
                      {"mean_return", finished ? sum_return / finished : 0.0},
                      {"mean_length", finished ? sum_length / finished : 0.0},
                      {"seconds", seconds},
                      {"steps_per_second", seconds > 0 ? steps / seconds : 0.0}});
  std::cout << summary.dump() << std::endl;
}

void setup_rollout(CLI::App& app) {
  auto* cmd = app.add_subcommand("rollout", "step an env (random policy by default), print JSON");
  auto args = std::make_shared<RolloutArgs>();
  add_env_request_options(*cmd, args->request, /*required=*/false);
  cmd->add_option("--steps", args->steps,
                  "steps to take (default 1000, or the number of --actions)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", args->seed, "seed of the episodes and of the random policy");
  cmd->add_option("--actions", args->actions,
                  "actions to play: indices comma-separated (0,3,4), or for a Box action space "
                  "vectors separated by ';' (\"0,0,-1,1;0,0,1,-1\")");
  cmd->add_flag("--trace", args->trace, "print one JSON line per step");
  cmd->add_option("--policy", args->policy,
                  "run directory of `lfgen train` (or an experiment's run): play its policy in "
                  "its last task's env instead of random actions");
  cmd->add_flag("--stochastic", args->stochastic,
                "with --policy: sample the policy's actions as in training (default: greedy)");
  cmd->callback([args] { run_rollout(*args); });
}

}  // namespace

LFGEN_COMMAND("rollout", setup_rollout);

}  // namespace lfgen::cli
