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
  std::vector<Measured> predicted, actual, predicted_after, actual_after;
  Json rows = Json::array();
  for (std::size_t i = 0; i < evidence.size(); ++i) {
    const auto& e = evidence[i];
    rows.push_back(Json{{"label", e.label},
                        {"predicted", acc.predicted[i] ? Json(*acc.predicted[i]) : Json(nullptr)},
                        {"hf_steps", e.hf_steps},
                        {"censored", e.hf_censored}});
    if (!acc.predicted[i]) continue;
    predicted.emplace_back(*acc.predicted[i]);
    actual.push_back(e.hf_censored ? Measured() : Measured(static_cast<double>(e.hf_steps)));
    if (e.lf.after) {
      predicted_after.push_back(predicted.back());
      actual_after.push_back(actual.back());
    }
  }
  const Correlation rho = spearman_with_interval(predicted, actual, seed);
  // The rows a priced search decides by: the target after each source, against each other.
  const Correlation after = spearman_with_interval(predicted_after, actual_after, seed);
  r.json["fitted"] = true;
  r.json["model"] = curriculum::cost_model_json(m);
  r.json["loto"] = Json{
      {"spearman", finite_or_null(rho.rho)},
      {"ci95", Json::array({finite_or_null(rho.ci_low), finite_or_null(rho.ci_high)})},
      {"n", rho.n},
      {"median_abs_log_error", finite_or_null(acc.median_abs_log_error)},
      {"refused_folds", acc.refused_folds},
      {"after_curriculum",
       Json{{"spearman", finite_or_null(after.rho)},
            {"ci95", Json::array({finite_or_null(after.ci_low), finite_or_null(after.ci_high)})},
            {"n", after.n}}},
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
      "them). Among the rows of the target after a source (what a priced search ranks "
      "curricula by): rho = {} ([{}, {}], {} rows).\n",
      m.rows, m.reached, m.tasks, terms, m.rms_log_error, shown(rho.rho, "{:.3f}"),
      shown(rho.ci_low, "{:.3f}"), shown(rho.ci_high, "{:.3f}"), rho.n,
      shown(acc.median_abs_log_error, "{:.3f}"),
      shown(std::exp(acc.median_abs_log_error), "{:.2f}"), acc.refused_folds, m.tasks,
      shown(after.rho, "{:.3f}"), shown(after.ci_low, "{:.3f}"), shown(after.ci_high, "{:.3f}"),
      after.n);
  return r;
}

std::vector<curriculum::CostEvidence> cost_evidence(const Json& report,
                                                    const oomdp::Task& lf_target) {
  std::vector<curriculum::CostEvidence> ev;
  auto add = [&](const oomdp::Task& task, const Json& lf, const Json& hf, const char* steps,
                 const char* budget, bool after, int fold, std::string label) {
    // A censored run's steps to threshold is its budget (RunMetrics): read it as the bound.
    auto measured = [&](const Json& side) {
      return side.at("censored").get<bool>() ? side.at(budget).get<long long>()
                                             : side.at(steps).get<long long>();
    };
    curriculum::CostEvidence e;
    e.lf_task = task;
    e.lf = {measured(lf), lf.at("censored").get<bool>(), after};
    e.hf_steps = measured(hf);
    e.hf_censored = hf.at("censored").get<bool>();
    e.fold = fold;
    e.label = std::move(label);
    ev.push_back(std::move(e));
  };
  try {
    const Json& tasks = report.at("tasks");
    const int n = static_cast<int>(tasks.size());
    for (int i = 0; i < n; ++i) {
      const Json& t = tasks.at(i);
      add(oomdp::task_from_json(t.at("lf_task")), t.at("lf"), t.at("hf"), "steps_to_threshold",
          "budget", false, i, fmt::format("task {}", i));
    }
    if (report.contains("transfer_agreement")) {
      const Json& ta = report.at("transfer_agreement");
      add(lf_target, ta.at("scratch").at("lf"), ta.at("scratch").at("hf"), "steps_to_threshold",
          "budget", false, n, "target");
      for (const Json& p : ta.at("pairs")) {
        const int k = p.at("source").get<int>();
        add(lf_target, p.at("lf"), p.at("hf"), "target_steps_to_threshold", "target_budget", true,
            k, fmt::format("target after task {}", k));
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("not a fidelity report as lfgen fidelity writes it ({})", e.what()));
  }
  return ev;
}

void FidelityReport::add_cost_model(Json& report, std::string& md) const {
  const CostModelReport r =
      cost_model_report(cost_evidence(report, lf_.lf_target), lf_.lf_domain, cfg_.seed);
  Json part = r.json;
  if (r.model) {
    write_file_atomic((out_ / "cost_model.json").string(),
                      curriculum::cost_model_json(*r.model).dump(2) + "\n");
    part["file"] = "cost_model.json";
  }
  report["cost_model"] = part;
  md += r.markdown;
}

}  // namespace lfgen::experiment
