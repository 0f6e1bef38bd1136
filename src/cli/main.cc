// lfgen: the command-line tool. Each subcommand lives in its own file (see command.h).
// Any lfgen::Error (bad spec, bad option, missing file) prints one message and exits 2.
//
// One convention for every subcommand: the spec is --spec FILE (generate also takes it as its
// first argument, as it always has); a file written is -o/--output FILE (--out is kept as an
// alias), a folder written is --out DIR; --help lists every option with its default.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>

#include "base/error.h"
#include "base/quote.h"
#include "cli/command.h"

namespace lfgen::cli {

std::vector<CommandEntry>& commands() {
  static std::vector<CommandEntry> list;
  return list;
}

bool add_command(std::string name, CommandSetup setup) {
  commands().push_back({std::move(name), std::move(setup)});
  return true;
}

CLI::Option* add_output_option(CLI::App& cmd, const std::string& names, std::string& out,
                               const std::string& help) {
  const CLI::Validator not_empty(
      [](const std::string& path) {
        return path.empty() ? std::string("an empty path names no file or folder; give one")
                            : std::string();
      },
      "");
  return cmd.add_option(names, out, help)->check(not_empty);
}

}  // namespace lfgen::cli

int main(int argc, char** argv) {
  CLI::App app{"lfgen: low-fidelity environments and curriculum schema transfer for RL"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "lfgen 0.1.0");
  // Subcommands inherit this: every option's help shows its default value.
  app.option_defaults()->always_capture_default();
  auto& cmds = lfgen::cli::commands();
  std::sort(cmds.begin(), cmds.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  for (auto& c : cmds) c.setup(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, as every other error: what is wrong with which option, and where to look.
    std::fflush(stdout);
    std::cerr << "lfgen: error: " << e.what() << " (--help lists the options)\n";
    return 2;
  } catch (const lfgen::Error& e) {
    std::fflush(stdout);
    std::cerr << "lfgen: error: " << e.what() << "\n";
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the system refused (a loop of symbolic links, a name past PATH_MAX, a folder that
    // cannot be searched) that no check before named: the user's path, so exit 2 as well.
    std::fflush(stdout);
    std::cerr << "lfgen: error: cannot use " << lfgen::quote(e.path1().string()) << ": "
              << e.code().message() << "; check the path\n";
    return 2;
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::cerr << "lfgen: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
