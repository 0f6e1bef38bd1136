// Damped-least-squares (DLS) inverse kinematics for the Panda's 7 joints, on plain arrays so
// that it needs no simulator: panda_arm.cc feeds it the hand site's Jacobian (mj_jacSite).
//
// The task is 6D: the effector's position (metres) and its orientation (radians, as a small
// rotation vector), so that the gripper keeps pointing down with a fixed yaw while it moves.
// One step solves
//   dq = J^+ e + (I - J^+ J) k (q_rest - q),   J^+ = J^T (J J^T + lambda^2 I)^-1
// The damping lambda keeps dq bounded near singularities; the second term uses the arm's one
// redundant degree of freedom to pull the joints gently towards a rest posture, so that a long
// random episode does not drift the elbow into a joint limit. Joint limits are respected by
// clamping: a joint that the step would carry past a limit is fixed at it and the step is solved
// again with the other joints (at most 7 passes). Last, the step is scaled down so that no joint
// moves more than max_step, which keeps the arm's motion smooth near a singularity (a straight
// arm) where the damped step is still large.
#pragma once

namespace lfgen::domains::pick_place {

struct DlsIk {
  double damping = 0.02;         // lambda (m, rad)
  double nullspace_gain = 0.02;  // k: fraction of (q_rest - q) per step, in the nullspace
  double max_step = 0.2;         // rad, the largest joint change of one step

  // jac: 6 x 7, row-major (rows: linear x, y, z, then angular x, y, z; columns: joints 1..7).
  // err: the 6D error (target - current: position, then orientation_error()). q, q_rest, lo,
  // hi: 7 joint angles (lo, hi: the limits the result must keep, lo < hi). Writes dq (7) with
  // lo <= q + dq <= hi when q is inside them. Allocates nothing.
  void solve(const double* jac, const double* err, const double* q, const double* q_rest,
             const double* lo, const double* hi, double* dq) const;
};

// The rotation vector (for small angles) that turns `current` towards `target`, both 3 x 3
// rotation matrices, row-major: 0.5 * sum_i current_col_i x target_col_i. Writes 3 values.
void orientation_error(const double* current, const double* target, double* err);

}  // namespace lfgen::domains::pick_place
