#include "domains/pick_place/panda_env.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>
#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/random.h"
#include "domains/pick_place/panda_arm.h"
#include "domains/pick_place/panda_render.h"
#include "env/canvas.h"

namespace lfgen::domains::pick_place {
namespace {

constexpr double kStartHeight = 0.15;    // m: the effector's start above the table, at most
constexpr double kMinGap = 0.045;        // m: cube centres at least this far apart along x or y
constexpr double kHeldSqueeze = 0.0005;  // m: a held start's pads inside the cube's faces
constexpr double kPi = 3.14159265358979323846;
// MuJoCo's picture: width / height. It spans the picture's width under the cairo views, so that
// `lfgen render --width W` gives a MuJoCo view of W x 3W/4 pixels (640 x 480 by default).
constexpr double kPanelAspect = 4.0 / 3.0;

double dist3(std::span<const float> a, std::span<const float> b) {
  double s = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double d = double(a[i]) - double(b[i]);
    s += d * d;
  }
  return std::sqrt(s);
}

std::vector<float> obs_bound(float sign) {
  std::vector<float> b(PandaEnv::kObsSize, sign * 2.0F);  // positions and goals, m
  for (int i = 0; i < 3; ++i) {
    b[PandaEnv::kEffectorVel + i] = sign * 20.0F;
    b[PandaEnv::kObjectVel + i] = sign * 20.0F;
    b[PandaEnv::kObjectAngVel + i] = sign * 200.0F;
    b[PandaEnv::kObjectEuler + i] = sign * static_cast<float>(kPi);
  }
  b[PandaEnv::kWidth] = sign > 0 ? 0.1F : 0.0F;
  return b;
}

double json_number(const Json& j, const std::string& what) {
  if (!j.is_number() || !std::isfinite(j.get<double>())) {
    throw Error(std::string(PandaEnv::kName) + " layout: " + what + " must be a number (m), got " +
                j.dump());
  }
  return j.get<double>();
}

// The arm's effector box (the workspace plus kMargin on x, y and above; z >= kMinEffectorZ) and
// start point (the effector above the workspace's centre).
std::array<double, 3> effector_lo(const PickPlaceTask& t) {
  return {-t.length / 2 - PandaEnv::kMargin, -t.width / 2 - PandaEnv::kMargin,
          PandaEnv::kMinEffectorZ};
}
std::array<double, 3> effector_hi(const PickPlaceTask& t) {
  return {t.length / 2 + PandaEnv::kMargin, t.width / 2 + PandaEnv::kMargin,
          t.height + PandaEnv::kMargin};
}
std::array<double, 3> start_point(const PickPlaceTask& t) {
  return {0.0, 0.0, std::min(kStartHeight, t.height + PandaEnv::kMargin)};
}

}  // namespace

void PandaEnv::DataDeleter::operator()(mjData* d) const {
  mj_deleteData(d);
}

env::EnvInfo PandaEnv::info() {
  env::EnvInfo i;
  i.name = kName;
  i.doc =
      "pick-and-place HF: Franka Panda in MuJoCo, Box[-1,1]^4 actions, 25 floats with goals; "
      "see panda_env.h";
  i.options = {{"max_steps", 50.0, "episode limit in steps of 0.04 s (truncation)"},
               {"step_reward", -1.0, "reward of a step where the goal does not hold"},
               {"goal_reward", 1.0, "reward of a step where the goal holds"}};
  i.expensive_steps = true;     // 20 MuJoCo steps an action
  const env::EnvInfo meta = i;  // name and options, for resolve_options
  i.make = [meta](const oomdp::Task& task,
                  const env::EnvOptions& options) -> std::unique_ptr<env::Env> {
    const auto resolved = env::resolve_options(meta, options);
    return std::make_unique<PandaEnv>(read_task(task, kSizeLimits, kName), resolved,
                                      options.layout);
  };
  // Every task that reads builds: checked without a simulation.
  i.can_build = [meta](const oomdp::Task& task, const env::EnvOptions& options, std::string* why) {
    try {
      const auto resolved = env::resolve_options(meta, options);
      const PickPlaceTask t = read_task(task, kSizeLimits, kName);
      read_max_steps(resolved, kName);
      read_reward(resolved, "step_reward", kName);
      read_reward(resolved, "goal_reward", kName);
      if (!options.layout.is_null()) parse_layout(options.layout, t);
      return true;
    } catch (const Error& e) {
      if (why) *why = e.what();
      return false;
    }
  };
  return i;
}

