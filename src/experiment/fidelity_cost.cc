// The fidelity report's HF cost model (fidelity.h, cost_model_report): the model fitted on the
// report's runs, its leave-one-task-out accuracy, and cost_model.json.
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "experiment/agreement.h"
#include "experiment/fidelity_report.h"

namespace lfgen::experiment {

namespace {

Json finite_or_null(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

std::string shown(double v, const char* format) {
  return std::isfinite(v) ? fmt::format(fmt::runtime(format), v) : std::string("undefined");
}

}  // namespace

CostModelReport cost_model_report(const std::vector<curriculum::CostEvidence>& evidence,
                                  const oomdp::Domain& lf_domain, std::uint64_t seed) {
  CostModelReport r;
  r.json = Json::object();
  r.markdown = "\n## HF cost model\n\n";
  try {
    r.model = curriculum::fit_cost_model(evidence, lf_domain);
  } catch (const Error& e) {
    r.json["fitted"] = false;
    r.json["refused"] = e.what();
    r.markdown += fmt::format("Not fitted (no cost_model.json): {}\n", e.what());
    return r;
  }
  const curriculum::CostModel& m = *r.model;
  const curriculum::LotoAccuracy acc = curriculum::loto_accuracy(evidence, lf_domain);
  std::vector<Measured> predicted, actual;
  Json rows = Json::array();
  for (std::size_t i = 0; i < evidence.size(); ++i) {
    const auto& e = evidence[i];
    rows.push_back(Json{{"label", e.label},
                        {"predicted", acc.predicted[i] ? Json(*acc.predicted[i]) : Json(nullptr)},
                        {"hf_steps", e.hf_steps},
                        {"censored", e.hf_censored}});
    if (!acc.predicted[i]) continue;
    predicted.push_back(*acc.predicted[i]);
    actual.push_back(e.hf_censored ? Measured() : Measured(static_cast<double>(e.hf_steps)));
  }
  const Correlation rho = spearman_with_interval(predicted, actual, seed);
  r.json["fitted"] = true;
  r.json["model"] = curriculum::cost_model_json(m);
  r.json["loto"] =
      Json{{"spearman", finite_or_null(rho.rho)},
           {"ci95", Json::array({finite_or_null(rho.ci_low), finite_or_null(rho.ci_high)})},
           {"n", rho.n},
           {"median_abs_log_error", finite_or_null(acc.median_abs_log_error)},
           {"refused_folds", acc.refused_folds},
           {"censored_ranked_last", true},
           {"rows", rows}};
  std::string terms;
  for (std::size_t g = 0; g < m.goals.size(); ++g) {
    terms += fmt::format("{}{}: {:.3f}", terms.empty() ? "" : ", ", m.goals[g], m.intercepts[g]);
  }
  for (std::size_t k = 0; k < m.features.size(); ++k) {
    terms += fmt::format(", {}: {:.3f}", m.features[k], m.slopes[k]);
  }
  r.markdown += fmt::format(
      "A log-linear model of HF steps to threshold (cost_model.json; curriculum/cost_model.h), "
      "fitted on {} rows ({} reached the HF threshold; censored runs as lower bounds) of {} "
      "tasks. Coefficients (log steps): {}. RMS log error on its own evidence {:.3f}.\n\n"
      "Leave-one-task-out: Spearman's rho between the held-out predictions and the HF steps = "
      "{} (95% bootstrap interval [{}, {}], {} rows; censored runs ranked last); median absolute "
      "log error {} (a factor of {}); {} of {} folds refused (too little evidence without "
      "them).\n",
      m.rows, m.reached, m.tasks, terms, m.rms_log_error, shown(rho.rho, "{:.3f}"),
      shown(rho.ci_low, "{:.3f}"), shown(rho.ci_high, "{:.3f}"), rho.n,
      shown(acc.median_abs_log_error, "{:.3f}"), shown(std::exp(acc.median_abs_log_error), "{:.2f}"),
      acc.refused_folds, m.tasks);
  return r;
}

void FidelityReport::add_cost_model(const std::vector<FidelityRun>& lf_runs,
                                    const std::vector<FidelityRun>& hf_runs,
                                    const FidelityRun& lf_target, const FidelityRun& hf_target,
                                    const std::vector<FidelityRun>& lf_transfer,
                                    const std::vector<FidelityRun>& hf_transfer, Json& report,
                                    std::string& md) const {
  auto steps = [](const FidelityRun& r) {
    return r.metrics.censored ? r.budget : r.metrics.time_to_threshold;
  };
  std::vector<curriculum::CostEvidence> ev;
  auto add = [&](const oomdp::Task& task, const FidelityRun& lf, const FidelityRun& hf,
                 bool after, int fold, std::string label) {
    curriculum::CostEvidence e;
    e.lf_task = task;
    e.lf = {steps(lf), lf.metrics.censored, after};
    e.hf_steps = steps(hf);
    e.hf_censored = hf.metrics.censored;
    e.fold = fold;
    e.label = std::move(label);
    ev.push_back(std::move(e));
  };
  for (int i = 0; i < cfg_.tasks; ++i) {
    add(lf_tasks_[i], lf_runs[i], hf_runs[i], false, i, fmt::format("task {}", i));
  }
  if (pairs_ > 0) {
    add(lf_.lf_target, lf_target, hf_target, false, cfg_.tasks, "target");
    for (int j = 0; j < pairs_; ++j) {
      add(lf_.lf_target, lf_transfer[j], hf_transfer[j], true, source_task(j),
          fmt::format("target after task {}", source_task(j)));
    }
  }
  const CostModelReport r = cost_model_report(ev, lf_.lf_domain, cfg_.seed);
  if (r.model) {
    write_file_atomic((out_ / "cost_model.json").string(),
                      curriculum::cost_model_json(*r.model).dump(2) + "\n");
    report["cost_model"] = r.json;
    report["cost_model"]["file"] = "cost_model.json";
  } else {
    report["cost_model"] = r.json;
  }
  md += r.markdown;
}

}  // namespace lfgen::experiment
