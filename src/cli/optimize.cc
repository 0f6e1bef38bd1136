// lfgen optimize --spec SPEC --out DIR [--seed S] [--jobs J] [--config AGENT.yaml] [--algo A]
//                [--candidates N] [--width W] [--depth D] [--source-steps N] [--target-steps N]
//                [--baselines] [--cost-model COST_MODEL.json [--hf-source-steps N]]
//                [--share-nodes OTHER_DIR]
// ACuTE beam search for an LF curriculum. Writes DIR/curriculum.json (the LF tasks in order,
// their steps, the score, and every node of the search with its parent and score), DIR/search.log,
// and with --baselines the scores of the none, random and handcrafted curricula. With
// --cost-model, the priced search (curriculum/beam_search.h): nodes ranked by predicted HF steps.
// With --share-nodes, the nodes an earlier search of the same settings and seed trained (priced
// or not) are taken instead of trained again; the result is the same.
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>

#include "cli/command.h"
#include "experiment/spec_optimize.h"
#include "oomdp/spec.h"
#include "rl/algorithm.h"

namespace lfgen::cli {
namespace {

struct OptimizeArgs {
  std::string spec, out, config, algo = "ppo", handcrafted, cost_model, share_nodes;
  std::uint64_t seed = 0;
  int jobs = 1;
  std::optional<int> candidates, width, depth;
  std::optional<long long> source_steps, target_steps, hf_source_steps;
  bool baselines = false;
};

void run_optimize(const OptimizeArgs& a) {
  experiment::SpecOptimizeRequest r;
  r.spec_path = a.spec;
  r.out = a.out;
  r.config_path = a.config;
  r.algo = a.algo;
  r.seed = a.seed;
  r.jobs = a.jobs;
  r.candidates = a.candidates;
  r.width = a.width;
  r.depth = a.depth;
  r.source_steps = a.source_steps;
  r.target_steps = a.target_steps;
  r.baselines = a.baselines;
  r.handcrafted = a.handcrafted;
  r.cost_model = a.cost_model;
  r.hf_source_steps = a.hf_source_steps;
  r.share_nodes = a.share_nodes;
  r.log = [](const std::string& line) { std::cerr << line << "\n"; };
  std::cout << experiment::optimize_on_spec(oomdp::load_spec(a.spec), r).report;
}

void setup_optimize(CLI::App& app) {
  auto* cmd = app.add_subcommand("optimize", "ACuTE beam search for an LF curriculum");
  auto a = std::make_shared<OptimizeArgs>();
  cmd->add_option("--spec", a->spec, "spec file (YAML)")->required();
  add_output_option(*cmd, "--out", a->out, "output folder")->required();
  cmd->add_option("--seed", a->seed, "seed of the search");
  cmd->add_option("--jobs", a->jobs, "candidates trained in parallel")->check(CLI::PositiveNumber);
  cmd->add_option("--config", a->config, "agent file (YAML) for the LF agent");
  cmd->add_option("--algo", a->algo, "the LF agent's algorithm: " + rl::algorithm_names());
  cmd->add_option("--candidates", a->candidates, "candidate tasks per node")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--width", a->width, "beam width")->check(CLI::PositiveNumber);
  cmd->add_option("--depth", a->depth, "source tasks before the target")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--source-steps", a->source_steps, "LF step budget per source task")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--target-steps", a->target_steps, "LF step budget of the target")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--baselines", a->baselines,
                "also score the none, random and handcrafted curricula");
  cmd->add_option("--handcrafted", a->handcrafted, "handcrafted curriculum file (for --baselines)");
  cmd->add_option("--cost-model", a->cost_model,
                  "HF cost model (lfgen fidelity's cost_model.json): rank nodes by predicted HF "
                  "steps, the empty curriculum included");
  cmd->add_option("--hf-source-steps", a->hf_source_steps,
                  "HF budget per source task, capping its predicted HF steps (with --cost-model)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--share-nodes", a->share_nodes,
                  "an earlier optimize --out folder of the same settings and seed (priced or "
                  "not): take the nodes it trained instead of training them again");
  cmd->callback([a] { run_optimize(*a); });
}

}  // namespace

LFGEN_COMMAND("optimize", setup_optimize);

}  // namespace lfgen::cli
