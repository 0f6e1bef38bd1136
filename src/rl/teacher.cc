// The HF teacher's learning-progress sampler (see teacher.h).
#include "rl/teacher.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/random.h"

namespace lfgen::rl {

Json TeacherConfig::to_json() const {
  return Json{{"window", window}, {"epsilon", epsilon}, {"cap", cap}, {"prior", prior}};
}

TaskTeacher::TaskTeacher(TeacherConfig config, std::vector<int> max_episode_steps)
    : c_(std::move(config)), max_steps_(std::move(max_episode_steps)) {
  const int n = num_tasks();
  if (n < 1) throw Error("teacher: no tasks to draw from");
  if (c_.window < 2) throw Error(fmt::format("teacher.window {}: use at least 2", c_.window));
  if (!(c_.epsilon >= 0.0 && c_.epsilon <= 1.0)) {
    throw Error(fmt::format("teacher.epsilon {}: use a share in [0, 1]", c_.epsilon));
  }
  if (c_.cap < 0) throw Error(fmt::format("teacher.cap {}: use 0 (none) or a step count", c_.cap));
  if (c_.prior.empty()) c_.prior.assign(static_cast<std::size_t>(n), 1.0);
  if (static_cast<int>(c_.prior.size()) != n) {
    throw Error(fmt::format("teacher: {} prior weights for {} tasks", c_.prior.size(), n));
  }
  for (double w : c_.prior) {
    if (!(w > 0.0) || !std::isfinite(w)) throw Error("teacher: prior weights must be > 0");
  }
  for (int t = 0; t + 1 < n; ++t) {
    if (c_.cap > 0 && c_.cap < max_steps_[t]) {
      throw Error(fmt::format(
          "teacher.cap {} is below source task {}'s episode limit ({} steps): that task could "
          "never be drawn; raise teacher.cap or set it to 0 (no cap)",
          c_.cap, t + 1, max_steps_[t]));
    }
  }
  stats_.assign(static_cast<std::size_t>(n), {});
  booked_.assign(static_cast<std::size_t>(n), 0);
  window_.assign(static_cast<std::size_t>(n) * c_.window, 0);
  progress_.assign(static_cast<std::size_t>(n), 0.0);
  probs_.assign(static_cast<std::size_t>(n), 0.0);
}

bool TaskTeacher::drawable(int task) const {
  return task == target() || c_.cap == 0 || booked_[task] + max_steps_[task] <= c_.cap;
}

void TaskTeacher::compute_probabilities() {
  const int n = num_tasks();
  int active = 0;
  double best = 0.0;
  bool measured = false;
  for (int t = 0; t < n; ++t) {
    if (!drawable(t)) continue;
    ++active;
    if (stats_[t].episodes >= c_.window) {
      best = std::max(best, progress_[t]);
      measured = true;
    }
  }
  const bool by_progress = measured && best > 0.0;
  double total = 0.0;
  for (int t = 0; t < n; ++t) {
    double s = 0.0;
    if (drawable(t)) {
      if (!by_progress) {
        s = c_.prior[t];
      } else {
        s = stats_[t].episodes >= c_.window ? progress_[t] : best;
      }
    }
    probs_[t] = s;
    total += s;
  }
  for (int t = 0; t < n; ++t) {
    const double floor = drawable(t) ? c_.epsilon / active : 0.0;
    // total > 0: the target is always drawable and its prior > 0 or some progress > 0.
    probs_[t] = floor + (1.0 - c_.epsilon) * (total > 0.0 ? probs_[t] / total : 0.0);
  }
}

int TaskTeacher::draw() {
  compute_probabilities();
  Rng rng(derive_seed(c_.seed, static_cast<std::uint64_t>(draws_)));
  const double u = rng.uniform();
  ++draws_;
  double acc = 0.0;
  int pick = target();
  for (int t = 0; t < num_tasks(); ++t) {
    if (probs_[t] <= 0.0) continue;
    acc += probs_[t];
    if (u < acc) {
      pick = t;
      break;
    }
  }
  ++stats_[pick].draws;
  booked_[pick] += max_steps_[pick];
  return pick;
}

void TaskTeacher::end_episode(int task, bool success, int length) {
  TeacherTaskStats& s = stats_[task];
  window_[static_cast<std::size_t>(task) * c_.window + s.episodes % c_.window] = success ? 1 : 0;
  ++s.episodes;
  s.successes += success ? 1 : 0;
  booked_[task] -= max_steps_[task] - length;
  update_progress(task);
}

void TaskTeacher::drop_episode(int task, int length) {
  booked_[task] -= max_steps_[task] - length;
}

void TaskTeacher::update_progress(int task) {
  const long long e = stats_[task].episodes;
  const int w = c_.window;
  if (e < w) return;
  // The window's episodes oldest first: x = 0 .. w-1; the ring's oldest sits at e % w.
  const unsigned char* ring = window_.data() + static_cast<std::size_t>(task) * w;
  const double mean_x = (w - 1) / 2.0;
  double mean_y = 0.0;
  for (int i = 0; i < w; ++i) mean_y += ring[i];
  mean_y /= w;
  double sxy = 0.0, sxx = 0.0;
  for (int x = 0; x < w; ++x) {
    const double y = ring[(e + x) % w];
    sxy += (x - mean_x) * (y - mean_y);
    sxx += (x - mean_x) * (x - mean_x);
  }
  progress_[task] = std::abs(sxy / sxx);
}

Json TaskTeacher::to_json() const {
  Json tasks = Json::array();
  for (int t = 0; t < num_tasks(); ++t) {
    const auto from = window_.begin() + static_cast<std::ptrdiff_t>(t) * c_.window;
    tasks.push_back(Json{{"draws", stats_[t].draws},
                         {"episodes", stats_[t].episodes},
                         {"successes", stats_[t].successes},
                         {"steps", stats_[t].steps},
                         {"booked", booked_[t]},
                         {"window", std::vector<int>(from, from + c_.window)}});
  }
  return Json{{"draws", draws_}, {"tasks", tasks}};
}

void TaskTeacher::load_json(const Json& j) {
  const Json& tasks = j.at("tasks");
  if (!tasks.is_array() || static_cast<int>(tasks.size()) != num_tasks()) {
    throw Error("teacher state: another number of tasks");
  }
  draws_ = j.at("draws").get<long long>();
  for (int t = 0; t < num_tasks(); ++t) {
    const Json& e = tasks[static_cast<std::size_t>(t)];
    stats_[t] = {e.at("draws").get<long long>(), e.at("episodes").get<long long>(),
                 e.at("successes").get<long long>(), e.at("steps").get<long long>()};
    booked_[t] = e.at("booked").get<long long>();
    const auto w = e.at("window").get<std::vector<int>>();
    if (static_cast<int>(w.size()) != c_.window) throw Error("teacher state: another window");
    for (int i = 0; i < c_.window; ++i) {
      window_[static_cast<std::size_t>(t) * c_.window + i] = w[i] != 0 ? 1 : 0;
    }
    progress_[t] = 0.0;
    update_progress(t);
  }
}

Json TaskTeacher::report(const std::vector<std::string>& names) const {
  Json tasks = Json::array();
  for (int t = 0; t < num_tasks(); ++t) {
    const TeacherTaskStats& s = stats_[t];
    tasks.push_back(Json{{"task", t < static_cast<int>(names.size()) ? names[t] : ""},
                         {"target", t == target()},
                         {"prior", c_.prior[t]},
                         {"draws", s.draws},
                         {"episodes", s.episodes},
                         {"successes", s.successes},
                         {"steps", s.steps},
                         {"learning_progress", progress_[t]},
                         {"capped", !drawable(t)}});
  }
  return Json{{"config", c_.to_json()}, {"draws", draws_}, {"tasks", tasks}};
}

}  // namespace lfgen::rl
