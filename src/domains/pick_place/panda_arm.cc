#include "domains/pick_place/panda_arm.h"

#include <algorithm>
#include <cmath>

#include <mujoco/mujoco.h>

#include "base/error.h"

namespace lfgen::domains::pick_place {
namespace {

// The hand's orientation: z down, y along -y of the world (the fingers close along y), x along
// x: the orientation the home pose has, so the IK never turns the wrist round.
constexpr double kHandDown[9] = {1, 0, 0, 0, -1, 0, 0, 0, -1};
constexpr double kJointMargin = 0.05;  // rad: IK targets stay this far inside the limits

}  // namespace

PandaArm::PandaArm(const PandaModel& pm, mjData* d, const std::array<double, 3>& box_lo,
                   const std::array<double, 3>& box_hi, const std::array<double, 3>& start)
    : pm_(&pm), d_(d), box_lo_(box_lo), box_hi_(box_hi) {
  LFGEN_CHECK(d_ != nullptr);
  for (int k = 0; k < kArmJoints; ++k) {
    q_lo_[k] = pm_->q_lo[k] + kJointMargin;
    q_hi_[k] = pm_->q_hi[k] - kJointMargin;
  }
  const mjModel* m = pm_->model;
  jacp_.assign(3 * std::size_t(m->nv), 0.0);
  jacr_.assign(3 * std::size_t(m->nv), 0.0);
  jac_.assign(3 * std::size_t(m->nv), 0.0);
  minv_jt_.assign(3 * std::size_t(m->nv), 0.0);
  qdd_.assign(std::size_t(m->nv), 0.0);
  tau_.assign(std::size_t(m->nv), 0.0);
  solve_start_posture(start);
}

void PandaArm::update_kinematics() {
  const mjModel* m = pm_->model;
  mj_kinematics(m, d_);
  mj_comPos(m, d_);
  update_jacobian();
}

void PandaArm::update_jacobian() {
  mj_jacSite(pm_->model, d_, jacp_.data(), jacr_.data(), pm_->tcp_site);
}

const double* PandaArm::effector() const {
  return d_->site_xpos + 3 * pm_->tcp_site;
}

double PandaArm::ik_step(const DlsIk& ik, const double* target, double* dq) const {
  const mjModel* m = pm_->model;
  const mjData* d = d_;
  double jac[6 * kArmJoints], err[6];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < kArmJoints; ++c) {
      jac[r * kArmJoints + c] = jacp_[std::size_t(r) * m->nv + c];
      jac[(r + 3) * kArmJoints + c] = jacr_[std::size_t(r) * m->nv + c];
    }
  }
  const double* p = d->site_xpos + 3 * pm_->tcp_site;
  for (int i = 0; i < 3; ++i) err[i] = target[i] - p[i];
  orientation_error(d->site_xmat + 9 * pm_->tcp_site, kHandDown, err + 3);
  ik.solve(jac, err, d->qpos, q_start_.data(), q_lo_.data(), q_hi_.data(), dq);
  double squared = 0.0;
  for (double e : err) squared += e * e;
  return squared;
}

void PandaArm::solve_start_posture(const std::array<double, 3>& start) {
  // Kinematic IK from the home pose to the start point, once per arm: many small undamped steps.
  const mjModel* m = pm_->model;
  mjData* d = d_;
  mj_resetData(m, d);
  std::copy(kHomePose.begin(), kHomePose.end(), d->qpos);
  std::copy(kHomePose.begin(), kHomePose.end(), q_start_.begin());
  DlsIk solver;
  solver.damping = 1e-3;
  solver.nullspace_gain = 0.0;
  solver.max_step = 0.1;
  double err = 1.0;
  for (int it = 0; it < 500 && err > 1e-20; ++it) {
    update_kinematics();
    double dq[kArmJoints];
    err = ik_step(solver, start.data(), dq);
    for (int k = 0; k < kArmJoints; ++k) d->qpos[k] += dq[k];
  }
  LFGEN_CHECK(err < 1e-12);  // within a micrometre: the start lies well inside the reach
  std::copy(d->qpos, d->qpos + kArmJoints, q_start_.begin());
}

void PandaArm::reset() {
  mjData* d = d_;
  std::copy(q_start_.begin(), q_start_.end(), d->qpos);
  d->qpos[kArmJoints] = d->qpos[kArmJoints + 1] = kMaxWidth / 2;
  std::fill(d->ctrl, d->ctrl + kArmJoints, 0.0);  // torques: control() sets them every step
  d->ctrl[kArmJoints] = d->ctrl[kArmJoints + 1] = kMaxWidth / 2;
}