PandaEnv::PandaEnv(const PickPlaceTask& task, const std::map<std::string, double>& options,
                   const Json& layout)
    : task_(task),
      pm_(&panda_model(task.objects)),
      max_steps_(read_max_steps(options, kName)),
      step_reward_(read_reward(options, "step_reward", kName)),
      goal_reward_(read_reward(options, "goal_reward", kName)),
      obs_space_(env::Space::box({kObsSize}, obs_bound(-1.0F), obs_bound(1.0F))),
      act_space_(env::Space::box({kActionSize}, -1.0F, 1.0F)),
      fixed_(!layout.is_null()),
      fixed_layout_(fixed_ ? parse_layout(layout, task_) : Layout{}),
      d_(mj_makeData(pm_->model)),
      arm_(*pm_, d_.get(), effector_lo(task_), effector_hi(task_), start_point(task_)) {}

PandaEnv::~PandaEnv() = default;

PandaEnv::Layout PandaEnv::parse_layout(const Json& j, const PickPlaceTask& task) {
  const std::string where = std::string(kName) + " layout: ";
  if (!j.is_object()) throw Error(where + "must be a JSON object, got " + j.dump());
  for (const auto& [key, value] : j.items()) {
    if (key != "object" && key != "distractor" && key != "target") {
      throw Error(where + "unknown key '" + key + "'; valid keys: object, distractor, target");
    }
  }
  const double hx = task.length / 2, hy = task.width / 2;
  auto read_xy = [&](const char* key) {
    const Json& p = j.at(key);
    if (!p.is_array() || p.size() != 2) {
      throw Error(where + key + " must be [x, y] (m, the cube's centre), got " + p.dump());
    }
    std::array<double, 2> v{json_number(p[0], key), json_number(p[1], key)};
    if (std::abs(v[0]) > hx || std::abs(v[1]) > hy) {
      throw Error(
          fmt::format("{}{} ({}, {}) is outside the workspace's floor [{}, {}] x [{}, {}] m", where,
                      key, v[0], v[1], -hx, hx, -hy, hy));
    }
    return v;
  };
  Layout l;
  if (!j.contains("object")) throw Error(where + "needs \"object\": [x, y] or \"held\"");
  if (j.at("object").is_string()) {
    if (j.at("object").get<std::string>() != "held") {
      throw Error(where +
                  "object must be [x, y] (m, the cube's centre) or \"held\" (in the "
                  "gripper), got " +
                  j.at("object").dump());
    }
    l.held = true;
  } else {
    l.object = read_xy("object");
  }
  const bool given = j.contains("distractor") && !j.at("distractor").is_null();
  if (task.objects == 2 && !given) {
    throw Error(where + "this task has 2 cubes: give \"distractor\": [x, y]");
  }
  if (task.objects == 1 && given) {
    throw Error(where + "a 1-cube task has no distractor; drop \"distractor\" or set it to null");
  }
  if (given) {
    l.distractor = read_xy("distractor");
    if (!l.held && std::abs(l.distractor[0] - l.object[0]) < 2 * kCubeHalf &&
        std::abs(l.distractor[1] - l.object[1]) < 2 * kCubeHalf) {
      throw Error(where +
                  "the cubes overlap; their centres must be at least 0.04 m apart along x "
                  "or y");
    }
  }
  if (!j.contains("target")) throw Error(where + "needs \"target\": [x, y, z]");
  const Json& t = j.at("target");
  if (!t.is_array() || t.size() != 3) {
    throw Error(where + "target must be [x, y, z] (m), got " + t.dump());
  }
  for (int i = 0; i < 3; ++i) l.target[i] = json_number(t[i], "target");
  const double zlo = kCubeHalf, zhi = std::max(kCubeHalf, task.height);
  if (std::abs(l.target[0]) > hx || std::abs(l.target[1]) > hy || l.target[2] < zlo ||
      l.target[2] > zhi) {
    throw Error(fmt::format("{}target ({}, {}, {}) is outside [{}, {}] x [{}, {}] x [{}, {}] m",
                            where, l.target[0], l.target[1], l.target[2], -hx, hx, -hy, hy, zlo,
                            zhi));
  }
  return l;
}

