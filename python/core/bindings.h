// The parts of the extension modules _lfgen (envs, values) and _lfgen_rl (the pipeline), each
// defined in its own file.
#pragma once

#include <pybind11/pybind11.h>

namespace lfgen::python {

void bind_envs(pybind11::module_& m);    // env_bindings.cc
void bind_values(pybind11::module_& m);  // value_bindings.cc: Task, AffineMap, generate, transfer
// pipeline_bindings.cc: train, optimize, experiment, fidelity (the module _lfgen_rl)
void bind_pipeline(pybind11::module_& m);

}  // namespace lfgen::python
