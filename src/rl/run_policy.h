// A trained policy read back from a run directory (train.h): the agent of config.json with the
// weights of checkpoint.bin, and the build request of the run's last task (the target), so that
// `lfgen render --policy RUN_DIR` can play it in the env it was trained in, LF or HF. No
// libtorch here.
#pragma once

#include <memory>
#include <string>

#include "env/registry.h"
#include "rl/agent.h"

namespace lfgen::rl {

struct RunPolicy {
  env::EnvRequest request;  // the last task's env, task, options (role included) and layout
  std::unique_ptr<Agent> agent;
  bool finished = false;  // result.json is there: the final policy (else the last checkpoint's)
};

// Throws lfgen::Error naming the file and the fix when `dir` is not a run directory: no
// config.json or checkpoint.bin, a malformed one, an env that is not registered, or an agent
// whose state does not fit config.json's agent.
RunPolicy load_run_policy(const std::string& dir);

}  // namespace lfgen::rl
