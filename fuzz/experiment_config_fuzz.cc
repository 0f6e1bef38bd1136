// Fuzz target `experiment_config`: an experiment config's text (`lfgen experiment CONFIG`),
// read by experiment::parse_experiment_config and written back as JSON (the form a run keeps).
#include <nlohmann/json.hpp>

#include "experiment/experiment_config.h"
#include "fuzz/fuzz_target.h"

namespace lfgen::fuzz {
namespace {

void experiment_config_target(std::string_view input) {
  refusal_allowed([&] {
    const auto config =
        experiment::parse_experiment_config(std::string(input), "configs/experiment.yaml");
    (void)config.to_json().dump();
  });
}

}  // namespace
}  // namespace lfgen::fuzz

LFGEN_FUZZ_TARGET("experiment_config", lfgen::fuzz::experiment_config_target)
