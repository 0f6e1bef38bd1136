// PandaArm: the Franka Panda's controller in panda_pick_place's scene (panda.xml, panda_model.h),
// apart from the task, as panda-gym's Robot (robots/panda.py: set_action, get_obs) is apart from
// its Task. It holds the arm's kinematics, IK, start posture, torque control and the fingers'
// commands; PandaEnv (panda_env.h) owns the simulation and the task (goals, reward, cubes,
// target) and drives the arm through this interface.
//
// Frame and units: the scene's world frame (metres, radians, seconds; panda_env.h): the origin is
// the centre of the workspace's floor on the table top, x away from the robot, z up. The effector
// is the hand's site `tcp`, between the fingertip pads.
//
// Action (4 floats in [-1, 1], set_action()), one every kSubsteps MuJoCo steps (20 of 2 ms):
//   a[0:3]  effector displacement kMoveScale (0.05 m) * a[0:3] from the effector's current
//           position, the target then clipped to the effector box given at construction
//   a[3]    finger width target = current width + kWidthScale (0.2 m) * a[3], clipped to
//           [0, kMaxWidth]
// The effector is driven through damped least-squares IK on the site's Jacobian (mj_jacSite,
// panda_ik.h), gripper down at a fixed yaw (fingers closing along y): kIkIterations (3) IK steps
// from the current posture, each from the last's kinematics, give the joints' goal (at most
// 0.2 rad a joint, 0.05 rad inside the limits). The joints follow a ramp to it over the 40 ms
// under computed-torque control (each joint a critically damped spring, omega 100 rad/s, about
// the ramp, its speed fed forward; tau = M qdd + bias, so gravity is compensated), so that
// repeated equal actions move the effector by the commanded step. The torques are scaled down
// together so that the hand's force stays under kMaxForce (300 N; kMaxBrake, 2 kN, for braking),
// no joint heads into a limit faster than it can stop, and every joint stays within its torque
// limit. The fingers are position servos (kp 4000 N/m, +-70 N, damping 150: panda.xml) with
// stiff contacts, so that a closing command of any size (a[3] <= -0.05) holds a cube through
// full-speed lifts and carries.
//
// Observation (get_obs(), kObsSize = 7 floats; panda-gym's robot part):
//   [0, 3)  effector position (m)   [3, 6)  effector velocity (m/s, J qvel)
//   6       finger width (m: the two finger joints' sum, clipped to [0, kMaxWidth], since
//           MuJoCo's joint limits are soft by a millimetre)
//
// Start: the constructor solves, once, the posture that puts the effector at the given start
// point with the gripper pointing down (kinematic IK from the home pose, kHomePose); reset()
// puts the arm in it with the fingers open.
//
// Simulation: the arm works on the mjData it is given (the env's, which must outlive it) and
// the shared model. The caller owns the episode's full restore (mj_resetData) and mj_forward;
// set_action() runs the MuJoCo steps itself (mj_step1 / control / mj_step2, kSubsteps times).
// Allocation: the constructor sizes every scratch buffer; reset(), set_fingers(),
// update_jacobian(), set_action() and get_obs() allocate nothing (nor does MuJoCo in them: its
// mj_step works in the arena mj_makeData preallocated).
//
// Differences from panda-gym's Panda (robots/panda.py, read at commit 10c4d8a):
//   control     three DLS IK steps into computed-torque joint control with force and torque
//               limits (above); panda-gym: PyBullet's iterative IK into position motors
//               (87/12/120 N m). DOMAINS.md asks for "IK into joint position actuators":
//               MuJoCo's position servos that track within 10% of the commanded step press a
//               finger on a cube hard enough to sink it 2 cm into the table (soft contacts),
//               while ones soft enough not to fall 20-30% short; the force-limited torque
//               controller does both. Repeated equal actions move the effector 0.99-1.01 x
//               0.05 m * a per step once up to speed (the first two steps from rest bring about
//               9.5 kg of effective hand mass to 1.25 m/s; panda_env_test.cc measures it).
//               Torque limits 174 N m (joints 1-4) and 24 N m (5-7), twice Franka's: this
//               model's stretched arm at the largest workspace's far side needs more than 87 N m
//               at the shoulder to move
//   fingers     position servos kp 4000 N/m, +-70 N; panda-gym: 170 N motors
//   effector    targets clipped to the box given (PandaEnv: the workspace plus 5 cm,
//               z >= 0.02); panda-gym clips z >= 0 only
// Shared: the 0.05 m and 0.2 m action scales, the observation's layout.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "domains/pick_place/panda_ik.h"
#include "domains/pick_place/panda_model.h"

struct mjData_;
typedef struct mjData_ mjData;  // NOLINT: MuJoCo's own spelling

