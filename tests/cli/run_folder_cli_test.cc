// Run folders at the command line: every command that writes a folder (train, optimize,
// experiment, fidelity) refuses the folder of every other, in one line naming what it holds and
// changing nothing in it; the same command run again still reads its folder back (or resumes
// it); and a finished training run reads back from a read-only folder, where a run that would
// write is refused by the lock.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "run_cli.h"

namespace lfgen::testing {
namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Every file under `dir` with its bytes and modification time: equal snapshots, nothing written.
std::map<std::string, std::string> snapshot(const std::string& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    if (!e.is_regular_file()) {
      out[rel] = "(folder)";
      continue;
    }
    out[rel] = slurp(e.path().string()) + "@" +
               std::to_string(fs::last_write_time(e.path()).time_since_epoch().count());
  }
  return out;
}

struct Command {
  std::string args;     // the command less --out
  std::string noun;     // what the command writes, as a refusal names it
  std::string program;  // the command's name in messages
  std::string result;   // the file whose bytes a rerun leaves as they were
};

std::vector<Command> commands(const std::string& dir) {
  const std::string spec = source_dir() + "/src/domains/crafter/crafter.yaml";
  std::ofstream(dir + "/exp.yaml") << "spec: " << spec
                                   << "\nseeds: 1\nconditions: [scratch]\n"
                                      "hf: {source_steps: 2048, target_steps: 4096, eval: "
                                      "{every: 4096, episodes: 1}}\n";
  std::ofstream(dir + "/fid.yaml") << "tasks: 1\nseed: 1\ntransfer: 1\n"
                                      "lf: {steps: 2048, source_steps: 2048}\n"
                                      "hf: {steps: 2048, source_steps: 2048}\n";
  return {
      {"train --spec " + spec + " --fidelity lf --algo ppo --steps 2048", "a training run",
       "lfgen train", "result.json"},
      {"optimize --spec " + spec +
           " --candidates 1 --width 1 --depth 1 --source-steps 2048 --target-steps 2048",
       "a curriculum search", "lfgen optimize", "curriculum.json"},
      {"experiment " + dir + "/exp.yaml --quiet --no-plot", "an experiment", "lfgen experiment",
       "summary.json"},
      {"fidelity --spec " + spec + " --config " + dir + "/fid.yaml --quiet", "a fidelity report",
       "lfgen fidelity", "fidelity.json"},
  };
}

TEST(CliRunFolderTest, EveryCommandRefusesTheFolderOfEveryOtherAndRereadsItsOwn) {
  const std::string dir = temp_dir("run_folders");
  const std::vector<Command> cs = commands(dir);
  std::map<std::string, std::map<std::string, std::string>> before;
  for (const Command& c : cs) {
    const std::string out = dir + "/" + c.program.substr(6);
    const auto r = run_cli(c.args + " --out " + out);
    ASSERT_EQ(r.status, 0) << c.args << ": " << r.err;
    before[out] = snapshot(out);
  }
  for (const Command& held : cs) {
    const std::string out = dir + "/" + held.program.substr(6);
    for (const Command& c : cs) {
      if (&c == &held) continue;
      const auto r = run_cli(c.args + " --out " + out);
      EXPECT_EQ(r.status, 2) << c.program << " in " << held.program << "'s folder: " << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
      EXPECT_EQ(r.err.rfind("lfgen: error: output folder '" + out + "' holds " + held.noun +
                                " of " + held.program + " (it has ",
                            0),
                0U)
          << r.err;
      EXPECT_NE(r.err.find("), not " + c.noun + ": " + c.program +
                           " writes a folder of its own; choose another --out"),
                std::string::npos)
          << r.err;
      EXPECT_EQ(snapshot(out), before[out])
          << c.program << " wrote in " << held.program << "'s folder";
    }
  }
  // The same command again reads its finished folder back: exit 0, its result as it was.
  for (const Command& c : cs) {
    const std::string out = dir + "/" + c.program.substr(6);
    const std::string result = slurp(out + "/" + c.result);
    const auto r = run_cli(c.args + " --out " + out);
    EXPECT_EQ(r.status, 0) << c.program << ": " << r.err;
    EXPECT_EQ(slurp(out + "/" + c.result), result) << c.program;
  }
}

