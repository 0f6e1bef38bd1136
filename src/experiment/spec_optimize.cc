#include "experiment/spec_optimize.h"

#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>

#include <fmt/format.h>

#include "base/error.h"
#include "base/files.h"
#include "base/folder_lock.h"
#include "base/quote.h"
#include "base/random.h"
#include "base/run_folder.h"
#include "curriculum/baselines.h"
#include "curriculum/beam_search.h"
#include "experiment/curriculum_trainer.h"
#include "experiment/inputs.h"
#include "lfgen/lf_gen.h"
#include "rl/config.h"

namespace lfgen::experiment {

curriculum::BeamSearchConfig beam_search_config(const oomdp::Spec& spec, const SearchShape& shape,
                                                int jobs) {
  curriculum::BeamSearchConfig cfg;
  cfg.candidates = shape.candidates.value_or(spec.curriculum.candidates);
  cfg.beam_width = shape.width.value_or(spec.curriculum.beam_width);
  cfg.depth = shape.depth.value_or(spec.curriculum.depth);
  cfg.source_budget = shape.source_steps.value_or(spec.curriculum.source_steps);
  cfg.target_budget = shape.target_steps.value_or(spec.curriculum.target_steps);
  cfg.jobs = jobs;
  if (cfg.jobs < 1) throw Error("jobs must be at least 1, got " + std::to_string(cfg.jobs));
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
  return cfg;
}

Json search_fingerprint(const rl::AgentFile& agent, const std::string& spec_path) {
  return Json{{"agent", agent.agent}, {"stop", agent.stop}, {"spec", spec_path}};
}

SpecOptimizeResult optimize_on_spec(const oomdp::Spec& spec, const SpecOptimizeRequest& a) {
  namespace fs = std::filesystem;
  if (a.out.empty()) throw Error("the search needs an output folder (out)");
  const auto lf = lf_gen(spec);
  const std::string& algo = rl::algorithm(a.algo).name;
  const rl::AgentFile agent = rl::agent_file_for(algo, oomdp::Fidelity::kLow, a.config_path);

  const auto space = curriculum::TaskSpace::for_spec(spec, lf);

  curriculum::BeamSearchConfig cfg = beam_search_config(
      spec, {a.candidates, a.width, a.depth, a.source_steps, a.target_steps}, a.jobs);
  // Checked before any work, not once the search has spent its time: the handcrafted file, and
  // the agent in the LF env (make_curriculum_trainer).
  if (!a.handcrafted.empty() && !a.baselines) {
    throw Error(
        "a handcrafted curriculum is scored with the baselines only: ask for them "
        "(--baselines), or leave the handcrafted file out");
  }
  std::optional<curriculum::Curriculum> handcrafted;
  if (!a.handcrafted.empty()) {
    handcrafted = curriculum::handcrafted_curriculum(space, a.handcrafted);
  }
  if (a.hf_source_steps && a.cost_model.empty()) {
    throw Error(
        "an HF source budget caps the priced search's source prices only: give the cost "
        "model too (--cost-model), or leave the HF source budget out");
  }
  if (!a.cost_model.empty()) {
    auto model =
        std::make_shared<const curriculum::CostModel>(curriculum::load_cost_model(a.cost_model));
    curriculum::check_cost_model_covers(*model, space);
    cfg.cost_model = std::move(model);
    cfg.hf_source_budget = a.hf_source_steps.value_or(0);
  }
  cfg.seed = a.seed;
  cfg.fingerprint = search_fingerprint(agent, a.spec_path);
  if (!a.share_nodes.empty()) {
    cfg.shared_dir = (fs::path(a.share_nodes) / "nodes").string();
    if (const auto why = curriculum::why_not_shared(cfg)) {
      throw Error(fmt::format(
          "the search to share nodes with, {}, {}: give the folder of an lfgen optimize of the "
          "same spec, agent, budgets and seed (the cost model aside), or leave it out",
          quote(a.share_nodes), *why));
    }
  }
  const auto trainer = make_curriculum_trainer(
      curriculum_trainer_config(spec, oomdp::Fidelity::kLow, agent.agent, agent.stop));
  std::string log;
  std::mutex mu;
  cfg.log = [&](const std::string& line) {
    std::lock_guard<std::mutex> lock(mu);
    log += line + "\n";
    if (a.log) a.log(line);
  };
  const fs::path out(a.out);
  check_run_folder(a.out, RunKind::kSearch);  // not another command's folder
  prepare_output_dir(a.out, "curriculum.json");
  // One search per folder at a time. A folder this process cannot write it cannot damage: a
  // finished search is read back from it unlocked and writes nothing (below).
  std::optional<FolderLock> lock;
  if (folder_writable(a.out)) lock.emplace(a.out);
  check_inputs(a.out, search_inputs(spec, agent), "a search");
  cfg.dir = (out / "nodes").string();
  if (a.log) {
    a.log(fmt::format("lfgen optimize: {} candidates per node, width {}, depth {}, {} jobs",
                      cfg.candidates, cfg.beam_width, cfg.depth, cfg.jobs));
  }
  const auto result = curriculum::beam_search(space, trainer, cfg);
  Json doc = curriculum::search_json(result, lf.lf_target);
  const std::string shared =
      cfg.shared_dir.empty()
          ? std::string()
          : fmt::format(" ({} nodes, {} LF steps, taken from {})", result.shared_nodes,
                        result.shared_steps, quote(a.share_nodes));
  log += fmt::format("search: {} nodes, {} LF steps{}, {:.1f} s wall\n", result.history.size(),
                     result.total_steps, shared, result.wall_seconds);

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
    if (handcrafted) score("handcrafted", *handcrafted);
    doc["baselines"] = b;
  }
  SpecOptimizeResult r;
  r.written = (out / "curriculum.json").string();
  // A search read back whole finds its curriculum.json as it was: its log (whose wall-clock line
  // would differ) stays as the search wrote it, and nothing is written.
  const std::string text = doc.dump(2) + "\n";
  const bool same = fs::exists(r.written) && read_file(r.written) == text;
  if (!same) {
    write_file_atomic((out / "search.log").string(), log);
    write_file_atomic(r.written, text);
  }
  r.report = fmt::format(
      "best curriculum (score {} LF steps, {}{}):\n", result.best.score,
      result.best.reached ? "target reached" : "target NOT reached",
      result.best.hf_cost
          ? fmt::format(
                "; predicted {:.0f} HF steps{}", *result.best.hf_cost,
                result.best.sources.empty() ? ", no curriculum pays: train from scratch" : "")
          : std::string());
  for (const auto& t : result.best.sources) r.report += "  " + t.describe() + "\n";
  r.report += "  " + lf.lf_target.describe() + "  (target)\n";
  r.report +=
      fmt::format("search: {} nodes, {} LF steps{}, {:.1f} s; wrote {}\n", result.history.size(),
                  result.total_steps, shared, result.wall_seconds, r.written);
  r.document = std::move(doc);
  return r;
}

}  // namespace lfgen::experiment
