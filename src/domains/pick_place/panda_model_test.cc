// The compiled scene: its layout, its joint limits, and its kinematics against the published
// modified-DH parameters (DOMAINS.md) multiplied out here independently of the MJCF.
#include "domains/pick_place/panda_model.h"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "base/error.h"
#include "base/random.h"

namespace lfgen::domains::pick_place {
namespace {

constexpr double kPi = 3.14159265358979323846;

// 4 x 4 homogeneous transforms, row-major.
struct T4 {
  double m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  T4 operator*(const T4& o) const {
    T4 r;
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        r.m[4 * i + j] = 0;
        for (int k = 0; k < 4; ++k) r.m[4 * i + j] += m[4 * i + k] * o.m[4 * k + j];
      }
    }
    return r;
  }
};
T4 trans(double x, double y, double z) {
  T4 t;
  t.m[3] = x;
  t.m[7] = y;
  t.m[11] = z;
  return t;
}
T4 rot_x(double a) {
  T4 t;
  t.m[5] = std::cos(a);
  t.m[6] = -std::sin(a);
  t.m[9] = std::sin(a);
  t.m[10] = std::cos(a);
  return t;
}
T4 rot_z(double a) {
  T4 t;
  t.m[0] = std::cos(a);
  t.m[1] = -std::sin(a);
  t.m[4] = std::sin(a);
  t.m[5] = std::cos(a);
  return t;
}

// Craig's convention: T_i = RotX(alpha_i) TransX(a_i) RotZ(theta_i) TransZ(d_i); flange 0.107.
T4 flange(const double* q) {
  const double a[7] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088};
  const double d[7] = {0.333, 0, 0.316, 0, 0.384, 0, 0};
  const double alpha[7] = {0, -kPi / 2, kPi / 2, kPi / 2, -kPi / 2, kPi / 2, kPi / 2};
  T4 t = trans(-0.5, 0, 0);  // the base's place on the table
  for (int i = 0; i < 7; ++i)
    t = t * rot_x(alpha[i]) * trans(a[i], 0, 0) * rot_z(q[i]) * trans(0, 0, d[i]);
  return t * trans(0, 0, 0.107);
}

TEST(PandaModel, LayoutOfBothModels) {
  const PandaModel& one = panda_model(1);
  const PandaModel& two = panda_model(2);
  EXPECT_EQ(&one, &panda_model(1)) << "compiled once, shared";
  EXPECT_EQ(one.model->nq, 9 + 7);
  EXPECT_EQ(one.model->nv, 9 + 6);
  EXPECT_EQ(two.model->nq, 9 + 14);
  EXPECT_EQ(two.model->nv, 9 + 12);
  EXPECT_EQ(one.object_qpos, 9);
  EXPECT_EQ(two.distractor_qpos, 16);
  EXPECT_EQ(one.distractor_qpos, -1);
  EXPECT_EQ(one.model->nu, 9);
  EXPECT_DOUBLE_EQ(one.model->opt.timestep, 0.002);
}

TEST(PandaModel, JointLimitsAreThePublishedOnes) {
  const double lo[7] = {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
  const double hi[7] = {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};
  const PandaModel& p = panda_model(1);
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(p.q_lo[i], lo[i]) << i;
    EXPECT_EQ(p.q_hi[i], hi[i]) << i;
    EXPECT_TRUE(p.model->jnt_limited[i]);
    // The arm's actuators are torque motors, within twice Franka's limits (87 / 12 N m).
    const double torque = i < 4 ? 174.0 : 24.0;
    EXPECT_EQ(p.model->actuator_ctrlrange[2 * i], -torque);
    EXPECT_EQ(p.model->actuator_ctrlrange[2 * i + 1], torque);
    EXPECT_EQ(p.model->actuator_gaintype[i], mjGAIN_FIXED);
    EXPECT_EQ(p.model->actuator_biastype[i], mjBIAS_NONE);
  }
  for (int f = 7; f < 9; ++f) {
    EXPECT_EQ(p.model->jnt_range[2 * f], 0.0);
    EXPECT_EQ(p.model->jnt_range[2 * f + 1], 0.04);
  }
}

TEST(PandaModel, KinematicsMatchThePublishedDhParameters) {
  const PandaModel& p = panda_model(1);
  mjData* d = mj_makeData(p.model);
  const int hand = mj_name2id(p.model, mjOBJ_BODY, "hand");
  Rng rng(1);
  for (int trial = 0; trial < 100; ++trial) {
    double q[7];
    for (int i = 0; i < 7; ++i) {
      q[i] = trial == 0 ? kHomePose[i] : rng.uniform(p.q_lo[i], p.q_hi[i]);
      d->qpos[i] = q[i];
    }
    mj_kinematics(p.model, d);
    const T4 f = flange(q);
    // The hand sits on the flange, turned -pi/4 about its z axis.
    const T4 h = f * rot_z(-kPi / 4);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(d->xpos[3 * hand + i], f.m[4 * i + 3], 1e-6) << "trial " << trial;
      for (int j = 0; j < 3; ++j) {
        EXPECT_NEAR(d->xmat[9 * hand + 3 * i + j], h.m[4 * i + j], 1e-6) << "trial " << trial;
      }
    }
    if (trial == 0) {
      // Franka's documented flange position in the home ("ready") pose: (0.307, 0, 0.590).
      EXPECT_NEAR(d->xpos[3 * hand] + 0.5, 0.3069, 5e-4);
      EXPECT_NEAR(d->xpos[3 * hand + 1], 0.0, 1e-9);
      EXPECT_NEAR(d->xpos[3 * hand + 2], 0.5903, 5e-4);
      // The effector points down there.
      EXPECT_NEAR(d->site_xmat[9 * p.tcp_site + 8], -1.0, 1e-9);
    }
  }
  mj_deleteData(d);
}

TEST(PandaModel, EmbeddedXmlIsTheShippedFile) {
  std::ifstream in(std::string(LFGEN_SOURCE_DIR) + "/src/domains/pick_place/panda.xml");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), std::string(panda_xml()));
}

void* no_memory(std::size_t /*bytes*/) {
  return nullptr;
}

TEST(PandaModel, MujocoErrorsBecomeLfgenErrorsAndNothingIsLogged) {
  // MuJoCo's handlers would write MUJOCO_LOG.TXT here, print, wait for Enter and exit 1.
  namespace fs = std::filesystem;
  const fs::path cwd = fs::current_path();
  const fs::path dir = fs::temp_directory_path() / ("lfgen_mujoco_log_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::current_path(dir);
  const mjModel* m = panda_model(1).model;  // installs the handlers
  std::string message;
  try {
    mju_error("forced error");
  } catch (const Error& e) {
    message = e.what();
  }
  EXPECT_EQ(message, "MuJoCo: forced error");
  // A real one: mj_makeData when memory runs out (every MuJoCo allocation fails).
  mju_user_malloc = no_memory;
  message.clear();
  try {
    mj_makeData(m);
  } catch (const Error& e) {
    message = e.what();
  }
  mju_user_malloc = nullptr;
  EXPECT_NE(message.find("MuJoCo: Could not allocate memory: there is too little memory for this "
                         "many envs; use fewer (num_envs)"),
            std::string::npos)
      << message;
  // A warning is a line on stderr; the simulation goes on.
  ::testing::internal::CaptureStderr();
  mju_warning("forced warning");
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "lfgen: MuJoCo warning: forced warning\n");
  EXPECT_FALSE(fs::exists(dir / "MUJOCO_LOG.TXT"));
  fs::current_path(cwd);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lfgen::domains::pick_place
