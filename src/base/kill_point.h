// Kill points, for crash tests: a test sets LFGEN_KILL_AT=NAME:N (several: NAME:N,NAME:M) and
// the process SIGKILLs itself at the N-th time it passes kill_point(NAME), wherever that is
// (after the N-th training update, after the N-th search node is stored, ...). A kill chosen by
// a count of work, not by wall-clock time, lands at the same place on any machine. Without the
// variable a kill point costs a check of a static pointer.
#pragma once

namespace lfgen {

// The names in use: "train_update" (rl/train.cc, after each update), "search_node"
// (curriculum/beam_search.cc, after a node's result is on disk), "fidelity_candidate"
// (experiment/fidelity.cc, before a calibration candidate's runs).
void kill_point(const char* name);

}  // namespace lfgen
