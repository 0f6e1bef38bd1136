#include "curriculum/cost_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/json_parse.h"
#include "base/quote.h"

namespace lfgen::curriculum {

namespace {

double log_steps(long long steps) {
  return std::log(static_cast<double>(std::max(1LL, steps)));
}

// The position of `v` within `r`, in [0, 1]; nullopt when the range has a single value.
std::optional<double> position(const oomdp::Range& r, double v) {
  if (r.kind() == oomdp::Range::Kind::kDiscrete) {
    const auto& vals = r.values();
    if (vals.size() < 2) return std::nullopt;
    const auto it = std::lower_bound(vals.begin(), vals.end(), v);
    std::size_t i = static_cast<std::size_t>(it - vals.begin());
    if (i == vals.size() || (i > 0 && v - vals[i - 1] < *it - v)) --i;  // the nearest value
    return static_cast<double>(i) / static_cast<double>(vals.size() - 1);
  }
  if (!(r.hi() > r.lo())) return std::nullopt;
  return (v - r.lo()) / (r.hi() - r.lo());
}

// Solves A x = b for a symmetric positive definite A (Cholesky), in place of b.
std::vector<double> solve_spd(std::vector<std::vector<double>> a, std::vector<double> b) {
  const std::size_t n = b.size();
  for (std::size_t j = 0; j < n; ++j) {
    double d = a[j][j];
    for (std::size_t k = 0; k < j; ++k) d -= a[j][k] * a[j][k];
    if (!(d > 1e-300)) {
      throw Error(
          "cost model: the evidence does not determine the coefficients (its features "
          "are collinear): add tasks that differ in them");
    }
    a[j][j] = std::sqrt(d);
    for (std::size_t i = j + 1; i < n; ++i) {
      double s = a[i][j];
      for (std::size_t k = 0; k < j; ++k) s -= a[i][k] * a[j][k];
      a[i][j] = s / a[j][j];
    }
  }
  for (std::size_t i = 0; i < n; ++i) {  // L y = b
    for (std::size_t k = 0; k < i; ++k) b[i] -= a[i][k] * b[k];
    b[i] /= a[i][i];
  }
  for (std::size_t i = n; i-- > 0;) {  // L^T x = y
    for (std::size_t k = i + 1; k < n; ++k) b[i] -= a[k][i] * b[k];
    b[i] /= a[i][i];
  }
  return b;
}

double linear(const CostModel& m, std::size_t goal, const std::map<std::string, double>& x) {
  double v = m.intercepts[goal];
  for (std::size_t k = 0; k < m.features.size(); ++k) {
    const auto it = x.find(m.features[k]);
    if (it != x.end()) v += m.slopes[k] * it->second;
  }
  return v;
}

std::size_t goal_index(const CostModel& m, const std::string& goal) {
  return static_cast<std::size_t>(std::find(m.goals.begin(), m.goals.end(), goal) -
                                  m.goals.begin());
}

}  // namespace

std::map<std::string, double> cost_features(const oomdp::Task& lf_task,
                                            const oomdp::Domain& lf_domain, const CostInput& in) {
  std::map<std::string, double> f;
  f["log_lf_steps"] = log_steps(in.lf_steps);
  f["lf_censored"] = in.lf_censored ? 1.0 : 0.0;
  f["after_curriculum"] = in.after ? 1.0 : 0.0;
  std::map<std::string, std::pair<double, int>> positions;  // sum, count
  for (const auto& o : lf_task.objects()) {
    f["objects." + o.cls] += 1.0;
    for (const auto& [param, v] : o.values) {
      const auto p = position(lf_domain.get_parameter(o.cls, param).range, v);
      if (!p) continue;
      auto& [sum, n] = positions["position." + o.cls + "." + param];
      sum += *p;
      ++n;
    }
  }
  for (const auto& [name, sn] : positions) f[name] = sn.first / sn.second;
  return f;
}

bool CostModel::has_goal(const std::string& goal) const {
  return goal_index(*this, goal) < goals.size();
}

double CostModel::predict(const oomdp::Task& lf_task, const oomdp::Domain& lf_domain,
                          const CostInput& in) const {
  const std::size_t g = goal_index(*this, lf_task.goal());
  if (g == goals.size()) {
    throw Error(fmt::format(
        "the cost model has no term for goal {} (its evidence covers {}): fit it on evidence "
        "with tasks of that goal (the fidelity config's goals)",
        quote(lf_task.goal()), fmt::join(goals, ", ")));
  }
  // Clamped to [1, 1e15] steps: an extrapolation far outside the evidence stays a number.
  return std::exp(std::clamp(linear(*this, g, cost_features(lf_task, lf_domain, in)), 0.0, 34.5));
}

CostModel fit_cost_model(const std::vector<CostEvidence>& evidence,
                         const oomdp::Domain& lf_domain) {
  CostModel m;
  std::vector<std::map<std::string, double>> x;
  std::map<std::string, std::pair<double, double>> span;  // min, max of each feature
  std::set<int> folds;
  for (const auto& e : evidence) {
    if (!m.has_goal(e.lf_task.goal())) m.goals.push_back(e.lf_task.goal());
    x.push_back(cost_features(e.lf_task, lf_domain, e.lf));
    folds.insert(e.fold);
  }
  // A feature missing from a row is 0 there (e.g. no object of that class).
  std::set<std::string> names;
  for (const auto& row : x) {
    for (const auto& [k, v] : row) names.insert(k);
  }
  for (const auto& k : names) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& row : x) {
      const auto it = row.find(k);
      const double v = it == row.end() ? 0.0 : it->second;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (hi - lo > 1e-12) m.features.push_back(k);
  }
  const std::size_t g = m.goals.size(), p = g + m.features.size();
  std::map<std::string, int> reached_per_goal;
  for (const auto& goal : m.goals) reached_per_goal[goal] = 0;
  for (const auto& e : evidence) {
    if (!e.hf_censored) {
      ++reached_per_goal[e.lf_task.goal()];
      ++m.reached;
    }
  }
  std::vector<std::string> short_goals;
  for (const auto& goal : m.goals) {
    if (reached_per_goal[goal] < kMinReachedPerGoal) {
      short_goals.push_back(fmt::format("{} has {}", goal, reached_per_goal[goal]));
    }
  }
  const int needed = static_cast<int>(p) + kMinResidualRows;
  if (m.reached < needed || !short_goals.empty() || evidence.empty()) {
    throw Error(fmt::format(
        "cost model: too little HF evidence: {} of {} rows reached the HF threshold ({} "
        "censored), over {} goal(s) and {} varying feature(s) ({}): the fit needs at least {} "
        "rows that reached it and {} per goal{}; add tasks (the fidelity config's tasks and "
        "transfer) or raise the HF budget (hf.steps) so fewer runs are censored",
        m.reached, evidence.size(), evidence.size() - m.reached, g, m.features.size(),
        m.features.empty() ? std::string("none") : fmt::format("{}", fmt::join(m.features, ", ")),
        needed, kMinReachedPerGoal,
        short_goals.empty() ? std::string()
                            : fmt::format(" (too few: {})", fmt::join(short_goals, "; "))));
  }
  // The design matrix: goal indicators, then the features.
  const std::size_t n = evidence.size();
  std::vector<std::vector<double>> design(n, std::vector<double>(p, 0.0));
  for (std::size_t i = 0; i < n; ++i) {
    design[i][goal_index(m, evidence[i].lf_task.goal())] = 1.0;
    for (std::size_t k = 0; k < m.features.size(); ++k) {
      const auto it = x[i].find(m.features[k]);
      design[i][g + k] = it == x[i].end() ? 0.0 : it->second;
    }
  }
  std::vector<std::vector<double>> normal(p, std::vector<double>(p, 0.0));
  for (const auto& row : design) {
    for (std::size_t a = 0; a < p; ++a) {
      for (std::size_t b = 0; b < p; ++b) normal[a][b] += row[a] * row[b];
    }
  }
  for (std::size_t k = g; k < p; ++k) normal[k][k] += 1e-6;
  std::vector<double> y(n);
  for (std::size_t i = 0; i < n; ++i) y[i] = log_steps(evidence[i].hf_steps);
  std::vector<double> beta(p, 0.0);
  for (int iter = 0; iter < 10000; ++iter) {
    std::vector<double> rhs(p, 0.0);
    std::vector<double> target = y;
    for (std::size_t i = 0; i < n; ++i) {
      if (!evidence[i].hf_censored || iter == 0) continue;
      double fit = 0.0;
      for (std::size_t a = 0; a < p; ++a) fit += design[i][a] * beta[a];
      target[i] = std::max(y[i], fit);  // a lower bound: above it costs nothing
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t a = 0; a < p; ++a) rhs[a] += design[i][a] * target[i];
    }
    const std::vector<double> next = solve_spd(normal, rhs);
    double moved = 0.0;
    for (std::size_t a = 0; a < p; ++a) moved = std::max(moved, std::abs(next[a] - beta[a]));
    beta = next;
    if (moved < 1e-12) break;
  }
  m.intercepts.assign(beta.begin(), beta.begin() + static_cast<std::ptrdiff_t>(g));
  m.slopes.assign(beta.begin() + static_cast<std::ptrdiff_t>(g), beta.end());
  m.rows = static_cast<int>(n);
  m.tasks = static_cast<int>(folds.size());
  double sq = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (evidence[i].hf_censored) continue;
    const double r = linear(m, goal_index(m, evidence[i].lf_task.goal()), x[i]) - y[i];
    sq += r * r;
  }
  m.rms_log_error = std::sqrt(sq / m.reached);
  return m;
}

