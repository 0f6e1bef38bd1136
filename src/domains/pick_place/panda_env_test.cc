// panda_pick_place: the IK reaches what it is told to, random actions cannot break the
// simulation, a scripted controller solves the target task and `pick`, rewards are the
// goal functions', reset restores everything, and stepping allocates nothing (MuJoCo's mallocs
// counted here; our code's news by src/env/alloc_test.cc).
#include "domains/pick_place/panda_env.h"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <set>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "base/error.h"
#include "base/random.h"
#include "domains/pick_place/test_util.h"

namespace lfgen::domains::pick_place {
namespace {

using testing::make;
using testing::pick_place_task;

constexpr double kCubeHalf = PandaEnv::kCubeHalf;
constexpr const char* kPanda = "panda_pick_place";

PandaEnv& panda(std::unique_ptr<env::Env>& e) {
  return dynamic_cast<PandaEnv&>(*e);
}

std::array<double, 3> effector(const PandaEnv& e) {
  const double* p = e.data()->site_xpos + 3 * e.panda().tcp_site;
  return {p[0], p[1], p[2]};
}

double distance(const std::array<double, 3>& a, const double* b) {
  return std::sqrt(std::pow(a[0] - b[0], 2) + std::pow(a[1] - b[1], 2) + std::pow(a[2] - b[2], 2));
}

// Drives the effector towards `to` (proportional actions) for `steps` steps.
void drive(env::Env& e, const double* to, int steps, std::vector<float>& obs, float grip = 1.0F) {
  for (int t = 0; t < steps; ++t) {
    float a[4];
    for (int i = 0; i < 3; ++i) {
      a[i] = static_cast<float>(std::clamp((to[i] - obs[i]) / PandaArm::kMoveScale, -1.0, 1.0));
    }
    a[3] = grip;
    e.step(a, obs);
  }
}

TEST(PandaEnv, SpacesGoalsAndStart) {
  auto e = make(kPanda, pick_place_task("pick_and_place", 0.3, 0.3, 0.2));
  EXPECT_EQ(e->observation_space().flat_size(), 25);
  const env::Space& as = e->action_space();
  EXPECT_FALSE(as.is_discrete());
  EXPECT_EQ(as.flat_size(), 4);
  EXPECT_EQ(as.low(), std::vector<float>(4, -1.0F));
  EXPECT_EQ(as.high(), std::vector<float>(4, 1.0F));
  EXPECT_EQ(e->max_episode_steps(), 50);
  const env::GoalEnv* g = env::as_goal_env(*e);
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->goal_layout().achieved_offset, 19);
  EXPECT_EQ(g->goal_layout().desired_offset, 22);
  EXPECT_EQ(g->goal_layout().size, 3);
  std::vector<float> obs(25);
  e->reset(5, obs);
  // The effector starts 0.15 m above the workspace's centre, open, pointing down.
  EXPECT_NEAR(obs[0], 0.0, 1e-6);
  EXPECT_NEAR(obs[1], 0.0, 1e-6);
  EXPECT_NEAR(obs[2], 0.15, 1e-6);
  EXPECT_NEAR(obs[6], 0.08, 1e-6);
  for (int i = 3; i < 6; ++i) EXPECT_EQ(obs[i], 0.0F);
  // The cube rests on the table inside the workspace, unrotated; the goals are in place.
  EXPECT_LE(std::abs(obs[7]), 0.15F);
  EXPECT_LE(std::abs(obs[8]), 0.15F);
  EXPECT_FLOAT_EQ(obs[9], 0.02F);
  for (int i = 10; i < 19; ++i) EXPECT_EQ(obs[i], 0.0F);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(obs[19 + i], obs[7 + i]) << "achieved = the cube";
  const Json layout = e->layout_json();
  for (int i = 0; i < 3; ++i) EXPECT_EQ(obs[22 + i], float(layout["target"][i].get<double>()));
  EXPECT_GE(obs[24], 0.02F);
  EXPECT_LE(obs[24], 0.2F);
}

TEST(PandaEnv, IkReachesACommandedPointWithinACentimetre) {
  // The largest workspace (0.4 m a side): its corners, at the height of a cube on the table
  // and at the top, and a point inside; the cube out of the way at the floor's centre.
  const auto task = pick_place_task("reach", 0.4, 0.4, 0.4);
  const Json layout = {{"object", {0.0, 0.0}}, {"target", {0.0, 0.0, 0.2}}};
  auto e = make(kPanda, task, layout);
  PandaEnv& p = panda(e);
  std::vector<float> obs(25);
  for (double x : {-0.2, 0.2}) {
    for (double y : {-0.2, 0.2}) {
      for (double z : {0.02, 0.4}) {
        e->reset(0, obs);
        const double to[3] = {x, y, z};
        drive(*e, to, 30, obs);
        EXPECT_LT(distance(effector(p), to), 0.01) << x << " " << y << " " << z;
        // Still pointing down (the hand's z axis against the world's -z).
        EXPECT_LT(p.data()->site_xmat[9 * p.panda().tcp_site + 8], -0.99);
      }
    }
  }
  e->reset(0, obs);
  const double centre[3] = {0.1, -0.05, 0.1};
  drive(*e, centre, 30, obs);
  EXPECT_LT(distance(effector(p), centre), 0.01);
}

TEST(PandaEnv, TargetsAreClippedToTheEffectorBox) {
  auto e = make(kPanda, pick_place_task("reach", 0.2, 0.1, 0.1),
                Json{{"object", {0.1, 0.05}}, {"target", {0.0, 0.0, 0.05}}});
  PandaEnv& p = panda(e);
  EXPECT_DOUBLE_EQ(p.arm().effector_hi()[0], 0.15);
  EXPECT_DOUBLE_EQ(p.arm().effector_lo()[1], -0.1);
  EXPECT_DOUBLE_EQ(p.arm().effector_lo()[2], 0.02);
  EXPECT_DOUBLE_EQ(p.arm().effector_hi()[2], 0.15);
  std::vector<float> obs(25);
  e->reset(0, obs);
  const float up_left[4] = {-1, 1, 1, 1};
  for (int t = 0; t < 20; ++t) e->step(up_left, obs);
  EXPECT_NEAR(obs[0], -0.15, 0.01);
  EXPECT_NEAR(obs[1], 0.1, 0.01);
  EXPECT_NEAR(obs[2], 0.15, 0.01);
  // The fingers: closing on nothing goes to 0, opening to 0.08.
  const float close[4] = {0, 0, 0, -1}, open[4] = {0, 0, 0, 1};
  for (int t = 0; t < 5; ++t) e->step(close, obs);
  EXPECT_LT(obs[6], 0.002F);
  for (int t = 0; t < 5; ++t) e->step(open, obs);
  EXPECT_GT(obs[6], 0.078F);
}

TEST(PandaEnv, TenThousandRandomActionsBreakNothing) {
  struct Case {
    oomdp::Task task;
    int steps;
  };
  for (const Case& c : {Case{pick_place_task("pick_and_place", 0.4, 0.4, 0.4, 2), 10000},
                        Case{pick_place_task("pick_and_place", 0.3, 0.3, 0.2, 1), 2000},
                        Case{pick_place_task("pick", 0.05, 0.05, 0.05, 2), 2000}}) {
    SCOPED_TRACE(c.task.describe());
    auto e = make(kPanda, c.task);
    PandaEnv& p = panda(e);
    const mjModel* m = p.panda().model;
    std::vector<float> obs(25);
    Rng rng(9);
    std::uint64_t episode = 0;
    e->reset(0, obs);
    double worst_limit = 0.0, worst_box = 0.0, lowest = 1.0;
    std::set<std::uint64_t> off_table;  // episodes in which a cube left the table
    for (int t = 0; t < c.steps; ++t) {
      float a[4];
      for (float& v : a) v = static_cast<float>(rng.uniform(-1.0, 1.0));
      const auto r = e->step(a, obs);
      const mjData* d = p.data();
      for (int i = 0; i < m->nq; ++i) ASSERT_TRUE(std::isfinite(d->qpos[i])) << "step " << t;
      // No explosion: the robot's joints under 20 rad/s (or m/s), the cubes under 10 m/s and
      // 200 rad/s (a cube that a finger strikes at its edge can spin at tens of rad/s).
      for (int i = 0; i < m->nv; ++i) {
        const int in_cube = i < kRobotDofs ? -1 : (i - kRobotDofs) % 6;
        const double limit = in_cube < 0 ? 20.0 : (in_cube < 3 ? 10.0 : 200.0);
        ASSERT_LT(std::abs(d->qvel[i]), limit) << "step " << t << " dof " << i;
      }
      for (int i = 0; i < 25; ++i) {
        ASSERT_LE(obs[i], e->observation_space().high()[i]) << "step " << t << " element " << i;
        ASSERT_GE(obs[i], e->observation_space().low()[i]) << "step " << t << " element " << i;
      }
      for (int j = 0; j < kArmJoints; ++j) {
        const double ex = std::max(p.panda().q_lo[j] - d->qpos[j], d->qpos[j] - p.panda().q_hi[j]);
        worst_limit = std::max(worst_limit, ex);
      }
      for (int i = 0; i < 3; ++i) {
        const double ex =
            std::max(p.arm().effector_lo()[i] - obs[i], obs[i] - p.arm().effector_hi()[i]);
        worst_box = std::max(worst_box, ex);
      }
      // A cube stays above the table's top while over it (0.7 m each way from the centre);
      // one that the hand strikes at full speed can leave it, and then lies on the floor (0.75 m
      // below), inside the observation's bounds.
      for (int adr : {p.panda().object_qpos, p.panda().distractor_qpos}) {
        if (adr < 0) continue;
        const double* q = d->qpos + adr;
        if (std::abs(q[0]) < 0.7 - kCubeHalf && std::abs(q[1]) < 0.7 - kCubeHalf) {
          lowest = std::min(lowest, q[2]);
          ASSERT_GT(q[2], 0.0) << "step " << t << ": through the table";
        } else {
          ASSERT_GT(q[2], -0.75) << "step " << t << ": through the floor";
          off_table.insert(episode);
        }
      }
      ASSERT_EQ(d->warning[mjWARN_BADQACC].number, 0);
      ASSERT_EQ(d->warning[mjWARN_CONTACTFULL].number, 0);
      ASSERT_EQ(d->warning[mjWARN_CNSTRFULL].number, 0);
      ASSERT_LT(d->maxuse_stack, m->nstack / 2) << "MuJoCo's arena is sized with room to spare";
      if (r.done()) e->reset(++episode, obs);
    }
    EXPECT_LT(worst_limit, 1e-3) << "joint limits held (rad)";
    EXPECT_GT(lowest, 0.01) << "a cube pressed into the table by the gripper sinks by 1 cm at most";
    EXPECT_LT(worst_box, 0.03) << "the effector stays in its box (m)";
    EXPECT_LE(off_table.size(), std::size_t(c.steps / 50 / 20))
        << "episodes (of random actions) "
           "that knocked a cube off the table";
    EXPECT_EQ(episode, std::uint64_t(c.steps / 50));
  }
}

// Runs the scripted controller for one episode; checks compute_reward and is_success against
// the env's own reward and success at every step. Returns the episode's success.
bool scripted_episode(env::Env& e, Goal goal, std::uint64_t seed) {
  const env::GoalEnv& g = *env::as_goal_env(e);
  const env::GoalLayout gl = g.goal_layout();
  testing::PandaScript script(goal);
  std::vector<float> obs(25);
  e.reset(seed, obs);
  env::StepResult r;
  do {
    const auto a = script.action(obs);
    r = e.step(a, obs);
    const std::span<const float> achieved(obs.data() + gl.achieved_offset, gl.size);
    const std::span<const float> desired(obs.data() + gl.desired_offset, gl.size);
    EXPECT_EQ(g.compute_reward(achieved, desired), r.reward) << "step " << e.episode_steps();
    EXPECT_EQ(g.is_success(achieved, desired), r.success);
    EXPECT_EQ(r.reward, r.success ? 1.0F : -1.0F);
  } while (!r.done());
  EXPECT_TRUE(r.truncated);
  EXPECT_EQ(e.episode_steps(), 50);
  return r.success;
}

TEST(PandaEnv, ScriptedControllerSolvesTheTargetTaskAndPick) {
  for (const char* goal : {"pick_and_place", "pick", "reach"}) {
    auto e = make(kPanda, pick_place_task(goal, 0.3, 0.3, 0.2));
    int successes = 0;
    for (std::uint64_t seed = 0; seed < 10; ++seed) {
      successes += scripted_episode(*e, parse_goal(goal, "test"), seed);
    }
    EXPECT_GE(successes, 9) << goal << ": " << successes << " of 10 seeds";
  }
}

TEST(PandaEnv, ScriptedControllerSolvesRandomTasksOfTheSpecsRanges) {
  // Workspaces anywhere in [0.05, 0.4] m (at least 0.1 high, the spec's requirement for pick
  // and pick_and_place), one cube or two, every goal.
  Rng rng(3);
  int successes = 0;
  const int tasks = 30;
  for (int i = 0; i < tasks; ++i) {
    const double l = rng.uniform(0.05, 0.4), w = rng.uniform(0.05, 0.4), h = rng.uniform(0.1, 0.4);
    const int objects = 1 + int(rng.below(2));
    const auto goal = static_cast<Goal>(rng.below(3));
    const auto task = pick_place_task(goal_name(goal), l, w, h, objects);
    auto e = make(kPanda, task);
    const bool ok = scripted_episode(*e, goal, std::uint64_t(i));
    EXPECT_TRUE(ok) << task.describe() << ": " << e->state_json().dump();
    successes += ok;
  }
  EXPECT_GE(successes, tasks * 9 / 10);
}

// DOMAINS.md: a cube grasped with a closing command (a[3] <= -0.05) stays in the gripper
// through full-speed lifts and carries (a[0:3] at +-1) until the fingers open, as panda-gym's
// 170 N position-controlled fingers hold it. The whole grasp here uses the weakest closing
// command, -0.05, from the open gripper on.
TEST(PandaEnv, AGraspWithTheWeakestClosingCommandHoldsThroughFullSpeedLiftsAndCarries) {
  auto e = make(kPanda, pick_place_task("pick_and_place", 0.3, 0.3, 0.2),
                Json{{"object", {0.0, 0.0}}, {"target", {0.1, 0.1, 0.2}}}, {{"max_steps", 500}});
  std::vector<float> obs(25);
  e->reset(0, obs);
  const double above[3] = {0.0, 0.0, 0.08}, at[3] = {0.0, 0.0, 0.02};
  drive(*e, above, 12, obs);
  drive(*e, at, 10, obs);
  ASSERT_LT(std::abs(obs[PandaEnv::kEffectorPos + 2] - 0.02F), 0.01F);
  for (int t = 0; t < 8; ++t) {  // close at -0.05: the width target 1 cm below the width
    const float close[4] = {0, 0, 0, -0.05F};
    e->step(close, obs);
  }
  ASSERT_LT(obs[PandaEnv::kWidth], 0.041F) << "the fingers did not close on the cube";
  auto held_offset = [&] {
    double d = 0;
    for (int i = 0; i < 3; ++i) {
      d = std::max<double>(
          d, std::abs(obs[PandaEnv::kObjectPos + i] - obs[PandaEnv::kEffectorPos + i]));
    }
    return d;
  };
  // Up at full speed, then across at full speed along each axis and diagonally, then down.
  const float moves[][4] = {{0, 0, 1, -0.05F},   {1, 0, 0, -0.05F},  {-1, 0, 0, -0.05F},
                            {0, 1, 0, -0.05F},   {0, -1, 0, -0.05F}, {1, 1, 0, -0.05F},
                            {-1, -1, 1, -0.05F}, {0, 0, -1, -0.05F}};
  double worst = 0;
  for (const auto& m : moves) {
    for (int t = 0; t < 5; ++t) {
      e->step(m, obs);
      worst = std::max(worst, held_offset());
    }
  }
  EXPECT_LT(worst, 0.015) << "the cube slid in (or out of) the fingers";
  EXPECT_TRUE(e->state_json()["held"].get<bool>());
  // Opened, the fingers let it go: it falls to the table.
  const float open[4] = {0, 0, 0, 1};
  for (int t = 0; t < 15; ++t) e->step(open, obs);
  EXPECT_LT(obs[PandaEnv::kObjectPos + 2], 0.025F);
  EXPECT_FALSE(e->state_json()["held"].get<bool>());
}

// Held starts (the HER paper's exploration aid, training episodes only): the cube starts between
// the pads at the effector; a closing command keeps it through a full-speed lift and carry, an
// opening one drops it; the layout records it and replays it.
TEST(PandaEnv, AHeldStartPutsTheCubeInTheGripperUntilTheFingersOpen) {
  const auto task = pick_place_task("pick_and_place", 0.3, 0.3, 0.2);
  auto e = make(kPanda, task);
  ASSERT_TRUE(e->has_held_start());
  e->set_held_start(1.0);
  std::vector<float> obs(25);
  e->reset(3, obs);
  ASSERT_TRUE(panda(e).held_at_start());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(obs[PandaEnv::kObjectPos + i], obs[PandaEnv::kEffectorPos + i], 0.002) << i;
  }
  EXPECT_NEAR(obs[PandaEnv::kWidth], 0.04, 0.002);
  EXPECT_EQ(e->layout_json()["object"], "held");
  const auto start = std::vector<float>(obs);
  const float moves[][4] = {{0, 0, 1, -0.05F}, {1, 0, 0, -0.05F}, {0, -1, 0, -0.05F}};
  for (const auto& m : moves) {
    for (int t = 0; t < 3; ++t) e->step(m, obs);
  }
  EXPECT_GT(obs[PandaEnv::kObjectPos + 2], 0.2F) << "the held cube did not come up";
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(obs[PandaEnv::kObjectPos + i], obs[PandaEnv::kEffectorPos + i], 0.015) << i;
  }
  EXPECT_TRUE(e->state_json()["held"].get<bool>());
  const float open[4] = {0, 0, 0, 1};
  for (int t = 0; t < 15; ++t) e->step(open, obs);
  EXPECT_LT(obs[PandaEnv::kObjectPos + 2], 0.025F) << "the opened fingers kept the cube";
  // The layout replays the held start.
  auto replay = make(kPanda, task, e->layout_json());
  std::vector<float> again(25);
  replay->reset(11, again);
  EXPECT_EQ(again, start);
  // A pick goal holds while the cube is held.
  auto pick = make(kPanda, pick_place_task("pick", 0.3, 0.3, 0.2));
  pick->set_held_start(1.0);
  pick->reset(3, obs);
  const float hold[4] = {0, 0, 0, -0.05F};
  EXPECT_TRUE(pick->step(hold, obs).success);
  EXPECT_THROW(e->set_held_start(1.5), Error);
  EXPECT_THROW(e->set_held_start(-0.1), Error);
  EXPECT_THROW(make(kPanda, task, Json{{"object", "grasped"}, {"target", {0.1, 0.1, 0.1}}}), Error);
}

