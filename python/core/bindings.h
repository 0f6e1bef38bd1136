// The parts of the _lfgen extension module, each defined in its own file.
#pragma once

#include <pybind11/pybind11.h>

namespace lfgen::python {

void bind_envs(pybind11::module_& m);      // env_bindings.cc
void bind_values(pybind11::module_& m);    // value_bindings.cc: Task, AffineMap, generate, transfer
void bind_pipeline(pybind11::module_& m);  // pipeline_bindings.cc: train, optimize, experiment

}  // namespace lfgen::python