PandaEnv::Layout PandaEnv::draw_layout(std::uint64_t seed) const {
  Rng rng(seed);
  const double hx = task_.length / 2, hy = task_.width / 2;
  Layout l;
  l.object = {rng.uniform(-hx, hx), rng.uniform(-hy, hy)};
  if (task_.objects == 2) {
    bool placed = false;
    for (int attempt = 0; attempt < 64 && !placed; ++attempt) {
      l.distractor = {rng.uniform(-hx, hx), rng.uniform(-hy, hy)};
      placed = std::abs(l.distractor[0] - l.object[0]) >= kMinGap ||
               std::abs(l.distractor[1] - l.object[1]) >= kMinGap;
    }
    if (!placed) {
      // A floor too small for chance: opposite corners, at least 0.05 m apart along x and y.
      l.object = {-hx, -hy};
      l.distractor = {hx, hy};
    }
  }
  // As panda-gym's PickAndPlace: the target's height drawn, then put on the table with
  // probability 0.3 (a target a push can reach).
  l.target = {rng.uniform(-hx, hx), rng.uniform(-hy, hy),
              rng.uniform(kCubeHalf, std::max(kCubeHalf, task_.height))};
  if (rng.uniform() < kTableTargetProbability) l.target[2] = kCubeHalf;
  return l;
}

void PandaEnv::reset(std::uint64_t seed, std::span<float> obs) {
  LFGEN_CHECK(static_cast<int>(obs.size()) == kObsSize);
  const mjModel* m = pm_->model;
  mjData* d = d_.get();
  layout_ = fixed_ ? fixed_layout_ : draw_layout(seed);
  if (!fixed_ && held_start_drawn(seed, held_start_)) layout_.held = true;
  // A full restore: MuJoCo's defaults for every field (warm start, contacts, applied forces),
  // then the episode's start.
  mj_resetData(m, d);
  arm_.reset();
  auto place = [&](int adr, const std::array<double, 2>& xy) {
    const double q[7] = {xy[0], xy[1], kCubeHalf, 1, 0, 0, 0};
    std::copy(q, q + 7, d->qpos + adr);
  };
  place(pm_->object_qpos, layout_.object);
  if (task_.objects == 2) place(pm_->distractor_qpos, layout_.distractor);
  std::copy(layout_.target.begin(), layout_.target.end(), d->mocap_pos + 3 * pm_->target_mocap);
  mj_forward(m, d);
  const double* tcp = arm_.effector();
  if (layout_.held) {
    // The cube's centre at the effector, the fingertip pads on its faces (half a millimetre
    // in, so that the first substep finds the contacts).
    const double q[7] = {tcp[0], tcp[1], tcp[2], 1, 0, 0, 0};
    std::copy(q, q + 7, d->qpos + pm_->object_qpos);
    arm_.set_fingers(kCubeHalf - kHeldSqueeze);
    mj_forward(m, d);
  }
  arm_.update_jacobian();
  if (task_.goal == Goal::kPick) {
    desired_ = layout_.held
                   ? std::array<double, 3>{tcp[0], tcp[1], kCubeHalf + kLift}
                   : std::array<double, 3>{layout_.object[0], layout_.object[1], kCubeHalf + kLift};
  } else {
    desired_ = layout_.target;
  }
  steps_ = 0;
  done_ = false;
  write_obs(obs);
}

env::StepResult PandaEnv::step(std::span<const float> action, std::span<float> obs) {
  LFGEN_CHECK(static_cast<int>(obs.size()) == kObsSize);
  check_step(kName, done_, act_space_, action);
  ++steps_;
  arm_.set_action(action);
  write_obs(obs);
  env::StepResult r;
  const auto achieved = obs.subspan(kAchieved, kGoalSize);
  const auto desired = obs.subspan(kDesired, kGoalSize);
  r.success = is_success(achieved, desired);
  r.reward = compute_reward(achieved, desired);
  r.truncated = steps_ >= max_steps_;
  done_ = r.truncated;
  return r;
}

