// lfgen optimize --spec SPEC --out DIR [--seed S] [--jobs J] [--config AGENT.yaml] [--algo A]
//                [--candidates N] [--width W] [--depth D] [--source-steps N] [--target-steps N]
//                [--baselines]
// ACuTE beam search for an LF curriculum. Writes DIR/curriculum.json (the LF tasks in order,
// their steps, the score, and every node of the search with its parent and score), DIR/search.log,
// and with --baselines the scores of the none, random and handcrafted curricula.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <mutex>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "cli/command.h"
#include "curriculum/baselines.h"
#include "curriculum/beam_search.h"
#include "env/registry.h"
#include "lfgen/lf_gen.h"
#include "oomdp/spec.h"
#include "rl/config.h"
#include "rl/curriculum_trainer.h"

namespace lfgen::cli {
namespace {

struct OptimizeArgs {
  std::string spec, out, config, algo = "ppo", handcrafted;
  std::uint64_t seed = 0;
  int jobs = 1;
  std::optional<int> candidates, width, depth;
  std::optional<long long> source_steps, target_steps;
  bool baselines = false;
};

void run_optimize(const OptimizeArgs& a) {
  namespace fs = std::filesystem;
  const auto spec = oomdp::load_spec(a.spec);
  const auto lf = lf_gen(spec);
  const rl::Algo algo = rl::parse_algo(a.algo);
  rl::AgentFile agent{rl::AgentConfig::defaults(algo, oomdp::Fidelity::kLow),
                      rl::StopCriterion::defaults(oomdp::Fidelity::kLow), std::nullopt};
  if (!a.config.empty()) agent = rl::load_agent_file(a.config, agent);
  agent.agent.algo = algo;

  const auto space = curriculum::TaskSpace::for_spec(spec, lf);

  curriculum::BeamSearchConfig cfg;
  cfg.candidates = a.candidates.value_or(spec.curriculum.candidates);
  cfg.beam_width = a.width.value_or(spec.curriculum.beam_width);
  cfg.depth = a.depth.value_or(spec.curriculum.depth);
  cfg.source_budget = a.source_steps.value_or(spec.curriculum.source_steps);
  cfg.target_budget = a.target_steps.value_or(spec.curriculum.target_steps);
  cfg.jobs = a.jobs;
  cfg.seed = a.seed;
  std::string log;
  std::mutex mu;
  cfg.log = [&](const std::string& line) {
    std::lock_guard<std::mutex> lock(mu);
    log += line + "\n";
    std::cerr << line << "\n";
  };
  if (const std::string why =
          oomdp::search_limits_problem(cfg.candidates, cfg.beam_width, cfg.depth);
      !why.empty()) {
    throw Error("the beam search's " + why);
  }
  for (long long budget : {cfg.source_budget, cfg.target_budget}) {
    if (const std::string why = oomdp::step_budget_problem(budget); !why.empty()) {
      throw Error("the search's step budget: " + why);
    }
  }
  const fs::path out(a.out);
  prepare_output_dir(a.out);
  cfg.dir = (out / "nodes").string();
  cfg.fingerprint = Json{{"agent", agent.agent}, {"stop", agent.stop}, {"spec", a.spec}};
  std::cerr << fmt::format("lfgen optimize: {} candidates per node, width {}, depth {}, {} jobs\n",
                           cfg.candidates, cfg.beam_width, cfg.depth, cfg.jobs);
  const auto trainer = rl::make_curriculum_trainer(
      rl::curriculum_trainer_config(spec, oomdp::Fidelity::kLow, agent.agent, agent.stop));
  const auto result = curriculum::beam_search(space, trainer, cfg);
  Json doc = curriculum::search_json(result, lf.lf_target);
  log += fmt::format("search: {} nodes, {} LF steps, {:.1f} s wall\n", result.history.size(),
                     result.total_steps, result.wall_seconds);

  if (a.baselines) {
    Json b = Json::object();
    auto score = [&](const std::string& name, const curriculum::Curriculum& c) {
      const auto n = curriculum::score_curriculum(space, trainer, c.sources(), cfg, cfg.seed);
      b[name] = curriculum::node_json(n);
      log += fmt::format("baseline {}: score {} ({})\n", name, n.score,
                         n.reached ? "reached" : "NOT reached");
    };
    score("none", curriculum::none_curriculum(space));
    score("random", curriculum::random_curriculum(space, cfg.depth, derive_seed(cfg.seed, 55)));
    if (!a.handcrafted.empty()) {
      score("handcrafted", curriculum::handcrafted_curriculum(space, a.handcrafted));
    }
    doc["baselines"] = b;
  }
  write_file_atomic((out / "search.log").string(), log);
  write_file_atomic((out / "curriculum.json").string(), doc.dump(2) + "\n");
  std::cout << fmt::format("best curriculum (score {} LF steps, {}):\n", result.best.score,
                           result.best.reached ? "target reached" : "target NOT reached");
  for (const auto& t : result.best.sources) std::cout << "  " << t.describe() << "\n";
  std::cout << "  " << lf.lf_target.describe() << "  (target)\n";
  std::cout << fmt::format("search: {} nodes, {} LF steps, {:.1f} s; wrote {}\n",
                           result.history.size(), result.total_steps, result.wall_seconds,
                           (out / "curriculum.json").string());
}

void setup_optimize(CLI::App& app) {
  auto* cmd = app.add_subcommand("optimize", "ACuTE beam search for an LF curriculum");
  auto a = std::make_shared<OptimizeArgs>();
  cmd->add_option("--spec", a->spec, "spec file (YAML)")->required();
  cmd->add_option("--out", a->out, "output folder")->required();
  cmd->add_option("--seed", a->seed, "seed of the search");
  cmd->add_option("--jobs", a->jobs, "candidates trained in parallel")->check(CLI::PositiveNumber);
  cmd->add_option("--config", a->config, "agent file (YAML) for the LF agent");
  cmd->add_option("--algo", a->algo, "ppo or reinforce");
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
  cmd->callback([a] { run_optimize(*a); });
}

}  // namespace

LFGEN_COMMAND("optimize", setup_optimize);

}  // namespace lfgen::cli
