#include "experiment/runner.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/json_parse.h"
#include "base/quote.h"
#include "base/random.h"
#include "curriculum/baselines.h"
#include "curriculum/beam_search.h"
#include "curriculum/schema_transfer.h"
#include "experiment/campaign.h"
#include "experiment/curriculum_trainer.h"
#include "experiment/inputs.h"
#include "experiment/lf_priced.h"
#include "experiment/race.h"
#include "experiment/spec_optimize.h"
#include "experiment/teacher_plan.h"
#include "lfgen/lf_gen.h"
#include "rl/config.h"

namespace lfgen::experiment {

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  return read_file(p.string());
}
// Every file the experiment writes is written only when it changes: a finished experiment read
// back writes nothing, so it reads back from a read-only disk too.
void write_atomic(const fs::path& p, const std::string& text) {
  write_file_if_changed(p.string(), text);
}

constexpr const char* kRedoSearch =
    "delete it to redo that seed's search (the finished nodes in nodes/ are kept)";

// A file of a finished LF search (curriculum.json, cost.json), read back on every run.
Json search_file(const fs::path& p) {
  try {
    return parse_json(slurp(p), quote(p.string()));
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", e.what(), kRedoSearch));
  }
}

// curves.csv: for each condition, the mean and 95% band over seeds of the target's evaluated
// success (stochastic and greedy policy) against HF steps (offset included), on a common grid.
std::string curves_csv(const std::vector<std::string>& names,
                       const std::vector<std::vector<RunMetrics>>& runs) {
  const long long horizon = curve_horizon(runs);
  const int points = 200;
  std::string out =
      "condition,step,success_mean,success_low,success_high,greedy_mean,greedy_low,greedy_high\n";
  auto num = [](double v) {
    return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string("nan");
  };
  for (std::size_t c = 0; c < names.size(); ++c) {
    for (int k = 0; k <= points; ++k) {
      const long long x = horizon * k / points;
      std::vector<double> succ, greedy;
      for (const auto& run : runs[c]) {
        succ.push_back(eval_curve_at(run, x, false));
        greedy.push_back(eval_curve_at(run, x, true));
      }
      const Stat s = describe(succ);
      const Stat g = describe(greedy);
      out += fmt::format("{},{},{},{},{},{},{},{}\n", names[c], x, num(s.mean),
                         num(std::max(0.0, s.ci_low)), num(std::min(1.0, s.ci_high)), num(g.mean),
                         num(std::max(0.0, g.ci_low)), num(std::min(1.0, g.ci_high)));
    }
  }
  return out;
}

// One call of run_experiment, in its three stages: the LF curriculum searches, the HF runs
// (one per condition and seed) and the metrics over seeds. Searches and runs are spread over
// the ranks (and runs over threads); rank 0 writes the summary.
class Experiment {
 public:
  Experiment(const ExperimentConfig& cfg, const RunnerOptions& opts, Comm& comm)
      : cfg_(cfg),
        campaign_(opts, comm),
        spec_(oomdp::load_spec(cfg.spec)),
        lf_(lf_gen(spec_)),
        out_(opts.out_dir),
        lf_agent_(cfg.lf.agent(oomdp::Fidelity::kLow)),
        hf_agent_(cfg.hf.agent(oomdp::Fidelity::kHigh)),
        hf_env_(spec_.domain.env_name(oomdp::Fidelity::kHigh)),
        hf_opts_(env::spec_env_options(spec_, oomdp::Fidelity::kHigh)),
        space_(curriculum::TaskSpace::for_spec(spec_, lf_)),
        hf_source_(cfg.hf.source_steps.value_or(2'000'000)),
        hf_target_(cfg.hf.target_steps.value_or(5'000'000)),
        handcrafted_(read_handcrafted()),
        cost_model_(load_priced_cost_model(cfg, space_)) {
    check_eval_schedule();
    check_agents();
  }

  ExperimentResult run() {
    // The config a folder was made with, and its inputs by content (the spec and the agent
    // files, experiment/inputs.h): another in the same folder is refused.
    campaign_.open(cfg_.to_json(), experiment_inputs(spec_, lf_agent_, hf_agent_), "an experiment");
    lf_searches();
    const std::vector<RunRecord> records = hf_runs();
    if (!campaign_.writer()) return {};
    return write_summary(records);
  }

