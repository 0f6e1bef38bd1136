// lfgen.Task, lfgen.AffineMap, lfgen.generate, lfgen.to_hf and lfgen.transfer: the spec's
// values and LF_Gen, as `lfgen generate` and `lfgen transfer` compute them.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>

#include "base/error.h"
#include "bindings.h"
#include "convert.h"
#include "curriculum/curriculum.h"
#include "curriculum/schema_transfer.h"
#include "lfgen/affine_map.h"
#include "lfgen/lf_gen.h"
#include "oomdp/spec.h"

namespace lfgen::python {
namespace {

oomdp::Task require_task(const py::handle& o, const std::string& what) {
  auto t = task_from_py(o, what);
  if (!t) throw Error(what + " is None; give a task dict or an lfgen.Task");
  return *t;
}

// An AffineMap, with the LF domain that to_lf rounds into when it came from a spec.
struct PyAffineMap {
  AffineMap map;
  std::optional<oomdp::Domain> lf_domain;
};

}  // namespace

void bind_values(py::module_& m) {
  py::class_<oomdp::Task>(m, "Task",
                          "An immutable task: a goal and objects with parameter values.\n\n"
                          "Task(d) builds one from its dict form {\"goal\": G, \"objects\": {NAME: "
                          "{\"class\": C, PARAM: VALUE, ...}}} (the task-file form).")
      .def(py::init([](const py::dict& d) { return require_task(d, "task"); }), py::arg("task"))
      .def_static(
          "load", [](const std::string& path) { return oomdp::load_task(path); }, py::arg("path"),
          "Reads a task file (JSON).")
      .def_property_readonly("goal", &oomdp::Task::goal)
      .def(
          "to_dict", [](const oomdp::Task& t) { return to_py(Json(t)); },
          "The task's dict (task-file) form.")
      .def("describe", &oomdp::Task::describe, "One line: goal and object values.")
      .def(
          "validate",
          [](const oomdp::Task& t, const std::string& spec, const std::string& fidelity) {
            const auto s = oomdp::load_spec(spec);
            if (fidelity_from_py(fidelity) == oomdp::Fidelity::kLow) {
              t.validate(lf_gen(s).lf_domain, "task");
            } else {
              t.validate(s.domain, "task");
            }
          },
          py::arg("spec"), py::arg("fidelity"),
          "Raises lfgen.Error unless the task lies in the spec's domain at that fidelity.")
      .def(
          "__eq__", [](const oomdp::Task& a, const oomdp::Task& b) { return a == b; },
          py::is_operator())
      .def("__repr__", [](const oomdp::Task& t) { return "lfgen.Task(" + t.describe() + ")"; })
      // Pickled (and deep-copied) as its dict form, so that lfgen.Env objects holding one pickle.
      .def(py::pickle([](const oomdp::Task& t) { return to_py(Json(t)); },
                      [](const py::object& d) { return require_task(d, "a pickled task"); }));

  py::class_<PyAffineMap>(
      m, "AffineMap",
      "LF_Gen's mapping F between fidelities: HF = k * LF + l per (object, parameter).\n\n"
      "AffineMap(spec) is the mapping of LF_Gen on a spec file (to_hf and to_lf both work);\n"
      "AffineMap.from_dict(d) one from its JSON form {OBJECT: {PARAM: {\"k\": K, \"l\": L}}}\n"
      "(to_hf only: to_lf needs the LF domain that a spec gives).")
      .def(py::init([](const std::string& spec) {
             const auto s = oomdp::load_spec(spec);
             auto gen = lf_gen(s);
             return PyAffineMap{std::move(gen.mapping), std::move(gen.lf_domain)};
           }),
           py::arg("spec"))
      .def_static(
          "from_dict",
          [](const py::dict& d) {
            return PyAffineMap{affine_map_from_json(from_py(d, "the mapping", kMappingJsonLimits)),
                               std::nullopt};
          },
          py::arg("mapping"))
      .def(
          "to_hf",
          [](const PyAffineMap& f, const py::handle& task) {
            return f.map.to_hf(require_task(task, "lf_task"));
          },
          py::arg("lf_task"), "The HF task (lfgen.Task) of an LF task (dict or lfgen.Task).")
      .def(
          "to_lf",
          [](const PyAffineMap& f, const py::handle& task) {
            if (!f.lf_domain) {
              throw Error("to_lf needs the LF domain: build the map with lfgen.AffineMap(spec)");
            }
            return f.map.to_lf(require_task(task, "hf_task"), *f.lf_domain);
          },
          py::arg("hf_task"),
          "The LF task of an HF task: (v - l) / k rounded to the nearest LF value, clamped.")
      .def(
          "get",
          [](const PyAffineMap& f, const std::string& object, const std::string& param) {
            const Affine& a = f.map.get(object, param);
            return py::make_tuple(a.k, a.l);
          },
          py::arg("object"), py::arg("param"), "(k, l) of object.param.")
      .def(
          "to_dict", [](const PyAffineMap& f) { return to_py(Json(f.map)); },
          "The JSON form, as `lfgen generate` writes it under \"mapping\".")
      .def(
          "__eq__", [](const PyAffineMap& a, const PyAffineMap& b) { return a.map == b.map; },
          py::is_operator());

  m.def(
      "generate",
      [](const std::string& spec_path) {
        const auto spec = oomdp::load_spec(spec_path);
        return to_py(generate_document(spec, lf_gen(spec)));
      },
      py::arg("spec"),
      "LF_Gen (the paper's Algorithm 1) on a spec file: the document `lfgen generate SPEC` "
      "prints (LF domain, LF target task, mapping), as a dict.");
  m.def(
      "to_hf",
      [](const std::string& spec_path, const py::handle& lf_task) {
        const auto spec = oomdp::load_spec(spec_path);
        return to_py(Json(lf_gen(spec).to_hf(require_task(lf_task, "lf_task"))));
      },
      py::arg("spec"), py::arg("lf_task"),
      "An LF task (dict or lfgen.Task) mapped to HF through the spec's mapping, as a dict.");
  m.def(
      "transfer",
      [](const std::string& spec_path, const py::handle& curriculum, bool noise, double scale,
         std::uint64_t seed) {
        const auto spec = oomdp::load_spec(spec_path);
        const auto lf = lf_gen(spec);
        const auto c = curriculum_dict_from_py(curriculum);
        Json doc;
        {
          py::gil_scoped_release release;
          doc = curriculum::transfer_document(c, spec, lf, {noise, scale, seed});
        }
        return to_py(doc);
      },
      py::arg("spec"), py::arg("curriculum"), py::arg("noise") = false,
      py::arg("noise_scale") = 1.0, py::arg("seed") = 0,
      "Schema transfer: an LF curriculum (dict {\"fidelity\": \"lf\", \"tasks\": [...]}) mapped "
      "to HF, exactly or with the paper's noise (noise=True, sigma = noise_scale * range / 6, "
      "seeded by seed). Returns the document `lfgen transfer` writes.");
}

}  // namespace lfgen::python