void PandaEnv::set_held_start(double probability) {
  held_start_ = check_held_start(probability, kName);
}

bool PandaEnv::is_success(std::span<const float> achieved, std::span<const float> desired) const {
  LFGEN_CHECK(achieved.size() >= kGoalSize && desired.size() >= kGoalSize);
  if (task_.goal == Goal::kPick) return achieved[2] >= desired[2];
  return dist3(achieved, desired) < kGoalDistance;
}

float PandaEnv::compute_reward(std::span<const float> achieved,
                               std::span<const float> desired) const {
  return is_success(achieved, desired) ? goal_reward_ : step_reward_;
}

void PandaEnv::write_obs(std::span<float> obs) const {
  const mjData* d = d_.get();
  arm_.get_obs(obs.first(PandaArm::kObsSize));
  const double* pos = d->qpos + pm_->object_qpos;
  const double* quat = pos + 3;  // w, x, y, z
  const double w = quat[0], x = quat[1], y = quat[2], z = quat[3];
  const double euler[3] = {std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)),
                           std::asin(std::clamp(2 * (w * y - z * x), -1.0, 1.0)),
                           std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))};
  const double* vel = d->qvel + pm_->object_dof;  // linear (world), angular (cube's frame)
  double angular[3];
  mju_rotVecQuat(angular, vel + 3, quat);
  for (int i = 0; i < 3; ++i) {
    obs[kObjectPos + i] = static_cast<float>(pos[i]);
    obs[kObjectEuler + i] = static_cast<float>(euler[i]);
    obs[kObjectVel + i] = static_cast<float>(vel[i]);
    obs[kObjectAngVel + i] = static_cast<float>(angular[i]);
  }
  const int achieved_from = task_.goal == Goal::kReach ? kEffectorPos : kObjectPos;
  for (int i = 0; i < 3; ++i) {
    obs[kAchieved + i] = obs[achieved_from + i];
    obs[kDesired + i] =
        task_.goal == Goal::kReach ? obs[kObjectPos + i] : static_cast<float>(desired_[i]);
  }
}

Json PandaEnv::layout_json() const {
  Json j;
  j["object"] = layout_.held ? Json("held") : Json{layout_.object[0], layout_.object[1]};
  j["distractor"] =
      task_.objects == 2 ? Json{layout_.distractor[0], layout_.distractor[1]} : Json(nullptr);
  j["target"] = {layout_.target[0], layout_.target[1], layout_.target[2]};
  return j;
}

Json PandaEnv::state_json() const {
  const mjModel* m = pm_->model;
  const mjData* d = d_.get();
  auto vec3 = [](const double* v) { return Json{v[0], v[1], v[2]}; };
  Json j;
  j["steps"] = steps_;
  j["time"] = d->time;
  j["effector"] = vec3(d->site_xpos + 3 * pm_->tcp_site);
  j["finger_width"] = d->qpos[kArmJoints] + d->qpos[kArmJoints + 1];
  j["joints"] = std::vector<double>(d->qpos, d->qpos + kArmJoints);
  j["object"] = vec3(d->qpos + pm_->object_qpos);
  j["distractor"] = task_.objects == 2 ? vec3(d->qpos + pm_->distractor_qpos) : Json(nullptr);
  j["target"] = {layout_.target[0], layout_.target[1], layout_.target[2]};
  j["desired_goal"] = {desired_[0], desired_[1], desired_[2]};
  // Held: both fingers touch the cube.
  bool left = false, right = false;
  for (int c = 0; c < d->ncon; ++c) {
    const int b1 = m->geom_bodyid[d->contact[c].geom1], b2 = m->geom_bodyid[d->contact[c].geom2];
    const int other = b1 == pm_->object_body ? b2 : (b2 == pm_->object_body ? b1 : -1);
    left |= other == pm_->left_finger_body;
    right |= other == pm_->right_finger_body;
  }
  j["held"] = left && right;
  j["done"] = done_;
  return j;
}

