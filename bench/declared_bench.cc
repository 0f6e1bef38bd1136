// Random-policy steps per second of declared_grid running the shipped declarations against the
// hand-written envs, on the same tasks and seeds, one env on one core, resets included:
// crafter's (src/domains/crafter/declared/lf_dynamics.yaml) against crafter_grid (the LF
// target, 12 x 12 cells, craft; and a tight 4 x 4 arena), and pick-place's
// (src/domains/pick_place/declared/lf_dynamics.yaml) against pick_place_grid (the LF target,
// 6 x 6 x 4 cells, pick_and_place; and 8 x 8 x 8 with a distractor). Run with
// --benchmark_repetitions=5 --benchmark_report_aggregates_only for medians
// (docs/lf_dynamics.md quotes them).
#include <benchmark/benchmark.h>

#include "base/files.h"
#include "base/random.h"
#include "env/registry.h"
#include "oomdp/spec.h"
#include "oomdp/task.h"

namespace {

using lfgen::Rng;
using namespace lfgen::env;

// A shipped spec with its declaration named (the spec keeps its hand-written LF env).
lfgen::oomdp::Spec declared_spec(const std::string& domain) {
  const std::string path =
      std::string(LFGEN_SOURCE_DIR) + "/src/domains/" + domain + "/" + domain + ".yaml";
  return lfgen::oomdp::parse_spec(
      lfgen::read_file(path) + "\nlf_dynamics: declared/lf_dynamics.yaml\n", path);
}

const lfgen::oomdp::Spec& spec() {
  static const lfgen::oomdp::Spec s = declared_spec("crafter");
  return s;
}

const lfgen::oomdp::Spec& pick_place_spec() {
  static const lfgen::oomdp::Spec s = declared_spec("pick_place");
  return s;
}

lfgen::oomdp::Task pick_place_task(double side, double height, int objects) {
  return lfgen::oomdp::Task(
      "pick_and_place",
      {{"workspace", "wall", {{"length", side}, {"width", side}, {"height", height}}},
       {"cubes", "object", {{"count", double(objects)}}}});
}

lfgen::oomdp::Task task(double size, int trees, int rocks) {
  return lfgen::oomdp::Task("craft", {{"arena", "wall", {{"width", size}, {"height", size}}},
                                      {"trees", "tree", {{"count", double(trees)}}},
                                      {"rocks", "rock", {{"count", double(rocks)}}},
                                      {"table", "crafting_table", {{"count", 1.0}}},
                                      {"robot", "agent", {{"wood", 0.0}, {"stone", 0.0}}}});
}

void run(benchmark::State& state, const char* name, const lfgen::oomdp::Task& t,
         const lfgen::oomdp::Spec& s = spec()) {
  auto env = make_env(name, t, spec_env_options(s, lfgen::oomdp::Fidelity::kLow));
  std::vector<float> obs(env->observation_space().flat_size());
  const auto actions = static_cast<std::uint64_t>(env->action_space().n());
  Rng rng(1);
  std::uint64_t episode = 0;
  env->reset(episode, obs);
  float action[1];
  for (auto _ : state) {
    action[0] = static_cast<float>(rng.below(actions));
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

void BM_HandPickPlaceTarget(benchmark::State& s) {
  run(s, "pick_place_grid", pick_place_task(6, 4, 1), pick_place_spec());
}
void BM_DeclaredPickPlaceTarget(benchmark::State& s) {
  run(s, "declared_grid", pick_place_task(6, 4, 1), pick_place_spec());
}
void BM_HandPickPlaceLarge(benchmark::State& s) {
  run(s, "pick_place_grid", pick_place_task(8, 8, 2), pick_place_spec());
}
void BM_DeclaredPickPlaceLarge(benchmark::State& s) {
  run(s, "declared_grid", pick_place_task(8, 8, 2), pick_place_spec());
}

}  // namespace

BENCHMARK(BM_HandTarget);
BENCHMARK(BM_DeclaredTarget);
BENCHMARK(BM_HandTight);
BENCHMARK(BM_DeclaredTight);
BENCHMARK(BM_HandPickPlaceTarget);
BENCHMARK(BM_DeclaredPickPlaceTarget);
BENCHMARK(BM_HandPickPlaceLarge);
BENCHMARK(BM_DeclaredPickPlaceLarge);
BENCHMARK_MAIN();
