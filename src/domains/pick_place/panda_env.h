// panda_pick_place: the pick-and-place domain's HF env, a Franka Panda arm on a table simulated
// by MuJoCo (DOMAINS.md, "Pick-and-place domain", HF). A goal-conditioned env (env/goal_env.h).
//
// Frame (metres): the origin is the centre of the workspace's floor on the table top, x points
// away from the robot (whose base stands at x = -0.5), z up. The workspace is the box
// [-L/2, L/2] x [-W/2, W/2] x [0, H] (L, W, H: the task's wall.length, width, height, each in
// [0.05, 0.4]). The scene (panda.xml, panda_model.h) is a Panda written from its published DH
// parameters, a table, 4 cm cubes (0.1 kg) and the target (a site that nothing touches).
//
// Action (Box [-1, 1]^4), one every 0.04 s (20 MuJoCo steps of 2 ms), the arm's (panda_arm.h):
//   a[0:3]  effector displacement 0.05 m * a[0:3] from the effector's current position, the
//           target then clipped to the effector box: the workspace plus 0.05 m on x and y and
//           above, and z >= 0.02 (the height of a cube's centre, so that the fingertips clear
//           the table)
//   a[3]    finger width target = current width + 0.2 m * a[3], clipped to [0, 0.08] m
// The effector (the hand's site `tcp`, between the fingertip pads) is driven through IK into
// force-limited computed-torque control, and the fingers are position servos that hold a cube
// through full-speed lifts and carries: panda_arm.h describes the controller.
//
// Observation (25 floats; panda-gym's layout, then the goals):
//   [0, 3)    effector position (m)               [3, 6)    effector velocity (m/s)
//   6         finger width (m: the two finger joints' sum, clipped to their range 0..0.08,
//             since MuJoCo's joint limits are soft by a millimetre)
//   [7, 10)   cube position (m)                    [10, 13)  cube orientation: Euler angles
//             roll, pitch, yaw (rad), R = Rz(yaw) Ry(pitch) Rx(roll), as PyBullet's
//             getEulerFromQuaternion; roll, yaw in [-pi, pi], pitch in [-pi/2, pi/2]
//   [13, 16)  cube linear velocity (m/s, world)    [16, 19)  cube angular velocity (rad/s, world)
//   [19, 22)  achieved goal                        [22, 25)  desired goal
// The distractor is not observed. Declared bounds: positions +-2 m, velocities +-20 m/s,
// angular velocities +-200 rad/s, angles +-pi, width [0, 0.1].
//
// Goals (achieved goal; desired goal; holds when):
//   reach           effector position; cube position; |a - d| < 0.05 m
//   pick            cube position; the cube's start + (0, 0, 0.05); a_z >= d_z (lifted 5 cm:
//                   the cube can be that high only in the gripper, or flying)
//   pick_and_place  cube position; target position; |a - d| < 0.05 m
// Reward: goal_reward (+1) at a step where the goal holds, step_reward (-1) otherwise; computed
// by compute_reward() from the goals in the observation, so a relabelled transition gets the
// same reward as a real one. Episodes never terminate; they are truncated after max_steps (50)
// and succeed when the goal holds at the last step (StepResult::success: the goal holds now).
//
// Placement (every draw from the episode's seed): the cube's centre uniform over the
// workspace's floor ([-L/2, L/2] x [-W/2, W/2], resting on the table, unrotated); the
// distractor likewise, at least 4.5 cm from the cube along x or y (after 64 rejected draws, the
// two go to opposite corners); the target uniform over [-L/2, L/2] x [-W/2, W/2] x [0.02, H],
// then, with probability 0.3 (a further uniform draw), on the table: z = 0.02, the height of a
// resting cube's centre (panda-gym's rule: a push can place the cube at those targets).
// The arm starts in the posture that puts the effector at (0, 0, min(0.15, H + 0.05)), gripper
// pointing down and open; the posture is solved once when the env is built.
// Held start (set_held_start(p), training episodes only: env/env.h): with probability p (a draw
// from its own stream of the episode's seed, so the layout's draws are unchanged) the cube
// starts between the fingertip pads at the effector, the fingers on its faces, instead of on
// the table; the distractor and the target are drawn as always. The hand does not squeeze until
// the first action's closing command: the agent still has to hold the cube. A pick goal is then
// the start's height over the table (the effector's x, y at z = 0.07), which holds while the
// cube is held.
//
// Fixed layouts (EnvOptions.layout, the form of Env::layout_json()), metres:
//   {"object": [x, y] or "held", "distractor": [x, y] or null, "target": [x, y, z]}
// the cubes inside the workspace's floor, no closer than 4 cm along both x and y, the target
// inside the workspace (z in [0.02, H]); "distractor" required with 2 cubes, null or absent
// with one; "object": "held" starts the cube in the gripper (held start, above).
//
// Differences from panda-gym's PandaPickAndPlace (the paper's HF env; panda_gym/envs/tasks/
// pick_and_place.py and robots/panda.py, read at commit 10c4d8a):
//   simulator   MuJoCo 2.2 with this arm written from the DH parameters (capsules and boxes);
//               panda-gym: PyBullet with Franka's URDF and meshes
//   arm         the controller, the fingers and the effector's clip: panda_arm.h lists them
//               (DLS IK into force-limited computed-torque control, not PyBullet's IK into
//               position motors; finger servos of +-70 N, not 170 N motors; targets kept in the
//               workspace plus 5 cm and z >= 0.02, not z >= 0 only)
//   scene       a floor 0.75 m below the table top: a cube that the hand strikes at full speed
//               can leave the table, and lies there (panda-gym's falls to its plane too)
//   cube        0.1 kg, pads' friction 1.5; panda-gym: 1 kg, fingers' lateral friction 1.0
//   target      z in [0.02, H] before the table draw; panda-gym: 0.02 + [0, 0.2] (H = 0.2 is
//               the target task's, so [0.02, 0.2] against [0.02, 0.22]); the cube is drawn
//               before the target (panda-gym: the goal first)
//   start       the effector at (0, 0, min(0.15, H + 0.05)); panda-gym: its neutral joints.
//               Held starts (off unless the trainer sets them) are the HER paper's, which
//               panda-gym and baselines do not have
//   reward      +1 / -1 (the paper's); panda-gym's sparse reward is 0 / -1
// Shared: 50 steps of 0.04 s, 5 cm success radius, 0.05 m and 0.2 m action scales, the
// observation's layout, targets on the table with probability 0.3, a grasp that holds.
//
// Options: max_steps (50), step_reward (-1), goal_reward (1).
// Allocation: reset() and step() allocate nothing; MuJoCo's mj_step works in the arena that
// mj_makeData preallocated (panda_env_test.cc counts MuJoCo's mallocs, alloc_test.cc our news).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "domains/pick_place/panda_arm.h"
#include "domains/pick_place/panda_model.h"
#include "domains/pick_place/pick_place.h"
#include "env/goal_env.h"
#include "env/registry.h"

