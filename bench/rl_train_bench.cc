// Training throughput (env steps per second, learning included) of the agents with their
// default configs on the crafter target tasks (DOMAINS.md: craft, 4 trees, 2 rocks, 1 table;
// LF 12 x 12 cells, HF 3 x 3 m), one thread. One iteration = one PPO update (rollout of
// num_envs x rollout_steps steps, then the epochs of minibatch updates), or for REINFORCE
// 8192 batch steps with the updates they trigger. BM_PpoAct* time acting alone.
#include <benchmark/benchmark.h>

#include "env/registry.h"
#include "env/vec_env.h"
#include "oomdp/task.h"
#include "rl/agent.h"
#include "rl/ppo_config.h"
#include "rl/reinforce_config.h"

namespace {

using namespace lfgen;

oomdp::Task target(double size) {
  return oomdp::Task("craft", {{"arena", "wall", {{"width", size}, {"height", size}}},
                               {"trees", "tree", {{"count", 4.0}}},
                               {"rocks", "rock", {{"count", 2.0}}},
                               {"table", "crafting_table", {{"count", 1.0}}},
                               {"robot", "agent", {{"wood", 0.0}, {"stone", 0.0}}}});
}

void train_throughput(benchmark::State& state, const std::string& algo, oomdp::Fidelity fidelity) {
  const bool lf = fidelity == oomdp::Fidelity::kLow;
  const char* name = lf ? "crafter_grid" : "crafter_turtlebot";
  const oomdp::Task task = target(lf ? 12.0 : 3.0);
  const auto config = rl::AgentConfig::defaults(algo, fidelity);
  auto probe = env::make_env(name, task);
  auto agent = rl::make_agent(config, probe->observation_space(), probe->action_space(), 1);
  std::vector<std::unique_ptr<env::Env>> envs;
  for (int i = 0; i < agent->num_envs(); ++i) envs.push_back(env::make_env(name, task));
  env::VecEnv vec(std::move(envs), 1);
  agent->begin_task(1'000'000'000);
  long long steps = 0;
  const int batch_steps = algo == "ppo" ? config.section<rl::PpoConfig>().rollout_steps
                                        : 8192 / config.section<rl::ReinforceConfig>().num_envs;
  for (auto _ : state) {
    for (int t = 0; t < batch_steps; ++t) agent->step(vec);
    steps += static_cast<long long>(batch_steps) * agent->num_envs();
  }
  state.counters["steps_per_second"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["updates"] = static_cast<double>(agent->updates());
}

void BM_PpoTrainLF(benchmark::State& s) {
  train_throughput(s, "ppo", oomdp::Fidelity::kLow);
}
void BM_PpoTrainHF(benchmark::State& s) {
  train_throughput(s, "ppo", oomdp::Fidelity::kHigh);
}
void BM_ReinforceTrainLF(benchmark::State& s) {
  train_throughput(s, "reinforce", oomdp::Fidelity::kLow);
}
void BM_ReinforceTrainHF(benchmark::State& s) {
  train_throughput(s, "reinforce", oomdp::Fidelity::kHigh);
}

// Acting alone (the policy's forward pass and sampling for a batch of num_envs observations, as
// training does every batch step), to split training's time into env steps, acting and updates.
void act_throughput(benchmark::State& state, oomdp::Fidelity fidelity) {
  const bool lf = fidelity == oomdp::Fidelity::kLow;
  const char* name = lf ? "crafter_grid" : "crafter_turtlebot";
  const auto config = rl::AgentConfig::defaults("ppo", fidelity);
  std::vector<std::unique_ptr<env::Env>> envs;
  for (int i = 0; i < config.section<rl::PpoConfig>().num_envs; ++i)
    envs.push_back(env::make_env(name, target(lf ? 12.0 : 3.0)));
  env::VecEnv vec(std::move(envs), 1);
  auto agent = rl::make_agent(config, vec.observation_space(), vec.action_space(), 1);
  std::vector<float> actions(static_cast<std::size_t>(vec.num_envs()) * vec.action_dim());
  long long steps = 0;
  for (auto _ : state) {
    for (int t = 0; t < 128; ++t) agent->act(vec.observations(), actions, false);
    steps += 128LL * vec.num_envs();
  }
  state.counters["steps_per_second"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}

void BM_PpoActLF(benchmark::State& s) {
  act_throughput(s, oomdp::Fidelity::kLow);
}
void BM_PpoActHF(benchmark::State& s) {
  act_throughput(s, oomdp::Fidelity::kHigh);
}

}  // namespace

BENCHMARK(BM_PpoActLF)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_PpoActHF)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_PpoTrainLF)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_PpoTrainHF)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_ReinforceTrainLF)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_ReinforceTrainHF)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK_MAIN();
