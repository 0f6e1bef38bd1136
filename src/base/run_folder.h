// What an output folder holds: which command's run, so that one command refuses the folder of
// another (`lfgen optimize --out` a finished training run's folder would otherwise write its
// search among the run's files, and the next `lfgen train` there would find a folder it cannot
// read). A folder is recognised by the files its command writes, and where it has none of them
// yet (a run cut off at its start) by the keys of its config.json or inputs.json, so folders
// made before this check are recognised too. lfgen.lock (any command's) and files of the
// user's own say nothing: a folder holding only those is free for any command.
#pragma once

#include <string>

#include "base/json.h"

namespace lfgen {

// The commands that write a folder as a whole.
enum class RunKind {
  kNone,        // no command's run (missing, empty, or files lfgen does not write)
  kTraining,    // lfgen train: config.json, curve.csv, checkpoint.bin, result.json, eval.csv
  kSearch,      // lfgen optimize: inputs.json, nodes/, search.log, curriculum.json
  kExperiment,  // lfgen experiment: config.json, inputs.json, lf/, runs/, summary.json, ...
  kFidelity,    // lfgen fidelity: config.json, inputs.json, tasks.json, runs/, fidelity.json
};

// "a training run of lfgen train", "a curriculum search of lfgen optimize", ...
std::string run_kind_description(RunKind kind);

// The kind whose config.json `config` is (experiment: "conditions"; fidelity: "transfer";
// training: "agent" and "budget"); kNone for another document.
RunKind run_kind_of_config(const Json& config);

// What `dir` holds (its top-level entries only), with the files that told; kNone when it holds
// no command's run. Reads only.
struct RunFolder {
  RunKind kind = RunKind::kNone;
  std::string evidence;  // e.g. "it has curve.csv, result.json", "its config.json says so"
};
RunFolder run_folder(const std::string& dir);

// Throws lfgen::Error when `dir` holds another command's run than `kind`'s, naming the folder,
// what it holds (and the files that say so), and what to do (another --out, or delete it).
// Reads only; a missing folder passes.
void check_run_folder(const std::string& dir, RunKind kind);

}  // namespace lfgen