 private:
  struct RunSpec {
    Condition condition;
    std::uint64_t seed;
  };

  // With an evaluation criterion the HF target's evaluations are the criterion's: hf.eval may
  // only repeat them. Checked before any work.
  void check_eval_schedule() const {
    const rl::StopCriterion& stop = hf_agent_.stop;
    if (!stop.on_evaluation()) return;
    const bool every_differs = cfg_.hf.eval_every && *cfg_.hf.eval_every != stop.eval_every;
    const bool episodes_differ =
        cfg_.hf.eval_episodes && *cfg_.hf.eval_episodes != stop.eval_episodes;
    if (every_differs || episodes_differ) {
      throw Error(fmt::format(
          "{}: hf.eval asks every {} steps on {} episodes, but the HF agent's stop criterion "
          "evaluates every {} on {} (stop.eval_every, stop.eval_episodes) and its evaluations are "
          "the target's: drop hf.eval or make the two the same",
          cfg_.path, cfg_.hf.eval_every.value_or(stop.eval_every),
          cfg_.hf.eval_episodes.value_or(stop.eval_episodes), stop.eval_every, stop.eval_episodes));
    }
  }

  // Whether a condition trains along a searched curriculum (random's length is the searched one's).
  bool needs_search() const {
    return std::any_of(cfg_.conditions.begin(), cfg_.conditions.end(), [](Condition c) {
      return c == Condition::kLfCurriculum || c == Condition::kLfCurriculumNoisy ||
             c == Condition::kRandom || c == Condition::kLfRaced || is_teacher(c);
    });
  }

  bool needs_priced() const { return cfg_.has(Condition::kLfPriced); }

  // The handcrafted condition's LF curriculum, read and checked before any work (not when its
  // first run comes, after the searches and earlier runs).
  std::optional<curriculum::Curriculum> read_handcrafted() const {
    if (std::find(cfg_.conditions.begin(), cfg_.conditions.end(), Condition::kHandcrafted) ==
        cfg_.conditions.end()) {
      return std::nullopt;
    }
    try {
      return curriculum::handcrafted_curriculum(space_, cfg_.handcrafted);
    } catch (const Error& e) {
      throw Error(fmt::format("{}: handcrafted: {}", cfg_.path, e.what()));
    }
  }

  // Each stage's agent in a probe env of its fidelity, before any work: one that cannot learn
  // there (REINFORCE on Box actions, HER in an env without goals, ...) is refused now, not once
  // the searches or earlier runs have spent their time.
  void check_agents() const {
    auto check = [&](const rl::AgentFile& agent, oomdp::Fidelity f, const oomdp::Task& task,
                     const char* stage) {
      const auto probe =
          env::make_env(spec_.domain.env_name(f), task, env::spec_env_options(spec_, f));
      try {
        rl::make_agent_for(agent.agent, *probe, 0);
      } catch (const Error& e) {
        throw Error(fmt::format("{}: {}: {}", cfg_.path, stage, e.what()));
      }
    };
    if (needs_search() || needs_priced()) {
      check(lf_agent_, oomdp::Fidelity::kLow, lf_.lf_target, "lf");
    }
    check(hf_agent_, oomdp::Fidelity::kHigh, spec_.target, "hf");
  }