struct mjData_;
typedef struct mjData_ mjData;  // NOLINT: MuJoCo's own spelling

namespace lfgen::domains::pick_place {

class PandaEnv final : public env::GoalEnv {
 public:
  static constexpr const char* kName = "panda_pick_place";
  static constexpr int kObsSize = 25;
  static constexpr int kActionSize = PandaArm::kActionSize;
  static constexpr SizeLimits kSizeLimits{0.05, 0.4, false, "m"};
  // Observation offsets.
  static constexpr int kEffectorPos = 0, kEffectorVel = 3, kWidth = 6, kObjectPos = 7,
                       kObjectEuler = 10, kObjectVel = 13, kObjectAngVel = 16, kAchieved = 19,
                       kDesired = 22, kGoalSize = 3;
  static_assert(kEffectorPos == PandaArm::kEffectorPos && kEffectorVel == PandaArm::kEffectorVel &&
                    kWidth == PandaArm::kWidth && kObjectPos == PandaArm::kObsSize,
                "the observation starts with the arm's (PandaArm::get_obs)");
  // The task's geometry (DOMAINS.md); the arm's scales and controller are PandaArm's.
  static constexpr double kMargin = 0.05;                 // effector box beyond the workspace, m
  static constexpr double kCubeHalf = 0.02;               // m
  static constexpr double kMinEffectorZ = 0.02;           // m
  static constexpr double kGoalDistance = 0.05;           // m
  static constexpr double kLift = 0.05;                   // m
  static constexpr double kTableTargetProbability = 0.3;  // panda-gym's