LotoAccuracy loto_accuracy(const std::vector<CostEvidence>& evidence,
                           const oomdp::Domain& lf_domain) {
  LotoAccuracy acc;
  acc.predicted.assign(evidence.size(), std::nullopt);
  std::vector<int> folds;
  for (const auto& e : evidence) {
    if (std::find(folds.begin(), folds.end(), e.fold) == folds.end()) folds.push_back(e.fold);
  }
  std::vector<double> errors;
  for (int fold : folds) {
    std::vector<CostEvidence> train;
    for (const auto& e : evidence) {
      if (e.fold != fold) train.push_back(e);
    }
    std::optional<CostModel> m;
    try {
      m = fit_cost_model(train, lf_domain);
    } catch (const Error&) {
      ++acc.refused_folds;
      continue;
    }
    for (std::size_t i = 0; i < evidence.size(); ++i) {
      const CostEvidence& e = evidence[i];
      if (e.fold != fold || !m->has_goal(e.lf_task.goal())) continue;
      acc.predicted[i] = m->predict(e.lf_task, lf_domain, e.lf);
      ++acc.predicted_rows;
      if (!e.hf_censored)
        errors.push_back(std::abs(std::log(*acc.predicted[i]) - log_steps(e.hf_steps)));
    }
  }
  if (errors.empty()) {
    acc.median_abs_log_error = std::numeric_limits<double>::quiet_NaN();
  } else {
    std::sort(errors.begin(), errors.end());
    const std::size_t h = errors.size() / 2;
    acc.median_abs_log_error =
        errors.size() % 2 == 1 ? errors[h] : 0.5 * (errors[h - 1] + errors[h]);
  }
  return acc;
}

