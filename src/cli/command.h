// Subcommands register themselves: each src/cli/<name>.cc defines a function that adds its
// subcommand to the app, and registers it with LFGEN_COMMAND. The CLI stays thin: parse the
// options, call the library, print.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "base/files.h"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace lfgen::cli {

using CommandSetup = std::function<void(CLI::App& app)>;

struct CommandEntry {
  std::string name;
  CommandSetup setup;
};

std::vector<CommandEntry>& commands();
bool add_command(std::string name, CommandSetup setup);

// Outputs go through lfgen::write_file_atomic (base/files.h).
using lfgen::write_file_atomic;

// Adds the option naming what a command writes, `names` "-o,--output,--out" (a file) or "--out"
// (a folder), into `out`. An empty path (--out '') is refused as every other bad option is:
// it names nothing, and was once taken as "print instead" or "write nothing".
CLI::Option* add_output_option(CLI::App& cmd, const std::string& names, std::string& out,
                               const std::string& help);

}  // namespace lfgen::cli

#define LFGEN_COMMAND(name, fn) \
  static const bool lfgen_command_registered_##fn = ::lfgen::cli::add_command(name, fn)
