// The pick-and-place envs on their target tasks (DOMAINS.md: pick_and_place, workspace
// 0.3 x 0.3 x 0.2 m, LF 6 x 6 x 4 cells, one cube), random policy, one core; resets included.
//   BM_PickPlaceGrid  LF steps per second
//   BM_Panda          HF actions per second (one action = IK + 20 MuJoCo steps + observation)
//   BM_PandaBare      the same physics as BM_Panda's, replayed as 20 bare mj_step calls per
//                     iteration on the same model: the env's overhead is
//                     time(BM_Panda) / time(BM_PandaBare) - 1, and mj_step_per_second is the
//                     model's bare rate.
//   BM_PandaOverhead  the same comparison made pairwise, action by action (robust to load)
// This file uses MuJoCo directly for the bare loop; the library keeps MuJoCo inside
// src/domains/pick_place/.
#include <ctime>
#include <vector>

#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include "base/random.h"
#include "domains/pick_place/panda_arm.h"
#include "domains/pick_place/panda_env.h"
#include "env/registry.h"
#include "oomdp/task.h"

namespace {

using lfgen::Rng;
using namespace lfgen::env;

lfgen::oomdp::Task target(double l, double w, double h) {
  return lfgen::oomdp::Task("pick_and_place",
                            {{"workspace", "wall", {{"length", l}, {"width", w}, {"height", h}}},
                             {"cubes", "object", {{"count", 1.0}}}});
}

void random_action(const Space& s, Rng& rng, float* a) {
  if (s.is_discrete()) {
    a[0] = static_cast<float>(rng.below(s.n()));
    return;
  }
  for (int i = 0; i < s.flat_size(); ++i) a[i] = float(rng.uniform(s.low()[i], s.high()[i]));
}

void single(benchmark::State& state, const char* name, const lfgen::oomdp::Task& task,
            const char* counter) {
  auto env = make_env(name, task);
  std::vector<float> obs(env->observation_space().flat_size());
  std::vector<float> action(env->action_space().flat_size());
  Rng rng(1);
  std::uint64_t episode = 0;
  env->reset(episode, obs);
  for (auto _ : state) {
    random_action(env->action_space(), rng, action.data());
    if (env->step(action, obs).done()) env->reset(++episode, obs);
    benchmark::DoNotOptimize(obs.data());
  }
  state.counters[counter] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_PickPlaceGrid(benchmark::State& s) {
  single(s, "pick_place_grid", target(6, 6, 4), "steps_per_second");
}

void BM_Panda(benchmark::State& s) {
  single(s, "panda_pick_place", target(0.3, 0.3, 0.2), "actions_per_second");
}

void BM_PandaBare(benchmark::State& state) {
  // Record what the env does in BM_Panda's first 40 episodes (the same seeds and random
  // actions): each episode's start state and each action's servo targets. The loop then replays
  // exactly that physics: per action, the targets, then 20 times the gravity compensation copy
  // (9 doubles) and mj_step. Same trajectory, without IK, kinematics and observation.
  using lfgen::domains::pick_place::kRobotDofs;
  using lfgen::domains::pick_place::PandaArm;
  using lfgen::domains::pick_place::PandaEnv;
  constexpr int kEpisodes = 40;
  auto env = make_env("panda_pick_place", target(0.3, 0.3, 0.2));
  auto& panda = dynamic_cast<PandaEnv&>(*env);
  const mjModel* m = panda.panda().model;
  std::vector<float> obs(PandaEnv::kObsSize), action(PandaEnv::kActionSize);
  std::vector<mjData*> starts;
  std::vector<std::vector<double>> ctrl;  // per episode: 50 x kRobotDofs
  Rng rng(1);
  for (int e = 0; e < kEpisodes; ++e) {
    env->reset(std::uint64_t(e), obs);
    starts.push_back(mj_makeData(m));
    mj_copyData(starts.back(), m, panda.data());
    ctrl.emplace_back();
    bool done = false;
    while (!done) {
      random_action(env->action_space(), rng, action.data());
      done = env->step(action, obs).done();
      ctrl.back().insert(ctrl.back().end(), panda.data()->ctrl, panda.data()->ctrl + kRobotDofs);
    }
  }
  mjData* d = mj_makeData(m);
  int episode = 0;
  std::size_t at = 0;
  mj_copyData(d, m, starts[0]);
  for (auto _ : state) {
    if (at == ctrl[episode].size()) {
      episode = (episode + 1) % kEpisodes;
      at = 0;
      mj_copyData(d, m, starts[episode]);
    }
    mju_copy(d->ctrl, ctrl[episode].data() + at, kRobotDofs);
    at += kRobotDofs;
    for (int s = 0; s < PandaArm::kSubsteps; ++s) {
      mju_copy(d->qfrc_applied, d->qfrc_bias, kRobotDofs);
      mj_step(m, d);
    }
    benchmark::DoNotOptimize(d->qpos);
  }
  state.counters["actions_per_second"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["mj_step_per_second"] = benchmark::Counter(
      double(state.iterations()) * PandaArm::kSubsteps, benchmark::Counter::kIsRate);
  mj_deleteData(d);
  for (mjData* s : starts) mj_deleteData(s);
}

// This thread's CPU time (not wall time: other processes on a busy machine do not count).
double thread_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// The env's overhead measured pairwise: each iteration takes one env step and then replays the
// same physics (the state the env started from, the servo targets it chose) as 20 bare mj_step
// calls, timing both in CPU time. Reports env time / bare time - 1.
void BM_PandaOverhead(benchmark::State& state) {
  using lfgen::domains::pick_place::kRobotDofs;
  using lfgen::domains::pick_place::PandaArm;
  using lfgen::domains::pick_place::PandaEnv;
  auto env = make_env("panda_pick_place", target(0.3, 0.3, 0.2));
  auto& panda = dynamic_cast<PandaEnv&>(*env);
  const mjModel* m = panda.panda().model;
  mjData* d = mj_makeData(m);
  std::vector<float> obs(PandaEnv::kObsSize), action(PandaEnv::kActionSize);
  Rng rng(1);
  std::uint64_t episode = 0;
  env->reset(episode, obs);
  double env_s = 0.0, bare_s = 0.0;
  for (auto _ : state) {
    random_action(env->action_space(), rng, action.data());
    // The state the env steps from (what mj_step reads), copied untimed.
    const mjData* e = panda.data();
    mju_copy(d->qpos, e->qpos, m->nq);
    mju_copy(d->qvel, e->qvel, m->nv);
    mju_copy(d->qacc_warmstart, e->qacc_warmstart, m->nv);
    mju_copy(d->qfrc_bias, e->qfrc_bias, m->nv);
    mju_copy(d->mocap_pos, e->mocap_pos, 3 * m->nmocap);
    mju_copy(d->mocap_quat, e->mocap_quat, 4 * m->nmocap);
    d->time = e->time;
    const double t0 = thread_seconds();
    const bool done = env->step(action, obs).done();
    const double t1 = thread_seconds();
    mju_copy(d->ctrl, e->ctrl, kRobotDofs);
    for (int s = 0; s < PandaArm::kSubsteps; ++s) {
      mju_copy(d->qfrc_applied, d->qfrc_bias, kRobotDofs);
      mj_step(m, d);
    }
    const double t2 = thread_seconds();
    env_s += t1 - t0;
    bare_s += t2 - t1;
    benchmark::DoNotOptimize(d->qpos);
    if (done) env->reset(++episode, obs);
  }
  state.counters["overhead_percent"] = 100.0 * (env_s / bare_s - 1.0);
  state.counters["env_us_per_action"] = 1e6 * env_s / double(state.iterations());
  state.counters["bare_us_per_20_steps"] = 1e6 * bare_s / double(state.iterations());
  mj_deleteData(d);
}

BENCHMARK(BM_PickPlaceGrid);
BENCHMARK(BM_Panda);
BENCHMARK(BM_PandaBare);
BENCHMARK(BM_PandaOverhead);

}  // namespace

BENCHMARK_MAIN();
