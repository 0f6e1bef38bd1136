// lfgen plot DIR -o CURVES.png: redraws an experiment's learning curves.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "base/error.h"
#include "base/quote.h"
#include "cli/command.h"
#include "cli/plot_script.h"

namespace lfgen::cli {

void draw_curves(const std::string& dir, const std::string& png) {
  namespace fs = std::filesystem;
  std::string script;
  if (const char* env = std::getenv("LFGEN_PLOT_SCRIPT")) script = env;
  if (script.empty()) {
    const fs::path self = fs::read_symlink("/proc/self/exe");
    for (const fs::path& p : {self.parent_path() / "../share/lfgen/plot.py",
                              fs::path(LFGEN_SOURCE_DIR) / "tools/plot.py"}) {
      if (fs::exists(p)) {
        script = p.string();
        break;
      }
    }
  }
  if (script.empty() || !fs::exists(script)) {
    throw Error("tools/plot.py not found: set LFGEN_PLOT_SCRIPT to its path");
  }
  if (!fs::exists(fs::path(dir) / "curves.csv")) {
    throw Error(fmt::format("{} has no curves.csv: run `lfgen experiment CONFIG --out {}` first",
                            quote(dir), escape(dir)));
  }
  // Run without a shell: the paths are passed as they are, whatever characters they hold.
  const std::string python = "/usr/bin/python3";
  std::vector<std::string> args = {python, script, dir, "-o", png};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  int status = 0;
  const bool ran = posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) == 0 &&
                   waitpid(pid, &status, 0) == pid;
  if (!ran || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw Error(
        fmt::format("plotting failed ({} {} {} -o {}): is python3-matplotlib installed? "
                    "(make deps)",
                    python, quote(script), quote(dir), quote(png)));
  }
}

namespace {

void setup_plot(CLI::App& app) {
  auto* cmd = app.add_subcommand("plot", "redraw an experiment's learning curves");
  auto dir = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("--dir,dir", *dir, "experiment folder; also as the first argument")->required();
  cmd->add_option("-o,--output,--out", *out, "PNG to write")->required();
  cmd->callback([dir, out] { draw_curves(*dir, *out); });
}

}  // namespace

LFGEN_COMMAND("plot", setup_plot);

}  // namespace lfgen::cli
