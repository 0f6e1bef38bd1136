// lfgen transfer --spec SPEC --curriculum C.json [--noise] [--noise-scale S] [--seed S] -o HF.json
// Maps an LF curriculum to HF through the spec's LF_Gen mapping, exactly or with the paper's noise.
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "curriculum/schema_transfer.h"
#include "env/registry.h"

namespace lfgen::cli {
namespace {

struct TransferArgs {
  std::string spec, curriculum, out;
  bool noise = false;
  double noise_scale = 1.0;
  std::uint64_t seed = 0;
};

void setup_transfer(CLI::App& app) {
  auto* cmd = app.add_subcommand("transfer", "map an LF curriculum to HF (schema transfer)");
  auto a = std::make_shared<TransferArgs>();
  cmd->add_option("--spec", a->spec, "spec file (YAML)")->required();
  cmd->add_option("--curriculum", a->curriculum, "LF curriculum (JSON, from lfgen optimize)")
      ->required();
  cmd->add_flag("--noise", a->noise, "apply the paper's noisy mapping (sigma = range / 6)");
  cmd->add_option("--noise-scale", a->noise_scale, "multiplies sigma")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", a->seed, "seed of the noise");
  add_output_option(*cmd, "-o,--output,--out", a->out,
                    "write the HF curriculum here (default: print it)");
  cmd->callback([a] {
    const auto spec = oomdp::load_spec(a->spec);
    const auto lf = lf_gen(spec);
    const auto lf_c = curriculum::load_curriculum(a->curriculum);
    const Json doc =
        curriculum::transfer_document(lf_c, spec, lf, {a->noise, a->noise_scale, a->seed});
    const std::string text = doc.dump(2) + "\n";
    if (a->out.empty()) {
      std::cout << text;
    } else {
      write_file_atomic(a->out, text);
    }
  });
}

}  // namespace

LFGEN_COMMAND("transfer", setup_transfer);

}  // namespace lfgen::cli
