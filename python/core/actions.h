// Actions from Python: one env's action (a Python int or float, a numpy scalar or array, a
// list) or a batch's numpy array, read into the float buffer an env steps with (env/env.h: a
// Discrete action is one float holding the index) and checked against the action space. Box
// actions are clipped to the space's bounds as panda-gym and Gymnasium-Robotics clip theirs.
// Everything refused is an lfgen::Error whose message names the space and what was given.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <span>

#include "env/space.h"

namespace lfgen::python {

// One env's action into `out` (the space's flat_size floats). Discrete: one integer (a Python
// int, a numpy integer or a 0-d array; an integral float is taken too), never an array of
// shape (1,) or a list. Box: numbers of exactly the space's shape (a (4,) action, not (1, 4)
// or (2, 2)); finite values are clipped to the bounds (an action inside them is left bit for
// bit), NaN and infinities refused.
void read_action(const pybind11::handle& action, const env::Space& space, std::span<float> out);

// A batch's actions into `out` (num_envs x the space's flat_size floats, row i = env i's):
// shape (num_envs,) for a Discrete space, (num_envs, action size) for a Box, of any numeric
// dtype (no allocation for C-contiguous int32, int64, float32 or float64 arrays). Every row is
// checked (Box rows clipped as one env's action is) before the caller steps any env, so a
// refused batch changes nothing; `out` is then partly written.
void read_actions(const pybind11::array& actions, const env::Space& space, int num_envs,
                  std::span<float> out);

}  // namespace lfgen::python