Json cost_model_json(const CostModel& m) {
  Json goals = Json::object(), slopes = Json::object();
  for (std::size_t i = 0; i < m.goals.size(); ++i) goals[m.goals[i]] = m.intercepts[i];
  for (std::size_t k = 0; k < m.features.size(); ++k) slopes[m.features[k]] = m.slopes[k];
  return Json{{"model", "log_linear"},
              {"goals", goals},
              {"slopes", slopes},
              {"evidence", Json{{"rows", m.rows},
                                {"reached", m.reached},
                                {"tasks", m.tasks},
                                {"rms_log_error", m.rms_log_error}}}};
}

CostModel cost_model_from_json(const Json& j) {
  auto number = [](const Json& v, const std::string& what) {
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      throw Error("cost model: " + what + " must be a finite number");
    }
    return v.get<double>();
  };
  if (!j.is_object() || j.value("model", "") != "log_linear") {
    throw Error(
        "cost model: not a cost model (expected {\"model\": \"log_linear\", ...}, as "
        "lfgen fidelity writes cost_model.json)");
  }
  for (const char* key : {"goals", "slopes", "evidence"}) {
    if (!j.contains(key) || !j.at(key).is_object()) {
      throw Error(fmt::format("cost model: {} must be an object", key));
    }
  }
  CostModel m;
  for (const auto& [goal, a] : j.at("goals").items()) {
    m.goals.push_back(goal);
    m.intercepts.push_back(number(a, "goals." + goal));
  }
  if (m.goals.empty()) throw Error("cost model: goals is empty; it prices no task");
  for (const auto& [name, b] : j.at("slopes").items()) {
    m.features.push_back(name);
    m.slopes.push_back(number(b, "slopes." + name));
  }
  const Json& ev = j.at("evidence");
  m.rows = static_cast<int>(number(ev.value("rows", Json(0)), "evidence.rows"));
  m.reached = static_cast<int>(number(ev.value("reached", Json(0)), "evidence.reached"));
  m.tasks = static_cast<int>(number(ev.value("tasks", Json(0)), "evidence.tasks"));
  m.rms_log_error = number(ev.value("rms_log_error", Json(0.0)), "evidence.rms_log_error");
  return m;
}

CostModel load_cost_model(const std::string& path) {
  try {
    return cost_model_from_json(parse_json(read_file(path), quote(path)));
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {} (make one with lfgen fidelity, which writes cost_model.json)",
                            quote(path), e.what()));
  }
}

}  // namespace lfgen::curriculum
