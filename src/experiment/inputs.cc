#include "experiment/inputs.h"

#include <filesystem>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/json_diff.h"
#include "base/json_parse.h"
#include "base/quote.h"

namespace lfgen::experiment {

namespace {

Json agent_json(const rl::AgentFile& a) {
  return Json{{"agent", a.agent}, {"stop", a.stop}};
}

}  // namespace

Json search_inputs(const oomdp::Spec& spec, const rl::AgentFile& lf_agent) {
  return Json{{"spec", oomdp::spec_content_json(spec)}, {"lf_agent", agent_json(lf_agent)}};
}

Json experiment_inputs(const oomdp::Spec& spec, const rl::AgentFile& lf_agent,
                       const rl::AgentFile& hf_agent) {
  Json j = search_inputs(spec, lf_agent);
  j["hf_agent"] = agent_json(hf_agent);
  return j;
}

void check_inputs(const std::string& dir, const Json& inputs, const std::string& what, bool write) {
  namespace fs = std::filesystem;
  const fs::path p = fs::path(dir) / kInputsFileName;
  const std::string redo = "use a new --out folder, or delete it to start again";
  if (!fs::exists(p)) {
    if (write) write_file_atomic(p.string(), inputs.dump(2) + "\n");
    return;
  }
  Json old;
  try {
    old = parse_json(read_file(p.string(), kMaxInputFileBytes), quote(p.string()));
  } catch (const Error& e) {
    throw Error(fmt::format("{} ({}): {}", e.what(), what, redo));
  }
  if (old != inputs) {
    throw Error(fmt::format("{} holds {} made with other inputs ({}): {}", quote(dir), what,
                            describe_differences(old, inputs), redo));
  }
}

void check_folder_config(const std::string& dir, const Json& config, const std::string& what,
                         bool write) {
  const std::string config_text = config.dump(2) + "\n";
  const std::string config_path = (std::filesystem::path(dir) / "config.json").string();
  if (std::filesystem::exists(config_path)) {
    const std::string old_text = read_file(config_path);
    if (old_text == config_text) return;
    std::string why;
    try {
      why = describe_differences(parse_json(old_text, quote(config_path)), config);
    } catch (const Error&) {
      why = "its config.json is damaged";
    }
    if (why.empty()) why = "its config.json is laid out differently";
    throw Error(fmt::format(
        "'{}' holds {} made with another config ({}): use a new --out folder, or delete it to "
        "start again",
        dir, what, why));
  }
  if (write) write_file_atomic(config_path, config_text);
}

FolderLock lock_folder_for_ranks(const std::string& dir, Comm& comm) {
  FolderLock lock;
  std::string refused;
  if (comm.rank() == 0) {
    try {
      lock = FolderLock(dir);
    } catch (const Error& e) {
      refused = e.what();
    }
  }
  const std::string first = comm.all_gather({refused}).front();  // rank 0's
  if (!first.empty()) throw Error(first);
  return lock;
}

}  // namespace lfgen::experiment