  // 1. The LF curriculum searches (one, or one per seed), each kept in lf/seed_S/, and with
  // lf_priced the priced ones in lf_priced/seed_S/; every rank ends with all of them in
  // searches_ and priced_searches_.
  void lf_searches() {
    const curriculum::BeamSearchConfig bcfg =
        beam_search_config(spec_,
                           {cfg_.lf.candidates, cfg_.lf.beam_width, cfg_.lf.depth,
                            cfg_.lf.source_steps, cfg_.lf.target_steps},
                           campaign_.options().jobs);
    const std::vector<std::uint64_t> seeds =
        cfg_.optimize_once ? std::vector<std::uint64_t>{cfg_.seeds.front()} : cfg_.seeds;
    std::vector<std::pair<std::uint64_t, bool>> searches;  // seed, priced
    if (needs_search()) {
      for (std::uint64_t s : seeds) searches.emplace_back(s, false);
    }
    if (needs_priced()) {
      for (std::uint64_t s : seeds) searches.emplace_back(s, true);
    }
    // One search at a time on each rank: a search spreads its own nodes over the jobs.
    const auto gathered = campaign_.spread(static_cast<int>(searches.size()), 1, [&](int i) {
      return lf_search(searches[i].first, bcfg, searches[i].second).dump();
    });
    for (const auto& s : gathered) {
      Json j = Json::parse(s);
      const bool priced = j.value("priced", false);
      (priced ? priced_searches_ : searches_)[j.at("seed").get<std::uint64_t>()] = j;
    }
  }

  // One search (skipped when its curriculum.json exists): its curriculum.json with its seed and
  // cost (and "priced": true for lf_priced's, priced by the cost model with the HF source budget).
  Json lf_search(std::uint64_t seed, const curriculum::BeamSearchConfig& bcfg, bool priced) {
    const fs::path dir = out_ / (priced ? "lf_priced" : "lf") / fmt::format("seed_{}", seed);
    if (!fs::exists(dir / "curriculum.json")) {
      campaign_.say(fmt::format(
          "LF curriculum search{}, seed {} ({} candidates, width {}, depth {})",
          priced ? " priced in HF steps" : "", seed, bcfg.candidates, bcfg.beam_width, bcfg.depth));
      auto trainer = make_curriculum_trainer(
          curriculum_trainer_config(spec_, oomdp::Fidelity::kLow, lf_agent_.agent, lf_agent_.stop));
      std::string log;
      std::mutex log_mu;
      auto b = bcfg;
      b.seed = seed;
      b.dir = (dir / "nodes").string();
      b.fingerprint = search_fingerprint(lf_agent_, cfg_.spec);
      if (priced) {
        b.cost_model = cost_model_;
        b.hf_source_budget = hf_source_;
        // The unpriced search of the seed, done first, trained the nodes both draw.
        if (needs_search())
          b.shared_dir = (out_ / "lf" / fmt::format("seed_{}", seed) / "nodes").string();
      }
      b.log = [&](const std::string& line) {
        std::lock_guard<std::mutex> lock(log_mu);
        log += line + "\n";
        campaign_.say(line);
      };
      const auto result = curriculum::beam_search(space_, trainer, b);
      Json cost = Json{{"lf_steps", result.total_steps}, {"wall_seconds", result.wall_seconds}};
      if (!b.shared_dir.empty()) {  // only then: other searches' cost.json stays as it was
        cost["shared_nodes"] = result.shared_nodes;
        cost["shared_lf_steps"] = result.shared_steps;
      }
      write_atomic(dir / "search.log", log);
      write_atomic(dir / "cost.json", cost.dump(2) + "\n");
      write_atomic(dir / "curriculum.json",
                   curriculum::search_json(result, lf_.lf_target).dump(2) + "\n");
    }
    Json item = search_file(dir / "curriculum.json");
    try {
      curriculum::curriculum_from_json(item);
    } catch (const std::exception& e) {
      throw Error(fmt::format("'{}' is damaged ({}): {}", (dir / "curriculum.json").string(),
                              e.what(), kRedoSearch));
    }
    item["seed"] = seed;
    if (priced) item["priced"] = true;
    item["cost"] = fs::exists(dir / "cost.json") ? search_file(dir / "cost.json") : Json(nullptr);
    return item;
  }

  // The searched curriculum of a seed (priced: lf_priced's search).
  const Json& search_of(std::uint64_t seed, bool priced = false) const {
    return (priced ? priced_searches_ : searches_)
        .at(cfg_.optimize_once ? cfg_.seeds.front() : seed);
  }
  curriculum::Curriculum lf_curriculum_of(std::uint64_t seed, bool priced = false) const {
    return curriculum::curriculum_from_json(search_of(seed, priced));
  }

