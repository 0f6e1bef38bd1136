// Values crossing between Python and C++: JSON-shaped values (tasks, curricula, result
// documents) as Python dicts and lists, env options from keyword arguments.
#pragma once

#include <pybind11/pybind11.h>

#include <optional>
#include <string>

#include "base/json.h"
#include "base/json_parse.h"
#include "curriculum/curriculum.h"
#include "env/registry.h"
#include "oomdp/spec.h"
#include "oomdp/task.h"

namespace lfgen::python {

namespace py = pybind11;

py::object to_py(const Json& j);
// Any JSON-serialisable Python value (what json.dumps takes: dicts, lists, tuples, strings,
// finite numbers, booleans, None; keys str, int, float, bool or None), read by lfgen's JSON
// reader (base/json_parse.h) as the value is walked: its limits and messages are those of a
// file, and a value past a limit is refused when the walk reaches it, not after all of it.
// Anything else is an lfgen::Error naming `what`.
Json from_py(const py::handle& o, const std::string& what, const JsonLimits& limits = {});
// A curriculum in its file form, a dict {"fidelity": "lf", "tasks": [...]}.
curriculum::Curriculum curriculum_dict_from_py(const py::handle& o);

// A task given as a dict ({"goal": ..., "objects": {...}}) or an lfgen.Task; None: nullopt.
std::optional<oomdp::Task> task_from_py(const py::handle& o, const std::string& what);

// Env options from a dict {NAME: number, "layout": dict}: numbers by name, a fixed layout.
env::EnvOptions env_options_from_py(const py::dict& options);

// "lf" / "hf" -> Fidelity, refusing anything else with lfgen::Error.
oomdp::Fidelity fidelity_from_py(const std::string& s);

}  // namespace lfgen::python