// A held start is drawn with its probability from a stream of its own: every other episode,
// and the target of every episode, is what the env without held starts draws for that seed.
TEST(PandaEnv, HeldStartsComeAtTheirProbabilityAndChangeNothingElse) {
  const auto task = pick_place_task("pick_and_place", 0.3, 0.3, 0.2);
  auto plain = make(kPanda, task), aided = make(kPanda, task);
  aided->set_held_start(0.5);
  std::vector<float> a(25), b(25);
  int held = 0;
  const int n = 200;
  for (int seed = 0; seed < n; ++seed) {
    plain->reset(seed, a);
    aided->reset(seed, b);
    const bool h = panda(aided).held_at_start();
    held += h ? 1 : 0;
    if (!h) {
      ASSERT_EQ(a, b) << "seed " << seed;
    }
    for (int i = 0; i < 3; ++i) ASSERT_EQ(a[PandaEnv::kDesired + i], b[PandaEnv::kDesired + i]);
  }
  EXPECT_GT(held, 70);  // 100 expected; 70 and 130 are 4.2 standard deviations away
  EXPECT_LT(held, 130);
  aided->set_held_start(0.0);
  for (int seed = 0; seed < 20; ++seed) {
    aided->reset(seed, b);
    EXPECT_FALSE(panda(aided).held_at_start());
  }
}