  // 2. The HF runs, one per (condition, seed), spread over the ranks and the jobs: every
  // run's record.
  std::vector<RunRecord> hf_runs() {
    std::vector<RunSpec> all_runs;
    for (Condition c : cfg_.conditions) {
      for (std::uint64_t s : cfg_.seeds) all_runs.push_back({c, s});
    }
    const auto probe = env::make_env(hf_env_, spec_.target, hf_opts_);
    const env::Space obs_space = probe->observation_space();
    const env::Space act_space = probe->action_space();
    return campaign_.run_all(
        static_cast<int>(all_runs.size()),
        [&](int k) { return hf_run(all_runs[k], obs_space, act_space); },
        [](const RunRecord& d, double seconds) {
          const rl::TaskResult& last = d.train_result.tasks.back();  // the target's
          return fmt::format("{} seed {}: source steps {}, target {} ({:.0f} s)",
                             d.key.at("condition").get<std::string>(),
                             d.key.at("seed").get<std::uint64_t>(), d.offset,
                             last.steps_to_threshold
                                 ? fmt::format("reached in {} steps", *last.steps_to_threshold)
                                 : fmt::format("not reached in {} steps", last.steps),
                             seconds);
        });
  }

  // The LF curriculum of a condition for a seed.
  curriculum::Curriculum lf_curriculum_for(const RunSpec& rs,
                                           curriculum::NoiseConfig* noise) const {
    switch (rs.condition) {
      case Condition::kScratch:
        return curriculum::none_curriculum(space_);
      case Condition::kLfCurriculum:
        return lf_curriculum_of(rs.seed);
      case Condition::kLfCurriculumNoisy:
        *noise = {true, cfg_.noise_scale, derive_seed(rs.seed, 77)};
        return lf_curriculum_of(rs.seed);
      case Condition::kHandcrafted:
        return *handcrafted_;
      case Condition::kRandom:
        return curriculum::random_curriculum(
            space_, static_cast<int>(lf_curriculum_of(rs.seed).tasks.size()) - 1,
            derive_seed(rs.seed, 55));
      case Condition::kLfRaced:
        break;                    // its candidates: race_candidates
      case Condition::kLfPriced:  // the empty curriculum when no curriculum pays: from scratch
        return lf_curriculum_of(rs.seed, true);
      case Condition::kTeacherLf:
      case Condition::kTeacherUniform:  // the teacher's tasks (experiment/teacher_plan.h)
        return teacher_tasks(search_of(rs.seed), cfg_.teacher->sources, lf_.lf_target);
    }
    return {};
  }

  // An LF curriculum mapped to HF (with `noise`), written to dir/hf_curriculum.json.
  curriculum::Curriculum hf_curriculum(const curriculum::Curriculum& lf_c,
                                       const curriculum::NoiseConfig& noise,
                                       const fs::path& dir) const {
    auto hf_c = curriculum::transfer(lf_c, spec_, lf_, noise, [&](const oomdp::Task& t) {
      return env::can_build(hf_env_, t, hf_opts_);
    });
    write_atomic(dir / "hf_curriculum.json", curriculum::curriculum_json(hf_c).dump(2) + "\n");
    return hf_c;
  }

  // One HF run (runs/CONDITION/seed_S/): the condition's curriculum mapped to HF, trained with a
  // fresh agent along it; resumed or read back when it is already there.
  RunRecord hf_run(const RunSpec& rs, const env::Space& obs_space, const env::Space& act_space) {
    if (rs.condition == Condition::kLfRaced) return hf_race(rs, obs_space, act_space);
    const std::string cname = condition_name(rs.condition);
    curriculum::NoiseConfig noise;
    const curriculum::Curriculum lf_c = lf_curriculum_for(rs, &noise);
    const fs::path dir = run_dir(cname, rs.seed);
    const auto hf_c = hf_curriculum(lf_c, noise, dir);
    StageRun run = hf_stage_run(hf_c, dir, cname, rs.seed, obs_space, act_space);
    if (rs.condition == Condition::kLfPriced) {  // what the priced search chose, and why
      const Json& j = search_of(rs.seed, true);
      run.extra["priced"] = Json{{"predicted_hf_steps", j.value("hf_cost", 0.0)},
                                 {"no_curriculum", j.value("no_curriculum", false)}};
    }
    if (is_teacher(rs.condition)) make_teacher_run(run, *cfg_.teacher, rs.condition, hf_source_);
    const rl::TrainResult r = train_stage(hf_agent_, run).result;
    return read_run_record(dir.string(), r, Json{{"condition", cname}, {"seed", rs.seed}},
                           r.tasks.back().steps, true);
  }

