// _lfgen_rl: the pipeline's runs (train, optimize, experiment, fidelity), which link the RL layer
// and so libtorch. A module of its own so that `import lfgen` does not load libtorch: the package
// imports it on the first use of lfgen.train and the others (lfgen/__init__.py). Its refusals
// raise the core module's lfgen.Error, so that one exception type covers the whole package.
#include <pybind11/pybind11.h>

#include "base/error.h"
#include "bindings.h"
#include "py_env.h"

namespace py = pybind11;

PYBIND11_MODULE(_lfgen_rl, m) {
  m.doc() = "lfgen's pipeline runs (libtorch); use the package `lfgen`, not this module.";
  // The type object outlives the module (released, never decremented at exit).
  static PyObject* error =
      py::object(py::module_::import("lfgen._lfgen").attr("Error")).release().ptr();
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const lfgen::Error& e) {
      PyErr_SetString(error, e.what());
    }
  });
  lfgen::python::bind_pipeline(m);
  lfgen::python::bind_python_envs(m);
}