// Runs `command` (a shell command) with `dir` read-only: as root (who writes through chmod) in a
// mount namespace of its own where `dir` is bound read-only, else after chmod -R a-w. Returns
// its exit status; 97 when `dir` could still be written, 98 when no read-only folder could be
// made (no unshare or no mount rights).
int read_only(const std::string& dir, const std::string& command) {
  const std::string probe = "if touch '" + dir + "/.probe' 2>/dev/null; then exit 97; fi; ";
  std::string sh;
  if (::geteuid() == 0) {
    sh = "unshare -m sh -c \"mount --bind '" + dir + "' '" + dir +
         "' && mount -o remount,bind,ro '" + dir + "' '" + dir + "' || exit 98; " + probe +
         command + "\"";
  } else {
    sh = "chmod -R a-w '" + dir + "' || exit 98; " + probe + command + "; s=$?; chmod -R u+w '" +
         dir + "'; exit $s";
  }
  const int raw = std::system(sh.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

TEST(CliRunFolderTest, AFinishedRunReadsBackFromAReadOnlyFolderWithoutTheLock) {
  const std::string dir = temp_dir("read_only");
  const std::string cli = "cd '" + source_dir() + "' && '" + LFGEN_CLI + "' ";
  const std::string args =
      "train --spec src/domains/crafter/crafter.yaml --fidelity lf --algo ppo --steps 16384 "
      "--seed 2 --out ";
  const std::string run = dir + "/run", cut = dir + "/cut";
  ASSERT_EQ(run_cli(args + run).status, 0);
  const auto back = run_cli(args + run);  // the read-back on a writable folder
  ASSERT_EQ(back.status, 0) << back.err;
  // A run cut off after its first update: going on needs the lock, so it is refused there.
  const std::string kill = "cd '" + source_dir() + "' && LFGEN_KILL_AT=train_update:1 '" +
                           LFGEN_CLI + "' " + args + cut + " >/dev/null 2>&1";
  ASSERT_NE(std::system(kill.c_str()), 0);
  ASSERT_FALSE(fs::exists(cut + "/result.json"));
  const auto files = snapshot(run);
  const int status = read_only(run, cli + args + run + " >'" + dir + "/out' 2>'" + dir + "/err'");
  if (status == 98) GTEST_SKIP() << "no read-only folder can be made on this machine";
  ASSERT_NE(status, 97) << "the folder was still writable";
  EXPECT_EQ(status, 0) << slurp(dir + "/err");
  EXPECT_EQ(slurp(dir + "/out"), back.out);
  EXPECT_EQ(snapshot(run), files);
  const auto cut_files = snapshot(cut);
  EXPECT_EQ(read_only(cut, cli + args + cut + " >/dev/null 2>'" + dir + "/err'"), 2);
  const std::string err = slurp(dir + "/err");
  EXPECT_NE(err.find("lfgen: error: cannot lock folder '" + cut + "'"), std::string::npos) << err;
  EXPECT_TRUE(err.find("Read-only file system") != std::string::npos ||
              err.find("Permission denied") != std::string::npos)
      << err;
  EXPECT_EQ(snapshot(cut), cut_files);
  // Writable again, the cut run resumes to its end.
  const auto resumed = run_cli(args + cut);
  EXPECT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_TRUE(fs::exists(cut + "/result.json"));
}

// A finished search, experiment and fidelity report read back from a read-only folder too:
// every file they write is written only when it changes, and nothing changes.
TEST(CliRunFolderTest, AFinishedSearchExperimentAndReportReadBackFromAReadOnlyFolder) {
  const std::string dir = temp_dir("read_only_campaigns");
  const std::string cli = "cd '" + source_dir() + "' && '" + LFGEN_CLI + "' ";
  for (const Command& c : commands(dir)) {
    if (c.program == "lfgen train") continue;  // the test above
    const std::string out = dir + "/" + c.program.substr(6);
    ASSERT_EQ(run_cli(c.args + " --out " + out).status, 0) << c.program;
    const auto back = run_cli(c.args + " --out " + out);  // the read-back on a writable folder
    ASSERT_EQ(back.status, 0) << back.err;
    const auto files = snapshot(out);
    const int status =
        read_only(out, cli + c.args + " --out " + out + " >'" + dir + "/out' 2>'" + dir + "/err'");
    if (status == 98) GTEST_SKIP() << "no read-only folder can be made on this machine";
    ASSERT_NE(status, 97) << "the folder was still writable";
    EXPECT_EQ(status, 0) << c.program << ": " << slurp(dir + "/err");
    EXPECT_EQ(slurp(dir + "/out"), back.out) << c.program;
    EXPECT_EQ(snapshot(out), files) << c.program << " wrote in its finished folder";
  }
}

}  // namespace
}  // namespace lfgen::testing