// DOMAINS.md: repeated equal actions move the effector within 10% of 0.05 m * a per step, along
// each axis and both ways, with little motion across; the first two steps from rest excepted
// (they bring about 9.5 kg of effective hand mass up to 1.25 m/s under the 300 N force limit).
TEST(PandaEnv, RepeatedEqualActionsMoveTheEffectorAtTheCommandedSpeed) {
  auto e = make(kPanda, pick_place_task("reach", 0.4, 0.4, 0.4), nullptr, {{"max_steps", 5000}});
  const PandaEnv& p = panda(e);
  std::vector<float> obs(25);
  e->reset(1, obs);
  double worst_along = 0, worst_across = 0;
  int measured = 0;
  for (int axis = 0; axis < 3; ++axis) {
    for (float a : {1.0F, -1.0F, 0.5F, -0.5F}) {
      // From rest near the far side of the effector box along `axis`, the box's centre across.
      double from[3];
      for (int i = 0; i < 3; ++i)
        from[i] = 0.5 * (p.arm().effector_lo()[i] + p.arm().effector_hi()[i]);
      from[axis] = a > 0 ? p.arm().effector_lo()[axis] + 0.02 : p.arm().effector_hi()[axis] - 0.02;
      drive(*e, from, 25, obs);
      const float still[4] = {0, 0, 0, 1};
      for (int t = 0; t < 10; ++t) e->step(still, obs);
      const double room =
          a > 0 ? p.arm().effector_hi()[axis] - obs[axis] : obs[axis] - p.arm().effector_lo()[axis];
      // Steps whose target stays inside the box (a clipped one is not the commanded step).
      const int steps = static_cast<int>(room / (PandaArm::kMoveScale * std::abs(a))) - 1;
      ASSERT_GE(steps, 4) << axis;
      float act[4] = {0, 0, 0, 1};
      act[axis] = a;
      std::array<float, 3> prev{};
      for (int t = 0; t < steps; ++t) {
        std::copy(obs.begin(), obs.begin() + 3, prev.begin());
        e->step(act, obs);
        if (t < 2) continue;  // coming up to speed from rest
        ++measured;
        for (int i = 0; i < 3; ++i) {
          const double moved = obs[i] - prev[i];
          if (i == axis) {
            worst_along = std::max(worst_along, std::abs(moved / (PandaArm::kMoveScale * a) - 1.0));
          } else {
            worst_across = std::max(worst_across, std::abs(moved));
          }
        }
      }
    }
  }
  EXPECT_GT(measured, 40);
  EXPECT_LT(worst_along, 0.1) << "relative error of a step along the commanded axis";
  EXPECT_LT(worst_across, 0.005) << "m of motion across it in one step";
}

