#include "experiment/metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/random.h"
#include "rl/criterion.h"

namespace lfgen::experiment {

namespace {

// Two-sided 95% quantiles of Student's t for 1..30 degrees of freedom.
double t95(int dof) {
  static const double table[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                                 2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
                                 2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
                                 2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return 0.0;
  if (dof <= 30) return table[dof - 1];
  return 1.96;
}

double mean_of(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

Json stat_json(const Stat& s) {
  return Json{{"mean", s.mean},
              {"std", s.stddev},
              {"ci95", Json::array({s.ci_low, s.ci_high})},
              {"n", s.n}};
}

}  // namespace

bool measures_greedy(const rl::StopCriterion& stop) {
  return stop.on_evaluation() && stop.eval_policy == rl::EvalPolicy::kGreedy;
}

RunMetrics run_metrics(const std::vector<CurvePoint>& curve, const std::vector<EvalPoint>& evals,
                       long long offset, long long budget, const MetricsConfig& cfg) {
  RunMetrics m;
  m.offset = offset;
  m.greedy = measures_greedy(cfg.stop);
  m.budget = budget;
  m.evals = evals;
  m.censored = true;
  m.time_to_threshold = budget;
  if (cfg.stop.on_evaluation()) {
    // The trainer's evaluation criterion, read off the same evaluations (rl/config.h).
    for (const auto& e : evals) {
      if (cfg.stop.holds_for_evaluation(e.success, e.greedy_success)) {
        m.time_to_threshold = e.step;
        m.censored = false;
        break;
      }
    }
  } else {
    rl::CriterionTracker tracker(cfg.stop);
    for (const auto& p : curve) {
      if (tracker.add(p.success, p.episode_return)) {
        m.time_to_threshold = p.step;
        m.censored = false;
        break;
      }
    }
  }
  if (!evals.empty()) {
    const EvalPoint& first = evals.front();
    if (first.step == 0) {
      m.jumpstart_success = first.success;
      m.jumpstart_greedy = first.greedy_success;
      m.jumpstart_return = first.episode_return;
    }
    const std::size_t k = std::min<std::size_t>(std::max(cfg.edge_evals, 1), evals.size());
    for (std::size_t i = evals.size() - k; i < evals.size(); ++i) {
      m.asymptote_success += evals[i].success / static_cast<double>(k);
      m.asymptote_greedy += evals[i].greedy_success / static_cast<double>(k);
    }
    m.final_success = evals.back().success;
    m.final_greedy = evals.back().greedy_success;
  }
  return m;
}

long long curve_horizon(const std::vector<std::vector<RunMetrics>>& runs) {
  long long horizon = 1;
  for (const auto& rs : runs) {
    for (const auto& r : rs) {
      horizon = std::max(horizon, r.offset + (r.evals.empty() ? r.budget : r.evals.back().step));
    }
  }
  return horizon;
}

double eval_curve_at(const RunMetrics& run, long long x, bool greedy) {
  auto value = [greedy](const EvalPoint& p) { return p.success_of(greedy); };
  const auto& e = run.evals;
  if (e.empty() || x < run.offset + e.front().step) return 0.0;
  for (std::size_t i = 0; i + 1 < e.size(); ++i) {
    const long long x0 = run.offset + e[i].step, x1 = run.offset + e[i + 1].step;
    if (x <= x1) {
      const double t = x1 > x0 ? static_cast<double>(x - x0) / static_cast<double>(x1 - x0) : 1.0;
      return value(e[i]) + t * (value(e[i + 1]) - value(e[i]));
    }
  }
  return value(e.back());
}

double success_area(const RunMetrics& run, long long horizon) {
  // Piecewise linear between evaluations: exact trapezoids, clipped to [0, horizon].
  const auto& e = run.evals;
  if (e.empty() || horizon <= 0) return 0.0;
  auto y = [&run](const EvalPoint& p) { return p.success_of(run.greedy); };
  const double h = static_cast<double>(horizon);
  double area = 0.0;
  for (std::size_t i = 0; i + 1 < e.size(); ++i) {
    const double x0 = static_cast<double>(run.offset + e[i].step);
    const double x1 = static_cast<double>(run.offset + e[i + 1].step);
    if (x0 >= h) break;
    const double b = std::min(x1, h);
    if (b <= x0) continue;
    const double yb = y(e[i]) + (y(e[i + 1]) - y(e[i])) * (b - x0) / (x1 - x0);
    area += 0.5 * (y(e[i]) + yb) * (b - x0);
  }
  const double last = static_cast<double>(run.offset + e.back().step);
  if (last < h) area += y(e.back()) * (h - last);
  return area / h;
}

Stat describe(const std::vector<double>& v) {
  Stat s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  s.mean = mean_of(v);
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.stddev = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  const double half = t95(s.n - 1) * s.stddev / std::sqrt(static_cast<double>(s.n));
  s.ci_low = s.mean - half;
  s.ci_high = s.mean + half;
  return s;
}

Ratio mean_ratio(const std::vector<double>& num, const std::vector<double>& den, std::uint64_t seed,
                 int resamples) {
  Ratio r;
  const double d = mean_of(den);
  r.value = d != 0.0 ? mean_of(num) / d : std::nan("");
  if (num.empty() || den.empty()) return r;
  Rng rng(seed);
  std::vector<double> samples;
  samples.reserve(resamples);
  for (int b = 0; b < resamples; ++b) {
    double sn = 0, sd = 0;
    for (std::size_t i = 0; i < num.size(); ++i) sn += num[rng.below(num.size())];
    for (std::size_t i = 0; i < den.size(); ++i) sd += den[rng.below(den.size())];
    if (sd != 0.0) samples.push_back((sn / num.size()) / (sd / den.size()));
  }
  if (static_cast<double>(resamples - static_cast<int>(samples.size())) > 0.025 * resamples) {
    r.ci_low = r.ci_high = std::nan("");
    return r;
  }
  std::sort(samples.begin(), samples.end());
  r.ci_low = samples[static_cast<std::size_t>(0.025 * (samples.size() - 1))];
  r.ci_high = samples[static_cast<std::size_t>(0.975 * (samples.size() - 1))];
  return r;
}

std::vector<ConditionSummary> summarize(const std::vector<std::string>& names,
                                        std::vector<std::vector<RunMetrics>>& runs,
                                        const std::string& scratch) {
  const long long horizon = curve_horizon(runs);
  for (auto& rs : runs) {
    for (auto& r : rs) r.area = success_area(r, horizon);
  }
  auto column = [](const std::vector<RunMetrics>& rs, auto f) {
    std::vector<double> v;
    v.reserve(rs.size());
    for (const auto& r : rs) v.push_back(static_cast<double>(f(r)));
    return v;
  };
  const auto scratch_it = std::find(names.begin(), names.end(), scratch);
  const std::vector<RunMetrics>* base =
      scratch_it == names.end() ? nullptr : &runs[scratch_it - names.begin()];

  std::vector<ConditionSummary> out;
  for (std::size_t c = 0; c < names.size(); ++c) {
    const auto& rs = runs[c];
    ConditionSummary s;
    s.name = names[c];
    s.runs = static_cast<int>(rs.size());
    for (const auto& r : rs) s.censored += r.censored ? 1 : 0;
    s.time_to_threshold =
        describe(column(rs, [](const RunMetrics& r) { return r.time_to_threshold; }));
    const auto ttt_off =
        column(rs, [](const RunMetrics& r) { return r.time_to_threshold_with_offset(); });
    s.time_to_threshold_with_offset = describe(ttt_off);
    s.ttt_with_offset = ttt_off;
    s.offset = describe(column(rs, [](const RunMetrics& r) { return r.offset; }));
    s.jumpstart_success =
        describe(column(rs, [](const RunMetrics& r) { return r.jumpstart_success; }));
    s.jumpstart_greedy =
        describe(column(rs, [](const RunMetrics& r) { return r.jumpstart_greedy; }));
    s.jumpstart_return =
        describe(column(rs, [](const RunMetrics& r) { return r.jumpstart_return; }));
    s.asymptote_success =
        describe(column(rs, [](const RunMetrics& r) { return r.asymptote_success; }));
    s.asymptote_greedy =
        describe(column(rs, [](const RunMetrics& r) { return r.asymptote_greedy; }));
    s.final_success = describe(column(rs, [](const RunMetrics& r) { return r.final_success; }));
    s.final_greedy = describe(column(rs, [](const RunMetrics& r) { return r.final_greedy; }));
    const auto areas = column(rs, [](const RunMetrics& r) { return r.area; });
    s.area = describe(areas);
    if (base != nullptr && names[c] != scratch && !base->empty() && !rs.empty()) {
      const auto base_ttt =
          column(*base, [](const RunMetrics& r) { return r.time_to_threshold_with_offset(); });
      s.ttt_ratio = mean_ratio(ttt_off, base_ttt);
      s.area_ratio = mean_ratio(areas, column(*base, [](const RunMetrics& r) { return r.area; }));
      auto jumpstart = [](const RunMetrics& r) { return r.measured_jumpstart(); };
      s.jumpstart_gain =
          describe(column(rs, jumpstart)).mean - describe(column(*base, jumpstart)).mean;
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<Claim> claims(const std::vector<ConditionSummary>& summaries) {
  static constexpr std::array<std::array<const char*, 3>, 14> kClaims = {{
      {"searched_vs_scratch", "lf_curriculum", "scratch"},
      {"noisy_vs_scratch", "lf_curriculum_noisy", "scratch"},
      {"searched_vs_random", "lf_curriculum", "random"},
      {"priced_vs_scratch", "lf_priced", "scratch"},
      {"priced_vs_random", "lf_priced", "random"},
      {"priced_vs_searched", "lf_priced", "lf_curriculum"},
      {"raced_vs_scratch", "lf_raced", "scratch"},
      {"raced_vs_random", "lf_raced", "random"},
      {"raced_vs_searched", "lf_raced", "lf_curriculum"},
      {"teacher_vs_scratch", "teacher_lf", "scratch"},
      {"teacher_vs_random", "teacher_lf", "random"},
      {"teacher_vs_searched", "teacher_lf", "lf_curriculum"},
      // Whether LF's ranking adds to the teacher, and the teacher of LF's tasks without it.
      {"teacher_vs_uniform", "teacher_lf", "teacher_uniform"},
      {"uniform_vs_scratch", "teacher_uniform", "scratch"},
  }};
  auto find = [&](const std::string& name) -> const ConditionSummary* {
    for (const auto& s : summaries) {
      if (s.name == name) return &s;
    }
    return nullptr;
  };
  std::vector<Claim> out;
  for (const auto& [name, num, den] : kClaims) {
    const ConditionSummary* n = find(num);
    const ConditionSummary* d = find(den);
    if (n == nullptr || d == nullptr || n->ttt_with_offset.empty() || d->ttt_with_offset.empty()) {
      continue;
    }
    Claim c{name,
            num,
            den,
            mean_ratio(n->ttt_with_offset, d->ttt_with_offset),
            permutation_test(n->ttt_with_offset, d->ttt_with_offset),
            n->runs,
            d->runs,
            ""};
    const bool significant = c.permutation.p < kClaimAlpha;
    if (std::isnan(c.ratio.ci_low) || std::isnan(c.ratio.ci_high)) {
      c.verdict = "undefined";
    } else if (c.ratio.ci_high < 1.0 && significant) {
      c.verdict = "supported";
    } else if (c.ratio.ci_low > 1.0 && significant) {
      c.verdict = "contradicted";
    } else {
      c.verdict = "not resolved";
    }
    out.push_back(std::move(c));
  }
  return out;
}

namespace {

Json ratio_json(const Ratio& r) {
  return Json{{"value", r.value}, {"ci95", Json::array({r.ci_low, r.ci_high})}};
}

std::string ratio_text(const std::optional<Ratio>& r) {
  if (!r) return "—";
  const std::string value = std::isnan(r->value) ? "undefined" : fmt::format("{:.2f}", r->value);
  if (std::isnan(r->ci_low)) return value + " [undefined]";
  return fmt::format("{} [{:.2f}, {:.2f}]", value, r->ci_low, r->ci_high);
}

std::string p_text(const PermutationTest& t) {
  if (std::isnan(t.p)) return "undefined";
  return fmt::format("{:.2g}{}", t.p, t.exact ? "" : " (sampled)");
}

}  // namespace

Json summary_json(const std::vector<ConditionSummary>& summaries, const MetricsConfig& cfg) {
  Json j = Json::object();
  j["stop_criterion"] = cfg.stop;
  j["asymptote_evaluations"] = cfg.edge_evals;
  j["conditions"] = Json::object();
  for (const auto& s : summaries) {
    Json c = Json::object();
    c["runs"] = s.runs;
    c["censored"] = s.censored;
    c["time_to_threshold"] = stat_json(s.time_to_threshold);
    c["time_to_threshold_with_offset"] = stat_json(s.time_to_threshold_with_offset);
    c["source_steps"] = stat_json(s.offset);
    c["jumpstart_success"] = stat_json(s.jumpstart_success);
    c["jumpstart_greedy"] = stat_json(s.jumpstart_greedy);
    c["jumpstart_return"] = stat_json(s.jumpstart_return);
    c["asymptote_success"] = stat_json(s.asymptote_success);
    c["asymptote_greedy"] = stat_json(s.asymptote_greedy);
    c["final_success"] = stat_json(s.final_success);
    c["final_greedy"] = stat_json(s.final_greedy);
    c["area"] = stat_json(s.area);
    auto ratio = [](const std::optional<Ratio>& r) { return r ? ratio_json(*r) : Json(nullptr); };
    c["ttt_ratio_to_scratch"] = ratio(s.ttt_ratio);
    c["area_ratio_to_scratch"] = ratio(s.area_ratio);
    c["jumpstart_gain"] = s.ttt_ratio ? Json(s.jumpstart_gain) : Json(nullptr);
    j["conditions"][s.name] = c;
  }
  j["claims"] = Json::array();
  for (const Claim& c : claims(summaries)) {
    j["claims"].push_back(Json{{"claim", c.name},
                               {"ratio_of", Json::array({c.numerator, c.denominator})},
                               {"ttt_ratio", ratio_json(c.ratio)},
                               {"permutation_p", c.permutation.p},
                               {"smallest_p", c.permutation.min_p},
                               {"p_exact", c.permutation.exact},
                               {"verdict", c.verdict}});
  }
  return j;
}

std::string summary_markdown(const std::vector<ConditionSummary>& summaries,
                             const MetricsConfig& cfg) {
  std::string windows;
  for (int w : cfg.stop.windows) windows += (windows.empty() ? "" : " and ") + std::to_string(w);
  const std::string criterion =
      cfg.stop.on_evaluation()
          ? fmt::format(
                "the first evaluation, every {} steps on {} episodes, whose {} success "
                "rate is above {:.2f}: the cadence is the measure's resolution",
                cfg.stop.eval_every, cfg.stop.eval_episodes, name_of(cfg.stop.eval_policy),
                cfg.stop.threshold)
          : fmt::format(
                "success rate above {:.2f} over the last {} episodes, at least {} "
                "episodes, episodes in start order",
                cfg.stop.threshold, windows, cfg.stop.min_episodes);
  const bool greedy = measures_greedy(cfg.stop);
  std::string md = fmt::format(
      "Time-to-threshold: HF target steps until the training's stop criterion held ({}), HF "
      "source-task steps included; mean over runs with its 95% confidence interval (Student's "
      "t), and the ratio of means to scratch with a 95% bootstrap interval. Runs that never "
      "reached the threshold count at their budget (censored). Jumpstart, final success and area "
      "come from evaluations of the policy on fixed seeds ({}): jumpstart at the target's first "
      "step, final at its last, area = mean evaluated success over the common horizon, source "
      "steps included at success 0.\n\n",
      criterion,
      greedy ? "jumpstart and area of the greedy policy, the one the stop criterion judges; final "
               "success of the stochastic policy, then the greedy one's"
             : "stochastic policy; greedy in summary.json");
  md +=
      "| condition | runs | time-to-threshold (steps, 95% CI) | ratio to scratch (95% CI) | source "
      "steps | jumpstart success | final success (greedy) | area ratio (95% CI) | censored |\n";
  md += "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : summaries) {
    const auto& t = s.time_to_threshold_with_offset;
    md += fmt::format(
        "| {} | {} | {:.0f} [{:.0f}, {:.0f}] | {} | {:.0f} | {:.2f} | {:.2f} ({:.2f}) | {} | {}/{} "
        "|\n",
        s.name, s.runs, t.mean, t.ci_low, t.ci_high, ratio_text(s.ttt_ratio), s.offset.mean,
        greedy ? s.jumpstart_greedy.mean : s.jumpstart_success.mean, s.final_success.mean,
        s.final_greedy.mean, ratio_text(s.area_ratio), s.censored, s.runs);
  }
  const auto cs = claims(summaries);
  if (!cs.empty()) {
    md +=
        "\nClaims (ratio of mean time-to-threshold, source steps included, with its 95% "
        "bootstrap interval, and the two-sided permutation p of the difference in mean, exact "
        "or from 10^6 random splits, with the smallest p the run counts allow): supported when "
        "the interval lies below 1 and p < 0.05, contradicted when it lies above 1 and p < "
        "0.05, not resolved otherwise. Where the smallest p is 0.05 or more, no verdict is "
        "possible at these run counts.\n";
    for (const Claim& c : cs) {
      md += fmt::format(
          "- {}: {} / {} = {}, p = {} (smallest possible {:.2g}, {} vs {} runs): {}\n", c.name,
          c.numerator, c.denominator, ratio_text(c.ratio), p_text(c.permutation),
          c.permutation.min_p, c.runs_numerator, c.runs_denominator, c.verdict);
    }
  }
  return md;
}

}  // namespace lfgen::experiment
