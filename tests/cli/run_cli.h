// Runs the lfgen CLI as a user would, capturing its exit status, stdout and stderr.
#pragma once

#include <string>

namespace lfgen::testing {

struct CliResult {
  int status = -1;
  std::string out;
  std::string err;
};

// Runs `lfgen ARGS` (ARGS is passed to /bin/sh as is) from the source directory.
CliResult run_cli(const std::string& args);
std::string source_dir();
std::string temp_dir(const std::string& name);

}  // namespace lfgen::testing
