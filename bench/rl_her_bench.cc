// HER training throughput in HF: panda_pick_place on the target task (pick_and_place, workspace
// 0.3 x 0.3 x 0.2 m, one cube), the agent's default config (DDPG, 2 envs, an update round of 40
// gradient steps on batches of 256 every 50 batch steps: 0.4 gradient steps per env step), one
// thread. One iteration = 50 batch steps (100 env steps) and what they trigger.
//   BM_HerTrainHF    env steps per second, updates included (the real training rate)
//   BM_HerCollectHF  the same without updates (acting, stepping, storing, normalising)
//   BM_PandaBatchHF  the two envs stepped with random actions alone (simulation)
//   BM_HerTrainHFSmall  BM_HerTrainHF with 3 x 64 hidden units (configs/pick_place_hf_agent.yaml)
// Shares of training time: simulation = rate(Train) / rate(Panda), updates = 1 - rate(Train) /
// rate(Collect), the rest acting and the replay.
#include <benchmark/benchmark.h>

#include "base/random.h"
#include "env/registry.h"
#include "env/vec_env.h"
#include "oomdp/task.h"
#include "rl/agent.h"
#include "rl/her_config.h"

namespace {

using namespace lfgen;

oomdp::Task target() {
  return oomdp::Task("pick_and_place",
                     {{"workspace", "wall", {{"length", 0.3}, {"width", 0.3}, {"height", 0.2}}},
                      {"cubes", "object", {{"count", 1.0}}}});
}

std::unique_ptr<env::VecEnv> batch(int n) {
  std::vector<std::unique_ptr<env::Env>> envs;
  for (int i = 0; i < n; ++i) envs.push_back(env::make_env("panda_pick_place", target()));
  return std::make_unique<env::VecEnv>(std::move(envs), 1);
}

void her_throughput(benchmark::State& state, bool updates, int width = 256) {
  rl::AgentConfig config;
  config.algo = "her";
  config.section<rl::HerConfig>().hidden = {width, width, width};
  if (!updates) config.section<rl::HerConfig>().update_every = 1 << 30;
  auto vec = batch(config.section<rl::HerConfig>().num_envs);
  auto agent = rl::make_agent(config, vec->observation_space(), vec->action_space(), 1);
  agent->begin_task(1'000'000'000);
  // Warm up: a replay with episodes in it, the first rounds done.
  for (int t = 0; t < 200; ++t) agent->step(*vec);
  long long steps = 0;
  for (auto _ : state) {
    for (int t = 0; t < 50; ++t) agent->step(*vec);
    steps += 50LL * agent->num_envs();
  }
  state.counters["steps_per_second"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}

void BM_HerTrainHF(benchmark::State& s) {
  her_throughput(s, true);
}
void BM_HerTrainHFSmall(benchmark::State& s) {
  her_throughput(s, true, 64);
}
void BM_HerCollectHF(benchmark::State& s) {
  her_throughput(s, false);
}

void BM_PandaBatchHF(benchmark::State& state) {
  auto vec = batch(2);
  Rng rng(1);
  std::vector<float> actions(2 * 4);
  long long steps = 0;
  for (auto _ : state) {
    for (int t = 0; t < 50; ++t) {
      for (auto& a : actions) a = static_cast<float>(rng.uniform(-1.0, 1.0));
      vec->step(actions);
    }
    steps += 100;
  }
  state.counters["steps_per_second"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_HerTrainHF)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_HerTrainHFSmall)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_HerCollectHF)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_PandaBatchHF)->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
