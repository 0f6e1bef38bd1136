#include "py_env.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "base/error.h"
#include "base/quote.h"
#include "convert.h"
#include "env/goal_env.h"
#include "env/registry.h"

namespace lfgen::python {
namespace {

// The Python traceback of `e` as text (traceback.format_exception's lines, joined).
std::string traceback_text(const py::error_already_set& e) {
  try {
    const py::object lines =
        py::module_::import("traceback").attr("format_exception")(e.type(), e.value(), e.trace());
    std::string out = py::str("").attr("join")(lines).cast<std::string>();
    while (!out.empty() && out.back() == '\n') out.pop_back();
    return out;
  } catch (const py::error_already_set&) {
    return e.what();
  }
}

// Runs f() (the GIL held); a Python exception becomes an lfgen::Error naming the env and the
// call, carrying the traceback.
template <class F>
decltype(auto) call_python(const std::string& env, const char* what, F&& f) {
  std::string traceback;
  try {
    return f();
  } catch (const py::error_already_set& e) {
    traceback = traceback_text(e);
  } catch (const py::cast_error& e) {
    traceback = std::string("a value of the wrong type (") + e.what() +
                "): see lfgen.register_env for what each call returns";
  }
  throw Error("python env '" + env + "': " + what + " raised an exception:\n" + traceback);
}

template <class T>
void copy_as_float(const void* data, std::span<float> out) {
  const auto* p = static_cast<const T*>(data);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<float>(p[i]);
}

// Copies the numbers of `o` (an array of out.size() numbers, any shape) into `out`. A
// C-contiguous buffer of a native numeric type (what numpy arrays are) is read in place,
// allocating nothing; anything else goes through numpy.ascontiguousarray first.
void copy_numbers(const py::handle& o, std::span<float> out, const std::string& what) {
  Py_buffer view;
  if (PyObject_GetBuffer(o.ptr(), &view, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) != 0) {
    PyErr_Clear();
    const py::object a = py::module_::import("numpy").attr("ascontiguousarray")(
        o, py::arg("dtype") = py::module_::import("numpy").attr("float32"));
    if (PyObject_GetBuffer(a.ptr(), &view, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) != 0) {
      PyErr_Clear();
      throw Error(what + " is not an array of numbers");
    }
  }
  struct Release {
    Py_buffer* v;
    ~Release() { PyBuffer_Release(v); }
  } release{&view};
  const Py_ssize_t count = view.itemsize > 0 ? view.len / view.itemsize : 0;
  if (count != static_cast<Py_ssize_t>(out.size())) {
    throw Error(what + " has " + std::to_string(count) + " numbers; its space has " +
                std::to_string(out.size()));
  }
  const char* f = view.format != nullptr ? view.format : "B";
  if (*f == '<' || *f == '=' || *f == '@') ++f;
  switch (*f) {
    case 'f':
      copy_as_float<float>(view.buf, out);
      return;
    case 'd':
      copy_as_float<double>(view.buf, out);
      return;
    case 'b':
      copy_as_float<std::int8_t>(view.buf, out);
      return;
    case 'B':
      copy_as_float<std::uint8_t>(view.buf, out);
      return;
    case '?':
      copy_as_float<bool>(view.buf, out);
      return;
    case 'h':
      copy_as_float<std::int16_t>(view.buf, out);
      return;
    case 'H':
      copy_as_float<std::uint16_t>(view.buf, out);
      return;
    case 'i':
      copy_as_float<std::int32_t>(view.buf, out);
      return;
    case 'I':
      copy_as_float<std::uint32_t>(view.buf, out);
      return;
    case 'l':
    case 'q':
      copy_as_float<std::int64_t>(view.buf, out);
      return;
    case 'L':
    case 'Q':
      copy_as_float<std::uint64_t>(view.buf, out);
      return;
    default:
      throw Error(what + " has numbers of format '" + std::string(f) + "'; give floats");
  }
}

std::vector<float> float_vector(const py::handle& a, std::size_t n, const std::string& what) {
  std::vector<float> out(n);
  copy_numbers(py::module_::import("numpy").attr("broadcast_to")(a, py::int_(n)), out, what);
  return out;
}

py::object attr_or_none(const py::handle& o, const char* name) {
  return py::hasattr(o, name) ? py::object(o.attr(name)) : py::object(py::none());
}

// A Gymnasium Box as an env::Space (shape, low, high).
env::Space read_box(const py::handle& s, const std::string& what) {
  if (!py::hasattr(s, "low") || !py::hasattr(s, "high") || !py::hasattr(s, "shape")) {
    throw Error(what + " must be a Box (low, high, shape), got " +
                py::str(py::type::of(s).attr("__name__")).cast<std::string>());
  }
  std::vector<int> shape;
  std::size_t n = 1;
  for (const auto& d : s.attr("shape")) {
    shape.push_back(d.cast<int>());
    n *= static_cast<std::size_t>(shape.back());
  }
  if (shape.empty() || n == 0) throw Error(what + " is a Box of no numbers; give it a shape");
  const py::object np = py::module_::import("numpy");
  auto flat = [&](const char* key) {
    return float_vector(np.attr("ravel")(s.attr(key)), n, what + "." + key);
  };
  return env::Space::box(shape, flat("low"), flat("high"));
}

// Discrete(n) (start 0) or a Box.
env::Space read_action_space(const py::handle& s, const std::string& what) {
  if (py::hasattr(s, "n") && !py::hasattr(s, "low")) {
    const py::object start = attr_or_none(s, "start");
    if (!start.is_none() && start.cast<long long>() != 0) {
      throw Error(what + " is a Discrete space starting at " + py::str(start).cast<std::string>() +
                  "; lfgen's agents take actions from 0");
    }
    return env::Space::discrete(s.attr("n").cast<int>());
  }
  return read_box(s, what);
}

const char* const kGoalKeys[3] = {"observation", "achieved_goal", "desired_goal"};

// The Python object and everything read from it once, at build. Owns its Python references;
// every method is called with the GIL held, except where it says.
struct PyEnvCore {
  std::string name;
  py::object object, reset_fn, step_fn, reward_fn, success_fn;
  env::Space obs_space, act_space;
  bool goal = false;
  bool terminates_on_success = false;
  env::GoalLayout layout;
  std::vector<int> part_sizes;  // the flat observation's parts (one, or the goal env's three)
  std::vector<py::ssize_t> act_shape;
  int max_steps = 0;
  int steps = 0;
  bool started = false, done = false;

