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

#include "actions.h"
#include "base/error.h"
#include "base/random.h"
#include "bindings.h"
#include "convert.h"
#include "env/canvas.h"
#include "env/episode_record.h"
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

// The env of a spec file at a fidelity, for a task (None: the fidelity's target) and env
// options given from Python.
env::SpecEnv spec_env_from_py(const std::string& spec_path, const std::string& fidelity,
                              const py::object& task, const py::dict& options) {
  const oomdp::Spec spec = oomdp::load_spec(spec_path);
  env::SpecEnvRequest r;
  r.fidelity = fidelity_from_py(fidelity);
  r.task = task_from_py(task, "task");
  r.overrides = env_options_from_py(options);
  return env::make_spec_env(spec, r);
}

// One env of a spec: lfgen.Env's core. It keeps the current episode's seed and actions (an
// env::EpisodeRecord), so that lfgen.Env can be pickled and copied: episode() hands them out,
// replay() rebuilds the state from them (env/episode_record.h).
class EnvCore {
 public:
  EnvCore(const std::string& spec_path, const std::string& fidelity, const py::object& task,
          const py::dict& options)
      : built_(spec_env_from_py(spec_path, fidelity, task, options)),
        record_(built_.env->action_space().flat_size()) {
    obs_.assign(env().observation_space().flat_size(), 0.0F);
    act_.assign(env().action_space().flat_size(), 0.0F);
    goal_ = env::as_goal_env(env());
    record_.reserve(std::min(env().max_episode_steps(), 4096));
  }

  env::Env& env() const { return *built_.env; }

  py::array_t<float> reset(std::uint64_t seed) {
    env().reset(seed, obs_);
    started_ = true;
    record_.start(seed);
    return observation();
  }

  // (observation, reward, terminated, truncated, success)
  py::tuple step(const py::handle& action) {
    if (!started_) {
      throw Error(built_.env_name + ": step() before the first reset(); call reset() first");
    }
    read_action(action, env().action_space(), act_);
    const env::StepResult r = env().step(act_, obs_);
    record_.record(act_);
    return py::make_tuple(observation(), r.reward, r.terminated, r.truncated, r.success);
  }

