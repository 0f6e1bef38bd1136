#include "experiment/fidelity_calibration.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace lfgen::experiment {

namespace {

double rho_of(const Json& agreement) {
  const Json& v = agreement.at("spearman");
  return v.is_null() ? std::nan("") : v.get<double>();
}

std::string interval_text(const Json& a) {
  auto num = [](const Json& v) {
    return v.is_null() ? std::string("undefined") : fmt::format("{:.3f}", v.get<double>());
  };
  return fmt::format("{} [{}, {}]", num(a.at("spearman")), num(a.at("ci95")[0]),
                     num(a.at("ci95")[1]));
}

}  // namespace

std::pair<Json, std::string> calibration_report(const std::string& spec_path,
                                                const oomdp::Spec& spec,
                                                const DiscretizationOption& option,
                                                const std::vector<CandidateScore>& candidates) {
  const bool transfer = candidates.front().report.contains("transfer_agreement");
  // Transfer agreement when any candidate has one defined, else difficulty agreement.
  bool transfer_defined = false;
  for (const auto& c : candidates) {
    transfer_defined =
        transfer_defined || (transfer && !std::isnan(rho_of(c.report.at("transfer_agreement"))));
  }
  const std::string criterion = transfer_defined ? "transfer_agreement" : "difficulty_agreement";
  std::vector<std::size_t> order(candidates.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto key = [&](std::size_t i) {
    const double r = rho_of(candidates[i].report.at(criterion));
    return std::isnan(r) ? -2.0 : r;
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return key(a) > key(b); });
  const CandidateScore& best = candidates[order.front()];
  const Json& best_a = best.report.at(criterion);
  const bool chosen = !std::isnan(rho_of(best_a));
  // Clear when the best's interval lies above the runner-up's.
  bool clear = false;
  if (chosen && order.size() > 1) {
    const Json& next = candidates[order[1]].report.at(criterion);
    clear = !best_a.at("ci95")[0].is_null() && !next.at("ci95")[1].is_null() &&
            best_a.at("ci95")[0].get<double>() > next.at("ci95")[1].get<double>();
  }
  Json spec_x = Json::object();
  for (const auto& p : option.params) spec_x[p.str()] = spec.lf_gen.discretization.at(p);
  const std::string generate =
      fmt::format("lfgen generate {} --discretization {}", spec_path, option.label(order.front()));
  Json cands = Json::array();
  for (const auto& c : candidates) {
    Json j = Json{{"x", c.x},
                  {"folder", c.folder},
                  {"qualification", c.report.at("qualification")},
                  {"censored", c.report.at("censored")},
                  {"difficulty_agreement", c.report.at("difficulty_agreement")}};
    if (transfer) j["transfer_agreement"] = c.report.at("transfer_agreement");
    if (transfer) {
      for (const char* k : {"pairs", "scratch"}) j["transfer_agreement"].erase(k);
    }
    cands.push_back(j);
  }
  Json doc = Json{{"parameters", option.params_text()},
                  {"spec_x", spec_x},
                  {"criterion", criterion},
                  {"candidates", cands},
                  {"best", chosen ? Json{{"x", best.x}, {"agreement", best_a}} : Json(nullptr)},
                  {"clear", clear},
                  {"generate", chosen ? Json(generate) : Json(nullptr)}};
  std::string md = fmt::format("# lfgen fidelity --calibrate {}\n\n", option.params_text());
  md += fmt::format(
      "The same tasks in HF (trained once) against their LF twins under each candidate X (the "
      "spec has {}). Each row's LF runs are in its folder; its fidelity.md has the details.\n\n",
      spec_x.dump());
  md += "| X | qualification | difficulty agreement (rho, 95% CI) |";
  md += transfer ? " transfer agreement (rho, 95% CI) | LF censored |\n|---:|---:|---|---|---:|\n"
                 : " LF censored |\n|---:|---:|---|---:|\n";
  for (const auto& c : candidates) {
    const Json& q = c.report.at("qualification");
    md +=
        fmt::format("| {} | {} of {} | {} |", fmt::format("{}", c.x), q.at("lf_faster").get<int>(),
                    q.at("tasks").get<int>(), interval_text(c.report.at("difficulty_agreement")));
    if (transfer) md += fmt::format(" {} |", interval_text(c.report.at("transfer_agreement")));
    md += fmt::format(" {} |\n", c.report.at("censored").at("lf").get<int>());
  }
  if (!chosen) {
    md +=
        "\nNo candidate's agreement is defined (too few tasks reached their thresholds, or "
        "their ranks are all tied): no X is chosen; give more tasks or larger budgets.\n";
    return {doc, md};
  }
  md += fmt::format(
      "\nBest by {}: X = {} (rho {}). {}\n\nTo use it: `{}` (or set lf_gen.discretization in the "
      "spec).\n",
      transfer_defined ? "transfer agreement" : "difficulty agreement", best.x,
      interval_text(best_a),
      clear ? "Its 95% interval lies above the runner-up's: the evidence separates them."
            : "Its 95% interval overlaps the runner-up's: the evidence does not separate them; "
              "more tasks (tasks:, transfer:) would narrow the intervals.",
      generate);
  return {doc, md};
}

}  // namespace lfgen::experiment
