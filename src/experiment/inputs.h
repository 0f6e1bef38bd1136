// A folder's inputs, by content: what the results kept in an optimize or experiment folder were
// computed from (the parsed spec, its env options, the agent configs), written to DIR/inputs.json
// when the folder is first used and compared on every later use, so that a resume after the
// spec or an agent file was edited in place is refused instead of mixing old and new results.
// (A training run's config.json does the same for a run, rl/train.h.) A folder made before
// inputs.json existed gets it on its next use: what it was made with can no longer be checked.
#pragma once

#include <string>

#include "base/folder_lock.h"
#include "base/json.h"
#include "experiment/comm.h"
#include "oomdp/spec.h"
#include "rl/config.h"

namespace lfgen::experiment {

inline constexpr const char* kInputsFileName = "inputs.json";

// {"spec": oomdp::spec_content_json(spec), "agent": {"agent", "stop"} of each agent file given}.
Json search_inputs(const oomdp::Spec& spec, const rl::AgentFile& lf_agent);
Json experiment_inputs(const oomdp::Spec& spec, const rl::AgentFile& lf_agent,
                       const rl::AgentFile& hf_agent);

// Compares `inputs` with DIR/inputs.json, or writes it there when there is none (and `write`).
// Throws lfgen::Error naming the folder and each input that differs, old -> new
// (base/json_diff.h), or that the file is damaged. `what` names the folder's content for the
// message ("a search", "an experiment").
void check_inputs(const std::string& dir, const Json& inputs, const std::string& what,
                  bool write = true);

// The config a folder was made with: DIR/config.json is compared with `config` (dumped with an
// indent of 2), or written when there is none (and `write`); another config is refused with an
// lfgen::Error naming each difference and the remedy (a new --out folder, or delete it).
void check_folder_config(const std::string& dir, const Json& config, const std::string& what,
                         bool write = true);

// One writer per folder: rank 0 locks DIR (base/folder_lock.h; every rank of one mpirun is one
// writer) and tells the others whether it got it, so that all ranks throw the same lfgen::Error
// together when it did not. The lock is held by the FolderLock returned on rank 0.
FolderLock lock_folder_for_ranks(const std::string& dir, Comm& comm);

}  // namespace lfgen::experiment