void PandaArm::set_fingers(double each) {
  d_->qpos[kArmJoints] = d_->qpos[kArmJoints + 1] = each;
  d_->ctrl[kArmJoints] = d_->ctrl[kArmJoints + 1] = each;
}

void PandaArm::set_action(std::span<const float> action) {
  LFGEN_CHECK(static_cast<int>(action.size()) == kActionSize);
  const mjModel* m = pm_->model;
  mjData* d = d_;
  // Effector target, IK into the arm's joints; the fingers' width target.
  const double* p = d->site_xpos + 3 * pm_->tcp_site;
  double target[3];
  for (int i = 0; i < 3; ++i) {
    target[i] = std::clamp(p[i] + kMoveScale * action[i], box_lo_[i], box_hi_[i]);
  }
  const double width = d->qpos[kArmJoints] + d->qpos[kArmJoints + 1];
  const double width_target = std::clamp(width + kWidthScale * action[3], 0.0, kMaxWidth);
  d->ctrl[kArmJoints] = d->ctrl[kArmJoints + 1] = width_target / 2;
  // The joints' goal: a few IK steps from the current posture, each from the kinematics of the
  // last (as PyBullet's calculateInverseKinematics iterates), so that the goal posture puts the
  // effector at the target. One linearised step leaves a second-order error (a 5 cm step along
  // x sagged ~4 mm in z) that the next action, relative to where the effector is, would not
  // undo: it drifted.
  double q_now[kArmJoints];
  std::copy(d->qpos, d->qpos + kArmJoints, q_now);
  std::copy(q_now, q_now + kArmJoints, q_goal_.begin());
  for (int it = 0; it < kIkIterations; ++it) {
    if (it > 0) {
      std::copy(q_goal_.begin(), q_goal_.end(), d->qpos);
      update_kinematics();
    }
    double dq[kArmJoints];
    ik_step(ik_, target, dq);
    for (int k = 0; k < kArmJoints; ++k) q_goal_[k] += dq[k];
  }
  std::copy(q_now, q_now + kArmJoints, d->qpos);  // mj_step1 recomputes the kinematics from it
  // No joint moves more than one IK step's max_step in an action, whatever the iterations
  // added: near the folded elbow's singularity they would spin joints 1 and 3 against each
  // other at 15 rad/s.
  double largest = 0.0;
  for (int k = 0; k < kArmJoints; ++k) largest = std::max(largest, std::abs(q_goal_[k] - q_now[k]));
  if (largest > ik_.max_step) {
    const double f = ik_.max_step / largest;
    for (int k = 0; k < kArmJoints; ++k) q_goal_[k] = q_now[k] + f * (q_goal_[k] - q_now[k]);
  }
  // The joints follow a straight ramp from the posture to the goal over the action's 40 ms, at
  // the ramp's speed (fed forward, so that repeated equal actions move the hand by the
  // commanded step rather than a lagging fraction of it).
  const double duration = kSubsteps * m->opt.timestep;
  double speed[kArmJoints];
  for (int k = 0; k < kArmJoints; ++k) speed[k] = (q_goal_[k] - q_now[k]) / duration;
  for (int s = 0; s < kSubsteps; ++s) {
    mj_step1(m, d);  // positions, velocities, the mass matrix and the bias forces of now
    const double f = static_cast<double>(s) / kSubsteps;
    double reference[kArmJoints];
    for (int k = 0; k < kArmJoints; ++k) reference[k] = q_now[k] + f * (q_goal_[k] - q_now[k]);
    control(reference, speed);
    mj_step2(m, d);
  }
  // MuJoCo resets a simulation whose accelerations blew up: a bug in panda.xml or the control.
  LFGEN_CHECK(d->warning[mjWARN_BADQACC].number == 0);
  update_kinematics();
}

