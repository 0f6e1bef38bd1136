// Random-policy steps per second of declared_grid running crafter's declaration
// (src/domains/crafter/lf_dynamics.yaml) against the hand-written crafter_grid, on the same
// tasks and seeds (the LF target, 12 x 12 cells, craft; and a tight 4 x 4 arena), one env on one
// core, resets included. Run with --benchmark_repetitions=5 --benchmark_report_aggregates_only
// for medians (docs/lf_dynamics.md quotes them).
#include <benchmark/benchmark.h>

#include "base/files.h"
#include "base/random.h"
#include "env/registry.h"
#include "oomdp/spec.h"
#include "oomdp/task.h"

namespace {

using lfgen::Rng;
using namespace lfgen::env;

const lfgen::oomdp::Spec& spec() {
  static const lfgen::oomdp::Spec s = [] {
    const std::string path = std::string(LFGEN_SOURCE_DIR) + "/src/domains/crafter/crafter.yaml";
    return lfgen::oomdp::parse_spec(
        lfgen::read_file(path) + "\nlf_dynamics: declared/lf_dynamics.yaml\n", path);
  }();
  return s;
}

lfgen::oomdp::Task task(double size, int trees, int rocks) {
  return lfgen::oomdp::Task("craft", {{"arena", "wall", {{"width", size}, {"height", size}}},
                                      {"trees", "tree", {{"count", double(trees)}}},
                                      {"rocks", "rock", {{"count", double(rocks)}}},
                                      {"table", "crafting_table", {{"count", 1.0}}},
                                      {"robot", "agent", {{"wood", 0.0}, {"stone", 0.0}}}});
}

void run(benchmark::State& state, const char* name, const lfgen::oomdp::Task& t) {
  auto env = make_env(name, t, spec_env_options(spec(), lfgen::oomdp::Fidelity::kLow));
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

void BM_HandTarget(benchmark::State& s) {
  run(s, "crafter_grid", task(12, 4, 2));
}
void BM_DeclaredTarget(benchmark::State& s) {
  run(s, "declared_grid", task(12, 4, 2));
}
void BM_HandTight(benchmark::State& s) {
  run(s, "crafter_grid", task(4, 2, 2));
}
void BM_DeclaredTight(benchmark::State& s) {
  run(s, "declared_grid", task(4, 2, 2));
}

}  // namespace

BENCHMARK(BM_HandTarget);
BENCHMARK(BM_DeclaredTarget);
BENCHMARK(BM_HandTight);
BENCHMARK(BM_DeclaredTight);
BENCHMARK_MAIN();
