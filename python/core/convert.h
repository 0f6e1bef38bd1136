// Values crossing between Python and C++: JSON-shaped values (tasks, curricula, result
// documents) as Python dicts and lists, env options from keyword arguments.
#pragma once

#include <pybind11/pybind11.h>

#include <optional>
#include <string>

#include "base/json.h"
#include "env/registry.h"
#include "oomdp/spec.h"
#include "oomdp/task.h"

namespace lfgen::python {

namespace py = pybind11;

py::object to_py(const Json& j);
// Any JSON-serialisable Python value; anything else is an lfgen::Error naming `what`.
Json from_py(const py::handle& o, const std::string& what);

// A task given as a dict ({"goal": ..., "objects": {...}}) or an lfgen.Task; None: nullopt.
std::optional<oomdp::Task> task_from_py(const py::handle& o, const std::string& what);

// Env options from a dict {NAME: number, "layout": dict}: numbers by name, a fixed layout.
env::EnvOptions env_options_from_py(const py::dict& options);

// "lf" / "hf" -> Fidelity, refusing anything else with lfgen::Error.
oomdp::Fidelity fidelity_from_py(const std::string& s);

}  // namespace lfgen::python