  // The current episode: (seed, actions as taken (steps x action size), clipped), or None
  // before the first reset.
  py::object episode() const {
    if (!started_) return py::none();
    const auto dim = static_cast<py::ssize_t>(act_.size());
    const std::span<const float> taken = record_.actions();
    py::array_t<float> actions({static_cast<py::ssize_t>(record_.steps()), dim});
    std::copy(taken.begin(), taken.end(), actions.mutable_data());
    return py::make_tuple(record_.seed(), actions);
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
    record_.assign(seed, std::span<const float>(actions.data(), std::size_t(actions.size())));
    started_ = true;
    const env::Replayed r = env::replay_episode(env(), record_, obs_);
    if (r.steps < record_.steps()) {
      // An action after the episode's end: the env refuses it with its own message, as step().
      env().step(record_.actions().subspan(std::size_t(r.steps) * act_.size(), act_.size()), obs_);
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
  env::EpisodeRecord record_;  // the current episode, with started_
  bool started_ = false;
};

// A batch of envs of a spec: lfgen.VectorEnv's core. Observations, rewards and flags live in
// the C++ VecEnv's buffers; the numpy arrays handed out are views of them. Its VecEnv records
// each env's current episode (env/episode_record.h), so that lfgen.VectorEnv can be pickled and
// copied: state() hands the records out, restore() replays them (VecEnv::restore_env).
class VecEnvCore {
 public:
  VecEnvCore(const std::string& spec_path, const std::string& fidelity, int num_envs,
             const py::object& task, std::uint64_t seed, const py::dict& options) {
    if (num_envs < 1 || num_envs > 65536) {
      throw Error("num_envs must be 1..65536, got " + std::to_string(num_envs));
    }
    env::SpecEnv first = spec_env_from_py(spec_path, fidelity, task, options);
    const env::EnvInfo& info = env::Registry::global().get(first.env_name);
    std::vector<std::unique_ptr<env::Env>> envs;
    envs.push_back(std::move(first.env));
    for (int i = 1; i < num_envs; ++i) envs.push_back(info.make(first.task, first.options));
    built_ = std::move(first);
    vec_ = std::make_unique<env::VecEnv>(std::move(envs), seed, /*record_episodes=*/true);
    goal_conditioned_ = env::as_goal_env(vec_->env(0)) != nullptr;
    actions_.assign(std::size_t(num_envs) * vec_->action_dim(), 0.0F);
    done_.assign(num_envs, 0);
    success_.assign(num_envs, 0);
    success_mask_.assign(num_envs, 0);
    steps_.assign(num_envs, 0);
    ep_success_.assign(num_envs, 0);
    ep_return_.assign(num_envs, 0.0);
    ep_length_.assign(num_envs, 0);
  }

  env::VecEnv& vec() { return *vec_; }

  // Where the batch stands: (seed, [episode index per env], [current episode's actions per env,
  // (steps, action size) float32], total steps).
  py::tuple state() const {
    const py::ssize_t dim = vec_->action_dim();
    py::list episodes, actions;
    for (int i = 0; i < vec_->num_envs(); ++i) {
      episodes.append(vec_->episode_index(i));
      const std::span<const float> a = vec_->episode_record(i).actions();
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
    }
    vec_->set_total_steps(total_steps);
    any_done_ = true;  // the episode buffers are cleared at the next step
  }
  const env::SpecEnv& built() const { return built_; }

  void reset(std::uint64_t seed) {
    py::gil_scoped_release release;
    vec_->reset(seed);
  }

  void start_next_episodes() {
    py::gil_scoped_release release;
    vec_->start_next_episodes();
  }

  // Steps every env; returns how many episodes ended, whose statistics are then in the
  // episode buffers (episode_views).
  int step(const py::array& actions) {
    read_actions(actions, vec_->action_space(), vec_->num_envs(), actions_);
    {
      py::gil_scoped_release release;
      vec_->step(actions_);
    }
    // The step info of the envs whose episode went on, as Gymnasium's vector envs batch it:
    // an ended episode's is its final_info, and the env's rows of `success` and `steps_` are
    // left 0.
    const auto successes = vec_->successes();
    const auto terminated = vec_->terminated();
    const auto truncated = vec_->truncated();
    for (std::size_t i = 0; i < success_.size(); ++i) {
      success_mask_[i] = !(terminated[i] || truncated[i]);
      success_[i] = success_mask_[i] && successes[i];
      steps_[i] = success_mask_[i] ? vec_->env(static_cast<int>(i)).episode_steps() : 0;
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
  // Per env, the steps taken in its episode where it went on, else 0: a goal env's step info
  // `episode_steps` (lfgen.GoalEnv's); an ended episode's is its length (ep_length_).
  std::vector<std::int64_t> steps_;
  // Whether the envs are goal-conditioned (lfgen.make builds a GoalEnv), whose step info
  // carries episode_steps.
  bool goal_conditioned_ = false;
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
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

 private:
  env::SpecEnv built_;
  std::unique_ptr<env::VecEnv> vec_;
  std::vector<float> actions_;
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
             return py::make_tuple(
                 view(c.success_.data(), n, 0, self, py::dtype("bool")),
                 view(c.success_mask_.data(), n, 0, self, py::dtype("bool")),
                 view(c.steps_.data(), n, 0, self, py::dtype::of<std::int64_t>()));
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
      .def_property_readonly("goal_conditioned",
                             [](const VecEnvCore& c) { return c.goal_conditioned_; })
      .def_property_readonly("max_episode_steps",
                             [](VecEnvCore& c) { return c.vec().env(0).max_episode_steps(); })
      .def_property_readonly("total_steps", [](VecEnvCore& c) { return c.vec().total_steps(); });
}

}  // namespace lfgen::python
