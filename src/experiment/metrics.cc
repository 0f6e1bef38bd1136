#include "experiment/metrics.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/random.h"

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

// Rolling success rate after each episode (over the last `window` episodes, or fewer early on).
std::vector<double> rolling_success(const std::vector<CurvePoint>& curve, int window) {
  std::vector<double> out(curve.size());
  int in_window = 0;
  for (std::size_t i = 0; i < curve.size(); ++i) {
    in_window += curve[i].success ? 1 : 0;
    if (i >= static_cast<std::size_t>(window)) in_window -= curve[i - window].success ? 1 : 0;
    out[i] =
        static_cast<double>(in_window) / static_cast<double>(std::min<std::size_t>(i + 1, window));
  }
  return out;
}

Json stat_json(const Stat& s) {
  return Json{{"mean", s.mean},
              {"std", s.stddev},
              {"ci95", Json::array({s.ci_low, s.ci_high})},
              {"n", s.n}};
}

}  // namespace

RunMetrics run_metrics(const std::vector<CurvePoint>& curve, long long offset, long long budget,
                       const MetricsConfig& cfg) {
  RunMetrics m;
  m.offset = offset;
  m.budget = budget;
  m.curve = curve;
  const auto rate = rolling_success(curve, cfg.window);
  m.censored = true;
  m.time_to_threshold = budget;
  // Episodes in start order (stable: ties keep their end order).
  std::vector<std::size_t> order(curve.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  if (cfg.num_envs > 0) {
    auto start = [&](std::size_t i) {
      return curve[i].step - static_cast<long long>(curve[i].length) * cfg.num_envs;
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return start(a) < start(b); });
  }
  std::vector<int> successes;  // prefix sums in start order
  successes.push_back(0);
  long long released_at = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    released_at = std::max(released_at, curve[order[k]].step);
    successes.push_back(successes.back() + (curve[order[k]].success ? 1 : 0));
    const int n = static_cast<int>(k) + 1;
    if (n < cfg.min_episodes) continue;
    bool holds = !cfg.windows.empty();
    for (int w : cfg.windows) {
      const int len = std::min(w, n);
      const double r = static_cast<double>(successes[n] - successes[n - len]) / len;
      if (!(r > cfg.threshold)) holds = false;
    }
    if (holds) {
      m.time_to_threshold = released_at;
      m.censored = false;
      break;
    }
  }
  const std::size_t k = std::min<std::size_t>(cfg.edge_episodes, curve.size());
  double js = 0, jr = 0, as = 0, ar = 0;
  int first = 0;
  for (std::size_t i = 0; i < curve.size(); ++i) {
    // An env's first episode started with the task: it ended after `length` batch steps.
    const bool first_wave =
        cfg.num_envs > 0
            ? curve[i].step <= static_cast<long long>(curve[i].length + 1) * cfg.num_envs
            : i < k;
    if (first_wave) js += curve[i].success, jr += curve[i].episode_return, ++first;
  }
  for (std::size_t i = 0; i < k; ++i) {
    as += curve[curve.size() - 1 - i].success, ar += curve[curve.size() - 1 - i].episode_return;
  }
  if (first > 0) m.jumpstart_success = js / first, m.jumpstart_return = jr / first;
  if (k > 0) {
    m.asymptote_success = as / k, m.asymptote_return = ar / k;
    m.final_success_rate = rate.back();
  }
  return m;
}

long long curve_horizon(const std::vector<std::vector<RunMetrics>>& runs) {
  long long horizon = 1;
  for (const auto& rs : runs) {
    for (const auto& r : rs) {
      horizon = std::max(horizon, r.offset + (r.curve.empty() ? r.budget : r.curve.back().step));
    }
  }
  return horizon;
}

double success_area(const RunMetrics& run, long long horizon, const MetricsConfig& cfg) {
  // The rolling success rate is a step function of steps: constant between episode ends. After
  // the last episode it holds its last value up to the horizon (the run stopped learning).
  const auto rate = rolling_success(run.curve, cfg.window);
  double area = 0.0;
  for (std::size_t i = 0; i < run.curve.size(); ++i) {
    const double x0 = static_cast<double>(run.offset + run.curve[i].step);
    const double x1 = i + 1 < run.curve.size()
                          ? static_cast<double>(run.offset + run.curve[i + 1].step)
                          : static_cast<double>(horizon);
    const double a = std::min(x0, static_cast<double>(horizon));
    const double b = std::min(x1, static_cast<double>(horizon));
    if (b > a) area += rate[i] * (b - a);
  }
  return area / static_cast<double>(std::max<long long>(1, horizon));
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
  if (samples.empty()) return r;
  std::sort(samples.begin(), samples.end());
  r.ci_low = samples[static_cast<std::size_t>(0.025 * (samples.size() - 1))];
  r.ci_high = samples[static_cast<std::size_t>(0.975 * (samples.size() - 1))];
  return r;
}

