// The env cores behind lfgen.Env and lfgen.VectorEnv (python/lfgen/): a spec's env at one
// fidelity, stepped with preallocated buffers. The Gymnasium surface (spaces, seeding, info
// dicts) is the Python layer's; these hold the C++ envs and move numbers.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/random.h"
#include "bindings.h"
#include "convert.h"
#include "env/canvas.h"
#include "env/goal_env.h"
#include "env/spec_env.h"
#include "env/vec_env.h"
#include "oomdp/spec.h"

namespace lfgen::python {
namespace {

py::dict space_dict(const env::Space& s) {
  py::dict d;
  d["kind"] = s.is_discrete() ? "discrete" : "box";
  if (s.is_discrete()) {
    d["n"] = s.n();
  } else {
    d["shape"] = py::tuple(py::cast(s.shape()));
    d["low"] = py::array_t<float>(static_cast<py::ssize_t>(s.low().size()), s.low().data());
    d["high"] = py::array_t<float>(static_cast<py::ssize_t>(s.high().size()), s.high().data());
  }
  return d;
}

// "(1, 4)", "(4,)", "()": a shape as Python writes it.
template <typename Int>
std::string shape_text(const Int* dims, std::size_t ndim) {
  std::string s = "(";
  for (std::size_t d = 0; d < ndim; ++d) {
    if (d > 0) s += ", ";
    s += std::to_string(dims[d]);
  }
  return s + (ndim == 1 ? ",)" : ")");
}

// "the action" (one env's) or "actions[i]" (row i of a batch): built only for a message.
std::string action_name(int index) {
  return index < 0 ? std::string("the action") : "actions[" + std::to_string(index) + "]";
}

// A Box action's finite values clipped to the bounds, as panda-gym and Gymnasium-Robotics clip
// theirs (an agent adding Gaussian noise relies on it); NaN and infinities are refused. An
// action inside the bounds is left bit for bit as it is.
void clip_box_action(std::span<float> a, const env::Space& space, int index) {
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!std::isfinite(a[k])) {
      throw Error(action_name(index) + " has " + std::to_string(a[k]) + " at element " +
                  std::to_string(k) + "; give finite numbers (finite values outside " +
                  space.describe() + " are clipped to its bounds)");
    }
    a[k] = std::clamp(a[k], space.low()[k], space.high()[k]);
  }
}

// Reads one action into `out`. Discrete: one integer (a Python int, a numpy integer or a 0-d
// array; an integral float is taken too), never an array of shape (1,) or a list. Box: numbers
// of exactly the space's shape (a (4,) action, not (1, 4) or (2, 2)), clipped as above.
// Anything else is refused with a message naming the space.
void read_action(const py::handle& action, const env::Space& space, std::span<float> out) {
  const auto shown = [&] { return py::repr(action).cast<std::string>(); };
  if (space.is_discrete()) {
    const std::string want = "the action must be one integer in [0, " + std::to_string(space.n()) +
                             ") for " + space.describe() + ", got ";
    if (py::isinstance<py::array>(action)) {
      const auto a = py::reinterpret_borrow<py::array>(action);
      if (a.ndim() != 0) {
        throw Error(want + "an array of shape " +
                    shape_text(a.shape(), static_cast<std::size_t>(a.ndim())) + ": " + shown());
      }
    } else if (py::isinstance<py::sequence>(action)) {
      throw Error(want + shown());
    }
    double v = 0.0;
    try {
      v = action.cast<double>();
    } catch (const py::cast_error&) {
      throw Error(want + shown());
    }
    out[0] = static_cast<float>(v);
    if (!space.contains(out)) {
      throw Error("the action " + shown() + " is outside " + space.describe() +
                  "; give one inside the action space");
    }
    return;
  }
  py::array_t<float, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(action);
  } catch (const py::error_already_set&) {
  }
  const std::vector<int>& shape = space.shape();
  const std::string want = "the action must be " + std::to_string(out.size()) +
                           " numbers of shape " + shape_text(shape.data(), shape.size()) + " for " +
                           space.describe() + ", got ";
  if (!a) throw Error(want + shown());
  bool same = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (std::size_t d = 0; same && d < shape.size(); ++d) same = a.shape(d) == shape[d];
  if (!same) {
    throw Error(want + "shape " + shape_text(a.shape(), static_cast<std::size_t>(a.ndim())) + ": " +
                shown());
  }
  std::copy(a.data(), a.data() + out.size(), out.begin());
  clip_box_action(out, space, -1);
}

