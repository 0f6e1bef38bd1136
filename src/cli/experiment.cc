// lfgen experiment CONFIG.yaml --out DIR [--jobs J]: the paper's experiment end to end (see
// experiment/runner.h). Under mpirun the runs are spread over the ranks, rank 0 writing the
// summary; after a kill the same command finishes the experiment.
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "cli/command.h"
#include "cli/plot_script.h"
#include "experiment/runner.h"

namespace lfgen::cli {

std::unique_ptr<experiment::Comm> make_comm();  // mpi_comm.cc

namespace {

struct ExperimentArgs {
  std::string config, out;
  int jobs = 1;
  bool quiet = false;
  bool no_plot = false;
};

void setup_experiment(CLI::App& app) {
  auto* cmd = app.add_subcommand("experiment", "the paper's experiment end to end");
  auto a = std::make_shared<ExperimentArgs>();
  cmd->add_option("--config,config", a->config,
                  "experiment config (YAML), e.g. configs/crafter.yaml; also as the first argument")
      ->required();
  add_output_option(*cmd, "--out", a->out, "output folder")->required();
  cmd->add_option("--jobs", a->jobs, "runs trained in parallel on this machine")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--quiet", a->quiet, "no progress lines");
  cmd->add_flag("--no-plot", a->no_plot, "do not draw curves.png");
  cmd->callback([a] {
    auto comm = make_comm();
    const auto r = experiment::run_experiment_file(a->config, {a->out, a->jobs, a->quiet}, *comm);
    if (comm->rank() != 0) return;
    std::cout << r.markdown << "\n";
    std::cout << "summary: " << r.summary_path << "\n";
    if (!a->no_plot) {
      const std::string png = (std::filesystem::path(a->out) / "curves.png").string();
      // A finished experiment on a read-only disk keeps the figure it has.
      if (folder_writable(a->out) || !std::filesystem::exists(png)) draw_curves(a->out, png);
      std::cout << "plot: " << png << "\n";
    }
  });
}

}  // namespace

LFGEN_COMMAND("experiment", setup_experiment);

}  // namespace lfgen::cli
