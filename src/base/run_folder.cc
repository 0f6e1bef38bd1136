#include "base/run_folder.h"

#include <array>
#include <filesystem>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/json_parse.h"
#include "base/quote.h"

namespace lfgen {

namespace {

namespace fs = std::filesystem;

struct KindName {
  RunKind kind;
  const char* what;
  const char* command;
};

constexpr std::array<KindName, 4> kNames = {{
    {RunKind::kTraining, "a training run", "lfgen train"},
    {RunKind::kSearch, "a curriculum search", "lfgen optimize"},
    {RunKind::kExperiment, "an experiment", "lfgen experiment"},
    {RunKind::kFidelity, "a fidelity report", "lfgen fidelity"},
}};

const KindName& name_of(RunKind kind) {
  for (const auto& n : kNames) {
    if (n.kind == kind) return n;
  }
  throw Error("internal: no name for this run kind");
}

// The files (or folders) that only one command writes at the top of its folder. None is
// shared: an experiment writes curves.csv and a training run curve.csv; the experiment's and
// the fidelity report's runs sit in runs/, which is in neither list.
struct Signature {
  RunKind kind;
  std::vector<const char*> names;
};

const std::vector<Signature>& signatures() {
  static const std::vector<Signature> s = {
      {RunKind::kExperiment, {"summary.json", "curves.csv"}},
      {RunKind::kFidelity, {"fidelity.json", "tasks.json", "calibration.json", "calibrate"}},
      {RunKind::kTraining, {"checkpoint.bin", "curve.csv", "result.json", "eval.csv"}},
      {RunKind::kSearch, {"curriculum.json", "search.log", "nodes"}},
  };
  return s;
}

bool present(const fs::path& p) {
  std::error_code ec;
  return fs::exists(fs::symlink_status(p, ec));
}

// The JSON document at `p`, or null when it is missing or cannot be read as JSON (a damaged
// file is the command's own check to report, with its remedy).
Json read_json_or_null(const fs::path& p) {
  if (!present(p)) return nullptr;
  try {
    return parse_json(read_file(p.string(), kMaxInputFileBytes), quote(p.string()));
  } catch (const Error&) {
    return nullptr;
  }
}

}  // namespace

std::string run_kind_description(RunKind kind) {
  if (kind == RunKind::kNone) return "no command's run";
  const KindName& n = name_of(kind);
  return fmt::format("{} of {}", n.what, n.command);
}

RunKind run_kind_of_config(const Json& config) {
  if (!config.is_object()) return RunKind::kNone;
  if (config.contains("conditions")) return RunKind::kExperiment;
  if (config.contains("transfer")) return RunKind::kFidelity;
  if (config.contains("agent") && config.contains("budget")) return RunKind::kTraining;
  return RunKind::kNone;
}

RunFolder run_folder(const std::string& dir) {
  const fs::path d(dir);
  RunFolder out;
  for (const Signature& s : signatures()) {
    std::vector<std::string> found;
    for (const char* name : s.names) {
      if (present(d / name)) found.emplace_back(name);
    }
    if (!found.empty()) {
      out.kind = s.kind;
      out.evidence = "it has " + join(found, JoinNames::kRaw);
      return out;
    }
  }
  // A run cut off before its first result: its config.json, or a search's inputs.json (an
  // experiment's and a fidelity report's also name the HF agent).
  if (const RunKind k = run_kind_of_config(read_json_or_null(d / "config.json"));
      k != RunKind::kNone) {
    out.kind = k;
    out.evidence = "its config.json says so";
    return out;
  }
  const Json inputs = read_json_or_null(d / "inputs.json");
  if (inputs.is_object() && inputs.contains("lf_agent") && !inputs.contains("hf_agent")) {
    out.kind = RunKind::kSearch;
    out.evidence = "its inputs.json says so";
  }
  return out;
}

void check_run_folder(const std::string& dir, RunKind kind) {
  const RunFolder held = run_folder(dir);
  if (held.kind == RunKind::kNone || held.kind == kind) return;
  const KindName& mine = name_of(kind);
  throw Error(fmt::format(
      "output folder {} holds {} ({}), not {}: {} writes a folder of its own; choose another "
      "--out (that folder is left as it is)",
      quote(dir), run_kind_description(held.kind), held.evidence, mine.what, mine.command));
}

}  // namespace lfgen