TEST(PandaEnv, TargetsAreOnTheTableThreeTimesInTen) {
  auto e = make(kPanda, pick_place_task("pick_and_place", 0.3, 0.3, 0.2));
  std::vector<float> obs(25);
  int table = 0;
  const int n = 2000;
  for (int seed = 0; seed < n; ++seed) {
    e->reset(static_cast<std::uint64_t>(seed), obs);
    const float z = obs[PandaEnv::kDesired + 2];
    ASSERT_GE(z, 0.02F);
    ASSERT_LE(z, 0.2F);
    table += z == static_cast<float>(PandaEnv::kCubeHalf);
  }
  // Binomial(2000, 0.3): sd 20.5; +-4 sd.
  EXPECT_NEAR(table, 0.3 * n, 82) << table << " of " << n;
}

TEST(PandaEnv, GoalFunctionsArePure) {
  const float a[3] = {0.1F, 0.0F, 0.02F};
  const float near[3] = {0.1F, 0.049F, 0.02F}, far[3] = {0.1F, 0.051F, 0.02F};
  auto pp = make(kPanda, pick_place_task("pick_and_place", 0.3, 0.3, 0.2));
  const env::GoalEnv& g = *env::as_goal_env(*pp);
  EXPECT_TRUE(g.is_success(a, near));
  EXPECT_FALSE(g.is_success(a, far));
  EXPECT_EQ(g.compute_reward(a, near), 1.0F);
  EXPECT_EQ(g.compute_reward(a, far), -1.0F);
  // pick: as high as the desired goal, wherever it is across.
  auto pick = make(kPanda, pick_place_task("pick", 0.3, 0.3, 0.2));
  const env::GoalEnv& gp = *env::as_goal_env(*pick);
  const float lifted[3] = {0.3F, -0.2F, 0.07F}, desired[3] = {0.0F, 0.0F, 0.07F};
  const float low[3] = {0.0F, 0.0F, 0.069F};
  EXPECT_TRUE(gp.is_success(lifted, desired));
  EXPECT_FALSE(gp.is_success(low, desired));
  // Options change the rewards.
  auto custom = make(kPanda, pick_place_task("reach", 0.3, 0.3, 0.2), nullptr,
                     {{"goal_reward", 0}, {"step_reward", -2}});
  EXPECT_EQ(env::as_goal_env(*custom)->compute_reward(a, a), 0.0F);
  EXPECT_EQ(env::as_goal_env(*custom)->compute_reward(a, far), -2.0F);
}