  // The race's candidates for a seed (experiment/race.h): scratch, then the LF search's best
  // distinct curricula in its own ranking (curriculum::ranks_before), at most race.candidates.
  std::vector<curriculum::Curriculum> race_candidates(std::uint64_t seed) const {
    std::vector<curriculum::Curriculum> out = {curriculum::none_curriculum(space_)};
    const Json& search = searches_.at(cfg_.optimize_once ? cfg_.seeds.front() : seed);
    std::vector<curriculum::SearchNode> nodes;
    for (const Json& n : search.at("search").at("nodes")) {
      nodes.push_back(curriculum::node_from_json(n));
    }
    std::sort(nodes.begin(), nodes.end(), curriculum::ranks_before);
    for (const auto& n : nodes) {
      if (static_cast<int>(out.size()) > cfg_.race.candidates) break;
      if (n.sources.empty()) continue;  // the root: scratch is candidate 0
      curriculum::Curriculum c;
      c.fidelity = "lf";
      c.tasks = n.sources;
      c.tasks.push_back(space_.lf_target());
      if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(std::move(c));
    }
    return out;
  }

  // The lf_raced run of a seed (runs/lf_raced/seed_S/): its candidates raced in HF
  // (candidate_K/, race.json); the record is the winner's run with every other candidate's
  // charged HF steps added to its source steps, so that its time to threshold counts them.
  RunRecord hf_race(const RunSpec& rs, const env::Space& obs_space, const env::Space& act_space) {
    const std::string cname = condition_name(rs.condition);
    const fs::path dir = out_ / "runs" / cname / fmt::format("seed_{}", rs.seed);
    std::vector<StageRun> runs;
    std::vector<int> tasks;
    for (const auto& lf_c : race_candidates(rs.seed)) {
      const fs::path cdir = dir / fmt::format("candidate_{}", runs.size());
      const auto hf_c = hf_curriculum(lf_c, {}, cdir);
      // The segments of every other HF run (rl/train.h): a rung's pause ends a segment at the
      // first update past it, so the candidates are measured as the other conditions are.
      StageRun run = hf_stage_run(hf_c, cdir, cname, rs.seed, obs_space, act_space);
      run.extra["race_candidate"] = runs.size();
      tasks.push_back(static_cast<int>(hf_c.tasks.size()));
      runs.push_back(std::move(run));
    }
    const RaceResult race = run_race(
        tasks,
        [&](int k, long long pause_at) {
          StageRun run = runs[k];
          run.pause_at_total_steps = pause_at;
          return train_stage(hf_agent_, run).result;
        },
        cfg_.race, (dir / "race.json").string());
    const rl::TrainResult& r = race.winner_result;
    RunRecord record = read_run_record(runs[race.winner].dir, r,
                                       Json{{"condition", cname},
                                            {"seed", rs.seed},
                                            {"race_winner", race.winner},
                                            {"race_overhead", race.overhead}},
                                       r.tasks.back().steps, true);
    record.offset += race.overhead;
    return record;
  }