void PandaArm::control(const double* reference, const double* speed) {
  const mjModel* m = pm_->model;
  mjData* d = d_;
  const int nv = m->nv;
  // Computed torque: each joint a critically damped unit-mass spring about the moving
  // reference, tau = M qdd + bias (gravity, Coriolis), as the real arm's torque controller does.
  double* qdd = qdd_.data();  // nv: zero past the arm
  for (int k = 0; k < kArmJoints; ++k) {
    qdd[k] = kStiffness * (reference[k] - d->qpos[k]) + kDamping * (speed[k] - d->qvel[k]);
    // A joint heading for a limit so fast that stopping before it takes more than
    // kLimitDeceleration decelerates at least as much as it takes (v^2 / 2 gap).
    const double v = d->qvel[k];
    const double gap = v > 0 ? pm_->q_hi[k] - d->qpos[k] : d->qpos[k] - pm_->q_lo[k];
    const double need = gap > 0 ? v * v / (2 * gap) : 0.0;
    if (need > kLimitDeceleration)
      qdd[k] = v > 0 ? std::min(qdd[k], -need) : std::max(qdd[k], need);
  }
  // The force this asks of the hand, F = Lambda J qdd (Lambda = (J M^-1 J^T)^-1, the hand's
  // inertia for linear motion), is limited to kMaxForce: a finger pressed on a cube pushes with
  // that at most, not with the stiffness times the error, which would sink the cube into the
  // table through MuJoCo's soft contacts. Lambda is damped (kMaxHandMass at most): near a
  // stretched arm's singularity it grows without bound, and the limit would switch control off.
  double* jac = jac_.data();
  double* minv_jt = minv_jt_.data();
  mj_jacSite(m, d, jac, nullptr, pm_->tcp_site);
  mj_solveM(m, d, minv_jt, jac, 3);  // row i: M^-1 J_i^T
  double lambda_inv[9], accel[3], force[3];
  for (int r = 0; r < 3; ++r) {
    for (int c = r; c < 3; ++c) {
      lambda_inv[r * 3 + c] = lambda_inv[c * 3 + r] =
          mju_dot(jac + std::size_t(r) * nv, minv_jt + std::size_t(c) * nv, nv);
    }
    lambda_inv[r * 4] += 1.0 / kMaxHandMass;
    accel[r] = mju_dot(jac + std::size_t(r) * nv, qdd, kArmJoints);
  }
  mju_cholFactor(lambda_inv, 3, 0.0);
  mju_cholSolve(force, lambda_inv, accel, 3);
  // Braking (the force's part against the hand's motion) may use kMaxBrake: a hand at speed
  // stops within a couple of centimetres, where kMaxForce alone would carry it ~4 cm past a
  // target at the effector box's side.
  double velocity[3];
  mju_mulMatVec(velocity, jac, d->qvel, 3, nv);
  const double speed_now = mju_norm3(velocity);
  double brake = 0.0;  // the force's component against the velocity (N, >= 0)
  if (speed_now > kBrakeSpeed) brake = std::max(0.0, -mju_dot3(force, velocity) / speed_now);
  const double total = mju_norm3(force);
  const double push = std::sqrt(std::max(0.0, total * total - brake * brake));
  double scale = 1.0;
  if (push > kMaxForce) scale = kMaxForce / push;
  if (scale * brake > kMaxBrake) scale = kMaxBrake / brake;
  // Within the joints' torque limits too, by the same scale (clipping each joint on its own
  // would turn the hand off its path; a stretched arm at the box's far side asks for more than
  // Franka's 87 N m at the shoulder).
  double* tau = tau_.data();
  mj_mulM(m, d, tau, qdd);
  for (int k = 0; k < kArmJoints; ++k) {
    const double limit = m->actuator_ctrlrange[2 * k + 1], bias = d->qfrc_bias[k];
    const double room = tau[k] > 0 ? limit - bias : -limit - bias;  // signed, as tau[k]
    if (scale * tau[k] / room > 1.0) scale = std::max(0.0, room / tau[k]);
  }
  // The joints' own damping (passive, applied by MuJoCo against qvel, implicitly, so whatever
  // the scale) damps motion in the null space, which no hand force limits; it is fed forward at
  // the reference's speed so that it costs the tracking nothing.
  for (int k = 0; k < kArmJoints; ++k) {
    d->ctrl[k] = scale * tau[k] + d->qfrc_bias[k] + m->dof_damping[k] * speed[k];
  }
}

void PandaArm::get_obs(std::span<float> obs) const {
  LFGEN_CHECK(static_cast<int>(obs.size()) >= kObsSize);
  const mjModel* m = pm_->model;
  const mjData* d = d_;
  const double* p = d->site_xpos + 3 * pm_->tcp_site;
  for (int i = 0; i < 3; ++i) {
    obs[kEffectorPos + i] = static_cast<float>(p[i]);
    double v = 0.0;  // J qvel: the hand moves with the arm's joints only
    for (int k = 0; k < kArmJoints; ++k) v += jacp_[std::size_t(i) * m->nv + k] * d->qvel[k];
    obs[kEffectorVel + i] = static_cast<float>(v);
  }
  // MuJoCo's joint limits are soft: a finger pressed against its stop can read a millimetre past
  // it. The width is reported inside the fingers' range.
  obs[kWidth] =
      static_cast<float>(std::clamp(d->qpos[kArmJoints] + d->qpos[kArmJoints + 1], 0.0, kMaxWidth));
}

}  // namespace lfgen::domains::pick_place