TEST(PandaEnv, ATargetAtTheCubesStartHoldsFromTheFirstStep) {
  auto e = make(kPanda, pick_place_task("pick_and_place", 0.3, 0.3, 0.2),
                Json{{"object", {0.1, 0.1}}, {"target", {0.1, 0.1, 0.02}}});
  std::vector<float> obs(25);
  e->reset(0, obs);
  const float still[4] = {0, 0, 0, 0};
  const auto r = e->step(still, obs);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.reward, 1.0F);
  EXPECT_FALSE(r.terminated) << "HF episodes run their 50 steps";
}

TEST(PandaEnv, ResetRestoresEverything) {
  const auto task = pick_place_task("pick_and_place", 0.3, 0.3, 0.2, 2);
  auto fresh = make(kPanda, task), used = make(kPanda, task);
  std::vector<float> a(25), b(25);
  // Mess up `used`: a random episode with the gripper closing on things.
  Rng rng(4);
  used->reset(99, b);
  for (int t = 0; t < 37; ++t) {
    float act[4];
    for (float& v : act) v = static_cast<float>(rng.uniform(-1.0, 1.0));
    used->step(act, b);
  }
  fresh->reset(7, a);
  used->reset(7, b);
  ASSERT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0);
  for (int t = 0; t < 50; ++t) {
    float act[4];
    for (float& v : act) v = static_cast<float>(rng.uniform(-1.0, 1.0));
    const auto ra = fresh->step(act, a), rb = used->step(act, b);
    ASSERT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0) << "step " << t;
    ASSERT_EQ(ra.reward, rb.reward);
  }
}

