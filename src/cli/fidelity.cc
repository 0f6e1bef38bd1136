// lfgen fidelity --spec SPEC [--config CONFIG.yaml] --out DIR [--jobs J] [--calibrate P=X1,X2]:
// is the LF twin a good proxy for HF? Tasks drawn from the spec's task space trained from scratch
// in both fidelities, and transfer pairs (a source task, then the target), compared
// (experiment/fidelity.h); with --calibrate, the LF side again for each candidate X. Under mpirun
// the runs are spread over the ranks, rank 0 writing the report; after a kill the same command
// finishes it.
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "base/files.h"
#include "cli/command.h"
#include "cli/plot_script.h"
#include "experiment/fidelity.h"

namespace lfgen::cli {

std::unique_ptr<experiment::Comm> make_comm();  // mpi_comm.cc

namespace {

struct FidelityArgs {
  std::string spec, config, out, calibrate;
  int jobs = 1;
  bool quiet = false;
  bool no_plot = false;
};

void setup_fidelity(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "fidelity", "LF against HF on tasks drawn from the spec: qualification and agreement");
  auto a = std::make_shared<FidelityArgs>();
  cmd->add_option("--spec", a->spec, "domain spec (YAML), e.g. src/domains/crafter/crafter.yaml")
      ->required();
  cmd->add_option("--config", a->config,
                  "fidelity config (YAML: tasks, seed, lf/hf algo, agent, steps); default: "
                  "every default");
  cmd->add_option("--out", a->out, "output folder")->required();
  cmd->add_option("--jobs", a->jobs, "runs trained in parallel on this machine")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--calibrate", a->calibrate,
                  "CLASS.PARAM=X1,X2,...: rerun the LF side with each discretization X of "
                  "PARAM (several parameters joined by '+'), report the X whose LF agrees best "
                  "with HF (calibration.json, calibration.md)");
  cmd->add_flag("--quiet", a->quiet, "no progress lines");
  cmd->add_flag("--no-plot", a->no_plot, "do not draw fidelity.png");
  cmd->callback([a] {
    auto comm = make_comm();
    const auto r = experiment::run_fidelity_file(a->spec, a->config, {a->out, a->jobs, a->quiet},
                                                 *comm, a->calibrate);
    if (comm->rank() != 0) return;
    std::cout << r.markdown << "\n";
    std::cout << "report: " << r.report_path << "\n";
    if (!r.calibration_markdown.empty()) {
      std::cout << "\n" << r.calibration_markdown << "\n";
      std::cout << "calibration: " << (std::filesystem::path(a->out) / "calibration.md").string()
                << "\n";
    }
    if (!a->no_plot) {
      const std::string png = (std::filesystem::path(a->out) / "fidelity.png").string();
      // A finished report on a read-only disk keeps the figure it has.
      if (folder_writable(a->out) || !std::filesystem::exists(png)) {
        draw_fidelity_scatter(a->out, png);
      }
      std::cout << "plot: " << png << "\n";
    }
  });
}

}  // namespace

LFGEN_COMMAND("fidelity", setup_fidelity);

}  // namespace lfgen::cli