std::vector<ConditionSummary> summarize(const std::vector<std::string>& names,
                                        std::vector<std::vector<RunMetrics>>& runs,
                                        const std::string& scratch, const MetricsConfig& cfg) {
  const long long horizon = curve_horizon(runs);
  for (auto& rs : runs) {
    for (auto& r : rs) r.area = success_area(r, horizon, cfg);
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
    s.offset = describe(column(rs, [](const RunMetrics& r) { return r.offset; }));
    s.jumpstart_success =
        describe(column(rs, [](const RunMetrics& r) { return r.jumpstart_success; }));
    s.jumpstart_return =
        describe(column(rs, [](const RunMetrics& r) { return r.jumpstart_return; }));
    s.asymptote_success =
        describe(column(rs, [](const RunMetrics& r) { return r.asymptote_success; }));
    s.final_success_rate =
        describe(column(rs, [](const RunMetrics& r) { return r.final_success_rate; }));
    const auto areas = column(rs, [](const RunMetrics& r) { return r.area; });
    s.area = describe(areas);
    if (base != nullptr && names[c] != scratch && !base->empty() && !rs.empty()) {
      const auto base_ttt =
          column(*base, [](const RunMetrics& r) { return r.time_to_threshold_with_offset(); });
      s.ttt_ratio = mean_ratio(ttt_off, base_ttt);
      s.area_ratio = mean_ratio(areas, column(*base, [](const RunMetrics& r) { return r.area; }));
      s.jumpstart_gain =
          s.jumpstart_success.mean -
          describe(column(*base, [](const RunMetrics& r) { return r.jumpstart_success; })).mean;
    }
    out.push_back(std::move(s));
  }
  return out;
}

Json summary_json(const std::vector<ConditionSummary>& summaries, const MetricsConfig& cfg) {
  Json j = Json::object();
  j["threshold"] = cfg.threshold;
  j["window"] = cfg.window;
  j["criterion_windows"] = cfg.windows;
  j["min_episodes"] = cfg.min_episodes;
  j["conditions"] = Json::object();
  for (const auto& s : summaries) {
    Json c = Json::object();
    c["runs"] = s.runs;
    c["censored"] = s.censored;
    c["time_to_threshold"] = stat_json(s.time_to_threshold);
    c["time_to_threshold_with_offset"] = stat_json(s.time_to_threshold_with_offset);
    c["source_steps"] = stat_json(s.offset);
    c["jumpstart_success"] = stat_json(s.jumpstart_success);
    c["jumpstart_return"] = stat_json(s.jumpstart_return);
    c["asymptote_success"] = stat_json(s.asymptote_success);
    c["final_success_rate"] = stat_json(s.final_success_rate);
    c["area"] = stat_json(s.area);
    auto ratio = [](const std::optional<Ratio>& r) {
      return r ? Json{{"value", r->value}, {"ci95", Json::array({r->ci_low, r->ci_high})}}
               : Json(nullptr);
    };
    c["ttt_ratio_to_scratch"] = ratio(s.ttt_ratio);
    c["area_ratio_to_scratch"] = ratio(s.area_ratio);
    c["jumpstart_gain"] = s.ttt_ratio ? Json(s.jumpstart_gain) : Json(nullptr);
    j["conditions"][s.name] = c;
  }
  return j;
}

std::string summary_markdown(const std::vector<ConditionSummary>& summaries,
                             const MetricsConfig& cfg) {
  std::string windows;
  for (int w : cfg.windows) windows += (windows.empty() ? "" : " and ") + std::to_string(w);
  std::string md = fmt::format(
      "HF target task: steps until the stop criterion held (success rate above {:.2f} over the "
      "last {} episodes, at least {} episodes, episodes in start order), HF source-task steps "
      "included; mean over runs with its 95% confidence interval (Student's t), and the ratio of "
      "means to scratch with a 95% bootstrap interval. Runs that never reached the threshold "
      "count at their budget (censored).\n\n",
      cfg.threshold, windows, cfg.min_episodes);
  md +=
      "| condition | runs | time-to-threshold (steps, 95% CI) | ratio to scratch (95% CI) | source "
      "steps | jumpstart success | final success | censored |\n";
  md += "|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : summaries) {
    const auto& t = s.time_to_threshold_with_offset;
    const std::string ratio = s.ttt_ratio
                                  ? fmt::format("{:.2f} [{:.2f}, {:.2f}]", s.ttt_ratio->value,
                                                s.ttt_ratio->ci_low, s.ttt_ratio->ci_high)
                                  : "—";
    md += fmt::format(
        "| {} | {} | {:.0f} [{:.0f}, {:.0f}] | {} | {:.0f} | {:.2f} | {:.2f} | {}/{} |\n", s.name,
        s.runs, t.mean, t.ci_low, t.ci_high, ratio, s.offset.mean, s.jumpstart_success.mean,
        s.final_success_rate.mean, s.censored, s.runs);
  }
  return md;
}

}  // namespace lfgen::experiment
