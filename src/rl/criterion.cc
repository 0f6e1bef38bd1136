#include "rl/criterion.h"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "base/error.h"

namespace lfgen::rl {

namespace {

// std::push_heap builds a max-heap: "later" ranks lower, so the top is the earliest episode.
bool later(const FinishedEpisode& a, const FinishedEpisode& b) {
  if (a.start_step != b.start_step) return a.start_step > b.start_step;
  return a.env > b.env;
}

}  // namespace

void EpisodeOrder::begin_batch(int num_envs, long long step) {
  LFGEN_CHECK(num_envs > 0 && pending_.empty());
  running_start_.assign(static_cast<std::size_t>(num_envs), step);
  pending_.reserve(static_cast<std::size_t>(num_envs) * 2);
}

void EpisodeOrder::finish(int env, long long end_step, bool success, double episode_return,
                          int length, int task) {
  LFGEN_CHECK(env >= 0 && env < static_cast<int>(running_start_.size()));
  pending_.push_back({running_start_[env], end_step, env, success, episode_return, length, task});
  running_start_[env] = end_step;
  std::push_heap(pending_.begin(), pending_.end(), later);
}

bool EpisodeOrder::pop_any(FinishedEpisode* out) {
  if (pending_.empty()) return false;
  std::pop_heap(pending_.begin(), pending_.end(), later);
  *out = pending_.back();
  pending_.pop_back();
  return true;
}

bool EpisodeOrder::pop_released(FinishedEpisode* out) {
  if (pending_.empty()) return false;
  const long long oldest = *std::min_element(running_start_.begin(), running_start_.end());
  if (pending_.front().start_step >= oldest) return false;
  return pop_any(out);
}

CriterionTracker::CriterionTracker(StopCriterion criterion)
    : criterion_(std::move(criterion)), history_(std::max(criterion_.history(), 1)) {
  successes_.reserve(static_cast<std::size_t>(4 * history_));
  returns_.reserve(static_cast<std::size_t>(4 * history_));
}

bool CriterionTracker::add(bool success, double episode_return) {
  ++episodes_;
  // Keep between history and 4 x history episodes: trimming in blocks keeps add() O(1) amortised.
  if (static_cast<int>(successes_.size()) >= 4 * history_) {
    successes_.erase(successes_.begin(), successes_.end() - (history_ - 1));
    returns_.erase(returns_.begin(), returns_.end() - (history_ - 1));
  }
  successes_.push_back(success ? 1 : 0);
  returns_.push_back(episode_return);
  return criterion_.holds(episodes_, successes_, returns_);
}

double CriterionTracker::success_rate(int window) const {
  const auto n = static_cast<long long>(successes_.size());
  const long long m = std::min<long long>(window, n);
  if (m <= 0) return 0.0;
  long long wins = 0;
  for (long long i = n - m; i < n; ++i) wins += successes_[i];
  return static_cast<double>(wins) / static_cast<double>(m);
}

Json CriterionTracker::to_json() const {
  const auto n = static_cast<long long>(successes_.size());
  const long long from = std::max<long long>(0, n - history_);
  Json j = Json::object();
  j["episodes"] = episodes_;
  j["successes"] = std::vector<int>(successes_.begin() + from, successes_.end());
  j["returns"] = std::vector<double>(returns_.begin() + from, returns_.end());
  return j;
}

void CriterionTracker::load_json(const Json& j) {
  episodes_ = j.at("episodes").get<long long>();
  successes_.clear();
  for (int v : j.at("successes")) successes_.push_back(static_cast<unsigned char>(v != 0));
  returns_ = j.at("returns").get<std::vector<double>>();
  if (returns_.size() != successes_.size()) throw Error("criterion state: lengths differ");
}

}  // namespace lfgen::rl
