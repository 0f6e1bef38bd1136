// _lfgen: the C++ half of the Python package `lfgen` (python/lfgen/ is the Gymnasium-shaped
// half) without the RL layer: envs, spaces, the spec's values, LF_Gen and transfer. It does not
// link libtorch (2 s to load), so that `import lfgen` and every subprocess worker that only
// steps envs stay fast; the pipeline's runs are the module _lfgen_rl (rl_module.cc), which
// lfgen/__init__.py imports on first use. Every lfgen::Error becomes lfgen.Error (a ValueError)
// carrying the C++ message.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>

#include "base/error.h"
#include "base/random.h"
#include "bindings.h"
#include "env/registry.h"
#include "py_env.h"

namespace py = pybind11;

PYBIND11_MODULE(_lfgen, m) {
  m.doc() = "lfgen's C++ core; use the package `lfgen`, not this module.";
  // A ValueError, as Gymnasium-Robotics' refusal of a wrong action shape is, so that code
  // catching ValueError around an env catches it too.
  static py::exception<lfgen::Error> error(m, "Error", PyExc_ValueError);
  error.doc() =
      "A refused input (spec, task, option, action, seed, ...): the message says what is wrong "
      "and how to mend it. The only exception type lfgen raises for bad input; a ValueError.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const lfgen::Error& e) {
      error(e.what());
    }
  });
  m.def(
      "derive_seed",
      [](std::uint64_t seed, std::uint64_t stream) { return lfgen::derive_seed(seed, stream); },
      py::arg("seed"), py::arg("stream"),
      "lfgen's seed derivation (SplitMix64 of seed and stream): episode k of `lfgen rollout "
      "--seed S` is seeded derive_seed(S, k).");
  m.def(
      "env_names", [] { return lfgen::env::Registry::global().names(); },
      "The registered env names.");
  lfgen::python::bind_values(m);
  lfgen::python::bind_envs(m);
  lfgen::python::bind_python_envs(m);
}
