// Envs written in Python (lfgen.register_env): a factory returning an object with Gymnasium's
// API, registered into env::Registry::global() as an Env (or a GoalEnv) that holds the object,
// so that lfgen's C++ trainers step it as they step a C++ env.
//
// What the object must have (Gymnasium's API; gymnasium itself is not needed):
//   observation_space  a Box, or a Dict of Boxes {observation, achieved_goal, desired_goal}
//                      (a GoalEnv, as Gymnasium-Robotics' and lfgen's goal envs): the flat
//                      observation is observation | achieved_goal | desired_goal
//   action_space       a Discrete(n) (start 0) or a Box
//   reset(seed=int) -> (obs, info); step(action) -> (obs, reward, terminated, truncated, info)
//   max_episode_steps  an int attribute, or spec.max_episode_steps (the episode limit; the
//                      bridge truncates there whatever the env says)
//   a GoalEnv also: compute_reward(achieved, desired, info) -> float, and
//                   is_success(achieved, desired) (or _is_success, or task.is_success)
// A step's success is info["is_success"] where the info has it, else `terminated` (a goal
// env: is_success of the observation's goals).
//
// Threads: every call into Python takes the GIL (pybind11's gil_scoped_acquire) and releases
// it after, so the trainers may step such envs from any thread, provided whoever called into
// C++ released the GIL (lfgen.train, experiment, fidelity and optimize do).
// Errors: an exception raised in Python becomes an lfgen::Error naming the env and the call and
// carrying the Python traceback's text.
#pragma once

#include <pybind11/pybind11.h>

#include <map>
#include <string>

namespace lfgen::python {

// Registers env `name` into this extension module's env registry (each of lfgen's two
// extensions links its own copy; lfgen/__init__.py registers into both). `options`: the env
// options the spec's `env: {hf: {...}}` may set, name -> default number (others are refused);
// the factory is called as factory(task_dict, seed, options_dict) with every option filled in.
// Throws lfgen::Error when the name is taken.
void register_python_env(const std::string& name, const pybind11::object& factory,
                         const std::map<std::string, double>& options, const std::string& doc);

// Binds register_env into `m` (both extension modules).
void bind_python_envs(pybind11::module_& m);

}  // namespace lfgen::python