  PyEnvCore(std::string env_name, py::object obj) : name(std::move(env_name)) {
    object = std::move(obj);
    const std::string what = "python env '" + name + "'";
    for (const char* m : {"reset", "step", "observation_space", "action_space"}) {
      if (!py::hasattr(object, m)) throw Error(what + " has no " + m + " (Gymnasium's API)");
    }
    reset_fn = object.attr("reset");
    step_fn = object.attr("step");
    act_space = read_action_space(object.attr("action_space"), what + ".action_space");
    for (const int d : act_space.shape()) act_shape.push_back(d);
    read_observation_space(object.attr("observation_space"), what + ".observation_space");
    py::object limit = attr_or_none(object, "max_episode_steps");
    if (limit.is_none()) {
      const py::object spec = attr_or_none(object, "spec");
      if (!spec.is_none()) limit = attr_or_none(spec, "max_episode_steps");
    }
    if (limit.is_none() || limit.cast<long long>() < 1 || limit.cast<long long>() > (1LL << 30)) {
      throw Error(what +
                  " needs an episode limit: give it an int attribute max_episode_steps "
                  "(1..2^30) or a spec.max_episode_steps");
    }
    max_steps = limit.cast<int>();
  }

  ~PyEnvCore() {
    py::object* refs[] = {&object, &reset_fn, &step_fn, &reward_fn, &success_fn};
    if (Py_IsInitialized() == 0) {  // at exit: the interpreter is gone, leak the references
      for (auto* r : refs) r->release();
      return;
    }
    py::gil_scoped_acquire gil;
    for (auto* r : refs) *r = py::object();
  }
  PyEnvCore(const PyEnvCore&) = delete;
  PyEnvCore& operator=(const PyEnvCore&) = delete;

