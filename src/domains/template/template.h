// The template domain: the smallest complete lfgen domain, written to be copied. It shows every
// piece a user writes to add a domain of their own, and nothing else:
//
//   1. template.yaml   the spec: the HF domain's classes (parameters, ranges, units), goals,
//                      target task, LF_Gen's inputs, and which registered env serves each
//                      fidelity (`envs: {hf: template_track, lf: template_line}`).
//   2. template.cc     one env per fidelity, each an env::Env (spaces, reset, step, state, draw)
//                      built from an immutable oomdp::Task, plus an env::EnvInfo per env (name,
//                      options with defaults, make, can_build).
//   3. CMakeLists.txt  `lfgen_domain(template NAMESPACE template_domain)` in
//                      src/domains/CMakeLists.txt: the domain's library, and a call of its
//                      register_envs(Registry::global()) at static initialisation.
// Nothing else changes: `lfgen generate/rollout/render`, the curriculum search and the shared
// env test suite (src/env/env_suite_test.cc, which runs every registered env on the tasks of
// every spec under src/domains/) pick the new domain up by name.
//
// The domain: a corridor of `length` metres (class `corridor`, HF [0.5, 2.0] m, LF cells of
// 0.1 m, so LF lengths 5..20 cells). The agent starts somewhere in the first half and must
// reach the far end (goal `reach_end`). Actions (Discrete(2)): 0 back, 1 ahead. Observation
// (Box, 1 float): the distance still to go, in metres in both fidelities (LF: cells * 0.1), so
// that one network serves every task of a fidelity and the meaning is the same in both.
// Reward: -1 a step, +10 on reaching the end (terminates). Episode limit: option max_steps
// (LF 50, HF 100).
//   template_line  (LF)  integer cells 0..L-1; "ahead" moves one cell; the end is cell L-1
//   template_track (HF)  position in [0, length] m; "ahead" moves 0.1 m (clamped); the end is
//                        within 0.05 m of `length`
#pragma once

namespace lfgen::env {
class Registry;
}

namespace lfgen::domains::template_domain {

// Registers template_line and template_track.
void register_envs(env::Registry& registry);

}  // namespace lfgen::domains::template_domain
