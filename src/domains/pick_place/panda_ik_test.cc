// The DLS IK step on plain matrices: it solves the task where J has full rank, the nullspace
// pull does not disturb the task, and the orientation error is the rotation vector.
#include "domains/pick_place/panda_ik.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "base/random.h"

namespace lfgen::domains::pick_place {
namespace {

constexpr double kLo[7] = {-1e9, -1e9, -1e9, -1e9, -1e9, -1e9, -1e9};
constexpr double kHi[7] = {1e9, 1e9, 1e9, 1e9, 1e9, 1e9, 1e9};

void random_jacobian(Rng& rng, double* jac) {
  for (int i = 0; i < 42; ++i) jac[i] = rng.uniform(-1.0, 1.0);
}

void apply(const double* jac, const double* dq, double* out) {
  for (int r = 0; r < 6; ++r) {
    out[r] = 0.0;
    for (int c = 0; c < 7; ++c) out[r] += jac[r * 7 + c] * dq[c];
  }
}

TEST(DlsIk, SolvesAFullRankTaskAndKeepsTheNullspacePullOutOfIt) {
  Rng rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    double jac[42], err[6], q[7], rest[7], dq[7], jdq[6];
    random_jacobian(rng, jac);
    for (double& e : err) e = rng.uniform(-0.05, 0.05);
    for (int k = 0; k < 7; ++k) {
      q[k] = rng.uniform(-1.0, 1.0);
      rest[k] = rng.uniform(-1.0, 1.0);
    }
    DlsIk ik;
    ik.damping = 1e-6;
    ik.nullspace_gain = 0.5;
    ik.max_step = 100.0;
    ik.solve(jac, err, q, rest, kLo, kHi, dq);
    apply(jac, dq, jdq);
    for (int r = 0; r < 6; ++r) EXPECT_NEAR(jdq[r], err[r], 1e-8);
    // With no task error, the step lies in the nullspace and moves towards the rest posture.
    const double zero[6] = {};
    ik.solve(jac, zero, q, rest, kLo, kHi, dq);
    apply(jac, dq, jdq);
    double towards = 0.0;
    for (int k = 0; k < 7; ++k) towards += dq[k] * (rest[k] - q[k]);
    for (int r = 0; r < 6; ++r) EXPECT_NEAR(jdq[r], 0.0, 1e-8);
    EXPECT_GT(towards, 0.0);
  }
}

TEST(DlsIk, DampingKeepsTheStepBoundedAtASingularity) {
  double jac[42] = {};
  for (int c = 0; c < 7; ++c) jac[c] = 1.0;  // one row of rank; the others zero
  const double err[6] = {0.01, 0.05, 0.05, 0.0, 0.0, 0.05};
  const double q[7] = {}, rest[7] = {};
  double dq[7];
  DlsIk ik;  // default damping 0.02
  ik.max_step = 100.0;
  ik.solve(jac, err, q, rest, kLo, kHi, dq);
  for (double v : dq) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_LT(std::abs(v), 0.01);
  }
}

TEST(DlsIk, AJointAtItsLimitStaysThereAndTheOthersTakeOver) {
  Rng rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    double jac[42], err[6], q[7] = {}, rest[7] = {}, dq[7], jdq[6];
    random_jacobian(rng, jac);
    for (double& e : err) e = rng.uniform(-0.05, 0.05);
    DlsIk ik;
    ik.damping = 1e-6;
    ik.max_step = 100.0;
    ik.solve(jac, err, q, rest, kLo, kHi, dq);
    // Put a limit just short of where the free solution takes joint 2: it must stop there, and
    // the six others (still full rank) must still solve the task.
    double lo[7], hi[7];
    std::copy(kLo, kLo + 7, lo);
    std::copy(kHi, kHi + 7, hi);
    const double limit = 0.5 * dq[2];
    (limit > 0 ? hi[2] : lo[2]) = limit;
    ik.solve(jac, err, q, rest, lo, hi, dq);
    EXPECT_DOUBLE_EQ(dq[2], limit);
    for (int k = 0; k < 7; ++k) {
      EXPECT_GE(q[k] + dq[k], lo[k]);
      EXPECT_LE(q[k] + dq[k], hi[k]);
    }
    apply(jac, dq, jdq);
    for (int r = 0; r < 6; ++r) EXPECT_NEAR(jdq[r], err[r], 1e-6);
  }
}

TEST(DlsIk, NoJointMovesMoreThanMaxStep) {
  Rng rng(8);
  double jac[42], q[7] = {}, rest[7] = {}, dq[7], free_dq[7];
  random_jacobian(rng, jac);
  const double err[6] = {1, -1, 1, 0, 0.5, 0};
  DlsIk ik;
  ik.max_step = 100.0;
  ik.solve(jac, err, q, rest, kLo, kHi, free_dq);
  ik.max_step = 0.05;
  ik.solve(jac, err, q, rest, kLo, kHi, dq);
  double largest = 0.0;
  for (int k = 0; k < 7; ++k) largest = std::max(largest, std::abs(dq[k]));
  EXPECT_NEAR(largest, 0.05, 1e-12);
  // The same direction, shorter.
  const double s = dq[0] / free_dq[0];
  for (int k = 0; k < 7; ++k) EXPECT_NEAR(dq[k], s * free_dq[k], 1e-12);
}

TEST(OrientationError, IsTheSmallRotationVector) {
  const double id[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double e[3];
  orientation_error(id, id, e);
  for (double v : e) EXPECT_EQ(v, 0.0);
  for (int axis = 0; axis < 3; ++axis) {
    const double t = 0.1, c = std::cos(t), s = std::sin(t);
    double rot[9];
    // Rotation by t about `axis`.
    const double rx[9] = {1, 0, 0, 0, c, -s, 0, s, c};
    const double ry[9] = {c, 0, s, 0, 1, 0, -s, 0, c};
    const double rz[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
    const double* r = axis == 0 ? rx : axis == 1 ? ry : rz;
    for (int i = 0; i < 9; ++i) rot[i] = r[i];
    orientation_error(id, rot, e);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(e[i], i == axis ? s : 0.0, 1e-12) << axis;
  }
}

}  // namespace
}  // namespace lfgen::domains::pick_place
