#include "domains/pick_place/panda_model.h"

#include <atomic>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>

#include <mujoco/mujoco.h>

#include "base/error.h"
#include "base/quote.h"

namespace lfgen::domains::pick_place {
namespace {

constexpr const char* kBegin = "<!-- distractor begin -->";
constexpr const char* kEnd = "<!-- distractor end -->";

// MuJoCo's default error handler prints on stdout, appends to MUJOCO_LOG.TXT in the current
// folder, waits for a line on stdin and exits 1; its warning handler prints and appends too.
// An error (an allocation that failed, a stack too small) becomes an lfgen::Error instead: the
// command exits 2 with one line and the files already written stay whole. It is thrown
// through MuJoCo's C frames (built with unwind tables, as Debian builds them), which free
// nothing: the process is ending, or the env was being built (mj_makeData) and is abandoned.
[[noreturn]] void mujoco_error(const char* msg) {
  std::string text = escape(msg);
  if (text.find("allocate") != std::string::npos) {
    text += ": there is too little memory for this many envs; use fewer (num_envs)";
  }
  throw Error("MuJoCo: " + text);
}

// A warning (MuJoCo reset an unstable simulation, a contact buffer was full) lets the
// simulation go on, as it did with MuJoCo's own handler: it goes to stderr, without a log file,
// at most ten times a process.
void mujoco_warning(const char* msg) {
  static std::atomic<int> shown{0};
  const int n = shown.fetch_add(1);
  if (n < 10) {
    std::fprintf(stderr, "lfgen: MuJoCo warning: %s%s\n", escape(msg).c_str(),
                 n == 9 ? " (further MuJoCo warnings are not shown)" : "");
  }
}

// Installs the handlers once, unless the program set its own.
void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (mju_user_error == nullptr) mju_user_error = mujoco_error;
    if (mju_user_warning == nullptr) mju_user_warning = mujoco_warning;
  });
}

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
  install_mujoco_handlers();  // every use of MuJoCo in lfgen starts here
  // Built on first use, never torn down before its users (like the env registry).
  if (objects == 1) {
    static const PandaModel one = load(1);
    return one;
  }
  static const PandaModel two = load(2);
  return two;
}

}  // namespace lfgen::domains::pick_place
