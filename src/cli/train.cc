// lfgen train --spec SPEC --fidelity lf|hf [--task T.json | --curriculum C.json]
//             --algo ALGO [--steps N] [--seed S] [--config AGENT.yaml] --out DIR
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
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "cli/command.h"
#include "curriculum/curriculum.h"
#include "experiment/spec_train.h"
#include "oomdp/spec.h"
#include "rl/algorithm.h"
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

void run_train(const TrainArgs& args) {
  if (!args.task_path.empty() && !args.curriculum_path.empty()) {
    throw Error("give --task or --curriculum, not both");
  }
  if (const std::string why = oomdp::step_budget_problem(args.steps); !why.empty()) {
    throw Error("--steps: " + why);
  }
  experiment::SpecTrainRequest r;
  r.spec_path = args.spec_path;
  r.fidelity = oomdp::parse_fidelity(args.fidelity);
  if (!args.curriculum_path.empty()) {
    r.curriculum = curriculum::load_curriculum(args.curriculum_path);
    r.tasks_name = args.curriculum_path;
  } else if (!args.task_path.empty()) {
    r.task = oomdp::load_task(args.task_path);
    r.tasks_name = args.task_path;
  }
  r.algo = args.algo;
  r.steps = args.steps;
  r.seed = args.seed;
  r.config_path = args.config_path;
  r.out = args.out;
  r.eval_every = args.eval_every;
  r.eval_episodes = args.eval_episodes;
  r.progress = rl::Progress::kAuto;
  const auto result = experiment::train_on_spec(oomdp::load_spec(args.spec_path), r);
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
  std::vector<std::string> algos;
  std::string algo_help = "the algorithm:";
  for (const rl::Algorithm& a : rl::algorithms()) {
    algos.push_back(a.name);
    algo_help += " " + a.name + " (" + a.summary + ");";
  }
  algo_help.back() = '.';
  cmd->add_option("--algo", args->algo, algo_help)->check(CLI::IsMember(algos));
  cmd->add_option("--steps", args->steps,
                  "step budget per task (default: LF the spec's curriculum budgets, HF 2e7)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", args->seed, "seed of the agent and the envs");
  cmd->add_option(
      "--config", args->config_path,
      "agent settings (YAML: threads, " + rl::algorithm_names() + ", stop, checkpoint_every)");
  cmd->add_option("--eval-every", args->eval_every,
                  "evaluate the last task's policy every N steps (and at its start and end) "
                  "into OUT/eval.csv; 0: never")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--eval-episodes", args->eval_episodes,
                  "episodes per evaluation and mode (stochastic, greedy), on fixed seeds")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  add_output_option(*cmd, "--out", args->out, "run directory")->required();
  cmd->callback([args] { run_train(*args); });
}

}  // namespace

LFGEN_COMMAND("train", setup_train);

}  // namespace lfgen::cli
