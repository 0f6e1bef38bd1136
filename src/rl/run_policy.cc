#include "rl/run_policy.h"

#include <filesystem>

#include "base/error.h"
#include "base/files.h"
#include "base/json_parse.h"
#include "base/quote.h"
#include "oomdp/task.h"
#include "rl/checkpoint.h"
#include "rl/config.h"

namespace lfgen::rl {

RunPolicy load_run_policy(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path config_path = fs::path(dir) / "config.json";
  const fs::path ckpt_path = fs::path(dir) / "checkpoint.bin";
  for (const fs::path& p : {config_path, ckpt_path}) {
    if (!fs::is_regular_file(p)) {
      throw Error(quote(dir) + " is not a trained run directory: " + quote(p.string()) +
                  " is missing (give the --out folder of `lfgen train`, or a run folder of an "
                  "experiment, after at least one checkpoint)");
    }
  }
  const Json config = parse_json(read_file(config_path.string()), quote(config_path.string()));
  RunPolicy out;
  try {
    const Json& task = config.at("tasks").back();
    out.request.env = task.at("env").get<std::string>();
    out.request.task = oomdp::task_from_json(task.at("task"));
    for (const auto& [k, v] : task.at("options").items()) {
      if (k == "source_task") {
        out.request.options.role =
            v.get<double>() != 0 ? env::TaskRole::kSource : env::TaskRole::kTarget;
      } else {
        out.request.options.values[k] = v.get<double>();
      }
    }
    out.request.options.layout = task.value("layout", Json(nullptr));
    const AgentConfig agent = agent_config_from_json(config.at("agent"));
    const auto probe = out.request.make();
    out.agent = make_agent_for(agent, *probe, 0);
  } catch (const Json::exception& e) {
    throw Error(quote(config_path.string()) + " is not a run's config.json (" + e.what() +
                "): give a run directory written by `lfgen train`");
  }
  const CheckpointParts parts =
      decode_checkpoint(read_file(ckpt_path.string()), ckpt_path.string());
  out.agent->load_state(parts.agent);
  out.finished = fs::is_regular_file(fs::path(dir) / "result.json");
  return out;
}

}  // namespace lfgen::rl