namespace lfgen::domains::pick_place {

class PandaArm {
 public:
  static constexpr int kActionSize = 4;
  // Observation offsets (get_obs()).
  static constexpr int kObsSize = 7, kEffectorPos = 0, kEffectorVel = 3, kWidth = 6;
  static constexpr double kMoveScale = 0.05;  // m per unit action
  static constexpr double kWidthScale = 0.2;  // m per unit action
  static constexpr double kMaxWidth = 0.08;   // m, both fingers
  static constexpr int kSubsteps = 20;        // MuJoCo steps per action
  // The controller (control()): IK iterations per action; the joints' tracking, omega
  // 100 rad/s critically damped (1/s^2, 1/s); the hand's force limit (N) and the largest
  // inertia the limit assumes the hand to have (kg).
  static constexpr int kIkIterations = 3;
  static constexpr double kStiffness = 1e4, kDamping = 200.0;
  static constexpr double kMaxForce = 300.0, kMaxHandMass = 100.0;
  // Braking (N) may be stronger, at hand speeds above kBrakeSpeed (m/s).
  static constexpr double kMaxBrake = 2000.0, kBrakeSpeed = 0.05;
  // A joint brakes for its limit once stopping before it needs this much (rad/s^2).
  static constexpr double kLimitDeceleration = 20.0;

  // The arm of `pm`'s scene working on `d` (not owned; it must outlive the arm). Action targets
  // are clipped to the effector box [box_lo, box_hi] (m, per axis); the start posture puts the
  // effector at `start` (m; a point well inside the arm's reach, else an LFGEN_CHECK fails).
  // Solving it leaves `d` in an unspecified state: reset the simulation before an episode.
  PandaArm(const PandaModel& pm, mjData* d, const std::array<double, 3>& box_lo,
           const std::array<double, 3>& box_hi, const std::array<double, 3>& start);
  PandaArm(const PandaArm&) = delete;
  PandaArm& operator=(const PandaArm&) = delete;

  // After the caller's mj_resetData: the arm's joints in the start posture, the fingers open
  // (kMaxWidth), the joints' torques zero (set_action sets them every MuJoCo step). The caller
  // runs mj_forward before the kinematics are read.
  void reset();
  // Both fingers at `each` (m, one finger's opening, 0..kMaxWidth / 2), commanded to stay there
  // (a held start's grip). The caller runs mj_forward.
  void set_fingers(double each);
  // After the caller's mj_forward: the effector's Jacobian that get_obs() reads.
  void update_jacobian();
  // One action (above): the fingers' and the effector's targets, the IK, then kSubsteps MuJoCo
  // steps along the ramp under control(); the kinematics and Jacobian are those of the state it
  // ends in. Fails an LFGEN_CHECK if MuJoCo reset a simulation whose accelerations blew up.
  void set_action(std::span<const float> action);
  // The arm's observation (above): writes kObsSize floats, from the kinematics and the
  // Jacobian of the last update_jacobian() or set_action().
  void get_obs(std::span<float> obs) const;

  // The effector's position (3 doubles, m, world), as of the simulation's last kinematics.
  const double* effector() const;
  // The effector box (lo, hi per axis) that action targets are clipped to.
  const std::array<double, 3>& effector_lo() const { return box_lo_; }
  const std::array<double, 3>& effector_hi() const { return box_hi_; }
  // The posture the arm starts in (rad).
  const std::array<double, kArmJoints>& start_posture() const { return q_start_; }

 private:
  void solve_start_posture(const std::array<double, 3>& start);
  // Position-dependent quantities and the effector's Jacobian for the current qpos.
  void update_kinematics();
  // One IK step from the current posture towards an effector position (at the fixed
  // orientation): writes the joints' change dq, returns the squared 6D error it started from.
  double ik_step(const DlsIk& ik, const double* target, double* dq) const;
  // The arm's joint torques (ctrl) for one MuJoCo step, after mj_step1: the joints towards
  // `reference` (rad) moving at `speed` (rad/s), the hand's force limited (kMaxForce).
  void control(const double* reference, const double* speed);

  // Constant after construction.
  const PandaModel* pm_ = nullptr;
  mjData* d_ = nullptr;
  std::array<double, 3> box_lo_{}, box_hi_{};
  std::array<double, kArmJoints> q_start_{};
  std::array<double, kArmJoints> q_lo_{}, q_hi_{};  // the IK's limits: the joints' less a margin

  // Scratch, sized once.
  std::vector<double> jacp_, jacr_;          // 3 x nv each, for the current qpos
  std::vector<double> jac_, minv_jt_;        // 3 x nv each: control()'s scratch
  std::vector<double> qdd_, tau_;            // nv each: control()'s scratch
  std::array<double, kArmJoints> q_goal_{};  // this step's IK goal
  DlsIk ik_;
};

}  // namespace lfgen::domains::pick_place
