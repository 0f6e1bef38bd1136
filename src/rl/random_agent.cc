// The random baseline's agent: uniform actions from its own stream, no learning, no libtorch.
#include "rl/random_config.h"

#include <cmath>
#include <cstring>
#include <string>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "env/vec_env.h"
#include "rl/agent_base.h"

namespace lfgen::rl {

namespace {

class RandomAgent final : public AgentBase<RandomAgent> {
 public:
  RandomAgent(AgentConfig config, const env::Space& obs_space, const env::Space& act_space,
              std::uint64_t seed)
      : AgentBase(std::move(config), obs_space, act_space, seed),
        act_dim_(act_space.flat_size()),
        identity_(config_.algo + "\n" + Json(obs_space).dump() + "\n" + Json(act_space).dump()) {
    if (!act_space.is_discrete()) {
      for (std::size_t i = 0; i < act_space.low().size(); ++i) {
        if (!std::isfinite(act_space.low()[i]) || !std::isfinite(act_space.high()[i])) {
          throw Error("the random agent draws Box actions uniformly in their bounds, but " +
                      act_space.describe() + " has an infinite one");
        }
      }
    }
    actions_.assign(static_cast<std::size_t>(n_) * act_dim_, 0.0F);
  }

  void begin_task(long long /*budget*/) override {}
  void end_segment() override {}

  bool step(env::VecEnv& envs) override {
    LFGEN_CHECK(envs.num_envs() == n_);
    draw(actions_.data(), n_);
    envs.step(actions_);
    return false;  // never updates
  }

  void act(std::span<const float> obs, std::span<float> actions, bool /*deterministic*/) override {
    const auto rows = static_cast<int>(actions.size() / act_dim_);
    LFGEN_CHECK(obs.size() == static_cast<std::size_t>(rows) * obs_space_.flat_size());
    draw(actions.data(), rows);
  }

  // The identity (algorithm and spaces), then the random stream's bytes.
  std::string save_state() const override {
    static_assert(std::is_trivially_copyable_v<Rng>);
    std::string bytes = identity_ + '\0';
    bytes.append(reinterpret_cast<const char*>(&rng_), sizeof(Rng));
    return bytes;
  }

  void load_state(const std::string& bytes) override {
    if (bytes.size() != identity_.size() + 1 + sizeof(Rng) ||
        bytes.compare(0, identity_.size() + 1, identity_ + '\0') != 0) {
      throw Error("this state is not a random agent's for these spaces");
    }
    std::memcpy(&rng_, bytes.data() + identity_.size() + 1, sizeof(Rng));
  }

  std::vector<float> flat_parameters() const override { return {}; }

 private:
  void draw(float* out, int rows) {
    for (int r = 0; r < rows; ++r) {
      float* a = out + static_cast<std::ptrdiff_t>(r) * act_dim_;
      if (act_space_.is_discrete()) {
        a[0] = static_cast<float>(rng_.below(static_cast<std::uint64_t>(act_space_.n())));
        continue;
      }
      for (int i = 0; i < act_dim_; ++i) {
        a[i] = static_cast<float>(rng_.uniform(act_space_.low()[i], act_space_.high()[i]));
      }
    }
  }

  int act_dim_;
  std::string identity_;
  std::vector<float> actions_;  // the batch's actions, reused every step
};

}  // namespace

std::unique_ptr<Agent> make_random_agent(const AgentConfig& config,
                                         const env::Space& observation_space,
                                         const env::Space& action_space, std::uint64_t seed) {
  return std::make_unique<RandomAgent>(config, observation_space, action_space, seed);
}

}  // namespace lfgen::rl