py::array_t<std::uint8_t> render_rgb(const env::Env& e, int width_px, bool beams) {
  if (width_px < 16 || width_px > 8192) {
    throw Error("render width must be 16..8192 pixels, got " + std::to_string(width_px));
  }
  const env::WorldBox box = e.world_box();
  env::Canvas canvas(width_px, box.x0, box.y0, box.x1, box.y1);
  e.draw(canvas, beams);
  py::array_t<std::uint8_t> out({canvas.height_px(), canvas.width_px(), 3});
  canvas.read_rgb(
      std::span<unsigned char>(out.mutable_data(), static_cast<std::size_t>(out.size())));
  return out;
}

// One env of a spec: lfgen.Env's core. It keeps the current episode's seed and actions, so
// that lfgen.Env can be pickled and copied: the C++ envs cannot hand their state out, but every
// draw of an episode comes from its seed, so replaying its actions from the seed rebuilds the
// state exactly.
class EnvCore {
 public:
  EnvCore(const std::string& spec_path, const std::string& fidelity, const py::object& task,
          const py::dict& options) {
    const oomdp::Spec spec = oomdp::load_spec(spec_path);
    env::SpecEnvRequest r;
    r.fidelity = fidelity_from_py(fidelity);
    r.task = task_from_py(task, "task");
    r.overrides = env_options_from_py(options);
    built_ = env::make_spec_env(spec, r);
    obs_.assign(env().observation_space().flat_size(), 0.0F);
    act_.assign(env().action_space().flat_size(), 0.0F);
    goal_ = env::as_goal_env(env());
    episode_actions_.reserve(std::size_t(std::min(env().max_episode_steps(), 4096)) * act_.size());
  }

  env::Env& env() const { return *built_.env; }

  py::array_t<float> reset(std::uint64_t seed) {
    env().reset(seed, obs_);
    started_ = true;
    episode_seed_ = seed;
    episode_actions_.clear();
    return observation();
  }

  // (observation, reward, terminated, truncated, success)
  py::tuple step(const py::handle& action) {
    if (!started_) {
      throw Error(built_.env_name + ": step() before the first reset(); call reset() first");
    }
    read_action(action, env().action_space(), act_);
    const env::StepResult r = env().step(act_, obs_);
    episode_actions_.insert(episode_actions_.end(), act_.begin(), act_.end());
    return py::make_tuple(observation(), r.reward, r.terminated, r.truncated, r.success);
  }

  // The current episode: (seed, actions as taken (steps x action size), clipped), or None
  // before the first reset.
  py::object episode() const {
    if (!started_) return py::none();
    const auto dim = static_cast<py::ssize_t>(act_.size());
    const auto steps = static_cast<py::ssize_t>(episode_actions_.size()) / dim;
    py::array_t<float> actions({steps, dim});
    std::copy(episode_actions_.begin(), episode_actions_.end(), actions.mutable_data());
    return py::make_tuple(episode_seed_, actions);
  }

  // Replays an episode read by episode(): reset(seed), then its actions in order. Returns the
  // observation, that of the episode's last step.
  py::array_t<float> replay(
      std::uint64_t seed,
      const py::array_t<float, py::array::c_style | py::array::forcecast>& actions) {
    const auto dim = static_cast<py::ssize_t>(act_.size());
    if (actions.ndim() != 2 || actions.shape(1) != dim) {
      throw Error("replay: actions must have shape (steps, " + std::to_string(dim) + ")");
    }
    reset(seed);
    for (py::ssize_t t = 0; t < actions.shape(0); ++t) {
      const std::span<const float> a(actions.data() + t * dim, static_cast<std::size_t>(dim));
      env().step(a, obs_);
      episode_actions_.insert(episode_actions_.end(), a.begin(), a.end());
    }
    return observation();
  }

