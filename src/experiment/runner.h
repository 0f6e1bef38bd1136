// The paper's experiment end to end (`lfgen experiment`):
//   1. LF_Gen on the spec;
//   2. the LF curriculum search (ACuTE beam search), once per seed or once for all, with its
//      cost (LF steps, wall time);
//   3. for each (condition, seed) an HF run along that condition's HF curriculum: scratch (the
//      target alone), lf_curriculum (mapped exactly), lf_curriculum_noisy (mapped with the
//      paper's noise, one draw per seed), handcrafted, random (random valid LF tasks, as many
//      as the optimised curriculum has, mapped exactly), lf_raced (scratch and the search's best
//      curricula raced in HF, experiment/race.h: the winner's run, the others' HF steps counted);
//   4. metrics on the HF target task per run and over seeds; summary.json, summary.md and
//      curves.csv (for tools/plot.py).
// Every run is a directory; a finished one is never run again and a cut-off one resumes, so the
// same command after a kill finishes the experiment. Runs go to a thread pool (`jobs`), and
// over the ranks of a Comm (MPI); rank 0 writes the summary. The experiment is a run plan on a
// campaign (experiment/campaign.h), as the fidelity report is.
//
// Output folder:
//   config.json                 the experiment config as resolved
//   inputs.json                 the spec and agent configs by content (experiment/inputs.h)
//   lf/seed_S/curriculum.json   the LF curriculum search (as `lfgen optimize` writes it)
//   lf/seed_S/search.log
//   runs/CONDITION/seed_S/      an HF run directory (rl/train.h): config.json, curve.csv, ...
//   runs/CONDITION/seed_S/hf_curriculum.json
//   runs/lf_raced/seed_S/candidate_K/   each race candidate's HF run (K = 0: scratch)
//   runs/lf_raced/seed_S/race.json      the race's rungs, winner and charges (experiment/race.h)
//   summary.json  summary.md  curves.csv
//   lfgen.lock    held by rank 0 while the experiment runs (base/folder_lock.h): a second
//                 experiment on the folder is refused, naming the process that holds it
#pragma once

#include <string>

#include <nlohmann/json.hpp>  // ExperimentResult holds a Json

#include "base/json.h"
#include "experiment/campaign.h"  // RunnerOptions
#include "experiment/comm.h"
#include "experiment/experiment_config.h"
#include "experiment/metrics.h"

namespace lfgen::experiment {

struct ExperimentResult {
  Json summary;              // summary.json's content (rank 0; empty elsewhere)
  std::string markdown;      // summary.md's content
  std::string summary_path;  // where summary.md was written
};

ExperimentResult run_experiment(const ExperimentConfig& config, const RunnerOptions& options,
                                Comm& comm);
// What `lfgen experiment CONFIG --out DIR` and Python's `lfgen.experiment` run: the config file
// loaded (load_experiment_config), the output folder prepared, then run_experiment.
ExperimentResult run_experiment_file(const std::string& config_path, const RunnerOptions& options,
                                     Comm& comm);

}  // namespace lfgen::experiment
