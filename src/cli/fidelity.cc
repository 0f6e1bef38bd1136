// lfgen fidelity --spec SPEC [--config CONFIG.yaml] --out DIR [--jobs J]: is the LF twin a good
// proxy for HF? Tasks drawn from the spec's task space trained from scratch in both fidelities,
// compared (experiment/fidelity.h). Under mpirun the runs are spread over the ranks, rank 0
// writing the report; after a kill the same command finishes it.
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "experiment/fidelity.h"

namespace lfgen::cli {

std::unique_ptr<experiment::Comm> make_comm();  // mpi_comm.cc

namespace {

struct FidelityArgs {
  std::string spec, config, out;
  int jobs = 1;
  bool quiet = false;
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
  cmd->add_flag("--quiet", a->quiet, "no progress lines");
  cmd->callback([a] {
    auto comm = make_comm();
    const auto r =
        experiment::run_fidelity_file(a->spec, a->config, {a->out, a->jobs, a->quiet}, *comm);
    if (comm->rank() != 0) return;
    std::cout << r.markdown << "\n";
    std::cout << "report: " << r.report_path << "\n";
  });
}

}  // namespace

LFGEN_COMMAND("fidelity", setup_fidelity);

}  // namespace lfgen::cli
