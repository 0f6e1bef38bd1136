// Random-policy steps per second of the crafter envs on their target tasks (DOMAINS.md: LF
// 12 x 12 cells, HF 3 x 3 m; craft; 4 trees, 2 rocks, 1 table), one env and a VecEnv of 64, on
// one core. Resets are included (a VecEnv auto-resets; the single env resets when done).
#include <benchmark/benchmark.h>

#include "base/random.h"
#include "env/registry.h"
#include "env/vec_env.h"
#include "oomdp/task.h"

namespace {

using lfgen::Rng;
using namespace lfgen::env;

lfgen::oomdp::Task target(double size) {
  return lfgen::oomdp::Task("craft", {{"arena", "wall", {{"width", size}, {"height", size}}},
                                      {"trees", "tree", {{"count", 4.0}}},
                                      {"rocks", "rock", {{"count", 2.0}}},
                                      {"table", "crafting_table", {{"count", 1.0}}},
                                      {"robot", "agent", {{"wood", 0.0}, {"stone", 0.0}}}});
}

void single(benchmark::State& state, const char* name, double size) {
  auto env = make_env(name, target(size));
  std::vector<float> obs(env->observation_space().flat_size());
  Rng rng(1);
  std::uint64_t episode = 0;
  env->reset(episode, obs);
  float action[1];
  for (auto _ : state) {
    action[0] = static_cast<float>(rng.below(5));
    if (env->step(action, obs).done()) env->reset(++episode, obs);
    benchmark::DoNotOptimize(obs.data());
  }
  state.counters["steps_per_second"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

void batch(benchmark::State& state, const char* name, double size) {
  std::vector<std::unique_ptr<Env>> envs;
  for (int i = 0; i < 64; ++i) envs.push_back(make_env(name, target(size)));
  VecEnv vec(std::move(envs), 1);
  std::vector<float> actions(64);
  Rng rng(2);
  for (auto _ : state) {
    for (auto& a : actions) a = static_cast<float>(rng.below(5));
    vec.step(actions);
    benchmark::DoNotOptimize(vec.observations().data());
  }
  state.counters["steps_per_second"] =
      benchmark::Counter(64.0 * double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_GridSingle(benchmark::State& s) {
  single(s, "crafter_grid", 12);
}
void BM_GridVec64(benchmark::State& s) {
  batch(s, "crafter_grid", 12);
}
void BM_TurtlebotSingle(benchmark::State& s) {
  single(s, "crafter_turtlebot", 3.0);
}
void BM_TurtlebotVec64(benchmark::State& s) {
  batch(s, "crafter_turtlebot", 3.0);
}

BENCHMARK(BM_GridSingle);
BENCHMARK(BM_GridVec64);
BENCHMARK(BM_TurtlebotSingle);
BENCHMARK(BM_TurtlebotVec64);

}  // namespace

BENCHMARK_MAIN();
