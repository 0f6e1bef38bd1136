// The CPU's floor for HER's updates: what one thread of libtorch (Debian's, on OpenBLAS) does
// per second on the products that dominate a gradient step, and what a whole gradient step of
// DDPG + HER achieves against it, at each network width.
//   BM_Sgemm/W          a (256 x W) x (W x W) float product, W = 64, 128, 256: GFLOP/s
//                       (2 * 256 * W * W flops), the peak a layer of that width can reach here
//   BM_HerGradientStep/W  DDPG + HER on panda_pick_place (the target task), 3 x W networks,
//                       batch 256: one gradient step (critic and actor) in the agent's own code
//                       path, with its GFLOP/s from the products' flop count (below)
// The flop count of one DDPG gradient step, products only (biases and ReLUs are a few
// percent): with n = batch, o = observation size (25), a = action size (4), W the width,
//   an MLP forward  F(i, k) = 2 n (i W + 2 W^2 + W k); its backward about 2 F (input and weight
//   gradients), or 1 F when only the input gradient is needed (frozen critic in the actor step)
//   critic step: target actor F(o, a) + target critic F(o + a, 1) + critic F + 2F
//   actor step:  actor F(o, a) + 2F, critic on the actor's action F(o + a, 1) + 1F (input only)
// Medians of 5 (make bench) are quoted in docs/results.md ("Performance").
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include "env/registry.h"
#include "env/vec_env.h"
#include "oomdp/task.h"
#include "rl/agent.h"
#include "rl/her_config.h"

namespace {

using namespace lfgen;

constexpr int kBatch = 256;

double mlp_flops(double in, double width, double out) {
  return 2.0 * kBatch * (in * width + 2.0 * width * width + width * out);
}

double ddpg_step_flops(int width) {
  const double o = 25, a = 4, w = width;
  const double critic = mlp_flops(o + a, w, 1), actor = mlp_flops(o, w, a);
  return (actor + critic + 3 * critic) + (3 * actor + 2 * critic);
}

void BM_Sgemm(benchmark::State& state) {
  rl::configure_runtime(1);  // one thread, libtorch's and OpenBLAS's, as the agents run
  const auto w = state.range(0);
  auto x = torch::randn({kBatch, w});
  auto m = torch::randn({w, w});
  for (auto _ : state) {
    auto y = torch::mm(x, m);
    benchmark::DoNotOptimize(y.data_ptr<float>());
  }
  state.counters["GFLOP/s"] = benchmark::Counter(
      2.0 * kBatch * static_cast<double>(w * w) * static_cast<double>(state.iterations()) / 1e9,
      benchmark::Counter::kIsRate);
}

void BM_HerGradientStep(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  rl::AgentConfig config;
  config.algo = "her";
  config.section<rl::HerConfig>().hidden = {width, width, width};
  config.section<rl::HerConfig>().update_every =
      1;  // a round at every batch step: the updates dominate
  config.section<rl::HerConfig>().gradient_steps = 20;
  const oomdp::Task task("pick_and_place",
                         {{"workspace", "wall", {{"length", 0.3}, {"width", 0.3}, {"height", 0.2}}},
                          {"cubes", "object", {{"count", 1.0}}}});
  std::vector<std::unique_ptr<env::Env>> envs;
  for (int i = 0; i < config.section<rl::HerConfig>().num_envs; ++i)
    envs.push_back(env::make_env("panda_pick_place", task));
  env::VecEnv vec(std::move(envs), 1);
  auto agent = rl::make_agent(config, vec.observation_space(), vec.action_space(), 1);
  agent->begin_task(1'000'000'000);
  for (int t = 0; t < 60; ++t) agent->step(vec);  // an episode stored, rounds running
  long long steps = 0;
  for (auto _ : state) {
    agent->step(vec);
    steps += config.section<rl::HerConfig>().gradient_steps;
  }
  state.counters["gradient_steps_per_second"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["GFLOP/s"] = benchmark::Counter(
      ddpg_step_flops(width) * static_cast<double>(steps) / 1e9, benchmark::Counter::kIsRate);
}

BENCHMARK(BM_Sgemm)->Arg(64)->Arg(128)->Arg(256)->MinTime(1.0);
BENCHMARK(BM_HerGradientStep)
    ->Arg(64)
    ->Arg(128)
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
