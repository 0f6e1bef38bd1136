#include "domains/pick_place/panda_model.h"

#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>

#include <mujoco/mujoco.h>

#include "base/error.h"

namespace lfgen::domains::pick_place {
namespace {

constexpr const char* kBegin = "<!-- distractor begin -->";
constexpr const char* kEnd = "<!-- distractor end -->";

// The XML for `objects` cubes: the one-cube model has the distractor's block cut out.
std::string model_text(int objects) {
  std::string xml(panda_xml());
  const auto b = xml.find(kBegin), e = xml.find(kEnd);
  LFGEN_CHECK(b != std::string::npos && e != std::string::npos && b < e);
  if (objects == 1) xml.erase(b, e + std::strlen(kEnd) - b);
  return xml;
}

// Compiles from memory through MuJoCo's virtual file system. mj_loadXML keeps global parser
// state, so calls are serialised.
mjModel* compile(const std::string& xml) {
  static std::mutex parser;
  const std::lock_guard<std::mutex> lock(parser);
  auto vfs = std::make_unique<mjVFS>();  // ~2 MB: not on the stack
  mj_defaultVFS(vfs.get());
  const char* name = "panda_pick_place.xml";
  LFGEN_CHECK(mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) == 0);
  const int file = mj_findFileVFS(vfs.get(), name);
  LFGEN_CHECK(file >= 0);
  std::memcpy(vfs->filedata[file], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!m) std::fprintf(stderr, "lfgen: MuJoCo refused panda.xml: %s\n", error);
  LFGEN_CHECK(m != nullptr);
  return m;
}

int id(const mjModel* m, int type, const char* name) {
  const int i = mj_name2id(m, type, name);
  LFGEN_CHECK(i >= 0);
  return i;
}

PandaModel load(int objects) {
  PandaModel p;
  mjModel* m = compile(model_text(objects));
  p.model = m;
  p.objects = objects;
  // The robot's joints come first, in order, one dof and one servo each.
  const char* joints[kRobotDofs] = {"joint1", "joint2", "joint3",      "joint4",      "joint5",
                                    "joint6", "joint7", "finger_left", "finger_right"};
  for (int i = 0; i < kRobotDofs; ++i) {
    const int j = id(m, mjOBJ_JOINT, joints[i]);
    LFGEN_CHECK(m->jnt_qposadr[j] == i && m->jnt_dofadr[j] == i);
    LFGEN_CHECK(m->actuator_trnid[2 * id(m, mjOBJ_ACTUATOR, joints[i])] == j);
    LFGEN_CHECK(id(m, mjOBJ_ACTUATOR, joints[i]) == i);
    if (i < kArmJoints) {
      p.q_lo[i] = m->jnt_range[2 * j];
      p.q_hi[i] = m->jnt_range[2 * j + 1];
    }
  }
  LFGEN_CHECK(m->nu == kRobotDofs);
  p.tcp_site = id(m, mjOBJ_SITE, "tcp");
  const int oj = id(m, mjOBJ_JOINT, "object");
  p.object_qpos = m->jnt_qposadr[oj];
  p.object_dof = m->jnt_dofadr[oj];
  p.object_body = id(m, mjOBJ_BODY, "object");
  if (objects == 2) {
    const int dj = id(m, mjOBJ_JOINT, "distractor");
    p.distractor_qpos = m->jnt_qposadr[dj];
    p.distractor_dof = m->jnt_dofadr[dj];
    p.distractor_body = id(m, mjOBJ_BODY, "distractor");
  } else {
    LFGEN_CHECK(mj_name2id(m, mjOBJ_BODY, "distractor") < 0);
  }
  p.target_mocap = m->body_mocapid[id(m, mjOBJ_BODY, "target")];
  LFGEN_CHECK(p.target_mocap == 0);
  p.left_finger_body = id(m, mjOBJ_BODY, "left_finger");
  p.right_finger_body = id(m, mjOBJ_BODY, "right_finger");
  return p;
}

}  // namespace

const PandaModel& panda_model(int objects) {
  LFGEN_CHECK(objects == 1 || objects == 2);
  // Built on first use, never torn down before its users (like the env registry).
  if (objects == 1) {
    static const PandaModel one = load(1);
    return one;
  }
  static const PandaModel two = load(2);
  return two;
}

}  // namespace lfgen::domains::pick_place