env::WorldBox PandaEnv::world_box() const {
  env::WorldBox b = views().world_box();
  b.y0 -= (b.x1 - b.x0) / kPanelAspect;  // room for MuJoCo's picture below the views
  return b;
}

TwoViews PandaEnv::views() const {
  return {-0.6, 0.3, -0.3, 0.3, -0.04, 0.7, 0.06};
}

void PandaEnv::draw(env::Canvas& canvas, bool /*beams*/) const {
  const mjModel* m = pm_->model;
  const mjData* d = d_.get();
  const TwoViews v = views();
  const env::Color table{0.86, 0.78, 0.66}, workspace{0.3, 0.3, 0.3}, cube{0.2, 0.6, 0.9},
      distractor{0.85, 0.55, 0.2}, target{0.2, 0.8, 0.3, 0.35}, target_dot{0.1, 0.6, 0.2},
      arm{0.35, 0.35, 0.4}, joint{0.1, 0.1, 0.15}, finger{0.15, 0.15, 0.15}, tcp{0.9, 0.2, 0.2};
  // The table (its top is z = 0), the workspace box.
  canvas.fill_rect(v.x0, v.y0, v.x1 - v.x0, v.y1 - v.y0, table);
  canvas.fill_rect(v.x0 + v.side_dx(), v.y0, v.x1 - v.x0, -v.z0, table);  // z in [z0, 0]
  v.stroke_box(canvas, 0, 0, task_.height / 2, task_.length / 2, task_.width / 2, task_.height / 2,
               workspace, 2.0);
  const double* t = d->mocap_pos + 3 * pm_->target_mocap;
  v.fill_disc(canvas, t[0], t[1], t[2], kGoalDistance, target);
  v.fill_disc(canvas, t[0], t[1], t[2], 0.006, target_dot);
  auto draw_cube = [&](int qadr, const env::Color& c) {
    const double* q = d->qpos + qadr;
    v.fill_box(canvas, q[0], q[1], q[2], kCubeHalf, kCubeHalf, kCubeHalf, c);
  };
  if (task_.objects == 2) draw_cube(pm_->distractor_qpos, distractor);
  draw_cube(pm_->object_qpos, cube);
  // The arm as a chain of its bodies' origins, base to hand, then the fingers and the effector.
  const char* chain[] = {"link0", "link1", "link2", "link3", "link4",
                         "link5", "link6", "link7", "hand"};
  const double* prev = nullptr;
  for (const char* name : chain) {
    const double* x = d->xpos + 3 * mj_name2id(m, mjOBJ_BODY, name);
    if (prev) v.line(canvas, prev, x, arm, 6.0);
    v.fill_disc(canvas, x[0], x[1], x[2], 0.012, joint);
    prev = x;
  }
  v.line(canvas, prev, d->site_xpos + 3 * pm_->tcp_site, arm, 3.0);
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    if (b != pm_->left_finger_body && b != pm_->right_finger_body) continue;
    const double* x = d->geom_xpos + 3 * g;
    v.fill_disc(canvas, x[0], x[1], x[2], 0.008, finger);
  }
  const double* e = d->site_xpos + 3 * pm_->tcp_site;
  v.fill_disc(canvas, e[0], e[1], e[2], 0.007, tcp);
  v.captions(canvas);
  // MuJoCo's picture, at the canvas's resolution, below the views and as wide as they are.
  const env::WorldBox b = v.world_box();
  const double w = b.x1 - b.x0, h = w / kPanelAspect;
  int width_px = std::max(1, static_cast<int>(w * canvas.pixels_per_unit()));
  int height_px = std::max(1, static_cast<int>(h * canvas.pixels_per_unit()));
  std::vector<unsigned char> rgb;
  std::string why;
  if (render_scene(m, d, width_px, height_px, rgb, &why)) {
    canvas.image(b.x0, b.y0 - h, w, h, rgb.data(), width_px, height_px);
  } else {
    canvas.text(b.x0 + 0.02 * w, b.y0 - 0.5 * h, "no MuJoCo view: " + why, env::Color{0.4, 0, 0},
                11.0);
  }
}

}  // namespace lfgen::domains::pick_place
