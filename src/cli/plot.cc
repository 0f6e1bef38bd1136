// lfgen plot DIR -o CURVES.png: redraws an experiment's learning curves.
#include <cstdlib>
#include <filesystem>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "base/error.h"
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
    throw Error(fmt::format("'{}' has no curves.csv: run `lfgen experiment CONFIG --out {}` first",
                            dir, dir));
  }
  const std::string cmd = fmt::format("/usr/bin/python3 '{}' '{}' -o '{}'", script, dir, png);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    throw Error(
        fmt::format("plotting failed ({}): is python3-matplotlib installed? (make deps)", cmd));
  }
}

namespace {

void setup_plot(CLI::App& app) {
  auto* cmd = app.add_subcommand("plot", "redraw an experiment's learning curves");
  auto dir = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("dir", *dir, "experiment folder")->required();
  cmd->add_option("-o,--out", *out, "PNG to write")->required();
  cmd->callback([dir, out] { draw_curves(*dir, *out); });
}

}  // namespace

LFGEN_COMMAND("plot", setup_plot);

}  // namespace lfgen::cli