  bool terminates_on_success() const { return goal_ != nullptr && goal_->terminates_on_success(); }

  py::array_t<float> observation() const {
    return py::array_t<float>(static_cast<py::ssize_t>(obs_.size()), obs_.data());
  }

  py::object goal_layout() const {
    if (!goal_) return py::none();
    const env::GoalLayout g = goal_->goal_layout();
    return py::make_tuple(g.achieved_offset, g.desired_offset, g.size);
  }

  // Rewards (or successes) of goal pairs: rows of `achieved` and `desired` (..., size).
  py::array_t<float> goal_values(
      const py::array_t<float, py::array::c_style | py::array::forcecast>& achieved,
      const py::array_t<float, py::array::c_style | py::array::forcecast>& desired,
      bool success) const {
    if (!goal_) throw Error(built_.env_name + " is not goal-conditioned: it has no compute_reward");
    const int size = goal_->goal_layout().size;
    if (achieved.ndim() < 1 || achieved.shape(achieved.ndim() - 1) != size ||
        achieved.ndim() != desired.ndim() || achieved.size() != desired.size()) {
      throw Error("achieved_goal and desired_goal must have the same shape (..., " +
                  std::to_string(size) + ")");
    }
    std::vector<py::ssize_t> shape(achieved.shape(), achieved.shape() + achieved.ndim() - 1);
    py::array_t<float> out(shape);
    const py::ssize_t rows = achieved.size() / size;
    float* o = out.mutable_data();
    for (py::ssize_t i = 0; i < rows; ++i) {
      const std::span<const float> a(achieved.data() + i * size, size);
      const std::span<const float> d(desired.data() + i * size, size);
      o[i] = success ? float(goal_->is_success(a, d)) : goal_->compute_reward(a, d);
    }
    return out;
  }

  const env::SpecEnv& built() const { return built_; }

 private:
  env::SpecEnv built_;
  std::vector<float> obs_, act_;
  const env::GoalEnv* goal_ = nullptr;
  bool started_ = false;
  std::uint64_t episode_seed_ = 0;
  std::vector<float> episode_actions_;  // steps x action size
};

// A batch of envs of a spec: lfgen.VectorEnv's core. Observations, rewards and flags live in
// the C++ VecEnv's buffers; the numpy arrays handed out are views of them. It keeps each env's
// current episode's actions (as EnvCore does), so that lfgen.VectorEnv can be pickled and
// copied: state() and restore() (VecEnv::restore_env replays them from the episode's seed). The
// per-env buffers grow to the longest episode and are reused, so steps allocate nothing then.
class VecEnvCore {
 public:
  VecEnvCore(const std::string& spec_path, const std::string& fidelity, int num_envs,
             const py::object& task, std::uint64_t seed, const py::dict& options) {
    if (num_envs < 1 || num_envs > 65536) {
      throw Error("num_envs must be 1..65536, got " + std::to_string(num_envs));
    }
    const oomdp::Spec spec = oomdp::load_spec(spec_path);
    env::SpecEnvRequest r;
    r.fidelity = fidelity_from_py(fidelity);
    r.task = task_from_py(task, "task");
    r.overrides = env_options_from_py(options);
    env::SpecEnv first = env::make_spec_env(spec, r);
    const env::EnvInfo& info = env::Registry::global().get(first.env_name);
    std::vector<std::unique_ptr<env::Env>> envs;
    envs.push_back(std::move(first.env));
    for (int i = 1; i < num_envs; ++i) envs.push_back(info.make(first.task, first.options));
    built_ = std::move(first);
    vec_ = std::make_unique<env::VecEnv>(std::move(envs), seed);
    actions_.assign(std::size_t(num_envs) * vec_->action_dim(), 0.0F);
    done_.assign(num_envs, 0);
    success_.assign(num_envs, 0);
    success_mask_.assign(num_envs, 0);
    ep_success_.assign(num_envs, 0);
    ep_return_.assign(num_envs, 0.0);
    ep_length_.assign(num_envs, 0);
    episode_actions_.resize(num_envs);
  }