  void read_observation_space(const py::handle& s, const std::string& what) {
    const py::object spaces = attr_or_none(s, "spaces");
    if (spaces.is_none() || !PyMapping_Check(spaces.ptr())) {
      obs_space = read_box(s, what);
      part_sizes = {obs_space.flat_size()};
      return;
    }
    std::vector<float> low, high;
    for (const char* key : kGoalKeys) {
      if (PyMapping_HasKeyString(spaces.ptr(), key) == 0) {
        throw Error(what +
                    " is a Dict but not a GoalEnv's: it needs the keys observation, "
                    "achieved_goal and desired_goal (Boxes)");
      }
      const env::Space b = read_box(spaces[key], what + "['" + key + "']");
      part_sizes.push_back(b.flat_size());
      low.insert(low.end(), b.low().begin(), b.low().end());
      high.insert(high.end(), b.high().begin(), b.high().end());
    }
    if (part_sizes[1] != part_sizes[2]) {
      throw Error(what + ": achieved_goal and desired_goal must have the same size");
    }
    goal = true;
    layout = {part_sizes[0], part_sizes[0] + part_sizes[1], part_sizes[1]};
    obs_space = env::Space::box({static_cast<int>(low.size())}, low, high);
    const py::object base = py::hasattr(object, "unwrapped") ? object.attr("unwrapped") : object;
    for (const py::object& o : {object, base}) {
      if (!reward_fn && py::hasattr(o, "compute_reward")) {
        reward_fn = o.attr("compute_reward");
      }
      for (const char* m : {"is_success", "_is_success"}) {
        if (!success_fn && py::hasattr(o, m)) success_fn = o.attr(m);
      }
      const py::object task = attr_or_none(o, "task");  // panda-gym: env.task.is_success
      if (!success_fn && !task.is_none() && py::hasattr(task, "is_success")) {
        success_fn = task.attr("is_success");
      }
    }
    if (!reward_fn || !success_fn) {
      throw Error("python env '" + name +
                  "' is a GoalEnv (Dict observation) but has no compute_reward(achieved_goal, "
                  "desired_goal, info) or no is_success(achieved_goal, desired_goal)");
    }
    terminates_on_success = py::bool_(attr_or_none(base, "terminates_on_success"));
  }

  // The observation `o` into the flat buffer.
  void write_obs(const py::handle& o, std::span<float> out, const char* call) {
    const std::string what = "python env '" + name + "': " + call + "'s observation";
    if (!goal) {
      copy_numbers(o, out, what);
      return;
    }
    std::size_t at = 0;
    for (int i = 0; i < 3; ++i) {
      const py::object part = py::reinterpret_steal<py::object>(
          PyMapping_Check(o.ptr()) != 0 ? PyMapping_GetItemString(o.ptr(), kGoalKeys[i]) : nullptr);
      if (!part) {
        PyErr_Clear();
        throw Error(what + " must be a dict with observation, achieved_goal and desired_goal");
      }
      const auto n = static_cast<std::size_t>(part_sizes[static_cast<std::size_t>(i)]);
      copy_numbers(part, out.subspan(at, n), what + "['" + kGoalKeys[i] + "']");
      at += n;
    }
  }

  py::object goal_array(std::span<const float> g) const {
    return py::array_t<float>(static_cast<py::ssize_t>(g.size()), g.data());
  }

  bool goal_success(std::span<const float> achieved, std::span<const float> desired) const {
    return call_python(name, "is_success", [&] {
      return py::bool_(success_fn(goal_array(achieved), goal_array(desired))).cast<bool>();
    });
  }

  float goal_reward(std::span<const float> achieved, std::span<const float> desired) const {
    return call_python(name, "compute_reward", [&] {
      return reward_fn(goal_array(achieved), goal_array(desired), py::dict()).cast<float>();
    });
  }

  // Called without the GIL.
  void reset(std::uint64_t seed, std::span<float> obs) {
    py::gil_scoped_acquire gil;
    call_python(name, "reset", [&] {
      const py::object r = reset_fn(py::arg("seed") = seed);
      const py::tuple t = r.cast<py::tuple>();
      if (t.size() != 2) throw Error("python env '" + name + "': reset must return (obs, info)");
      write_obs(t[0], obs, "reset");
    });
    steps = 0;
    started = true;
    done = false;
  }

