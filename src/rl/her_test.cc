// The HER agent: its config keys, the variant each action space gets and the ones it refuses,
// the spaces and envs it refuses, determinism of each variant, kill-and-resume equal to an
// uninterrupted run (replay included), learning HF `reach`, and DQN + HER learning bit flipping
// and LF `reach`.
#include "rl/her.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

#include "base/error.h"
#include "env/goal_env.h"
#include "env/registry.h"
#include "oomdp/task.h"
#include "rl/agent.h"
#include "rl/config.h"
#include "rl/evaluate.h"
#include "rl/her_config.h"
#include "rl/run_files_test.h"
#include "rl/test_envs_test.h"
#include "rl/train.h"

namespace lfgen::rl {
namespace {

namespace fs = std::filesystem;

oomdp::Task panda_task(const std::string& goal) {
  return oomdp::Task(goal,
                     {{"workspace", "wall", {{"length", 0.3}, {"width", 0.3}, {"height", 0.2}}},
                      {"cubes", "object", {{"count", 1.0}}}});
}

std::unique_ptr<Agent> panda_agent(const AgentConfig& c, std::uint64_t seed) {
  auto e = env::make_env("panda_pick_place", panda_task("reach"));
  return make_agent(c, e->observation_space(), e->action_space(), seed);
}

oomdp::Task grid_task(const std::string& goal, int length, int width, int height) {
  return oomdp::Task(
      goal, {{"workspace",
              "wall",
              {{"length", double(length)}, {"width", double(width)}, {"height", double(height)}}},
             {"cubes", "object", {{"count", 1.0}}}});
}

std::unique_ptr<Agent> grid_agent(const AgentConfig& c, std::uint64_t seed) {
  auto e = env::make_env("pick_place_grid", grid_task("reach", 3, 3, 2));
  return make_agent(c, e->observation_space(), e->action_space(), seed);
}

AgentConfig small_her(OffPolicyVariant v) {
  AgentConfig c;
  c.algo = "her";
  c.section<HerConfig>().variant = v;
  c.section<HerConfig>().hidden = {32, 32};
  c.section<HerConfig>().batch_size = 32;
  c.section<HerConfig>().update_every = 25;
  c.section<HerConfig>().gradient_steps = 4;
  c.section<HerConfig>().target_update_every = 2;
  return c;
}

using run_files::curve_without_wall;
using run_files::fresh_dir;
using run_files::read;

TEST(HerConfig, KeysAreCheckedAndRoundTrip) {
  AgentFile base;
  base.agent.algo = "her";
  const auto f = parse_agent_file(
      "her: {variant: td3, batch_size: 128, hidden: [64, 64], replay_k: 8, keep_replay: true}",
      base);
  EXPECT_EQ(f.agent.section<HerConfig>().variant, OffPolicyVariant::kTd3);
  EXPECT_EQ(f.agent.section<HerConfig>().batch_size, 128);
  EXPECT_EQ(f.agent.section<HerConfig>().replay_k, 8);
  EXPECT_TRUE(f.agent.section<HerConfig>().keep_replay);
  EXPECT_EQ(f.agent.section<HerConfig>().gamma, 0.98);
  EXPECT_EQ(agent_config_from_json(Json(f.agent)), f.agent);
  auto refused = [&](const std::string& yaml) {
    try {
      parse_agent_file(yaml, base);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refused("her: {batchsize: 3}").find("valid keys here: variant, num_envs"),
            std::string::npos);
  EXPECT_NE(refused("her: {variant: ppo}").find("ddpg, td3, sac"), std::string::npos);
  EXPECT_NE(refused("her: {variant: ppo}").find("dqn"), std::string::npos);
  EXPECT_EQ(parse_agent_file("her: {variant: dqn}", base).agent.section<HerConfig>().variant,
            OffPolicyVariant::kDqn);
  EXPECT_EQ(HerConfig{}.variant, OffPolicyVariant::kAuto);
  // reward_scale came after her runs existed: written only when set (their config.json stays).
  EXPECT_FALSE(Json(f.agent)["her"].contains("reward_scale"));
  const auto scaled = parse_agent_file("her: {reward_scale: 0.001}", base);
  EXPECT_EQ(Json(scaled.agent)["her"]["reward_scale"], 0.001);
  EXPECT_EQ(agent_config_from_json(Json(scaled.agent)), scaled.agent);
  EXPECT_NE(refused("her: {reward_scale: 0}").find("her.reward_scale"), std::string::npos);
  // held_start likewise.
  EXPECT_FALSE(Json(f.agent)["her"].contains("held_start"));
  const auto held = parse_agent_file("her: {held_start: 0.5}", base);
  EXPECT_EQ(Json(held.agent)["her"]["held_start"], 0.5);
  EXPECT_EQ(agent_config_from_json(Json(held.agent)), held.agent);
  EXPECT_NE(refused("her: {held_start: 1.5}").find("her.held_start"), std::string::npos);
  EXPECT_NE(refused("her: {gamma: 1.0}").find("her.gamma"), std::string::npos);
  EXPECT_NE(refused("her: {buffer_size: 0}").find("her.buffer_size"), std::string::npos);
  EXPECT_NE(refused("her: {tau: 0}").find("her.tau"), std::string::npos);
  EXPECT_EQ(algorithm("her").name, "her");
  // PPO's config.json has no her section (old run directories stay valid).
  EXPECT_FALSE(Json(AgentConfig{}).contains("her"));
}

TEST(HerAgent, AutoPicksTheVariantOfTheActionsAndConfigJsonRecordsIt) {
  AgentConfig c;
  c.algo = "her";
  ASSERT_EQ(c.section<HerConfig>().variant, OffPolicyVariant::kAuto);
  auto panda = panda_agent(c, 1);
  EXPECT_EQ(panda->config().section<HerConfig>().variant, OffPolicyVariant::kDdpg);
  // A Box run's config.json is what it was when ddpg was the default: byte for byte.
  AgentConfig before = c;
  before.section<HerConfig>().variant = OffPolicyVariant::kDdpg;
  EXPECT_EQ(Json(panda->config()).dump(2), Json(before).dump(2));
  auto grid = grid_agent(c, 1);
  EXPECT_EQ(grid->config().section<HerConfig>().variant, OffPolicyVariant::kDqn);
  EXPECT_EQ(Json(grid->config())["her"]["variant"], "dqn");
  // A clone, and a state loaded into an agent made from the unresolved config, are the same
  // agent.
  EXPECT_EQ(grid->clone()->flat_parameters(), grid->flat_parameters());
  auto again = grid_agent(c, 9);
  again->load_state(grid->save_state());
  EXPECT_EQ(again->flat_parameters(), grid->flat_parameters());
}

TEST(HerAgent, RefusesAVariantThatCannotLearnTheActionsNamingTheFix) {
  auto refusal = [](OffPolicyVariant v, const env::Space& actions) {
    AgentConfig c = small_her(v);
    try {
      make_agent(c, env::Space::box({17}, 0, 1), actions, 1);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  for (auto v : {OffPolicyVariant::kDdpg, OffPolicyVariant::kTd3, OffPolicyVariant::kSac}) {
    const auto why = refusal(v, env::Space::discrete(7));
    EXPECT_NE(why.find(std::string("her.variant ") + name_of(v) + " learns Box actions"),
              std::string::npos)
        << why;
    EXPECT_NE(why.find("set her.variant to dqn"), std::string::npos) << why;
  }
  const auto why = refusal(OffPolicyVariant::kDqn, env::Space::box({4}, -1, 1));
  EXPECT_NE(why.find("set her.variant to ddpg, td3 or sac"), std::string::npos) << why;
  EXPECT_EQ(refusal(OffPolicyVariant::kDqn, env::Space::discrete(7)), "");
  EXPECT_EQ(refusal(OffPolicyVariant::kAuto, env::Space::discrete(7)), "");
  EXPECT_EQ(refusal(OffPolicyVariant::kAuto, env::Space::box({4}, -1, 1)), "");
}

TEST(HerAgent, RefusesDiscreteActionsAndEnvsWithoutGoals) {
  testing::register_test_envs();
  AgentConfig c = small_her(OffPolicyVariant::kDdpg);
  EXPECT_THROW(make_agent(c, env::Space::box({4}, -1, 1), env::Space::discrete(7), 1), Error);
  EXPECT_THROW(make_agent(c, env::Space::box({4}, -1, 1),
                          env::Space::box({2}, -std::numeric_limits<float>::infinity(),
                                          std::numeric_limits<float>::infinity()),
                          1)
                   .get(),
               Error);
  auto e = env::make_env("rl_point", oomdp::Task{});
  auto agent = make_agent(c, e->observation_space(), e->action_space(), 1);
  try {
    train(*agent, {train_task({"rl_point", oomdp::Task{}, {}})}, StopCriterion{}, 1000);
    FAIL() << "trained on an env without goals";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("goal-conditioned"), std::string::npos);
  }
}

// Forwards to a pick-and-place env (either fidelity) and logs, per reset, whether the trainer set
// held starts on this env and whether the episode started held.
class HeldLogEnv final : public env::GoalEnv {
 public:
  using Log = std::vector<std::pair<bool, bool>>;  // (held starts set, episode held)
  HeldLogEnv(std::unique_ptr<env::Env> inner, std::shared_ptr<Log> log)
      : inner_(std::move(inner)), goal_(*env::as_goal_env(*inner_)), log_(std::move(log)) {}
  const env::Space& observation_space() const override { return inner_->observation_space(); }
  const env::Space& action_space() const override { return inner_->action_space(); }
  void reset(std::uint64_t seed, std::span<float> obs) override {
    inner_->reset(seed, obs);
    log_->emplace_back(set_, inner_->layout_json()["object"] == "held");
  }
  env::StepResult step(std::span<const float> a, std::span<float> obs) override {
    return inner_->step(a, obs);
  }
  int episode_steps() const override { return inner_->episode_steps(); }
  int max_episode_steps() const override { return inner_->max_episode_steps(); }
  Json state_json() const override { return inner_->state_json(); }
  Json layout_json() const override { return inner_->layout_json(); }
  void draw(env::Canvas& c, bool beams) const override { inner_->draw(c, beams); }
  bool has_held_start() const override { return inner_->has_held_start(); }
  void set_held_start(double p) override {
    set_ = p > 0;
    inner_->set_held_start(p);
  }
  env::GoalLayout goal_layout() const override { return goal_.goal_layout(); }
  float compute_reward(std::span<const float> a, std::span<const float> d) const override {
    return goal_.compute_reward(a, d);
  }
  bool is_success(std::span<const float> a, std::span<const float> d) const override {
    return goal_.is_success(a, d);
  }

 private:
  std::unique_ptr<env::Env> inner_;
  const env::GoalEnv& goal_;
  std::shared_ptr<Log> log_;
  bool set_ = false;
};

// her.held_start reaches the training envs only: every training episode starts held at 1.0,
// no evaluation episode does; an env without held starts is refused before any step.
TEST(HerAgent, HeldStartsAreForTrainingEpisodesOnly) {
  RunOptions run;
  run.eval = {100, 2, 9};
  // Trains `agent` 200 steps on logged `name` envs and checks the log.
  auto check = [&run](Agent& agent, const std::string& name, const oomdp::Task& task) {
    auto log = std::make_shared<HeldLogEnv::Log>();
    TrainTask t = train_task({name, task, {}});
    t.make_env = [log, name, task] {
      return std::make_unique<HeldLogEnv>(env::make_env(name, task), log);
    };
    train(agent, {t}, StopCriterion{}, 200, run);
    int training = 0, evaluation = 0;
    for (const auto& [set, held] : *log) {
      EXPECT_EQ(set, held) << name;
      (set ? training : evaluation) += 1;
    }
    EXPECT_GE(training, 4) << name;     // 2 envs x 2 episodes of 50 steps
    EXPECT_GE(evaluation, 12) << name;  // 3 evaluations x 2 episodes x 2 modes
  };
  AgentConfig c = small_her(OffPolicyVariant::kDdpg);
  c.section<HerConfig>().held_start = 1.0;
  check(*panda_agent(c, 5), "panda_pick_place", panda_task("pick_and_place"));
  // The LF grid has held starts too (DQN + HER).
  AgentConfig dqn = small_her(OffPolicyVariant::kDqn);
  dqn.section<HerConfig>().held_start = 1.0;
  const oomdp::Task cells = grid_task("pick_and_place", 3, 3, 2);
  check(*make_agent_for(dqn, *env::make_env("pick_place_grid", cells), 5), "pick_place_grid",
        cells);
  // An env without held starts (bit flipping) is refused, naming the key.
  testing::register_test_envs();
  env::EnvOptions bits;
  bits.values["bits"] = 4;
  auto flips = env::make_env("rl_bits", oomdp::Task{}, bits);
  dqn.section<HerConfig>().held_start = 0.5;
  try {
    make_agent_for(dqn, *flips, 1);
    FAIL() << "held starts accepted for an env without them";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("her.held_start"), std::string::npos) << e.what();
  }
}

TEST(HerAgent, EachVariantIsDeterministicAndFinite) {
  for (auto v : {OffPolicyVariant::kDdpg, OffPolicyVariant::kTd3, OffPolicyVariant::kSac}) {
    std::vector<float> params[2];
    for (int k = 0; k < 2; ++k) {
      auto agent = panda_agent(small_her(v), 7);
      RunOptions run;
      run.seed = 3;
      const auto r = train(*agent, {train_task({"panda_pick_place", panda_task("reach"), {}})},
                           StopCriterion{}, 400, run);
      EXPECT_EQ(r.total_steps, 400);
      EXPECT_GE(agent->updates(), 7) << name_of(v);
      EXPECT_TRUE(agent->last_update().finite);
      EXPECT_TRUE(std::isfinite(agent->last_update().value_loss));
      EXPECT_TRUE(std::isfinite(agent->last_update().policy_loss));
      params[k] = agent->flat_parameters();
      // A clone acts as the original.
      auto copy = agent->clone();
      std::vector<float> obs(25, 0.1F), a1(4), a2(4);
      agent->act(obs, a1, true);
      copy->act(obs, a2, true);
      EXPECT_EQ(a1, a2);
    }
    EXPECT_EQ(params[0], params[1]) << name_of(v);
  }
}

TEST(HerAgent, KilledAndResumedEqualsUninterrupted) {
  // Two tasks (reach, then pick): the replay is cleared between them, the normaliser kept;
  // segments of 200 steps, so checkpoints hold a replay and the staging is dropped at each.
  for (auto v : {OffPolicyVariant::kDdpg, OffPolicyVariant::kSac}) {
    const std::vector<TrainTask> tasks = {
        train_task({"panda_pick_place", panda_task("reach"), {}}, 600),
        train_task({"panda_pick_place", panda_task("pick"), {}}, 500)};
    RunOptions run;
    run.seed = 4;
    run.checkpoint_every = 200;
    const auto full = fresh_dir(std::string("full_") + name_of(v));
    run.dir = full.string();
    auto a = panda_agent(small_her(v), 2);
    ASSERT_TRUE(train(*a, tasks, StopCriterion{}, 600, run).finished);

    const auto cut = fresh_dir(std::string("cut_") + name_of(v));
    run.dir = cut.string();
    int sessions = 0;
    TrainResult rb;
    std::unique_ptr<Agent> b;
    do {
      b = panda_agent(small_her(v), 2);
      run.stop_after_updates = 3 + sessions % 3;
      rb = train(*b, tasks, StopCriterion{}, 600, run);
      ++sessions;
      ASSERT_LT(sessions, 200);
    } while (!rb.finished);
    EXPECT_GT(sessions, 3);
    EXPECT_EQ(curve_without_wall(full / "curve.csv"), curve_without_wall(cut / "curve.csv"))
        << name_of(v);
    EXPECT_EQ(a->flat_parameters(), b->flat_parameters()) << name_of(v);
    fs::remove_all(full);
    fs::remove_all(cut);
  }
}

TEST(HerAgent, NewTaskClearsTheReplayUnlessKeptAndKeepsTheNetworks) {
  std::size_t state_bytes[2];
  for (int keep = 0; keep < 2; ++keep) {
    AgentConfig c = small_her(OffPolicyVariant::kDdpg);
    c.section<HerConfig>().keep_replay = keep == 1;
    auto agent = panda_agent(c, 5);
    train(*agent, {train_task({"panda_pick_place", panda_task("reach"), {}})}, StopCriterion{},
          400);
    const auto before = agent->flat_parameters();
    std::vector<float> obs(25, 0.05F), a1(4), a2(4);
    agent->act(obs, a1, true);
    agent->begin_task(1000);
    EXPECT_EQ(agent->flat_parameters(), before);  // the networks carry over
    agent->act(obs, a2, true);
    EXPECT_EQ(a1, a2);  // and the normaliser
    state_bytes[keep] = agent->save_state().size();
  }
  // 400 stored transitions of 25 + 4 floats (and the 8 final observations) are kept or not.
  EXPECT_GT(state_bytes[1], state_bytes[0] + 400 * 29 * 4);
}

TEST(HerAgent, FinishedRunKeepsNoReplayYetGoesOnAsTheLiveAgent) {
  // A finished run's checkpoint (Agent::save_final_state) drops the replay that the next task
  // clears, unless keep_replay; an agent read back from it learns the next task bit for bit as
  // the one that trained.
  for (int keep = 0; keep < 2; ++keep) {
    AgentConfig c = small_her(OffPolicyVariant::kDdpg);
    c.section<HerConfig>().keep_replay = keep == 1;
    RunOptions run;
    run.seed = 6;
    const auto dir = fresh_dir("final_" + std::to_string(keep));
    run.dir = dir.string();
    const std::vector<TrainTask> first = {
        train_task({"panda_pick_place", panda_task("reach"), {}}, 400)};
    auto a = panda_agent(c, 5);
    ASSERT_TRUE(train(*a, first, StopCriterion{}, 400, run).finished);
    const auto file = static_cast<std::size_t>(fs::file_size(dir / "checkpoint.bin"));
    const std::size_t live = a->save_state().size();
    // 400 stored transitions of 25 + 4 floats are in the live state, and in the file if kept.
    if (keep == 1) {
      EXPECT_GT(file, live);  // the file adds the run's counters to the agent's state
    } else {
      EXPECT_LT(file + 400 * 29 * 4, live);
    }
    auto b = panda_agent(c, 99);  // other weights until the finished run is read back
    const TrainResult again = train(*b, first, StopCriterion{}, 400, run);
    EXPECT_TRUE(again.finished);
    EXPECT_EQ(a->flat_parameters(), b->flat_parameters());
    const std::vector<TrainTask> next = {
        train_task({"panda_pick_place", panda_task("pick"), {}}, 300)};
    RunOptions next_run;
    next_run.seed = 7;
    train(*a, next, StopCriterion{}, 300, next_run);
    train(*b, next, StopCriterion{}, 300, next_run);
    EXPECT_EQ(a->flat_parameters(), b->flat_parameters()) << "keep_replay " << keep;
    fs::remove_all(dir);
  }
}

AgentConfig small_dqn() {
  AgentConfig c = small_her(OffPolicyVariant::kDqn);
  c.section<HerConfig>().update_every = 10;
  return c;
}

TEST(HerDqn, IsDeterministicAndFinite) {
  std::vector<float> params[2];
  for (int k = 0; k < 2; ++k) {
    auto agent = grid_agent(small_dqn(), 7);
    RunOptions run;
    run.seed = 3;
    const auto r = train(*agent, {train_task({"pick_place_grid", grid_task("reach", 3, 3, 2), {}})},
                         StopCriterion{}, 600, run);
    EXPECT_EQ(r.total_steps, 600);
    EXPECT_GE(agent->updates(), 20);
    EXPECT_TRUE(agent->last_update().finite);
    EXPECT_TRUE(std::isfinite(agent->last_update().value_loss));
    params[k] = agent->flat_parameters();
    auto copy = agent->clone();
    std::vector<float> obs(17, 0.05F), a1(1), a2(1);
    agent->act(obs, a1, true);
    copy->act(obs, a2, true);
    EXPECT_EQ(a1, a2);
    EXPECT_TRUE(agent->action_space().contains(a1));
  }
  EXPECT_EQ(params[0], params[1]);
  // Another seed, other weights.
  auto other = grid_agent(small_dqn(), 8);
  EXPECT_NE(other->flat_parameters(), params[0]);
}

TEST(HerDqn, KilledAndResumedEqualsUninterrupted) {
  // reach, then pick_and_place in a one-cell-high workspace: the replay cleared between them,
  // the normaliser kept; checkpoints every 200 steps hold a replay.
  const std::vector<TrainTask> tasks = {
      train_task({"pick_place_grid", grid_task("reach", 3, 3, 2), {}}, 500),
      train_task({"pick_place_grid", grid_task("pick_and_place", 3, 3, 1), {}}, 400)};
  RunOptions run;
  run.seed = 4;
  run.checkpoint_every = 200;
  StopCriterion never;
  never.threshold = 1.0;
  const auto full = fresh_dir("dqn_full");
  run.dir = full.string();
  auto a = grid_agent(small_dqn(), 2);
  ASSERT_TRUE(train(*a, tasks, never, 900, run).finished);

  const auto cut = fresh_dir("dqn_cut");
  run.dir = cut.string();
  int sessions = 0;
  TrainResult rb;
  std::unique_ptr<Agent> b;
  do {
    b = grid_agent(small_dqn(), 2);
    run.stop_after_updates = 7 + sessions % 5;
    rb = train(*b, tasks, never, 900, run);
    ++sessions;
    ASSERT_LT(sessions, 200);
  } while (!rb.finished);
  EXPECT_GT(sessions, 3);
  EXPECT_EQ(curve_without_wall(full / "curve.csv"), curve_without_wall(cut / "curve.csv"));
  EXPECT_EQ(a->flat_parameters(), b->flat_parameters());
  fs::remove_all(full);
  fs::remove_all(cut);
}

// DQN + HER learns 8-bit flipping (the HER paper's test: random play almost never meets the
// goal) in a few seconds.
TEST(HerDqn, LearnsBitFlipping) {
  testing::register_test_envs();
  env::EnvOptions opts;
  opts.values["bits"] = 8;
  auto probe = env::make_env("rl_bits", oomdp::Task{}, opts);
  AgentConfig c;
  c.algo = "her";
  c.section<HerConfig>().hidden = {64, 64};
  c.section<HerConfig>().batch_size = 64;
  c.section<HerConfig>().update_every = 8;
  c.section<HerConfig>().gradient_steps = 4;
  c.section<HerConfig>().target_update_every = 4;
  c.section<HerConfig>().random_eps = 0.2;
  auto agent = make_agent(c, probe->observation_space(), probe->action_space(), 1);
  StopCriterion stop;
  stop.threshold = 1.0;
  RunOptions run;
  run.seed = 1;
  const auto t0 = std::chrono::steady_clock::now();
  const long long budget = 12000;
  train(*agent, {train_task({"rl_bits", oomdp::Task{}, opts})}, stop, budget, run);
  EvalOptions eval;
  eval.episodes = 100;
  const auto r = evaluate_policy(
      *agent, [&] { return env::make_env("rl_bits", oomdp::Task{}, opts); }, eval);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("bits: %lld steps, %.1f s, greedy success %.2f\n", budget, s, r.greedy.success_rate);
  EXPECT_GE(r.greedy.success_rate, 0.9);
}

// DDPG + HER with the paper's settings learns HF reach (the effector within 5 cm of the cube).
// Measured on the env whose hand tracks the commanded step (greedy success of 50 episodes):
// 6k steps, seeds 1-4: 0.74, 0.90, 0.64, 0.60; 12k, seed 1: 0.86; 20k, seeds 1 and 3: 0.88,
// 0.88. (The earlier env, whose hand lagged 10-30% behind each command, gave 0.9 at 6k.)
// What keeps it under 0.9 (12k steps, 200 greedy episodes: 168 succeed at the last step): every
// one of the 200 brings the effector within 5 cm of the cube at some step; each failure then
// strikes the cube, the goal itself, and pushes it out of reach (to the effector box's side or
// off the table). A policy that stops beside the cube is still being learnt, not a broken env.
TEST(HerLearn, DdpgReachesTheCube) {
  AgentConfig c;
  c.algo = "her";
  auto agent = panda_agent(c, 1);
  StopCriterion stop;
  stop.threshold = 1.0;  // never holds: train the whole budget
  RunOptions run;
  run.seed = 1;
  const auto t0 = std::chrono::steady_clock::now();
  const long long budget = 12000;
  train(*agent, {train_task({"panda_pick_place", panda_task("reach"), {}})}, stop, budget, run);
  EvalOptions eval;
  eval.episodes = 50;
  const auto r = evaluate_policy(
      *agent, [] { return env::make_env("panda_pick_place", panda_task("reach")); }, eval);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("reach: %lld steps, %.1f s, greedy success %.2f, stochastic %.2f\n", budget, s,
              r.greedy.success_rate, r.stochastic.success_rate);
  EXPECT_GE(r.greedy.success_rate, 0.8);
}

}  // namespace
}  // namespace lfgen::rl