  env::VecEnv& vec() { return *vec_; }

  // Where the batch stands: (seed, [episode index per env], [current episode's actions per env,
  // (steps, action size) float32], total steps).
  py::tuple state() const {
    const py::ssize_t dim = vec_->action_dim();
    py::list episodes, actions;
    for (int i = 0; i < vec_->num_envs(); ++i) {
      episodes.append(vec_->episode_index(i));
      const std::vector<float>& a = episode_actions_[i];
      py::array_t<float> rows({static_cast<py::ssize_t>(a.size()) / dim, dim});
      std::copy(a.begin(), a.end(), rows.mutable_data());
      actions.append(rows);
    }
    return py::make_tuple(vec_->seed(), episodes, actions, vec_->total_steps());
  }

  // Puts a batch built with state()'s seed where state() says (before any step).
  void restore(const py::list& episodes, const py::list& actions, long long total_steps) {
    const int n = vec_->num_envs();
    if (py::len(episodes) != std::size_t(n) || py::len(actions) != std::size_t(n)) {
      throw Error("restore: " + std::to_string(n) + " episode indices and action arrays expected");
    }
    for (int i = 0; i < n; ++i) {
      auto a = actions[i].cast<py::array_t<float, py::array::c_style | py::array::forcecast>>();
      const std::span<const float> rows(a.data(), static_cast<std::size_t>(a.size()));
      vec_->restore_env(i, episodes[i].cast<std::uint64_t>(), rows);
      episode_actions_[i].assign(rows.begin(), rows.end());
    }
    vec_->set_total_steps(total_steps);
    any_done_ = true;  // the episode buffers are cleared at the next step
  }
  const env::SpecEnv& built() const { return built_; }

  void reset(std::uint64_t seed) {
    py::gil_scoped_release release;
    vec_->reset(seed);
    for (auto& a : episode_actions_) a.clear();
  }

  void start_next_episodes() {
    py::gil_scoped_release release;
    vec_->start_next_episodes();
    for (auto& a : episode_actions_) a.clear();
  }

  // Steps every env; returns how many episodes ended, whose statistics are then in the
  // episode buffers (episode_views).
  int step(const py::array& actions) {
    read_actions(actions);
    {
      py::gil_scoped_release release;
      vec_->step(actions_);
      record_actions();
    }
    // The step info of the envs whose episode went on, as Gymnasium's vector envs batch it:
    // an ended episode's is its final_info, and the env's row of `success` is left 0.
    const auto successes = vec_->successes();
    const auto terminated = vec_->terminated();
    const auto truncated = vec_->truncated();
    for (std::size_t i = 0; i < success_.size(); ++i) {
      success_mask_[i] = !(terminated[i] || truncated[i]);
      success_[i] = success_mask_[i] && successes[i];
    }
    const auto finished = vec_->finished();
    if (!finished.empty() || any_done_) {
      // Rows of envs whose episode did not end hold 0, as Gymnasium's.
      std::fill(done_.begin(), done_.end(), 0);
      std::fill(ep_success_.begin(), ep_success_.end(), 0);
      std::fill(ep_return_.begin(), ep_return_.end(), 0.0);
      std::fill(ep_length_.begin(), ep_length_.end(), 0);
      for (const auto& f : finished) {
        done_[f.env_index] = 1;
        ep_return_[f.env_index] = f.episode_return;
        ep_length_[f.env_index] = f.length;
        ep_success_[f.env_index] = f.success;
      }
      any_done_ = !finished.empty();
    }
    return static_cast<int>(finished.size());
  }

