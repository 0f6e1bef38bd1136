// lfgen train --spec SPEC --fidelity lf|hf [--task T.json | --curriculum C.json]
//             --algo ppo|reinforce|her [--steps N] [--seed S] [--config AGENT.yaml] --out DIR
// Trains an agent on one task (default: the fidelity's target task) or along a curriculum
// ({"tasks": [TASK, ...]}, the last one the target), writing the run directory DIR (config.json,
// curve.csv, checkpoint.bin, result.json; see rl/train.h). Run again on a finished DIR it does
// nothing; on a cut-off DIR it resumes. Prints result.json's document when done.
//
// --steps: the step budget of each task. Default: LF, the spec's curriculum budgets
// (source_steps for source tasks, target_steps for the target); HF, 20,000,000 per task.
// --seed seeds both the agent (derive_seed(seed, 1)) and the envs (derive_seed(seed, 2)).
// Source tasks (all but a curriculum's last, or a --task other than the target) get the env's
// source_task option (the crafter break bonus).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/random.h"
#include "cli/command.h"
#include "curriculum/curriculum.h"
#include "env/registry.h"
#include "lfgen/lf_gen.h"
#include "oomdp/spec.h"
#include "rl/agent.h"
#include "rl/config.h"
#include "rl/train.h"

namespace lfgen::cli {
namespace {

struct TrainArgs {
  std::string spec_path;
  std::string fidelity;
  std::string task_path;
  std::string curriculum_path;
  std::string algo = "ppo";
  long long steps = 0;
  std::uint64_t seed = 0;
  std::string config_path;
  std::string out;
  long long eval_every = 0;
  int eval_episodes = 32;
};

constexpr long long kHfDefaultSteps = 20'000'000;

// The curriculum file's tasks (curriculum::load_curriculum), each validated against `domain`.
std::vector<oomdp::Task> read_curriculum(const std::string& path, const oomdp::Domain& domain) {
  std::vector<oomdp::Task> tasks = curriculum::load_curriculum(path).tasks;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    tasks[i].validate(domain, path + ": tasks[" + std::to_string(i) + "]");
  }
  return tasks;
}

void run_train(const TrainArgs& args) {
  if (!args.task_path.empty() && !args.curriculum_path.empty()) {
    throw Error("give --task or --curriculum, not both");
  }
  if (const std::string why = oomdp::step_budget_problem(args.steps); !why.empty()) {
    throw Error("--steps: " + why);
  }
  const oomdp::Spec spec = oomdp::load_spec(args.spec_path);
  const oomdp::Fidelity fidelity = oomdp::parse_fidelity(args.fidelity);
  const bool lf = fidelity == oomdp::Fidelity::kLow;
  const LfGenResult gen = lf_gen(spec);
  const oomdp::Domain& domain = lf ? gen.lf_domain : spec.domain;
  const oomdp::Task& target = lf ? gen.lf_target : spec.target;
  const std::string env_name = spec.domain.env_name(fidelity);
  const env::EnvInfo& info = env::Registry::global().get(env_name);

  std::vector<oomdp::Task> tasks;
  std::vector<bool> source;
  if (!args.curriculum_path.empty()) {
    tasks = read_curriculum(args.curriculum_path, domain);
    for (std::size_t i = 0; i < tasks.size(); ++i) source.push_back(i + 1 < tasks.size());
  } else if (!args.task_path.empty()) {
    oomdp::Task t = oomdp::load_task(args.task_path);
    t.validate(domain, args.task_path);
    source.push_back(!(t == target));
    tasks.push_back(std::move(t));
  } else {
    tasks.push_back(target);
    source.push_back(false);
  }

  const env::EnvOptions base = env::spec_env_options(spec, oomdp::parse_fidelity(args.fidelity));
  std::vector<rl::TrainTask> train_tasks;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    rl::TrainTask tt;
    tt.env_name = env_name;
    tt.task = tasks[i];
    tt.options = env::with_source_task(info, base, source[i]);
    if (args.steps > 0) {
      tt.budget = args.steps;
    } else if (lf) {
      tt.budget = source[i] ? spec.curriculum.source_steps : spec.curriculum.target_steps;
    } else {
      tt.budget = kHfDefaultSteps;
    }
    std::string why;
    if (!env::can_build(env_name, tt.task, tt.options, &why)) {
      throw Error("task " + std::to_string(i + 1) + " (" + tt.task.describe() +
                  ") cannot be built by " + env_name + ": " + why);
    }
    train_tasks.push_back(std::move(tt));
  }

  rl::AgentFile file;
  file.agent = rl::AgentConfig::defaults(rl::parse_algo(args.algo), fidelity);
  file.stop = rl::StopCriterion::defaults(fidelity);
  if (!args.config_path.empty()) file = rl::load_agent_file(args.config_path, file);
  file.agent.algo = rl::parse_algo(args.algo);

  auto probe = env::make_env(env_name, train_tasks.front().task, train_tasks.front().options);
  auto agent = rl::make_agent(file.agent, probe->observation_space(), probe->action_space(),
                              derive_seed(args.seed, 1));
  rl::RunOptions run;
  run.seed = derive_seed(args.seed, 2);
  run.dir = args.out;
  if (file.checkpoint_every) run.checkpoint_every = *file.checkpoint_every;
  run.eval.every = args.eval_every;
  run.eval.episodes = args.eval_episodes;
  run.progress = rl::Progress::kAuto;
  run.extra = Json{{"spec", std::filesystem::absolute(args.spec_path).string()},
                   {"fidelity", args.fidelity},
                   {"seed", args.seed},
                   {"command", "train"}};
  const auto result = rl::train(*agent, train_tasks, file.stop, train_tasks.front().budget, run);
  std::cout << result.to_json().dump(2) << std::endl;
}

void setup_train(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "train", "train an agent on a task or along a curriculum; writes a run directory");
  auto args = std::make_shared<TrainArgs>();
  cmd->add_option("--spec", args->spec_path, "spec file (YAML)")->required();
  cmd->add_option("--fidelity", args->fidelity, "lf or hf")
      ->required()
      ->check(CLI::IsMember({"lf", "hf"}));
  cmd->add_option("--task", args->task_path,
                  "task file (JSON); default: the target task of that fidelity");
  cmd->add_option("--curriculum", args->curriculum_path,
                  "curriculum file (JSON {\"tasks\": [TASK, ...]}, the last one the target)");
  cmd->add_option("--algo", args->algo,
                  "ppo, reinforce or her (DDPG/TD3/SAC + HER: Box actions, goal envs)")
      ->check(CLI::IsMember({"ppo", "reinforce", "her"}));
  cmd->add_option("--steps", args->steps,
                  "step budget per task (default: LF the spec's curriculum budgets, HF 2e7)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", args->seed, "seed of the agent and the envs");
  cmd->add_option("--config", args->config_path,
                  "agent settings (YAML: threads, ppo, reinforce, her, stop, checkpoint_every)");
  cmd->add_option("--eval-every", args->eval_every,
                  "evaluate the last task's policy every N steps (and at its start and end) "
                  "into OUT/eval.csv; 0: never")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--eval-episodes", args->eval_episodes,
                  "episodes per evaluation and mode (stochastic, greedy), on fixed seeds")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  cmd->add_option("--out", args->out, "run directory")->required();
  cmd->callback([args] { run_train(*args); });
}

}  // namespace

LFGEN_COMMAND("train", setup_train);

}  // namespace lfgen::cli
