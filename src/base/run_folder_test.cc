// run_folder: each command's folder recognised by its files (and, cut off at its start, by its
// config.json or inputs.json), a folder of another command refused naming what it holds, and a
// folder of lfgen.lock and the user's own files free for any command.
#include "base/run_folder.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/test_util_test.h"

namespace lfgen {
namespace {

namespace fs = std::filesystem;

using testing::message;

fs::path folder(const std::string& name, std::initializer_list<const char*> files) {
  const fs::path d = testing::temp_folder("run_folder_test", name);
  for (const char* f : files) std::ofstream(d / f) << "{}\n";
  return d;
}

TEST(RunFolder, EachCommandsFolderIsKnownByItsFiles) {
  EXPECT_EQ(run_folder(folder("train", {"config.json", "curve.csv", "result.json"}).string()).kind,
            RunKind::kTraining);
  EXPECT_EQ(run_folder(folder("cut_train", {"checkpoint.bin"}).string()).kind, RunKind::kTraining);
  const fs::path search = folder("search", {"inputs.json", "search.log"});
  fs::create_directories(search / "nodes");
  const RunFolder s = run_folder(search.string());
  EXPECT_EQ(s.kind, RunKind::kSearch);
  EXPECT_EQ(s.evidence, "it has search.log, nodes");
  EXPECT_EQ(run_folder(folder("exp", {"config.json", "summary.json"}).string()).kind,
            RunKind::kExperiment);
  EXPECT_EQ(run_folder(folder("fid", {"config.json", "tasks.json"}).string()).kind,
            RunKind::kFidelity);
}

TEST(RunFolder, ARunCutOffAtItsStartIsKnownByItsConfigOrInputs) {
  auto with = [](const std::string& name, const char* file, const nlohmann::json& doc) {
    const fs::path d = folder(name, {});
    std::ofstream(d / file) << doc.dump(2) << "\n";
    return run_folder(d.string());
  };
  EXPECT_EQ(with("c_exp", "config.json", {{"conditions", {"scratch"}}, {"seeds", {0}}}).kind,
            RunKind::kExperiment);
  EXPECT_EQ(with("c_fid", "config.json", {{"tasks", 3}, {"transfer", 2}}).kind, RunKind::kFidelity);
  const RunFolder t = with("c_train", "config.json", {{"agent", {}}, {"budget", 10}});
  EXPECT_EQ(t.kind, RunKind::kTraining);
  EXPECT_EQ(t.evidence, "its config.json says so");
  EXPECT_EQ(with("i_search", "inputs.json", {{"spec", {}}, {"lf_agent", {}}}).kind,
            RunKind::kSearch);
  // An experiment's or a fidelity report's inputs.json alone cannot tell which.
  EXPECT_EQ(with("i_both", "inputs.json", {{"lf_agent", {}}, {"hf_agent", {}}}).kind,
            RunKind::kNone);
  EXPECT_EQ(with("c_other", "config.json", {{"mine", 1}}).kind, RunKind::kNone);
}

TEST(RunFolder, ALockTheUsersFilesADamagedConfigOrNoFolderSayNothing) {
  EXPECT_EQ(run_folder(folder("lock", {"lfgen.lock", "notes.txt"}).string()).kind, RunKind::kNone);
  const fs::path bad = folder("bad", {});
  std::ofstream(bad / "config.json") << "{not json";
  EXPECT_EQ(run_folder(bad.string()).kind, RunKind::kNone);
  EXPECT_EQ(run_folder((bad / "missing").string()).kind, RunKind::kNone);
  EXPECT_EQ(message([&] { check_run_folder((bad / "missing").string(), RunKind::kSearch); }),
            "(no error)");
}

TEST(RunFolder, AnotherCommandsFolderIsRefusedNamingWhatItHolds) {
  const fs::path d = folder("refuse", {"config.json", "curve.csv", "result.json"});
  EXPECT_EQ(message([&] { check_run_folder(d.string(), RunKind::kTraining); }), "(no error)");
  EXPECT_EQ(message([&] { check_run_folder(d.string(), RunKind::kSearch); }),
            "output folder '" + d.string() +
                "' holds a training run of lfgen train (it has curve.csv, result.json), not a "
                "curriculum search: lfgen optimize writes a folder of its own; choose another "
                "--out (that folder is left as it is)");
  for (RunKind k : {RunKind::kExperiment, RunKind::kFidelity}) {
    EXPECT_NE(message([&] { check_run_folder(d.string(), k); }).find("holds a training run"),
              std::string::npos);
  }
  EXPECT_EQ(run_kind_description(RunKind::kFidelity), "a fidelity report of lfgen fidelity");
}

}  // namespace
}  // namespace lfgen
