// The fidelity report's report (fidelity_report.h): fidelity.json, fidelity.md and timing.json
// from the runs' records.
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/files.h"
#include "experiment/fidelity_report.h"

namespace lfgen::experiment {

namespace {

Measured steps_of(const FidelityRun& r) {
  return steps_to_threshold(r.metrics);
}
Measured seconds_of(const FidelityRun& r) {
  if (r.metrics.censored) return std::nullopt;
  return r.wall_seconds;
}

std::string number(double v) {
  return std::isfinite(v) ? fmt::format("{:.3f}", v) : std::string("undefined");
}

Json number_or_null(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

Json measured_json(const Measured& m) {
  return m ? Json(*m) : Json(nullptr);
}

Json measured_json(const std::optional<long long>& m) {
  return m ? Json(*m) : Json(nullptr);
}

}  // namespace

FidelityResult FidelityReport::write_report(const std::vector<RunRecord>& records) {
  std::vector<FidelityRun> lf_runs(cfg_.tasks), hf_runs(cfg_.tasks);
  std::vector<FidelityRun> lf_transfer(pairs_), hf_transfer(pairs_);
  FidelityRun lf_target, hf_target;
  for (const auto& record : records) {
    const FidelityRun r = fidelity_run(record);
    const bool lf = r.fidelity == "lf";
    switch (r.kind) {
      case RunKind::kTask:
        (lf ? lf_runs : hf_runs)[r.task] = r;
        break;
      case RunKind::kTarget:
        (lf ? lf_target : hf_target) = r;
        break;
      case RunKind::kTransfer:
        for (int j = 0; j < pairs_; ++j) {
          if (source_task(j) == r.task) (lf ? lf_transfer : hf_transfer)[j] = r;
        }
        break;
    }
  }
  std::vector<FidelityPair> steps, seconds;
  std::vector<Measured> lf_steps, hf_steps;
  Json per_task = Json::array();
  Json timing_tasks = Json::array();
  auto side = [](const FidelityRun& r) {
    return Json{{"budget", r.budget},
                {"steps_to_threshold", r.metrics.time_to_threshold},
                {"censored", r.metrics.censored},
                {"trainer_steps_to_threshold", measured_json(r.trainer_steps_to_threshold)},
                {"final_success", r.final_success}};
  };
  int lf_censored = 0, hf_censored = 0;
  for (int i = 0; i < cfg_.tasks; ++i) {
    const FidelityRun& a = lf_runs[i];
    const FidelityRun& b = hf_runs[i];
    steps.push_back({steps_of(a), steps_of(b)});
    seconds.push_back({seconds_of(a), seconds_of(b)});
    lf_steps.push_back(steps_of(a));
    hf_steps.push_back(steps_of(b));
    lf_censored += a.metrics.censored ? 1 : 0;
    hf_censored += b.metrics.censored ? 1 : 0;
    per_task.push_back(Json{{"index", i},
                            {"goal", lf_tasks_[i].goal()},
                            {"lf_task", lf_tasks_[i]},
                            {"hf_task", hf_tasks_[i]},
                            {"lf", side(a)},
                            {"hf", side(b)},
                            {"lf_faster", qualified_fraction({steps.back()}) == 1.0}});
    timing_tasks.push_back(
        Json{{"index", i}, {"lf_seconds", a.wall_seconds}, {"hf_seconds", b.wall_seconds}});
  }
  const double q_steps = qualified_fraction(steps);
  const double q_seconds = qualified_fraction(seconds);
  const Correlation rho = spearman_with_interval(lf_steps, hf_steps, cfg_.seed);
  const int n = cfg_.tasks;
  Json report = Json::object();
  report["domain"] = spec_.domain.name();
  if (!variant_.params.empty()) {
    Json d = Json::object();
    for (const auto& p : variant_.params) d[p.str()] = variant_.x;
    report["discretization"] = d;
  }
  report["budgets"] = Json{{"lf", lf_steps_}, {"hf", hf_steps_}};
  report["stop"] = Json{{"lf", lf_agent_.stop}, {"hf", hf_agent_.stop}};
  report["tasks"] = per_task;
  report["censored"] = Json{{"lf", lf_censored}, {"hf", hf_censored}};
  report["qualification"] = Json{{"fraction", q_steps},
                                 {"lf_faster", static_cast<int>(std::lround(q_steps * n))},
                                 {"tasks", n}};
  report["difficulty_agreement"] =
      Json{{"spearman", number_or_null(rho.rho)},
           {"ci95", Json::array({number_or_null(rho.ci_low), number_or_null(rho.ci_high)})},
           {"n", rho.n},
           {"censored_ranked_last", true}};
  Json timing = Json{
      {"tasks", timing_tasks},
      {"qualification_seconds", Json{{"fraction", q_seconds},
                                     {"lf_faster", static_cast<int>(std::lround(q_seconds * n))},
                                     {"tasks", n}}}};

  std::string md = fmt::format("# lfgen fidelity: {}\n\n", spec_.domain.name());
  if (!variant_.params.empty()) {
    md += fmt::format(
        "LF_Gen's discretization {} (a calibration candidate; the HF runs are the "
        "main report's).\n\n",
        variant_.label);
  }
  md += fmt::format(
      "{} tasks drawn from the task space (seed {}, stratified over goals and sizes), each "
      "trained from scratch in LF ({}, at most {} steps) and, through the spec's mapping, in HF "
      "({}, at most {} steps), each until its stop criterion held.\n\n",
      n, cfg_.seed, cfg_.lf.algo, lf_steps_, cfg_.hf.algo, hf_steps_);
  md += "| task | goal | LF steps to threshold | HF steps to threshold | LF faster |\n";
  md += "|---:|---|---:|---:|:---:|\n";
  auto cell = [](const FidelityRun& r) {
    return r.metrics.censored ? fmt::format("> {} (censored)", r.budget)
                              : std::to_string(r.metrics.time_to_threshold);
  };
  for (int i = 0; i < n; ++i) {
    md += fmt::format("| {} | {} | {} | {} | {} |\n", i, lf_tasks_[i].goal(), cell(lf_runs[i]),
                      cell(hf_runs[i]), per_task[i]["lf_faster"].get<bool>() ? "yes" : "no");
  }
  md += fmt::format(
      "\nQualification (LF reached its threshold in fewer steps than HF, the paper's Delta > 0): "
      "{} of {} tasks ({}). Censored: {} LF, {} HF.\n",
      report["qualification"]["lf_faster"].get<int>(), n, number(q_steps), lf_censored,
      hf_censored);
  md += fmt::format(
      "\nDifficulty agreement: Spearman's rho between LF and HF steps to threshold = {} (95% "
      "bootstrap interval [{}, {}], {} tasks; censored tasks ranked last).\n",
      number(rho.rho), number(rho.ci_low), number(rho.ci_high), rho.n);
  if (pairs_ > 0) {
    add_transfer(lf_target, hf_target, lf_transfer, hf_transfer, report, md, timing);
  }
  add_cost_model(report, md);
  md += fmt::format(
      "\nQualification in wall-clock seconds (timing.json): {} of {} tasks ({}) reached the "
      "threshold sooner in LF.\n",
      static_cast<int>(std::lround(q_seconds * n)), n, number(q_seconds));
  // Only what changed: a finished report read back writes nothing (a read-only disk too).
  write_file_if_changed((out_ / "fidelity.json").string(), report.dump(2) + "\n");
  write_file_if_changed((out_ / "timing.json").string(), timing.dump(2) + "\n");
  write_file_if_changed((out_ / "fidelity.md").string(), md);
  FidelityResult result;
  result.report = report;
  result.markdown = md;
  result.report_path = (out_ / "fidelity.md").string();
  return result;
}

// The transfer agreement: each pair's gain in both fidelities (transfer_gain), their rank
// correlation and how often the two fidelities agree that the source helps.
void FidelityReport::add_transfer(const FidelityRun& lf_target, const FidelityRun& hf_target,
                                  const std::vector<FidelityRun>& lf_transfer,
                                  const std::vector<FidelityRun>& hf_transfer, Json& report,
                                  std::string& md, Json& timing) const {
  const Measured lf_scratch = steps_of(lf_target), hf_scratch = steps_of(hf_target);
  Json pairs = Json::array();
  Json timing_pairs = Json::array();
  auto side = [](const FidelityRun& r, const TransferGain& g) {
    return Json{
        {"source_steps", r.metrics.offset},
        {"target_budget", r.budget},
        {"target_steps_to_threshold", r.metrics.time_to_threshold},
        {"censored", r.metrics.censored},
        {"trainer_steps_to_threshold",
         r.trainer_steps_to_threshold ? Json(*r.trainer_steps_to_threshold) : Json(nullptr)},
        {"steps_to_threshold_with_source", measured_json(g.cost)},
        {"gain_steps", measured_json(g.gain_steps)},
        {"ratio_to_scratch", measured_json(g.ratio)},
        {"helps", g.helps},
        {"target_final_success", g.target_success}};
  };
  std::vector<TransferGain> lf_gains, hf_gains;
  for (int i = 0; i < pairs_; ++i) {
    lf_gains.push_back(
        transfer_gain(lf_transfer[i].metrics, lf_scratch, lf_transfer[i].final_success));
    hf_gains.push_back(
        transfer_gain(hf_transfer[i].metrics, hf_scratch, hf_transfer[i].final_success));
    pairs.push_back(Json{{"source", source_task(i)},
                         {"goal", lf_tasks_[source_task(i)].goal()},
                         {"lf", side(lf_transfer[i], lf_gains.back())},
                         {"hf", side(hf_transfer[i], hf_gains.back())}});
    timing_pairs.push_back(Json{{"source", source_task(i)},
                                {"lf_seconds", lf_transfer[i].wall_seconds},
                                {"hf_seconds", hf_transfer[i].wall_seconds}});
  }
  const TransferAgreement a = transfer_agreement(lf_gains, hf_gains, cfg_.seed);
  const std::vector<Measured> lf_rank = search_ranks(lf_gains);
  for (int i = 0; i < pairs_; ++i) pairs[i]["lf"]["search_rank"] = *lf_rank[i];
  auto target_json = [](const FidelityRun& r) {
    return Json{
        {"budget", r.budget},
        {"steps_to_threshold", r.metrics.time_to_threshold},
        {"censored", r.metrics.censored},
        {"trainer_steps_to_threshold",
         r.trainer_steps_to_threshold ? Json(*r.trainer_steps_to_threshold) : Json(nullptr)}};
  };
  report["transfer_agreement"] =
      Json{{"scratch", Json{{"lf", target_json(lf_target)}, {"hf", target_json(hf_target)}}},
           {"source_budgets", Json{{"lf", lf_source_steps_}, {"hf", hf_source_steps_}}},
           {"pairs", pairs},
           {"spearman", number_or_null(a.rho.rho)},
           {"ci95", Json::array({number_or_null(a.rho.ci_low), number_or_null(a.rho.ci_high)})},
           {"n", a.rho.n},
           {"helps", Json{{"lf", a.lf_helps}, {"hf", a.hf_helps}, {"agree", a.agree}}},
           {"censored_ranked_last", true}};
  timing["transfer"] = Json{{"scratch", Json{{"lf_seconds", lf_target.wall_seconds},
                                             {"hf_seconds", hf_target.wall_seconds}}},
                            {"pairs", timing_pairs}};

  auto scratch_cell = [](const FidelityRun& r) {
    return r.metrics.censored ? fmt::format("> {} (censored)", r.budget)
                              : std::to_string(r.metrics.time_to_threshold);
  };
  md += fmt::format(
      "\n## Transfer agreement\n\n{} of the tasks (spread over the draw) each as a source task, "
      "then the target "
      "(source budget {} LF, {} HF steps; the target's as above), against the target from "
      "scratch: {} LF steps, {} HF steps. A pair's cost is its steps to the target's threshold "
      "counting the source's steps (the curriculum search's score in LF, the experiment's "
      "time-to-threshold with offset in HF); its gain is scratch's steps less the cost, its "
      "ratio the cost over scratch's (the experiment's ratio to scratch).\n\n",
      pairs_, lf_source_steps_, hf_source_steps_, scratch_cell(lf_target), scratch_cell(hf_target));
  md +=
      "| source | goal | LF cost | LF target success | LF search rank | HF cost | HF ratio | "
      "helps (LF, HF) |\n";
  md += "|---:|---|---:|---:|---:|---:|---:|:---:|\n";
  auto cost_cell = [](const FidelityRun& r, const TransferGain& g) {
    return g.cost ? fmt::format("{:.0f}", *g.cost)
                  : fmt::format("> {} (censored)", r.metrics.offset + r.budget);
  };
  auto ratio_cell = [](const TransferGain& g) {
    return g.ratio ? fmt::format("{:.2f}", *g.ratio) : std::string("—");
  };
  for (int i = 0; i < pairs_; ++i) {
    md += fmt::format("| {} | {} | {} | {:.2f} | {:g} | {} | {} | {}, {} |\n", source_task(i),
                      lf_tasks_[source_task(i)].goal(), cost_cell(lf_transfer[i], lf_gains[i]),
                      lf_gains[i].target_success, *lf_rank[i],
                      cost_cell(hf_transfer[i], hf_gains[i]), ratio_cell(hf_gains[i]),
                      lf_gains[i].helps ? "yes" : "no", hf_gains[i].helps ? "yes" : "no");
  }
  md += fmt::format(
      "\nTransfer agreement: Spearman's rho between the LF and HF gains of the {} source "
      "tasks = {} (95% bootstrap interval [{}, {}]; LF gains in the curriculum search's order: "
      "pairs that reached the target by cost, then the others by the target's final success; "
      "HF pairs that never reached it ranked as the smallest gains). The source helps (costs "
      "fewer steps than scratch) in {} pairs in LF, {} in HF; "
      "the two fidelities agree on it in {} of {}.\n",
      a.rho.n, number(a.rho.rho), number(a.rho.ci_low), number(a.rho.ci_high), a.lf_helps,
      a.hf_helps, a.agree, pairs_);
}

}  // namespace lfgen::experiment