  // Per env, for the episodes that ended in the last step (where done): return, length,
  // success; 0 in the rows of other envs. Preallocated.
  std::vector<std::uint8_t> done_, ep_success_;
  // Per env, the last step's success where its episode went on (success_mask_), else 0.
  std::vector<std::uint8_t> success_, success_mask_;
  std::vector<double> ep_return_;
  std::vector<std::int64_t> ep_length_;

  // `batches` batch steps with uniformly random actions drawn in C++: the C++ rate that
  // bench/python_vec_env_bench.py compares Python's against. Returns seconds.
  double random_steps(long long batches, std::uint64_t seed) {
    py::gil_scoped_release release;
    const env::Space& as = vec_->action_space();
    const int dim = vec_->action_dim();
    Rng rng(seed);
    const auto t0 = std::chrono::steady_clock::now();
    for (long long b = 0; b < batches; ++b) {
      for (int i = 0; i < vec_->num_envs(); ++i) {
        float* a = actions_.data() + std::size_t(i) * dim;
        if (as.is_discrete()) {
          a[0] = static_cast<float>(rng.below(as.n()));
        } else {
          for (int k = 0; k < dim; ++k) a[k] = float(rng.uniform(as.low()[k], as.high()[k]));
        }
      }
      vec_->step(actions_);
      record_actions();
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

 private:
  // After a step: each env's row of actions_ joins its episode's actions, or, where the
  // episode ended, its buffer is emptied for the next episode.
  void record_actions() {
    const auto dim = static_cast<std::size_t>(vec_->action_dim());
    const auto terminated = vec_->terminated();
    const auto truncated = vec_->truncated();
    for (std::size_t i = 0; i < episode_actions_.size(); ++i) {
      std::vector<float>& e = episode_actions_[i];
      if (terminated[i] || truncated[i]) {
        e.clear();
      } else {
        e.insert(e.end(), actions_.begin() + i * dim, actions_.begin() + (i + 1) * dim);
      }
    }
  }

  template <typename T>
  void convert(const py::array& a) {
    const T* src = static_cast<const T*>(a.data());
    for (std::size_t i = 0; i < actions_.size(); ++i) actions_[i] = static_cast<float>(src[i]);
  }

  // The batch's actions -> actions_ (no allocation for C-contiguous int or float arrays);
  // every action is checked (Box rows clipped as one env's are) before any env steps, so a
  // refused batch changes nothing.
  void read_actions(const py::array& actions) {
    const int n = vec_->num_envs();
    const int dim = vec_->action_dim();
    const env::Space& as = vec_->action_space();
    const bool shape_ok = as.is_discrete() ? (actions.ndim() == 1 && actions.shape(0) == n)
                                           : (actions.ndim() == 2 && actions.shape(0) == n &&
                                              actions.shape(1) == dim);
    if (!shape_ok) {
      const std::string got = shape_text(actions.shape(), static_cast<std::size_t>(actions.ndim()));
      throw Error("actions must have shape " +
                  (as.is_discrete() ? "(" + std::to_string(n) + ",)"
                                    : "(" + std::to_string(n) + ", " + std::to_string(dim) + ")") +
                  " (num_envs" + (as.is_discrete() ? "" : " x action size") + ") for " +
                  as.describe() + ", got " + got);
    }
    const py::dtype dt = actions.dtype();
    const bool contiguous = (actions.flags() & py::array::c_style) != 0;
    if (contiguous && dt.is(py::dtype::of<std::int64_t>())) {
      convert<std::int64_t>(actions);
    } else if (contiguous && dt.is(py::dtype::of<std::int32_t>())) {
      convert<std::int32_t>(actions);
    } else if (contiguous && dt.is(py::dtype::of<float>())) {
      convert<float>(actions);
    } else if (contiguous && dt.is(py::dtype::of<double>())) {
      convert<double>(actions);
    } else {
      const char kind = dt.kind();
      if (kind != 'i' && kind != 'u' && kind != 'f' && kind != 'b') {
        throw Error("actions must be a numeric numpy array, got dtype " +
                    py::repr(dt).cast<std::string>());
      }
      auto f = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(actions);
      std::copy(f.data(), f.data() + actions_.size(), actions_.begin());
    }
    for (int i = 0; i < n; ++i) {
      const std::span<float> a(actions_.data() + std::size_t(i) * dim, dim);
      if (!as.is_discrete()) {
        clip_box_action(a, as, i);
      } else if (!as.contains(a)) {
        throw Error("actions[" + std::to_string(i) +
                    "] = " + (dim == 1 ? std::to_string(a[0]) : std::string("(vector)")) +
                    " is outside " + as.describe() + "; give actions inside the action space");
      }
    }
  }

  env::SpecEnv built_;
  std::unique_ptr<env::VecEnv> vec_;
  std::vector<float> actions_;
  std::vector<std::vector<float>> episode_actions_;  // per env: steps x action size
  bool any_done_ = false;
};

// A numpy view of `n` x `dim` elements owned by `owner` (kept alive by the array).
template <typename T>
py::array view(const T* data, py::ssize_t n, py::ssize_t dim, const py::handle& owner,
               const py::dtype& dt) {
  if (dim == 0) {
    return py::array(dt, {n}, {py::ssize_t(sizeof(T))}, data, owner);
  }
  return py::array(dt, {n, dim}, {py::ssize_t(sizeof(T)) * dim, py::ssize_t(sizeof(T))}, data,
                   owner);
}

py::dict spec_env_dict(const env::SpecEnv& b) {
  py::dict d;
  d["env_name"] = b.env_name;
  d["fidelity"] = oomdp::fidelity_name(b.fidelity);
  d["task"] = to_py(Json(b.task));
  d["source_task"] = b.source_task;
  py::dict opts;
  for (const auto& [k, v] : b.options.values) opts[py::str(k)] = v;
  d["options"] = opts;
  return d;
}

}  // namespace

void bind_envs(py::module_& m) {
  py::class_<EnvCore>(m, "_EnvCore", "The C++ env behind lfgen.Env (internal).")
      .def(py::init<const std::string&, const std::string&, const py::object&, const py::dict&>(),
           py::arg("spec"), py::arg("fidelity"), py::arg("task"), py::arg("options"))
      .def("reset", &EnvCore::reset, py::arg("seed"))
      .def("step", &EnvCore::step, py::arg("action"))
      .def("episode", &EnvCore::episode)
      .def("replay", &EnvCore::replay, py::arg("seed"), py::arg("actions"))
      .def("observation", &EnvCore::observation)
      .def(
          "render",
          [](const EnvCore& e, int width, bool beams) { return render_rgb(e.env(), width, beams); },
          py::arg("width") = 480, py::arg("beams") = false)
      .def("state", [](const EnvCore& e) { return to_py(e.env().state_json()); })
      .def("layout", [](const EnvCore& e) { return to_py(e.env().layout_json()); })
      .def("compute_reward",
           [](const EnvCore& e,
              const py::array_t<float, py::array::c_style | py::array::forcecast>& a,
              const py::array_t<float, py::array::c_style | py::array::forcecast>& d) {
             return e.goal_values(a, d, false);
           })
      .def("is_success",
           [](const EnvCore& e,
              const py::array_t<float, py::array::c_style | py::array::forcecast>& a,
              const py::array_t<float, py::array::c_style | py::array::forcecast>& d) {
             return e.goal_values(a, d, true);
           })
      .def_property_readonly("goal_layout", &EnvCore::goal_layout)
      .def_property_readonly("terminates_on_success", &EnvCore::terminates_on_success)
      .def_property_readonly(
          "observation_space",
          [](const EnvCore& e) { return space_dict(e.env().observation_space()); })
      .def_property_readonly("action_space",
                             [](const EnvCore& e) { return space_dict(e.env().action_space()); })
      .def_property_readonly("info", [](const EnvCore& e) { return spec_env_dict(e.built()); })
      .def_property_readonly("episode_steps",
                             [](const EnvCore& e) { return e.env().episode_steps(); })
      .def_property_readonly("max_episode_steps",
                             [](const EnvCore& e) { return e.env().max_episode_steps(); });

  py::class_<VecEnvCore>(m, "_VecEnvCore", "The C++ VecEnv behind lfgen.VectorEnv (internal).")
      .def(py::init<const std::string&, const std::string&, int, const py::object&, std::uint64_t,
                    const py::dict&>(),
           py::arg("spec"), py::arg("fidelity"), py::arg("num_envs"), py::arg("task"),
           py::arg("seed"), py::arg("options"))
      .def("reset", &VecEnvCore::reset, py::arg("seed"))
      .def("start_next_episodes", &VecEnvCore::start_next_episodes)
      .def(
          "render",
          [](VecEnvCore& c, int i, int width) {
            if (i < 0 || i >= c.vec().num_envs()) {
              throw Error("env index " + std::to_string(i) + " is outside 0.." +
                          std::to_string(c.vec().num_envs() - 1));
            }
            return render_rgb(c.vec().env(i), width, false);
          },
          py::arg("index"), py::arg("width") = 480)
      .def("step", &VecEnvCore::step, py::arg("actions"))
      .def("state", &VecEnvCore::state)
      .def("restore", &VecEnvCore::restore, py::arg("episodes"), py::arg("actions"),
           py::arg("total_steps"))
      .def("random_steps", &VecEnvCore::random_steps, py::arg("batches"), py::arg("seed") = 0)
      // Views of the C++ buffers, valid for the core's life; their contents change at each
      // step and reset.
      .def("views",
           [](py::object self) {
             auto& c = self.cast<VecEnvCore&>();
             env::VecEnv& v = c.vec();
             const py::ssize_t n = v.num_envs(), d = v.obs_dim();
             return py::make_tuple(
                 view(v.observations().data(), n, d, self, py::dtype::of<float>()),
                 view(v.rewards().data(), n, 0, self, py::dtype::of<float>()),
                 view(v.terminated().data(), n, 0, self, py::dtype("bool")),
                 view(v.truncated().data(), n, 0, self, py::dtype("bool")),
                 view(v.final_observations().data(), n, d, self, py::dtype::of<float>()));
           })
      .def("episode_views",
           [](py::object self) {
             auto& c = self.cast<VecEnvCore&>();
             const py::ssize_t n = c.vec().num_envs();
             return py::make_tuple(
                 view(c.done_.data(), n, 0, self, py::dtype("bool")),
                 view(c.ep_return_.data(), n, 0, self, py::dtype::of<double>()),
                 view(c.ep_length_.data(), n, 0, self, py::dtype::of<std::int64_t>()),
                 view(c.ep_success_.data(), n, 0, self, py::dtype("bool")));
           })
      .def("step_info_views",
           [](py::object self) {
             auto& c = self.cast<VecEnvCore&>();
             const py::ssize_t n = c.vec().num_envs();
             return py::make_tuple(view(c.success_.data(), n, 0, self, py::dtype("bool")),
                                   view(c.success_mask_.data(), n, 0, self, py::dtype("bool")));
           })
      .def(
          "finished",
          [](VecEnvCore& c) {
            py::list out;
            for (const auto& s : c.vec().finished()) {
              out.append(py::make_tuple(s.env_index, s.episode_return, s.length, s.success));
            }
            return out;
          },
          "Episodes that ended in the last step: (env_index, return, length, success).")
      .def_property_readonly("observation_space",
                             [](VecEnvCore& c) { return space_dict(c.vec().observation_space()); })
      .def_property_readonly("action_space",
                             [](VecEnvCore& c) { return space_dict(c.vec().action_space()); })
      .def_property_readonly("info", [](const VecEnvCore& c) { return spec_env_dict(c.built()); })
      .def_property_readonly("num_envs", [](VecEnvCore& c) { return c.vec().num_envs(); })
      .def_property_readonly("max_episode_steps",
                             [](VecEnvCore& c) { return c.vec().env(0).max_episode_steps(); })
      .def_property_readonly("total_steps", [](VecEnvCore& c) { return c.vec().total_steps(); });
}

}  // namespace lfgen::python