TEST(PandaEnv, LayoutsAreChecked) {
  const auto two = pick_place_task("pick", 0.2, 0.2, 0.2, 2);
  const Json ok = {{"object", {0.0, 0.0}}, {"distractor", {0.05, 0.0}}, {"target", {0, 0, 0.1}}};
  EXPECT_NO_THROW(make(kPanda, two, ok));
  for (const Json& bad :
       {Json{{"object", {0.0, 0.0}}, {"target", {0, 0, 0.1}}},  // no distractor
        Json{{"object", {0.0, 0.0}},
             {"distractor", {0.03, 0.03}},
             {"target", {0, 0, 0.1}}},  // overlap
        Json{{"object", {0.2, 0.0}}, {"distractor", {-0.1, 0.0}}, {"target", {0, 0, 0.1}}},
        Json{{"object", {0.0, 0.0}}, {"distractor", {0.1, 0.0}}, {"target", {0, 0, 0.3}}},
        Json{{"object", {0.0, 0.0}}, {"distractor", {0.1, 0.0}}, {"target", {0, 0}}},
        Json{{"object", {0.0, 0.0}}, {"distractor", {0.1, 0.0}}, {"target", {0, 0, 0.1}}, {"x", 1}},
        Json{{"object", {"a", 0.0}}, {"distractor", {0.1, 0.0}}, {"target", {0, 0, 0.1}}}}) {
    EXPECT_THROW(make(kPanda, two, bad), Error) << bad.dump();
    EXPECT_FALSE(env::can_build(kPanda, two, {{}, bad})) << bad.dump();
  }
  EXPECT_THROW(make(kPanda, pick_place_task("pick", 0.2, 0.2, 0.2, 1), ok), Error)
      << "a distractor in a 1-cube task";
  // A floor too small for chance placement still places two cubes apart.
  auto tiny = make(kPanda, pick_place_task("pick", 0.05, 0.05, 0.05, 2));
  std::vector<float> obs(25);
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    tiny->reset(seed, obs);
    const Json l = tiny->layout_json();
    const double dx = l["object"][0].get<double>() - l["distractor"][0].get<double>();
    const double dy = l["object"][1].get<double>() - l["distractor"][1].get<double>();
    EXPECT_GE(std::max(std::abs(dx), std::abs(dy)), 0.045) << l.dump();
  }
}

