#include "run_cli.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace lfgen::testing {

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

std::string source_dir() {
  return LFGEN_SOURCE_DIR;
}

std::string temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("lfgen_cli_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

CliResult run_cli(const std::string& args) {
  // One folder per call and process: ctest runs test cases in parallel processes.
  static int calls = 0;
  const std::string dir =
      temp_dir("io_" + std::to_string(::getpid()) + "_" + std::to_string(calls++));
  const std::string out = dir + "/out", err = dir + "/err";
  const std::string cmd = "cd '" + source_dir() + "' && '" + LFGEN_CLI + "' " + args + " >'" + out +
                          "' 2>'" + err + "'";
  const int raw = std::system(cmd.c_str());
  CliResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove_all(dir);
  return r;
}

}  // namespace lfgen::testing