  // The StageRun of an HF run along `hf_c` in `dir`: every source task until its threshold or
  // hf.source_steps, the target until hf.target_steps in all.
  StageRun hf_stage_run(const curriculum::Curriculum& hf_c, const fs::path& dir,
                        const std::string& cname, std::uint64_t seed, const env::Space& obs_space,
                        const env::Space& act_space) const {
    StageRun run;
    for (auto& r : env::curriculum_requests(hf_env_, hf_c.tasks, hf_opts_)) {
      const bool source = r.options.role == env::TaskRole::kSource;
      rl::TrainTask t = rl::train_task(std::move(r), source ? hf_source_ : hf_target_);
      if (!source) {
        // Every condition's run covers hf_target HF steps, its source steps included.
        t.until_total_steps = hf_target_;
        t.stop_at_threshold = cfg_.hf.stop_at_threshold;
      }
      run.tasks.push_back(std::move(t));
    }
    run.budget = hf_target_;
    run.seed = seed;
    run.dir = dir.string();
    run.extra = Json{{"condition", cname}, {"experiment_seed", seed}};
    run.needs_final_agent = false;  // only the result is used: an archived run needs no checkpoint
    if (hf_agent_.stop.on_evaluation()) {
      run.eval.every = hf_agent_.stop.eval_every;
      run.eval.episodes = hf_agent_.stop.eval_episodes;
    } else {
      run.eval.every = cfg_.hf.eval_every.value_or(std::max<long long>(1, hf_target_ / 40));
      run.eval.episodes = cfg_.hf.eval_episodes.value_or(32);
    }
    run.observation_space = obs_space;
    run.action_space = act_space;
    return run;
  }

  fs::path run_dir(const std::string& condition, std::uint64_t seed) const {
    return out_ / "runs" / condition / fmt::format("seed_{}", seed);
  }

  // 3. Metrics over seeds, in the config's order of conditions and seeds (rank 0): summary.json,
  // summary.md, timing.json, curves.csv.
  ExperimentResult write_summary(const std::vector<RunRecord>& records) {
    ExperimentResult result;
    MetricsConfig mcfg;
    mcfg.stop = hf_agent_.stop;
    std::map<std::pair<std::string, std::uint64_t>, const RunRecord*> by_key;
    for (const auto& d : records) {
      by_key[{d.key.at("condition").get<std::string>(), d.key.at("seed").get<std::uint64_t>()}] =
          &d;
    }
    std::vector<std::string> names;
    std::vector<std::vector<RunMetrics>> metrics;
    for (Condition c : cfg_.conditions) {
      names.emplace_back(condition_name(c));
      std::vector<RunMetrics> rs;
      for (std::uint64_t s : cfg_.seeds) {
        rs.push_back(by_key.at({names.back(), s})->metrics(mcfg.stop));
      }
      metrics.push_back(std::move(rs));
    }
    const auto summaries = summarize(names, metrics, "scratch");
    Json summary = summary_json(summaries, mcfg);
    // The LF search's cost: its LF steps in summary.json (a function of the seeds), its wall time
    // in timing.json and summary.md (not reproducible).
    Json lf_cost = Json::object();
    Json timing = Json::object();
    double lf_wall = 0.0;
    long long lf_steps = 0;
    for (const auto& [seed, j] : searches_) {
      const Json cost = j.value("cost", Json(nullptr));
      const long long steps = j.at("search").value("total_steps", 0LL);
      lf_steps += steps;
      lf_cost[fmt::format("seed_{}", seed)] =
          Json{{"score", j.value("score", 0LL)}, {"lf_steps", steps}, {"tasks", j.at("tasks")}};
      if (cost.is_object()) {
        lf_wall += cost.value("wall_seconds", 0.0);
        timing[fmt::format("lf_search_seed_{}", seed)] = cost;
      }
    }
    summary["lf_optimization"] = lf_cost;
    if (!priced_searches_.empty()) {  // only with lf_priced: other summaries are as they were
      summary["lf_priced_optimization"] =
          priced_searches_json(priced_searches_, timing, lf_steps, lf_wall);
    }
    Json runs_json = Json::object();
    std::string teacher_md;  // summary.md's teacher lines, when a condition is a teacher
    for (std::size_t c = 0; c < names.size(); ++c) {
      Json per_seed = Json::array();
      for (std::size_t s = 0; s < cfg_.seeds.size(); ++s) {
        const auto& m = metrics[c][s];
        const RunRecord& record = *by_key.at({names[c], cfg_.seeds[s]});
        const auto& trainer_ttt = record.train_result.total_steps_to_threshold;
        per_seed.push_back(
            Json{{"seed", cfg_.seeds[s]},
                 {"source_steps", m.offset},
                 {"time_to_threshold", m.time_to_threshold},
                 {"time_to_threshold_with_offset", m.time_to_threshold_with_offset()},
                 {"trainer_steps_to_threshold", trainer_ttt ? Json(*trainer_ttt) : Json(nullptr)},
                 {"censored", m.censored},
                 {"jumpstart_success", m.jumpstart_success},
                 {"final_success", m.final_success},
                 {"final_greedy", m.final_greedy},
                 {"area", m.area}});
        if (record.key.contains("race_winner")) {
          // The winner's trainer counts its own steps; the race's charges come on top.
          per_seed.back()["race_winner"] = record.key.at("race_winner");
          per_seed.back()["race_overhead_steps"] = record.key.at("race_overhead");
        }
        add_teacher_report(run_dir(names[c], cfg_.seeds[s]).string(),
                           fmt::format("{} seed {}", names[c], cfg_.seeds[s]), per_seed.back(),
                           teacher_md);
      }
      runs_json[names[c]] = per_seed;
    }
    summary["runs"] = runs_json;
    std::string md =
        "# lfgen experiment: " + spec_.domain.name() + "\n\n" + summary_markdown(summaries, mcfg);
    md += fmt::format(
        "\nLF curriculum search: {} search(es), {} LF steps in all, {:.0f} s wall ({}). HF "
        "budgets: "
        "{} steps per source task (each until the threshold); every run covers {} HF steps, its "
        "source steps included ({}); {} seeds.\n",
        searches_.size() + priced_searches_.size(), lf_steps, lf_wall,
        cfg_.optimize_once ? "once for all seeds" : "one per seed", hf_source_, hf_target_,
        cfg_.hf.stop_at_threshold ? "the target stops at the threshold"
                                  : "the target trains on after the threshold",
        cfg_.seeds.size());
    // Each search's curriculum, as the LF search log names its tasks (the last is the target).
    for (const auto& [seed, j] : searches_) {
      std::string tasks;
      for (const auto& t : curriculum::curriculum_from_json(j).tasks) {
        if (!tasks.empty()) tasks += " -> ";
        tasks += t.describe();
      }
      md +=
          fmt::format("\nLF curriculum{}: {} (LF target {}, score {}).\n",
                      cfg_.optimize_once ? "" : fmt::format(" (seed {})", seed), tasks,
                      j.value("reached", false) ? "reached" : "not reached", j.value("score", 0LL));
    }
    md += priced_searches_markdown(priced_searches_, cfg_.optimize_once);
    md += teacher_md.empty() ? "" : teacher_md + "\n";
    write_atomic(out_ / "summary.json", summary.dump(2) + "\n");
    write_atomic(out_ / "timing.json", timing.dump(2) + "\n");
    write_atomic(out_ / "summary.md", md);
    write_atomic(out_ / "curves.csv", curves_csv(names, metrics));
    result.summary = summary;
    result.markdown = md;
    result.summary_path = (out_ / "summary.md").string();
    return result;
  }

