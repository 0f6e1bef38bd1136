#include "experiment/fidelity.h"

#include <filesystem>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/kill_point.h"
#include "base/quote.h"
#include "experiment/fidelity_calibration.h"
#include "experiment/fidelity_report.h"
#include "lfgen/discretization_option.h"
#include "oomdp/spec.h"

namespace lfgen::experiment {

namespace fs = std::filesystem;

FidelityResult run_fidelity(const std::string& spec_path, const FidelityConfig& config,
                            const RunnerOptions& options, Comm& comm,
                            const std::string& calibrate) {
  std::error_code ec;
  if (!fs::exists(spec_path, ec) && !ec) {
    throw Error(fmt::format("spec {} does not exist: check --spec (e.g. src/domains/*/*.yaml)",
                            quote(spec_path)));
  }
  // Everything that can be refused is refused before any run: the option, and each candidate's
  // LF twins of the drawn tasks.
  std::optional<DiscretizationOption> option;
  const oomdp::Spec spec = oomdp::load_spec(spec_path);
  std::vector<RunnerOptions> candidate_options;
  std::vector<std::unique_ptr<FidelityReport>> candidates;
  const fs::path out = options.out_dir;
  if (!calibrate.empty()) {
    option = parse_discretization_option(calibrate, spec, "--calibrate");
    candidate_options.reserve(option->values.size());
    for (std::size_t i = 0; i < option->values.size(); ++i) {
      RunnerOptions o = options;
      o.out_dir = (out / "calibrate" / option->label(i)).string();
      candidate_options.push_back(o);
    }
  }
  FidelityReport main(spec_path, config, options, comm);
  main.prepare();
  std::vector<bool> is_spec_x;
  if (option) {
    for (std::size_t i = 0; i < option->values.size(); ++i) {
      bool same = true;
      for (const auto& p : option->params) {
        same = same && spec.lf_gen.discretization.at(p) == option->values[i];
      }
      is_spec_x.push_back(same);
      FidelityVariant v;
      v.params = option->params;
      v.x = option->values[i];
      v.label = option->label(i);
      v.hf_runs = out / "runs" / "hf";
      v.checks = false;
      candidates.push_back(
          std::make_unique<FidelityReport>(spec_path, config, candidate_options[i], comm, v));
      candidates.back()->prepare();
    }
  }
  prepare_output_dir(options.out_dir, "fidelity.json");
  FidelityResult result = main.run();
  if (!option) return result;
  // Each candidate's LF runs (its HF runs are the main report's, read back); the spec's own X
  // is the main report.
  std::vector<CandidateScore> scores;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (!is_spec_x[i]) kill_point("fidelity_candidate");
    FidelityResult r = is_spec_x[i] ? result : candidates[i]->run();
    scores.push_back(
        {option->values[i],
         is_spec_x[i] ? std::string(".") : fs::path("calibrate").append(option->label(i)).string(),
         r.report});
  }
  if (comm.rank() != 0) return result;
  auto [doc, md] = calibration_report(fs::absolute(spec_path).lexically_normal().string(), spec,
                                      *option, scores);
  write_file_if_changed((out / "calibration.json").string(), doc.dump(2) + "\n");
  write_file_if_changed((out / "calibration.md").string(), md);
  result.calibration = doc;
  result.calibration_markdown = md;
  return result;
}

FidelityResult run_fidelity_file(const std::string& spec_path, const std::string& config_path,
                                 const RunnerOptions& options, Comm& comm,
                                 const std::string& calibrate) {
  const FidelityConfig cfg =
      config_path.empty() ? FidelityConfig{} : load_fidelity_config(config_path);
  return run_fidelity(spec_path, cfg, options, comm, calibrate);
}

}  // namespace lfgen::experiment
