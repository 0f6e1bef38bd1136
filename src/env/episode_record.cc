#include "env/episode_record.h"

#include <string>

#include "base/error.h"

namespace lfgen::env {

EpisodeRecord::EpisodeRecord(int action_dim) : action_dim_(action_dim) {
  LFGEN_CHECK(action_dim >= 1);
}

void EpisodeRecord::start(std::uint64_t seed) {
  seed_ = seed;
  actions_.clear();
}

void EpisodeRecord::record(std::span<const float> action) {
  if (action.size() != std::size_t(action_dim_)) {
    throw Error("EpisodeRecord::record: " + std::to_string(action.size()) + " action floats, " +
                std::to_string(action_dim_) + " expected");
  }
  actions_.insert(actions_.end(), action.begin(), action.end());
}

void EpisodeRecord::assign(std::uint64_t seed, std::span<const float> actions) {
  if (actions.size() % std::size_t(action_dim_) != 0) {
    throw Error("EpisodeRecord::assign: " + std::to_string(actions.size()) +
                " action floats, a multiple of " + std::to_string(action_dim_) + " expected");
  }
  seed_ = seed;
  actions_.assign(actions.begin(), actions.end());
}

void EpisodeRecord::reserve(int steps) {
  actions_.reserve(std::size_t(steps) * action_dim_);
}

Replayed replay_episode(Env& env, std::uint64_t seed, std::span<const float> actions,
                        std::span<float> obs) {
  const auto dim = static_cast<std::size_t>(env.action_space().flat_size());
  LFGEN_CHECK(actions.size() % dim == 0);
  env.reset(seed, obs);
  Replayed out;
  for (std::size_t t = 0; t < actions.size() && !out.last.done(); t += dim) {
    out.last = env.step(actions.subspan(t, dim), obs);
    out.episode_return += out.last.reward;
    ++out.steps;
  }
  return out;
}

}  // namespace lfgen::env