// MuJoCo allocates through mju_malloc, which calls mju_user_malloc when it is set.
std::atomic<long long> g_mujoco_mallocs{0};
// Aligned as MuJoCo's own allocator aligns: mj_makeData lays out its arena from the address it
// gets, and mj_copyData refuses two mjData whose arenas were laid out differently.
void* counting_malloc(std::size_t n) {
  g_mujoco_mallocs.fetch_add(1, std::memory_order_relaxed);
  return std::aligned_alloc(64, (n + 63) / 64 * 64);
}

TEST(PandaEnv, StepsAllocateNothingInMujoco) {
  auto e = make(kPanda, pick_place_task("pick_and_place", 0.4, 0.4, 0.4, 2));
  PandaEnv& p = panda(e);
  std::vector<float> obs(25);
  Rng rng(6);
  e->reset(0, obs);
  mju_user_malloc = counting_malloc;
  mju_user_free = std::free;
  std::uint64_t episode = 0;
  for (int t = 0; t < 2000; ++t) {
    float a[4];
    for (float& v : a) v = static_cast<float>(rng.uniform(-1.0, 1.0));
    if (e->step(a, obs).done()) e->reset(++episode, obs);
  }
  const long long in_env = g_mujoco_mallocs.load();
  // Bare mj_step on a copy of the env's state, the same model.
  const mjModel* m = p.panda().model;
  mjData* d = mj_makeData(m);  // allocates: before counting
  const long long before_bare = g_mujoco_mallocs.load();
  mj_copyData(d, m, p.data());
  for (int t = 0; t < 20000; ++t) mj_step(m, d);
  const long long in_bare = g_mujoco_mallocs.load() - before_bare;
  mju_user_malloc = nullptr;
  mju_user_free = nullptr;
  mj_deleteData(d);
  EXPECT_EQ(in_env, 0) << "mallocs in 2000 env steps (40000 mj_step)";
  EXPECT_EQ(in_bare, 0) << "mallocs in 20000 bare mj_step";
  EXPECT_GT(before_bare, 0) << "the counter sees MuJoCo's allocations (mj_makeData)";
}

}  // namespace
}  // namespace lfgen::domains::pick_place
