// The MuJoCo scene of panda_pick_place (panda.xml in this folder: a Franka Panda written from
// its published DH parameters, a table, the cube(s), the target). The XML is embedded into the
// library at build time, so an installed lfgen needs no file at run time. It is compiled once
// per process and cube count, on first use (thread-safe), and shared read-only by every env:
// mjModel is immutable, each env owns its mjData.
//
// Layout of the compiled model (checked when it is compiled):
//   qpos / dof / actuator 0..6   joint1..joint7 (hinges, radians), position servos
//   qpos / dof / actuator 7, 8   finger_left, finger_right (slides, 0..0.04 m each)
//   then the cube's free joint (qpos 7: x y z, quat w x y z; dof 6: linear, angular in the
//   cube's frame) and, in the 2-cube model, the distractor's; the target is mocap body 0.
// Only this folder's code includes MuJoCo's headers; this one forward-declares its types.
#pragma once

#include <array>
#include <string_view>

struct mjModel_;
typedef struct mjModel_ mjModel;  // NOLINT: MuJoCo's own spelling

namespace lfgen::domains::pick_place {

inline constexpr int kArmJoints = 7;
inline constexpr int kRobotDofs = 9;  // arm + two fingers

struct PandaModel {
  const mjModel* model = nullptr;
  int objects = 1;  // cubes in the scene
  int tcp_site = -1;
  int object_qpos = -1, object_dof = -1, object_body = -1;
  int distractor_qpos = -1, distractor_dof = -1, distractor_body = -1;  // -1 with one cube
  int target_mocap = -1;
  int left_finger_body = -1, right_finger_body = -1;
  // Joint ranges of the arm (radians), from the model.
  std::array<double, kArmJoints> q_lo{}, q_hi{};
};

// The usual home pose of the Panda (DOMAINS.md): [0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4].
inline constexpr std::array<double, kArmJoints> kHomePose = {0.0,
                                                             -0.78539816339744831,
                                                             0.0,
                                                             -2.3561944901923448,
                                                             0.0,
                                                             1.5707963267948966,
                                                             0.78539816339744831};

// The MJCF text as shipped (both cubes).
std::string_view panda_xml();
// The shared model with `objects` cubes (1 or 2), compiled on first use. A model MuJoCo refuses
// is a bug in panda.xml (LFGEN_CHECK, with MuJoCo's message on stderr).
// The first call also installs MuJoCo's error and warning handlers (where the program has set
// none): an error of MuJoCo's (mju_error: memory that could not be allocated, ...) throws
// lfgen::Error "MuJoCo: ..."; a warning is one line on stderr (at most ten a process). Neither
// writes MUJOCO_LOG.TXT, prints on stdout or waits for input, as MuJoCo's own handlers do.
const PandaModel& panda_model(int objects);

}  // namespace lfgen::domains::pick_place