  // Registry entry: name, doc, options, make, can_build.
  static env::EnvInfo info();

  // `options` resolved. Throws lfgen::Error on a bad layout.
  PandaEnv(const PickPlaceTask& task, const std::map<std::string, double>& options,
           const Json& layout);
  ~PandaEnv() override;
  PandaEnv(const PandaEnv&) = delete;
  PandaEnv& operator=(const PandaEnv&) = delete;

  const env::Space& observation_space() const override { return obs_space_; }
  const env::Space& action_space() const override { return act_space_; }
  void reset(std::uint64_t seed, std::span<float> obs) override;
  env::StepResult step(std::span<const float> action, std::span<float> obs) override;
  int episode_steps() const override { return steps_; }
  int max_episode_steps() const override { return max_steps_; }
  Json state_json() const override;
  Json layout_json() const override;
  void draw(env::Canvas& canvas, bool beams) const override;
  // Top and side views (cairo), then MuJoCo's own perspective picture where an offscreen
  // OpenGL context can be made (panda_render.h), else a line saying why.
  env::WorldBox world_box() const override;

  env::GoalLayout goal_layout() const override { return {kAchieved, kDesired, kGoalSize}; }
  float compute_reward(std::span<const float> achieved,
                       std::span<const float> desired) const override;
  bool is_success(std::span<const float> achieved, std::span<const float> desired) const override;
  // Held start (above): p in [0, 1], else lfgen::Error.
  bool has_held_start() const override { return true; }
  void set_held_start(double probability) override;
  // Whether this episode started with the cube in the gripper.
  bool held_at_start() const { return layout_.held; }

  // For tests and benchmarks: the shared model, this env's simulation state and its arm (the
  // effector box, the start posture).
  const PandaModel& panda() const { return *pm_; }
  const mjData* data() const { return d_.get(); }
  const PandaArm& arm() const { return arm_; }

 private:
  struct DataDeleter {
    void operator()(mjData* d) const;
  };
  struct Layout {
    std::array<double, 2> object{}, distractor{};  // object: unused when held
    std::array<double, 3> target{};
    bool held = false;  // the cube starts in the gripper
  };

  static Layout parse_layout(const Json& j, const PickPlaceTask& task);
  Layout draw_layout(std::uint64_t seed) const;
  void write_obs(std::span<float> obs) const;
  TwoViews views() const;

  // Constant after construction.
  PickPlaceTask task_;
  const PandaModel* pm_ = nullptr;
  int max_steps_ = 50;
  float step_reward_ = -1.0F, goal_reward_ = 1.0F;
  env::Space obs_space_, act_space_;
  bool fixed_ = false;
  Layout fixed_layout_;
  double held_start_ = 0.0;  // set_held_start's probability

  // Episode state: the simulation (the arm works on it too), and what the goals need.
  std::unique_ptr<mjData, DataDeleter> d_;
  PandaArm arm_;                     // after d_, which it steps
  std::array<double, 3> desired_{};  // the desired goal (pick: start + lift; else the target)
  Layout layout_;                    // this episode's start
  int steps_ = 0;
  bool done_ = true;
};

}  // namespace lfgen::domains::pick_place