  const ExperimentConfig& cfg_;
  Campaign campaign_;
  const oomdp::Spec spec_;
  const LfGenResult lf_;
  const fs::path out_;
  const rl::AgentFile lf_agent_, hf_agent_;
  const std::string hf_env_;
  const env::EnvOptions hf_opts_;
  const curriculum::TaskSpace space_;
  const long long hf_source_, hf_target_;
  const std::optional<curriculum::Curriculum> handcrafted_;        // with the handcrafted condition
  const std::shared_ptr<const curriculum::CostModel> cost_model_;  // with lf_priced
  std::map<std::uint64_t, Json> searches_;         // by seed: curriculum.json, seed and cost
  std::map<std::uint64_t, Json> priced_searches_;  // lf_priced's, likewise
};

}  // namespace

ExperimentResult run_experiment(const ExperimentConfig& cfg, const RunnerOptions& opts,
                                Comm& comm) {
  return Experiment(cfg, opts, comm).run();
}

ExperimentResult run_experiment_file(const std::string& config_path, const RunnerOptions& options,
                                     Comm& comm) {
  const ExperimentConfig cfg = load_experiment_config(config_path);
  Experiment experiment(cfg, options, comm);  // every check before work, before the folder
  prepare_output_dir(options.out_dir, "summary.json");
  return experiment.run();
}

}  // namespace lfgen::experiment
