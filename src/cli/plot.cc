// lfgen plot DIR -o PICTURE.png: redraws an experiment's learning curves, or a fidelity report's
// scatter.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "base/error.h"
#include "base/quote.h"
#include "cli/command.h"
#include "cli/plot_script.h"

namespace lfgen::cli {

namespace {

namespace fs = std::filesystem;

// Runs tools/plot.py DIR -o PNG EXTRA...; its refusals become lfgen::Error.
void run_plot_script(const std::string& dir, const std::string& png,
                     const std::vector<std::string>& extra) {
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
  // Run without a shell: the paths are passed as they are, whatever characters they hold. Its
  // stderr is read here, so that what it says becomes lfgen's one line.
  const std::string python = "/usr/bin/python3";
  std::vector<std::string> args = {python, script, dir, "-o", png};
  args.insert(args.end(), extra.begin(), extra.end());
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int err_pipe[2];
  if (pipe2(err_pipe, O_CLOEXEC) != 0) throw Error("plotting failed: cannot make a pipe");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], STDERR_FILENO);
  pid_t pid = 0;
  const bool spawned =
      posix_spawn(&pid, python.c_str(), &actions, nullptr, argv.data(), environ) == 0;
  posix_spawn_file_actions_destroy(&actions);
  close(err_pipe[1]);
  std::string said;  // its stderr, the last 64 KiB of it
  char buf[4096];
  for (ssize_t n = 0; (n = read(err_pipe[0], buf, sizeof buf)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    said.append(buf, static_cast<std::size_t>(n));
    if (said.size() > (64U << 10)) said.erase(0, said.size() - (64U << 10));
  }
  close(err_pipe[0]);
  int status = 0;
  const bool ran = spawned && waitpid(pid, &status, 0) == pid;
  if (ran && WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  while (!said.empty() && (said.back() == '\n' || said.back() == '\r')) said.pop_back();
  std::string last =
      said.substr(said.find_last_of('\n') == std::string::npos ? 0 : said.find_last_of('\n') + 1);
  // Exit 2: the script refused the input or the output, in one line of its own.
  constexpr std::string_view kPrefix = "plot.py: ";
  if (ran && WIFEXITED(status) && WEXITSTATUS(status) == 2 && last.starts_with(kPrefix)) {
    throw Error(escape(last.substr(kPrefix.size()), 1000));
  }
  throw Error(fmt::format(
      "plotting failed ({} {} {} -o {}{}): is python3-matplotlib installed? (make deps)", python,
      quote(script), quote(dir), quote(png), last.empty() ? "" : ": " + escape(last)));
}

}  // namespace

void draw_curves(const std::string& dir, const std::string& png) {
  if (!fs::exists(fs::path(dir) / "curves.csv")) {
    throw Error(fmt::format("{} has no curves.csv: run `lfgen experiment CONFIG --out {}` first",
                            quote(dir), escape(dir)));
  }
  run_plot_script(dir, png, {});
}

void draw_fidelity_scatter(const std::string& dir, const std::string& png) {
  if (!fs::exists(fs::path(dir) / "fidelity.json")) {
    throw Error(
        fmt::format("{} has no fidelity.json: run `lfgen fidelity --spec SPEC --out {}` first",
                    quote(dir), escape(dir)));
  }
  run_plot_script(dir, png, {"--fidelity"});
}

namespace {

void setup_plot(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "plot", "redraw an experiment's learning curves or a fidelity report's scatter");
  auto dir = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("--dir,dir", *dir,
                  "experiment or fidelity folder (its curves.csv, else its fidelity.json); also "
                  "as the first argument")
      ->required();
  add_output_option(*cmd, "-o,--output,--out", *out, "PNG to write")->required();
  cmd->callback([dir, out] {
    // A folder with a fidelity report and no experiment's curves is a fidelity folder.
    if (!fs::exists(fs::path(*dir) / "curves.csv") &&
        fs::exists(fs::path(*dir) / "fidelity.json")) {
      draw_fidelity_scatter(*dir, *out);
    } else {
      draw_curves(*dir, *out);
    }
  });
}

}  // namespace

LFGEN_COMMAND("plot", setup_plot);

}  // namespace lfgen::cli
