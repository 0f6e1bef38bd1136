// lfgen generate [--spec] SPEC [-o OUT.json]: LF_Gen on a spec; prints the LF domain, the LF target
// task and the mapping as one JSON document (format: lfgen::generate_document).
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "lfgen/lf_gen.h"
#include "oomdp/spec.h"

namespace lfgen::cli {
namespace {

void setup_generate(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("generate", "LF_Gen: the LF domain, LF target task and mapping of a spec");
  auto spec_path = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("--spec,spec", *spec_path, "spec file (YAML); also as the first argument")
      ->required();
  add_output_option(*cmd, "-o,--output,--out", *out, "write the JSON here instead of printing it");
  cmd->callback([spec_path, out] {
    const auto spec = oomdp::load_spec(*spec_path);
    const auto result = lf_gen(spec);
    const std::string text = generate_document(spec, result).dump(2) + "\n";
    if (out->empty()) {
      std::cout << text;
    } else {
      write_file_atomic(*out, text);
    }
  });
}

}  // namespace

LFGEN_COMMAND("generate", setup_generate);

}  // namespace lfgen::cli
