// Python bindings: the spec model, LF_Gen, schema transfer and the registered envs, for
// notebooks and Python RL code. JSON-shaped values cross as Python dicts; observations as numpy
// arrays. Every lfgen::Error becomes lfgen.Error.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "base/error.h"
#include "curriculum/schema_transfer.h"
#include "env/registry.h"
#include "lfgen/lf_gen.h"
#include "oomdp/spec.h"

namespace py = pybind11;

namespace {

using lfgen::Json;

py::object to_py(const Json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}
Json from_py(const py::object& o) {
  return Json::parse(py::module_::import("json").attr("dumps")(o).cast<std::string>());
}

// An env of a spec at one fidelity, built for a task (default: that fidelity's target).
class PyEnv {
 public:
  PyEnv(const std::string& spec_path, const std::string& fidelity, const py::object& task) {
    const auto spec = lfgen::oomdp::load_spec(spec_path);
    const auto fid = lfgen::oomdp::parse_fidelity(fidelity);
    const auto gen = lfgen::lf_gen(spec);
    const auto& target = fid == lfgen::oomdp::Fidelity::kLow ? gen.lf_target : spec.target;
    task_ = task.is_none() ? target : lfgen::oomdp::task_from_json(from_py(task));
    task_.validate(fid == lfgen::oomdp::Fidelity::kLow ? gen.lf_domain : spec.domain, "task");
    name_ = spec.domain.env_name(fid);
    const auto& info = lfgen::env::Registry::global().get(name_);
    env_ = lfgen::env::make_env(
        name_, task_,
        lfgen::env::with_source_task(info, lfgen::env::spec_env_options(spec, fid),
                                     !(task_ == target)));
    obs_.assign(env_->observation_space().flat_size(), 0.0F);
  }

  py::array_t<float> reset(std::uint64_t seed) {
    env_->reset(seed, obs_);
    return py::array_t<float>(static_cast<py::ssize_t>(obs_.size()), obs_.data());
  }

  py::tuple step(const py::object& action) {
    std::vector<float> a;
    if (env_->action_space().is_discrete()) {
      a.push_back(action.cast<float>());
    } else {
      a = action.cast<std::vector<float>>();
    }
    if (static_cast<int>(a.size()) != env_->action_space().flat_size()) {
      throw lfgen::Error("the action has the wrong size for " + env_->action_space().describe());
    }
    const auto r = env_->step(a, obs_);
    py::dict info;
    info["success"] = r.success;
    return py::make_tuple(py::array_t<float>(static_cast<py::ssize_t>(obs_.size()), obs_.data()),
                          r.reward, r.terminated, r.truncated, info);
  }

  py::object observation_space() const { return to_py(Json(env_->observation_space())); }
  py::object action_space() const { return to_py(Json(env_->action_space())); }
  py::object state() const { return to_py(env_->state_json()); }
  py::object task() const { return to_py(Json(task_)); }
  const std::string& name() const { return name_; }
  int max_episode_steps() const { return env_->max_episode_steps(); }

 private:
  std::string name_;
  lfgen::oomdp::Task task_;
  std::unique_ptr<lfgen::env::Env> env_;
  std::vector<float> obs_;
};

}  // namespace

PYBIND11_MODULE(lfgen, m) {
  m.doc() = "lfgen: low-fidelity environments and curriculum schema transfer for RL";
  static py::exception<lfgen::Error> error(m, "Error");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const lfgen::Error& e) {
      error(e.what());
    }
  });

  m.def(
      "generate",
      [](const std::string& spec_path) {
        const auto spec = lfgen::oomdp::load_spec(spec_path);
        return to_py(lfgen::generate_document(spec, lfgen::lf_gen(spec)));
      },
      py::arg("spec"), "LF_Gen on a spec: the document `lfgen generate` prints, as a dict.");
  m.def(
      "to_hf",
      [](const std::string& spec_path, const py::object& lf_task) {
        const auto spec = lfgen::oomdp::load_spec(spec_path);
        return to_py(
            Json(lfgen::lf_gen(spec).to_hf(lfgen::oomdp::task_from_json(from_py(lf_task)))));
      },
      py::arg("spec"), py::arg("lf_task"),
      "Maps an LF task (dict) to HF through the spec's mapping.");
  m.def(
      "transfer",
      [](const std::string& spec_path, const py::object& curriculum, bool noise, double scale,
         std::uint64_t seed) {
        const auto spec = lfgen::oomdp::load_spec(spec_path);
        const auto lf = lfgen::lf_gen(spec);
        const auto c = lfgen::curriculum::curriculum_from_json(from_py(curriculum));
        return to_py(lfgen::curriculum::curriculum_json(
            lfgen::curriculum::transfer(c, spec, lf, {noise, scale, seed})));
      },
      py::arg("spec"), py::arg("curriculum"), py::arg("noise") = false,
      py::arg("noise_scale") = 1.0, py::arg("seed") = 0,
      "Schema transfer of an LF curriculum (dict) to HF, exact or noisy.");
  m.def(
      "env_names", [] { return lfgen::env::Registry::global().names(); },
      "The registered env names.");

  py::class_<PyEnv>(m, "Env", "An env of a spec at one fidelity ('lf' or 'hf').")
      .def(py::init<const std::string&, const std::string&, const py::object&>(), py::arg("spec"),
           py::arg("fidelity"), py::arg("task") = py::none())
      .def("reset", &PyEnv::reset, py::arg("seed") = 0,
           "Starts an episode; returns the observation.")
      .def("step", &PyEnv::step, py::arg("action"),
           "Returns (observation, reward, terminated, truncated, info).")
      .def_property_readonly("observation_space", &PyEnv::observation_space)
      .def_property_readonly("action_space", &PyEnv::action_space)
      .def_property_readonly("name", &PyEnv::name)
      .def_property_readonly("max_episode_steps", &PyEnv::max_episode_steps)
      .def_property_readonly("task", &PyEnv::task)
      .def("state", &PyEnv::state, "The episode's state (agent pose, inventory, items).");
}
