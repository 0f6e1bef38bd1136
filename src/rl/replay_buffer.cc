// Episode replay with 'future' relabelling (see replay_buffer.h).
#include "rl/replay_buffer.h"

#include <algorithm>
#include <cstring>

#include <fmt/format.h>

#include "base/error.h"
#include "base/memory.h"

namespace lfgen::rl {

EpisodeReplay::EpisodeReplay(int obs_dim, int act_dim, long long capacity_transitions)
    : obs_dim_(obs_dim), act_dim_(act_dim), capacity_transitions_(capacity_transitions) {
  LFGEN_CHECK(obs_dim > 0 && act_dim > 0 && capacity_transitions > 0);
}

void EpisodeReplay::set_goals(env::GoalLayout goals) {
  if (goals.size <= 0 || goals.achieved_offset < 0 || goals.desired_offset < 0 ||
      goals.achieved_offset + goals.size > obs_dim_ ||
      goals.desired_offset + goals.size > obs_dim_) {
    throw Error(
        fmt::format("goal layout (achieved at {}, desired at {}, size {}) does not fit "
                    "observations of {} floats",
                    goals.achieved_offset, goals.desired_offset, goals.size, obs_dim_));
  }
  goals_ = goals;
}

void EpisodeReplay::allocate(int max_steps) {
  LFGEN_CHECK(max_steps > 0 && obs_dim_ > 0);
  if (max_steps == max_steps_) return;
  const int capacity = static_cast<int>(std::max<long long>(1, capacity_transitions_ / max_steps));
  // Checked before any of it is allocated: the replay, and while a checkpoint is written up to
  // three copies of its bytes (to_bytes, the archive's tensor, the checkpoint's string).
  const std::uint64_t floats =
      static_cast<std::uint64_t>(capacity) * (static_cast<std::uint64_t>(max_steps + 1) * obs_dim_ +
                                              static_cast<std::uint64_t>(max_steps) * act_dim_);
  const std::uint64_t replay = floats * sizeof(float) + capacity * sizeof(int);
  require_memory(4 * replay,
                 fmt::format("her.buffer_size {} (a replay of {} episodes of {} steps, {}, and up "
                             "to three copies of it while a checkpoint is written)",
                             capacity_transitions_, capacity, max_steps,
                             human_bytes(static_cast<double>(replay))),
                 "lower her.buffer_size");
  max_steps_ = max_steps;
  capacity_ = capacity;
  obs_.assign(static_cast<std::size_t>(capacity_) * obs_stride(), 0.0F);
  actions_.assign(static_cast<std::size_t>(capacity_) * act_stride(), 0.0F);
  length_.assign(capacity_, 0);
  task_.assign(capacity_, 0);
  clear();
}

void EpisodeReplay::clear() {
  size_ = 0;
  head_ = 0;
  transitions_ = 0;
  std::fill(length_.begin(), length_.end(), 0);
  std::fill(task_.begin(), task_.end(), 0);
}

int EpisodeReplay::store(std::span<const float> obs, std::span<const float> actions, int length,
                         int task) {
  LFGEN_CHECK(allocated() && length >= 1 && length <= max_steps_ && task >= 0);
  LFGEN_CHECK(obs.size() >= static_cast<std::size_t>(length + 1) * obs_dim_ &&
              actions.size() >= static_cast<std::size_t>(length) * act_dim_);
  const int slot = head_;
  transitions_ += length - length_[slot];
  std::memcpy(obs_.data() + slot * obs_stride(), obs.data(),
              sizeof(float) * static_cast<std::size_t>(length + 1) * obs_dim_);
  std::memcpy(actions_.data() + slot * act_stride(), actions.data(),
              sizeof(float) * static_cast<std::size_t>(length) * act_dim_);
  length_[slot] = length;
  task_[slot] = task;
  head_ = (head_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
  return slot;
}

std::span<const float> EpisodeReplay::observation(int episode, int t) const {
  return {obs_.data() + episode * obs_stride() + static_cast<std::size_t>(t) * obs_dim_,
          static_cast<std::size_t>(obs_dim_)};
}

std::span<const float> EpisodeReplay::action(int episode, int t) const {
  return {actions_.data() + episode * act_stride() + static_cast<std::size_t>(t) * act_dim_,
          static_cast<std::size_t>(act_dim_)};
}

void EpisodeReplay::sample(Rng& rng, double future_p, const env::GoalEnv& rewards,
                           const TransitionBatch& out, int episode,
                           std::vector<SampleIndex>* info) const {
  LFGEN_CHECK(size_ > 0 && episode < size_ && goals_.size > 0);
  const std::size_t batch = out.rewards.size();
  LFGEN_CHECK(out.obs.size() == batch * obs_dim_ && out.next_obs.size() == batch * obs_dim_ &&
              out.actions.size() == batch * act_dim_);
  LFGEN_CHECK(out.terminals.empty() || out.terminals.size() == batch);
  const bool terminal = !out.terminals.empty() && rewards.terminates_on_success();
  if (info != nullptr) info->resize(batch);
  const auto g = static_cast<std::size_t>(goals_.size);
  for (std::size_t b = 0; b < batch; ++b) {
    const int e = episode >= 0 ? episode : static_cast<int>(rng.below(size_));
    const int len = length_[e];
    const env::GoalEnv& r = rewards.task_goal_env(task_[e]);
    const int t = static_cast<int>(rng.below(len));
    float* o = out.obs.data() + b * obs_dim_;
    float* o2 = out.next_obs.data() + b * obs_dim_;
    std::memcpy(o, observation(e, t).data(), sizeof(float) * obs_dim_);
    std::memcpy(o2, observation(e, t + 1).data(), sizeof(float) * obs_dim_);
    std::memcpy(out.actions.data() + b * act_dim_, action(e, t).data(), sizeof(float) * act_dim_);
    int future = -1;
    if (rng.uniform() < future_p) {
      future = t + 1 + static_cast<int>(rng.below(len - t));
      const float* goal = observation(e, future).data() + goals_.achieved_offset;
      std::memcpy(o + goals_.desired_offset, goal, sizeof(float) * g);
      std::memcpy(o2 + goals_.desired_offset, goal, sizeof(float) * g);
    }
    const std::span<const float> achieved(o2 + goals_.achieved_offset, g),
        desired(o2 + goals_.desired_offset, g);
    out.rewards[b] = r.compute_reward(achieved, desired);
    if (!out.terminals.empty()) {
      out.terminals[b] = terminal && r.is_success(achieved, desired) ? 1.0F : 0.0F;
    }
    if (info != nullptr) (*info)[b] = {e, t, future};
  }
}

namespace {

// Marks the optional trailer of the episodes' tasks.
constexpr std::int64_t kTaskTrailer = 0x7A5C5;

template <class T>
void put(std::string& s, const T& v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
T take(std::string_view& s) {
  if (s.size() < sizeof(T)) throw Error("replay state is truncated");
  T v;
  std::memcpy(&v, s.data(), sizeof(T));
  s.remove_prefix(sizeof(T));
  return v;
}

}  // namespace

std::string EpisodeReplay::to_bytes(bool episodes) const {
  std::string s;
  const int size = episodes ? size_ : 0;
  put(s, static_cast<std::int64_t>(obs_dim_));
  put(s, static_cast<std::int64_t>(act_dim_));
  put(s, static_cast<std::int64_t>(capacity_transitions_));
  put(s, static_cast<std::int64_t>(max_steps_));
  put(s, static_cast<std::int64_t>(size));
  put(s, static_cast<std::int64_t>(episodes ? head_ : 0));
  for (int e = 0; e < size; ++e) {
    put(s, static_cast<std::int64_t>(length_[e]));
    const auto n = static_cast<std::size_t>(length_[e]);
    s.append(reinterpret_cast<const char*>(obs_.data() + e * obs_stride()),
             sizeof(float) * (n + 1) * obs_dim_);
    s.append(reinterpret_cast<const char*>(actions_.data() + e * act_stride()),
             sizeof(float) * n * act_dim_);
  }
  if (std::any_of(task_.begin(), task_.begin() + size, [](int t) { return t != 0; })) {
    put(s, kTaskTrailer);
    for (int e = 0; e < size; ++e) put(s, static_cast<std::int64_t>(task_[e]));
  }
  return s;
}

void EpisodeReplay::from_bytes(std::string_view s) {
  const auto od = take<std::int64_t>(s), ad = take<std::int64_t>(s), cap = take<std::int64_t>(s),
             steps = take<std::int64_t>(s), size = take<std::int64_t>(s),
             head = take<std::int64_t>(s);
  if (od != obs_dim_ || ad != act_dim_ || cap != capacity_transitions_) {
    throw Error("replay state is of another replay (dims or capacity differ)");
  }
  if (steps == 0) {
    clear();
    return;
  }
  if (steps < 0 || steps > (1 << 30)) throw Error("replay state is damaged");
  allocate(static_cast<int>(steps));
  if (size < 0 || size > capacity_ || head < 0 || head >= capacity_) {
    throw Error("replay state is damaged");
  }
  clear();
  for (int e = 0; e < size; ++e) {
    const auto len = take<std::int64_t>(s);
    if (len < 1 || len > max_steps_) throw Error("replay state is damaged");
    const auto n = static_cast<std::size_t>(len);
    const std::size_t ob = sizeof(float) * (n + 1) * obs_dim_, ab = sizeof(float) * n * act_dim_;
    if (s.size() < ob + ab) throw Error("replay state is truncated");
    std::memcpy(obs_.data() + e * obs_stride(), s.data(), ob);
    std::memcpy(actions_.data() + e * act_stride(), s.data() + ob, ab);
    s.remove_prefix(ob + ab);
    length_[e] = static_cast<int>(len);
    transitions_ += len;
  }
  std::int64_t mark = 0;
  if (s.size() >= sizeof(mark)) std::memcpy(&mark, s.data(), sizeof(mark));
  if (mark == kTaskTrailer) {
    s.remove_prefix(sizeof(mark));
    for (int e = 0; e < size; ++e) {
      const auto t = take<std::int64_t>(s);
      if (t < 0 || t > (1 << 20)) throw Error("replay state is damaged");
      task_[e] = static_cast<int>(t);
    }
  }
  if (!s.empty()) throw Error("replay state has extra bytes");
  size_ = static_cast<int>(size);
  head_ = static_cast<int>(head);
}

}  // namespace lfgen::rl
