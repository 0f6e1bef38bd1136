#include "domains/pick_place/panda_ik.h"

#include <algorithm>
#include <cmath>

#include <mujoco/mujoco.h>

namespace lfgen::domains::pick_place {
namespace {

constexpr int kTask = 6, kJoints = 7;

// dq = J^T A^-1 e + g - J^T A^-1 J g over the free joints (a clamped joint's column and pull
// are zero), A = J J^T + lambda^2 I.
void dls(const double* jac, const double* err, const double* g, const bool* fixed, double damping,
         double* dq) {
  double j[kTask * kJoints];
  for (int i = 0; i < kTask; ++i) {
    for (int k = 0; k < kJoints; ++k) j[i * kJoints + k] = fixed[k] ? 0.0 : jac[i * kJoints + k];
  }
  double a[kTask * kTask];
  for (int r = 0; r < kTask; ++r) {
    for (int c = 0; c < kTask; ++c) {
      double s = 0.0;
      for (int k = 0; k < kJoints; ++k) s += j[r * kJoints + k] * j[c * kJoints + k];
      a[r * kTask + c] = s + (r == c ? damping * damping : 0.0);
    }
  }
  mju_cholFactor(a, kTask, 0.0);
  double rhs[kTask], y[kTask];
  for (int r = 0; r < kTask; ++r) {
    double jg = 0.0;
    for (int k = 0; k < kJoints; ++k) jg += j[r * kJoints + k] * g[k];
    rhs[r] = err[r] - jg;  // one solve serves both terms: J^T A^-1 (e - J g)
  }
  mju_cholSolve(y, a, rhs, kTask);
  for (int k = 0; k < kJoints; ++k) {
    double s = 0.0;
    for (int r = 0; r < kTask; ++r) s += j[r * kJoints + k] * y[r];
    dq[k] = fixed[k] ? 0.0 : s + g[k];
  }
}

}  // namespace

void DlsIk::solve(const double* jac, const double* err, const double* q, const double* q_rest,
                  const double* lo, const double* hi, double* dq) const {
  bool fixed[kJoints] = {};
  double clamped[kJoints] = {};  // the fixed joints' steps (to their limits)
  double g[kJoints], e[kTask];
  for (int k = 0; k < kJoints; ++k) g[k] = nullspace_gain * (q_rest[k] - q[k]);
  for (int pass = 0; pass < kJoints; ++pass) {
    // The free joints serve what the fixed ones leave of the error.
    for (int r = 0; r < kTask; ++r) {
      e[r] = err[r];
      for (int k = 0; k < kJoints; ++k) e[r] -= jac[r * kJoints + k] * clamped[k];
    }
    dls(jac, e, g, fixed, damping, dq);
    bool again = false;
    for (int k = 0; k < kJoints; ++k) {
      if (fixed[k]) continue;
      const double to = q[k] + dq[k];
      if (to < lo[k] || to > hi[k]) {
        fixed[k] = true;
        clamped[k] = std::clamp(to, lo[k], hi[k]) - q[k];
        g[k] = 0.0;
        again = true;
      }
    }
    if (!again) break;
  }
  double largest = 0.0;
  for (int k = 0; k < kJoints; ++k) {
    if (fixed[k]) dq[k] = clamped[k];
    largest = std::max(largest, std::abs(dq[k]));
  }
  const double scale = largest > max_step ? max_step / largest : 1.0;
  for (int k = 0; k < kJoints; ++k) {
    dq[k] = std::clamp(q[k] + scale * dq[k], std::min(lo[k], q[k]), std::max(hi[k], q[k])) - q[k];
  }
}

void orientation_error(const double* current, const double* target, double* err) {
  err[0] = err[1] = err[2] = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double a[3] = {current[c], current[3 + c], current[6 + c]};
    const double b[3] = {target[c], target[3 + c], target[6 + c]};
    err[0] += 0.5 * (a[1] * b[2] - a[2] * b[1]);
    err[1] += 0.5 * (a[2] * b[0] - a[0] * b[2]);
    err[2] += 0.5 * (a[0] * b[1] - a[1] * b[0]);
  }
}

}  // namespace lfgen::domains::pick_place