  // Called without the GIL.
  env::StepResult step(std::span<const float> action, std::span<float> obs) {
    if (!started) throw Error("python env '" + name + "': step() before reset()");
    if (done) throw Error("python env '" + name + "': step() after the episode ended; reset()");
    if (!act_space.contains(action)) {
      throw Error("python env '" + name + "': action outside " + act_space.describe());
    }
    env::StepResult r;
    {
      py::gil_scoped_acquire gil;
      call_python(name, "step", [&] {
        const py::object a = act_space.is_discrete()
                                 ? py::object(py::int_(static_cast<long>(action[0])))
                                 : py::object(py::array_t<float>(act_shape, action.data()));
        const py::object out = step_fn(a);
        if (!py::isinstance<py::tuple>(out) || py::len(out) != 5) {
          throw Error("python env '" + name +
                      "': step must return (obs, reward, terminated, truncated, info)");
        }
        const py::tuple t = out.cast<py::tuple>();
        write_obs(t[0], obs, "step");
        r.reward = t[1].cast<float>();
        r.terminated = py::bool_(t[2]);
        r.truncated = py::bool_(t[3]);
        if (goal) {
          r.success = goal_success(obs.subspan(layout.achieved_offset, layout.size),
                                   obs.subspan(layout.desired_offset, layout.size));
        } else if (PyDict_Check(t[4].ptr()) != 0 &&
                   PyDict_GetItemString(t[4].ptr(), "is_success") != nullptr) {
          r.success = PyObject_IsTrue(PyDict_GetItemString(t[4].ptr(), "is_success")) == 1;
        } else {
          r.success = r.terminated;
        }
      });
    }
    ++steps;
    if (steps >= max_steps && !r.terminated) r.truncated = true;
    done = r.done();
    return r;
  }
};

// The Env methods, forwarded to the core.
template <class Base>
class Bridged : public Base {
 public:
  explicit Bridged(std::unique_ptr<PyEnvCore> core) : core_(std::move(core)) {}
  const env::Space& observation_space() const override { return core_->obs_space; }
  const env::Space& action_space() const override { return core_->act_space; }
  void reset(std::uint64_t seed, std::span<float> obs) override { core_->reset(seed, obs); }
  env::StepResult step(std::span<const float> action, std::span<float> obs) override {
    return core_->step(action, obs);
  }
  int episode_steps() const override { return core_->steps; }
  int max_episode_steps() const override { return core_->max_steps; }
  Json state_json() const override {
    return Json{{"python_env", core_->name}, {"episode_steps", core_->steps}};
  }
  Json layout_json() const override { return nullptr; }
  void draw(env::Canvas& /*canvas*/, bool /*beams*/) const override {}

 protected:
  std::unique_ptr<PyEnvCore> core_;
};

class PyEnv final : public Bridged<env::Env> {
  using Bridged::Bridged;
};

class PyGoalEnv final : public Bridged<env::GoalEnv> {
 public:
  using Bridged::Bridged;
  env::GoalLayout goal_layout() const override { return core_->layout; }
  float compute_reward(std::span<const float> achieved,
                       std::span<const float> desired) const override {
    py::gil_scoped_acquire gil;
    return core_->goal_reward(achieved, desired);
  }
  bool is_success(std::span<const float> achieved, std::span<const float> desired) const override {
    py::gil_scoped_acquire gil;
    return core_->goal_success(achieved, desired);
  }
  bool terminates_on_success() const override { return core_->terminates_on_success; }
};

// FNV-1a of `text`: the factory's seed, a fixed function of the task and the options.
std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  return h;
}

}  // namespace

void register_python_env(const std::string& name, const py::object& factory,
                         const std::map<std::string, double>& options, const std::string& doc) {
  if (name.empty()) throw Error("register_env: give the env a name");
  if (!PyCallable_Check(factory.ptr())) {
    throw Error("register_env('" + name + "'): factory must be callable (task, seed, options)");
  }
  env::EnvInfo info;
  info.name = name;
  info.doc = doc.empty() ? "an env written in Python (lfgen.register_env)" : doc;
  info.role_shapes_rewards = true;  // the factory is told the role (options["source_task"])
  for (const auto& [k, v] : options) info.options.push_back({k, v, ""});
  // The registry lives as long as the process: the factory's reference is never given back
  // (giving it back at exit, after the interpreter, would crash).
  PyObject* fn = factory.inc_ref().ptr();
  info.make = [name, fn](const oomdp::Task& task,
                         const env::EnvOptions& o) -> std::unique_ptr<env::Env> {
    const std::map<std::string, double> values =
        env::resolve_options(env::Registry::global().get(name), o);
    py::gil_scoped_acquire gil;
    Json options = Json::object();
    for (const auto& [k, v] : values) options[k] = v;
    if (!o.layout.is_null()) options["layout"] = o.layout;
    options["source_task"] = o.role == env::TaskRole::kSource ? 1.0 : 0.0;
    const Json task_json = task;
    const std::uint64_t seed = fnv1a(task_json.dump() + options.dump());
    py::object object = call_python(name, "the factory", [&] {
      return py::reinterpret_borrow<py::object>(fn)(to_py(task_json), seed, to_py(options));
    });
    // Reading the spaces calls into Python too (properties, numpy).
    auto core = call_python(name, "reading its spaces",
                            [&] { return std::make_unique<PyEnvCore>(name, std::move(object)); });
    if (core->goal) return std::make_unique<PyGoalEnv>(std::move(core));
    return std::make_unique<PyEnv>(std::move(core));
  };
  env::Registry::global().add(std::move(info));
}

void bind_python_envs(py::module_& m) {
  m.def("register_env", &register_python_env, py::arg("name"), py::arg("factory"),
        py::arg("options") = std::map<std::string, double>{}, py::arg("doc") = "",
        "Registers a Python env factory into this module's env registry (use "
        "lfgen.register_env, which registers it into both extension modules).");
}

}  // namespace lfgen::python
