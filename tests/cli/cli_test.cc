// The command-line contract of `lfgen generate` and of errors in general: outputs a user relies
// on, exit status 2 with a message naming the problem on bad input, nothing lost on failure.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/folder_lock.h"
#include "run_cli.h"

namespace lfgen::testing {
namespace {

TEST(CliGenerateTest, PrintsTheLfTaskOfTheCrafterSpec) {
  const auto r = run_cli("generate src/domains/crafter/crafter.yaml");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["lf"]["target"]["objects"]["arena"]["width"], 12);
  EXPECT_EQ(doc["lf"]["classes"]["wall"]["width"]["range"], nlohmann::json::array({4, 12}));
  EXPECT_EQ(doc["mapping"]["arena"]["width"]["k"], 0.25);
  EXPECT_EQ(doc["mapping"]["trees"]["count"]["k"], 1);
}

TEST(CliGenerateTest, DiscretizationOptionReplacesTheSpecsX) {
  // The X that `lfgen fidelity --calibrate` chose, taken back: HF 1..3 m at 0.5 m per cell.
  const auto r = run_cli(
      "generate src/domains/crafter/crafter.yaml --discretization wall.width+wall.height=0.5");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["lf"]["classes"]["wall"]["width"]["range"], nlohmann::json::array({2, 6}));
  EXPECT_EQ(doc["lf"]["target"]["objects"]["arena"]["height"], 6);
  EXPECT_EQ(doc["mapping"]["arena"]["width"]["k"], 0.5);
  const auto bad =
      run_cli("generate src/domains/crafter/crafter.yaml --discretization wall.width=0");
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_NE(bad.err.find("--discretization: wall.width = 0"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
}

TEST(CliGenerateTest, WritesTheSameDocumentWithDashO) {
  const std::string dir = temp_dir("generate_o");
  const auto printed = run_cli("generate src/domains/pick_place/pick_place.yaml");
  const auto written =
      run_cli("generate src/domains/pick_place/pick_place.yaml -o " + dir + "/lf.json");
  ASSERT_EQ(written.status, 0) << written.err;
  std::ifstream in(dir + "/lf.json");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), printed.out);
  EXPECT_TRUE(written.out.empty());
}

TEST(CliGenerateTest, MatchesTheGoldenFile) {
  const auto r = run_cli("generate src/domains/crafter/crafter.yaml");
  std::ifstream in(source_dir() + "/tests/golden/crafter_generate.json");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(r.out, ss.str());
}

TEST(CliErrorsTest, MissingSpecExitsTwoWithAMessage) {
  const auto r = run_cli("generate no/such/spec.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no/such/spec.yaml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
}

TEST(CliErrorsTest, BadSpecExitsTwoNamingLineAndKey) {
  const std::string dir = temp_dir("bad_spec");
  std::ifstream in(source_dir() + "/src/domains/crafter/crafter.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  text.replace(text.find("max_cardinality: 10"), 19, "max_cardinality: -1");
  std::ofstream(dir + "/spec.yaml") << text;
  const auto r = run_cli("generate " + dir + "/spec.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("lf_gen.max_cardinality"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("positive integer"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("terminate"), std::string::npos) << r.err;
}

TEST(CliErrorsTest, FailureLeavesAnExistingOutputUntouched) {
  const std::string dir = temp_dir("keep_output");
  std::ofstream(dir + "/lf.json") << "previous";
  const auto r = run_cli("generate no/such/spec.yaml -o " + dir + "/lf.json");
  EXPECT_EQ(r.status, 2);
  std::ifstream in(dir + "/lf.json");
  std::string s;
  in >> s;
  EXPECT_EQ(s, "previous");
}

TEST(CliErrorsTest, BinarySpecBytesAreEscapedInTheMessage) {
  const std::string dir = temp_dir("binary_spec");
  std::ifstream in(source_dir() + "/src/domains/crafter/crafter.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::ofstream(dir + "/ansi.yaml") << ss.str() << "colour\x1b[31m: red\n";
  auto r = run_cli("generate " + dir + "/ansi.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("colour\\x1b[31m: unknown key"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err;
  std::ofstream(dir + "/latin1.yaml") << "domain: caf\xe9\n";
  r = run_cli("generate " + dir + "/latin1.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("line 1, column 12: byte 0xe9 is not UTF-8 text"), std::string::npos)
      << r.err;
}

TEST(CliErrorsTest, AnUnwritableOutputIsAClearError) {
  // A path through a regular file cannot be created, whoever runs the test (root included).
  const std::string dir = temp_dir("unwritable");
  std::ofstream(dir + "/file") << "x";
  auto r = run_cli("generate src/domains/crafter/crafter.yaml -o " + dir + "/file/sub/lf.json");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("cannot write"), std::string::npos) << r.err;
#ifdef LFGEN_WITH_TORCH
  r = run_cli("optimize --spec src/domains/crafter/crafter.yaml --out " + dir + "/file/search");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("cannot create output folder"), std::string::npos) << r.err;
  r = run_cli("experiment configs/crafter.yaml --out " + dir + "/file/exp");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("cannot create output folder"), std::string::npos) << r.err;
  r = run_cli(
      "train --spec src/domains/crafter/crafter.yaml --fidelity lf --algo ppo --steps 1000 "
      "--out " +
      dir + "/file/run");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("cannot create run directory"), std::string::npos) << r.err;
#endif
}

#ifdef LFGEN_WITH_TORCH
TEST(CliErrorsTest, AbsurdBudgetsAndBeamsAreRefusedBeforeAnyWork) {
  const std::string dir = temp_dir("absurd");
  auto r = run_cli(
      "train --spec src/domains/crafter/crafter.yaml --fidelity lf --algo ppo "
      "--steps 100000000000000000 --out " +
      dir + "/run");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--steps"), std::string::npos) << r.err;
  r = run_cli("optimize --spec src/domains/crafter/crafter.yaml --candidates 1000000 --out " + dir +
              "/search");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("candidates = 1000000"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/search"));
}
#endif

TEST(CliPlotTest, PathsReachTheScriptAsTheyAre) {
  // The plot script runs without a shell: a folder named with a quote and a semicolon is one
  // argument (once a shell command line, which such a name broke, or worse).
  const std::string dir = temp_dir("plot_paths");
  const std::string odd = dir + "/it's; touch " + dir + "/injected";
  std::filesystem::create_directories(odd);
  std::ofstream(odd + "/curves.csv") << "condition,step,success\n";
  const std::string script = dir + "/fake_plot.py";
  std::ofstream(script) << "import sys\nopen(sys.argv[3], 'w').write(sys.argv[1])\n";
  setenv("LFGEN_PLOT_SCRIPT", script.c_str(), 1);
  const auto r = run_cli("plot \"" + odd + "\" -o \"" + dir + "/out.png\"");
  unsetenv("LFGEN_PLOT_SCRIPT");
  EXPECT_EQ(r.status, 0) << r.err;
  std::ifstream in(dir + "/out.png");
  std::string got((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(got, odd);
  EXPECT_FALSE(std::filesystem::exists(dir + "/injected"));
}

TEST(CliPlotTest, DamagedCurvesAndBadOutputsAreOneLineAndExitTwo) {
  const std::string dir = temp_dir("plot_damaged");
  const std::string header =
      "condition,step,success_mean,success_low,success_high,greedy_mean,greedy_low,greedy_high\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"empty", ""},
      {"header_only", header},
      {"garbage", "hello, world\nthis is not a csv\n"},
      {"short_row", header + "scratch,0,0.5\n"},
      {"not_a_number", header + "scratch,0,x,0,0,0,0,0\n"},
      {"nul", header + "scratch,0,0" + std::string(1, '\0') + ",0,0,0,0,0\n"},
      {"latin1", header + "caf\xe9,0,0,0,0,0,0,0\n"}};
  auto check = [](const CliResult& r, const std::string& what, const std::string& expect) {
    EXPECT_EQ(r.status, 2) << what << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": " << r.err;
    EXPECT_EQ(r.err.rfind("lfgen: error: ", 0), 0U) << what << ": " << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << what << ": " << r.err;
    EXPECT_EQ(r.err.find("Traceback"), std::string::npos) << what << ": " << r.err;
  };
  const std::vector<std::string> expected = {"is empty",    "holds no curve",  "has no column",
                                             "3 cells",     "is not a number", "NUL byte",
                                             "is not UTF-8"};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string d = dir + "/" + cases[i].first;
    std::filesystem::create_directories(d);
    std::ofstream(d + "/curves.csv", std::ios::binary) << cases[i].second;
    check(run_cli("plot " + d + " -o " + d + "/out.png"), cases[i].first, expected[i]);
    EXPECT_FALSE(std::filesystem::exists(d + "/out.png")) << cases[i].first;
  }
  const std::string fifo = dir + "/fifo";
  std::filesystem::create_directories(fifo);
  ASSERT_EQ(mkfifo((fifo + "/curves.csv").c_str(), 0600), 0);
  check(run_cli("plot " + fifo + " -o " + dir + "/f.png"), "fifo", "is not a regular file");
  const std::string folder = dir + "/folder";
  std::filesystem::create_directories(folder + "/curves.csv");
  check(run_cli("plot " + folder + " -o " + dir + "/d.png"), "folder", "is not a regular file");
  // A good curves.csv, with outputs that cannot be written.
  const std::string good = dir + "/good";
  std::filesystem::create_directories(good);
  std::ofstream(good + "/curves.csv")
      << header << "scratch,0,0,0,0,0,0,0\nscratch,100,0.5,0.4,0.6,0.5,0.4,0.6\n";
  check(run_cli("plot " + good + " -o " + dir + "/no/such/out.png"), "missing folder",
        "does not exist");
  check(run_cli("plot " + good + " -o " + good), "onto a folder", "is a folder");
}

TEST(CliPlotTest, AFidelityFolderGetsItsScatter) {
  // A fidelity.json as lfgen fidelity writes it (two tasks, one censored in HF; one pair).
  const std::string dir = temp_dir("plot_fidelity");
  auto side = [](long long steps, bool censored) {
    return nlohmann::json{{"budget", 1000},
                          {"steps_to_threshold", steps},
                          {"censored", censored},
                          {"trainer_steps_to_threshold", nullptr}};
  };
  auto pair_side = [](long long source, long long target, bool censored) {
    return nlohmann::json{{"source_steps", source},
                          {"target_budget", 1000},
                          {"target_steps_to_threshold", target},
                          {"censored", censored},
                          {"steps_to_threshold_with_source",
                           censored ? nlohmann::json(nullptr) : nlohmann::json(source + target)}};
  };
  const nlohmann::json agreement = {{"spearman", 1.0}, {"ci95", {nullptr, nullptr}}, {"n", 2}};
  nlohmann::json doc = {
      {"domain", "crafter"},
      {"tasks",
       {{{"goal", "navigate"}, {"lf", side(100, false)}, {"hf", side(300, false)}},
        {{"goal", "craft"}, {"lf", side(500, false)}, {"hf", side(1000, true)}}}},
      {"difficulty_agreement", agreement},
      {"transfer_agreement",
       {{"pairs",
         {{{"goal", "navigate"},
           {"lf", pair_side(100, 200, false)},
           {"hf", pair_side(300, 1000, true)}}}},
        {"scratch", {{"lf", side(800, false)}, {"hf", side(900, false)}}},
        {"spearman", nullptr},
        {"ci95", {nullptr, nullptr}},
        {"n", 1}}}};
  std::ofstream(dir + "/fidelity.json") << doc.dump();
  const auto ok = run_cli("plot " + dir + " -o " + dir + "/fidelity.png");
  ASSERT_EQ(ok.status, 0) << ok.err;
  std::ifstream in(dir + "/fidelity.png", std::ios::binary);
  std::string png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // Damaged: one line, exit 2, no picture.
  doc["tasks"][0].erase("hf");
  std::ofstream(dir + "/fidelity.json") << doc.dump();
  auto r = run_cli("plot " + dir + " -o " + dir + "/damaged.png");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("is not the fidelity.json lfgen writes"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/damaged.png"));
  std::ofstream(dir + "/fidelity.json") << "{not json";
  r = run_cli("plot " + dir + " -o " + dir + "/damaged.png");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("not JSON"), std::string::npos) << r.err;
  // Neither an experiment's nor a fidelity folder.
  const std::string empty = temp_dir("plot_neither");
  r = run_cli("plot " + empty + " -o " + empty + "/x.png");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("has no curves.csv"), std::string::npos) << r.err;
}

TEST(CliPlotTest, APictureThatCannotBeWrittenLeavesTheOldOneWhole) {
  // /dev/full fails every write: a symlink named PICTURE.tmp sends the temporary file there.
  const std::string dir = temp_dir("picture_full");
  const std::string header =
      "condition,step,success_mean,success_low,success_high,greedy_mean,greedy_low,greedy_high\n";
  std::ofstream(dir + "/curves.csv")
      << header << "scratch,0,0,0,0,0,0,0\nscratch,100,0.5,0.4,0.6,0.5,0.4,0.6\n";
  auto png = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const auto ok = run_cli("plot " + dir + " -o " + dir + "/curves.png");
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_EQ(png(dir + "/curves.png").substr(1, 3), "PNG");
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  for (const std::string& command :
       {"plot " + dir + " -o " + dir + "/old.png",
        "render --spec src/domains/crafter/crafter.yaml --fidelity lf -o " + dir + "/old.png"}) {
    std::ofstream(dir + "/old.png") << "old";
    std::filesystem::remove(dir + "/old.png.tmp");
    std::filesystem::create_symlink("/dev/full", dir + "/old.png.tmp");
    const auto r = run_cli(command);
    EXPECT_EQ(r.status, 2) << command << ": " << r.err;
    EXPECT_NE(r.err.find("disk full"), std::string::npos) << command << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << command << ": " << r.err;
    EXPECT_EQ(png(dir + "/old.png"), "old") << command;
  }
}

TEST(CliErrorsTest, KeysGivenTwiceAndBytesAfterTheDocumentAreRefused) {
  // Once accepted: the last value of a key won silently, and "{...}\0junk" read as "{...}".
  const std::string dir = temp_dir("twice");
  const std::string task = R"({"goal": "navigate", "objects": {
      "arena": {"class": "wall", "width": 6, "height": 6}, "trees": {"class": "tree", "count": 1},
      "rocks": {"class": "rock", "count": 0}, "table": {"class": "crafting_table", "count": 0},
      "robot": {"class": "agent", "wood": 0, "stone": 0}}})";
  std::ofstream(dir + "/good.json") << task;
  std::ofstream(dir + "/twice.json") << R"({"goal": "craft", )" << task.substr(1);
  std::ofstream(dir + "/nul.json", std::ios::binary) << task << '\0' << "junk";
  std::ofstream(dir + "/garbage.json") << task << " junk";
  const std::string rollout =
      "rollout --spec src/domains/crafter/crafter.yaml --fidelity lf --steps 3 --task " + dir;
  ASSERT_EQ(run_cli(rollout + "/good.json").status, 0);
  for (const auto& [file, expect] : std::vector<std::pair<std::string, std::string>>{
           {"twice", "has the key 'goal' twice in one object"},
           {"nul", "a NUL byte at line 4"},
           {"garbage", "is not valid JSON"}}) {
    const auto r = run_cli(rollout + "/" + file + ".json");
    EXPECT_EQ(r.status, 2) << file << ": " << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << file << ": " << r.err;
  }
#ifdef LFGEN_WITH_TORCH
  std::ofstream(dir + "/agent.yaml") << "ppo: {learning_rate: 0.001}\nppo: {epochs: 3}\n";
  const auto r =
      run_cli("train --spec src/domains/crafter/crafter.yaml --fidelity lf --steps 1000 --config " +
              dir + "/agent.yaml --out " + dir + "/run");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("agent.yaml:2: ppo: given twice; give it once"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/run"));
#endif
}

TEST(CliErrorsTest, UnknownSubcommandOrOptionExitsTwo) {
  EXPECT_EQ(run_cli("frobnicate").status, 2);
  EXPECT_EQ(run_cli("generate src/domains/crafter/crafter.yaml --colour red").status, 2);
  EXPECT_EQ(run_cli("--help").status, 0);
}

TEST(CliConventionTest, TheSpecIsGivenTheSameWayEverywhere) {
  // generate takes --spec like every other subcommand (its positional form stays).
  const auto positional = run_cli("generate src/domains/crafter/crafter.yaml");
  const auto named = run_cli("generate --spec src/domains/crafter/crafter.yaml");
  ASSERT_EQ(named.status, 0) << named.err;
  EXPECT_EQ(named.out, positional.out);
  EXPECT_EQ(run_cli("generate").status, 2);  // no spec at all
}

TEST(CliConventionTest, EveryFileOutputIsDashOOrOutput) {
  // -o, --output and the old --out write the same file, for each command that writes one.
  const std::string dir = temp_dir("output_flags");
  const std::string spec = " --spec src/domains/crafter/crafter.yaml ";
  const std::vector<std::string> commands = {
      "generate" + spec, "transfer" + spec + "--curriculum src/domains/crafter/handcrafted.json",
      "render" + spec + "--fidelity lf"};
  for (std::size_t i = 0; i < commands.size(); ++i) {
    std::string first;
    for (const char* flag : {"-o", "--output", "--out"}) {
      const std::string file = dir + "/" + std::to_string(i) + flag + ".out";
      const auto r = run_cli(commands[i] + " " + flag + " " + file);
      ASSERT_EQ(r.status, 0) << commands[i] << " " << flag << ": " << r.err;
      std::ifstream in(file, std::ios::binary);
      const std::string got((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      EXPECT_FALSE(got.empty()) << commands[i] << " " << flag;
      if (first.empty()) first = got;
      EXPECT_EQ(got, first) << commands[i] << " " << flag;
    }
  }
}

TEST(CliConventionTest, HelpListsEveryOptionWithItsDefault) {
  const auto top = run_cli("--help");
  ASSERT_EQ(top.status, 0);
  for (const char* cmd : {"generate", "rollout", "render", "transfer", "plot"}) {
    EXPECT_NE(top.out.find(cmd), std::string::npos) << cmd;
  }
  // Each option's default follows its type: "--seed UINT=0".
  auto line_of = [](const std::string& help, const std::string& option) {
    const auto at = help.find(option + " ");
    return at == std::string::npos ? std::string() : help.substr(at, help.find('\n', at) - at);
  };
  const auto rollout = run_cli("rollout --help");
  ASSERT_EQ(rollout.status, 0);
  EXPECT_NE(line_of(rollout.out, "--seed").find("=0"), std::string::npos) << rollout.out;
  const auto transfer = run_cli("transfer --help");
  EXPECT_NE(line_of(transfer.out, "--noise-scale").find("=1"), std::string::npos) << transfer.out;
#ifdef LFGEN_WITH_TORCH
  const auto train = run_cli("train --help");
  EXPECT_NE(line_of(train.out, "--algo").find("=ppo"), std::string::npos) << train.out;
#endif
}

TEST(CliRolloutTest, PrintsASummaryWithStepsPerSecond) {
  const auto r = run_cli(
      "rollout --spec src/domains/crafter/crafter.yaml --fidelity hf --steps 2000 --seed 4");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out.substr(r.out.rfind('{')));
  EXPECT_EQ(summary["env"], "crafter_turtlebot");
  EXPECT_EQ(summary["steps"], 2000);
  EXPECT_GT(summary["steps_per_second"].get<double>(), 0.0);
  EXPECT_GE(summary["episodes_finished"].get<int>(), 3);  // 600-step limit
}

TEST(CliRolloutTest, TraceIsOneJsonLineAStepAndSeeded) {
  const std::string args =
      "rollout --spec src/domains/crafter/crafter.yaml --fidelity lf --actions 0,1,3,4 --trace "
      "--seed 2";
  const auto a = run_cli(args), b = run_cli(args);
  ASSERT_EQ(a.status, 0) << a.err;
  std::istringstream lines(a.out);
  std::string line;
  int steps = 0;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    if (j.contains("observation")) {
      EXPECT_EQ(j["observation"].size(), 35U);
      ++steps;
    }
  }
  EXPECT_EQ(steps, 4);
  // Identical but for the wall-clock fields of the summary line.
  EXPECT_EQ(a.out.substr(0, a.out.rfind('{')), b.out.substr(0, b.out.rfind('{')));
}

TEST(CliRolloutTest, BadInputExitsTwo) {
  EXPECT_EQ(run_cli("rollout --spec src/domains/crafter/crafter.yaml --fidelity mf").status, 2);
  const auto r =
      run_cli("rollout --spec src/domains/crafter/crafter.yaml --fidelity lf --actions 0,9");
  EXPECT_EQ(r.status, 2);
  EXPECT_FALSE(r.err.empty());
  EXPECT_EQ(
      run_cli("rollout --spec src/domains/crafter/crafter.yaml --fidelity lf --task /no/task.json")
          .status,
      2);
  // Past train's bound on budgets (1e15), refused at once: 2^63 once ran until killed.
  for (const char* steps : {"1000000000000001", "9223372036854775807", "9223372036854775808"}) {
    const auto big = run_cli(
        std::string("rollout --spec src/domains/crafter/crafter.yaml --fidelity lf --steps ") +
        steps);
    EXPECT_EQ(big.status, 2) << steps << ": " << big.err;
    EXPECT_NE(big.err.find("--steps"), std::string::npos) << steps << ": " << big.err;
  }
}

TEST(CliRenderTest, WritesAPng) {
  const std::string dir = temp_dir("render");
  for (const char* fid : {"lf", "hf"}) {
    const std::string png = dir + "/" + fid + ".png";
    const auto r =
        run_cli(std::string("render --spec src/domains/crafter/crafter.yaml --beams --fidelity ") +
                fid + " -o " + png);
    ASSERT_EQ(r.status, 0) << r.err;
    std::ifstream in(png, std::ios::binary);
    char magic[8] = {};
    in.read(magic, 8);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG") << fid;
  }
}

TEST(CliRolloutTest, DrivesBothPickAndPlaceFidelities) {
  // LF: discrete actions, 17 floats; HF: Box actions (random, then given as vectors), 25 floats.
  struct Case {
    std::string args;
    std::size_t obs, steps;
  };
  const std::string spec = "--spec src/domains/pick_place/pick_place.yaml ";
  for (const Case& c :
       {Case{spec + "--fidelity lf --steps 60 --trace --seed 1", 17, 60},
        Case{spec + "--fidelity hf --steps 3 --trace --seed 1", 25, 3},
        Case{spec + "--fidelity hf --trace --actions \"0,0,-1,1;0.5,0,1,-1\"", 25, 2}}) {
    const auto r = run_cli("rollout " + c.args);
    ASSERT_EQ(r.status, 0) << c.args << ": " << r.err;
    std::istringstream lines(r.out);
    std::string line;
    std::size_t steps = 0;
    while (std::getline(lines, line)) {
      const auto j = nlohmann::json::parse(line);
      if (!j.contains("observation")) continue;
      EXPECT_EQ(j["observation"].size(), c.obs);
      EXPECT_TRUE(j.contains("effector") && j.contains("object")) << line;
      if (c.obs == 25) {
        EXPECT_EQ(j["action"].size(), 4U);
      }
      ++steps;
    }
    EXPECT_EQ(steps, c.steps) << c.args;
  }
  const auto bad = run_cli("rollout " + spec + "--fidelity hf --actions 0,0,1");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("give 4 per action"), std::string::npos) << bad.err;
}

TEST(CliRenderTest, DrawsThePickAndPlaceScene) {
  const std::string dir = temp_dir("render_pick_place");
  for (const char* fid : {"lf", "hf"}) {
    const std::string png = dir + "/" + fid + ".png";
    const auto r = run_cli(std::string("render --spec src/domains/pick_place/pick_place.yaml "
                                       "--fidelity ") +
                           fid + " -o " + png);
    ASSERT_EQ(r.status, 0) << r.err;
    std::ifstream in(png, std::ios::binary);
    char magic[8] = {};
    in.read(magic, 8);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG") << fid;
  }
}

// Width and height from a PNG's IHDR chunk (bytes 16..23, big-endian).
std::pair<int, int> png_size(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), 24);
  auto be = [&](int i) { return (h[i] << 24) | (h[i + 1] << 16) | (h[i + 2] << 8) | h[i + 3]; };
  return {be(16), be(20)};
}

TEST(CliRenderTest, TheArmsMujocoViewIsAsWideAsThePictureAndThreeQuartersOfItHigh) {
  // The MuJoCo view sits under the cairo views, W x 3W/4: at least 480 x 360 from --width 480
  // on (it was 143 px high beside them at the default width).
  const std::string dir = temp_dir("render_mujoco_size");
  for (int width : {480, 640, 960}) {
    const std::string png = dir + "/hf" + std::to_string(width) + ".png";
    const auto r = run_cli(
        "render --spec src/domains/pick_place/pick_place.yaml --fidelity hf "
        "--seed 2 --width " +
        std::to_string(width) + " -o " + png);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto [w, h] = png_size(png);
    EXPECT_EQ(w, width);
    EXPECT_GE(h, width * 3 / 4 + width / 4) << "the views and the MuJoCo view below them";
  }
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

#ifdef LFGEN_WITH_TORCH
// A policy to play: 8192 PPO steps on a 5 x 5 LF navigation task, into DIR/run.
void train_small_run(const std::string& dir) {
  std::ofstream(dir + "/task.json")
      << R"({"goal": "navigate", "objects": {"arena": {"class": "wall", "width": 5, "height": 5},
             "trees": {"class": "tree", "count": 1}}})";
  const auto t = run_cli("train --spec src/domains/crafter/crafter.yaml --fidelity lf --task " +
                         dir + "/task.json --steps 8192 --seed 1 --out " + dir + "/run");
  ASSERT_EQ(t.status, 0) << t.err;
}

TEST(CliRenderTest, PlaysATrainedPolicyIntoAnMp4OrAGif) {
  const std::string dir = temp_dir("render_policy");
  ASSERT_NO_FATAL_FAILURE(train_small_run(dir));
  const auto gif =
      run_cli("render --policy " + dir + "/run --episodes 2 --width 200 -o " + dir + "/a.gif");
  ASSERT_EQ(gif.status, 0) << gif.err;
  const auto j = nlohmann::json::parse(gif.out);
  EXPECT_EQ(j["env"], "crafter_grid");
  EXPECT_EQ(j["policy"], "greedy");
  ASSERT_EQ(j["episodes"].size(), 2U);
  EXPECT_EQ(read_bytes(dir + "/a.gif").substr(0, 6), "GIF89a");
  EXPECT_FALSE(std::filesystem::exists(dir + "/a.gif.partial"));
  // Greedy and seeded: the same episodes again; stochastic into an MP4.
  const auto again =
      run_cli("render --policy " + dir + "/run --episodes 2 --width 200 -o " + dir + "/b.gif");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out)["episodes"], j["episodes"]);
  EXPECT_EQ(read_bytes(dir + "/a.gif"), read_bytes(dir + "/b.gif"));
  const auto mp4 =
      run_cli("render --policy " + dir + "/run --stochastic --fps 20 -o " + dir + "/a.mp4");
  ASSERT_EQ(mp4.status, 0) << mp4.err;
  EXPECT_EQ(nlohmann::json::parse(mp4.out)["policy"], "stochastic");
  EXPECT_EQ(read_bytes(dir + "/a.mp4").substr(4, 4), "ftyp");
}

// rollout --policy plays the episodes render --policy draws (same seeds, same policy), and
// with --trace gives their steps; what would build another env is refused.
TEST(CliRolloutTest, PlaysATrainedPolicyAsRenderDoes) {
  const std::string dir = temp_dir("rollout_policy");
  ASSERT_NO_FATAL_FAILURE(train_small_run(dir));
  for (const bool stochastic : {false, true}) {
    const std::string how = stochastic ? " --stochastic" : "";
    const auto video = run_cli("render --policy " + dir + "/run --episodes 3 --seed 4 --width 64" +
                               how + " -o " + dir + "/v.gif");
    ASSERT_EQ(video.status, 0) << video.err;
    const auto episodes = nlohmann::json::parse(video.out)["episodes"];
    long long steps = 0, successes = 0;
    double ret = 0;
    for (const auto& e : episodes) {
      steps += e["length"].get<long long>();
      successes += e["success"].get<bool>();
      ret += e["return"].get<double>();
    }
    const auto r = run_cli("rollout --policy " + dir + "/run --seed 4 --trace --steps " +
                           std::to_string(steps) + how);
    ASSERT_EQ(r.status, 0) << r.err;
    std::vector<nlohmann::json> lines;
    std::istringstream in(r.out);
    for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
    ASSERT_EQ(static_cast<long long>(lines.size()), steps + 1) << "a line a step, then the summary";
    const auto& summary = lines.back();
    EXPECT_EQ(summary["policy"], stochastic ? "stochastic" : "greedy");
    EXPECT_EQ(summary["env"], "crafter_grid");
    EXPECT_EQ(summary["episodes_finished"], 3);
    EXPECT_EQ(summary["successes"], successes) << how;
    EXPECT_DOUBLE_EQ(summary["mean_return"].get<double>(), ret / 3) << how;
    EXPECT_EQ(lines[0]["episode"], 0);
    EXPECT_TRUE(lines[0].contains("agent"));
  }
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"--policy " + dir + "/run --spec src/domains/crafter/crafter.yaml", "leave out --spec"},
           {"--policy " + dir + "/run --actions 0,1", "leave out --spec"},
           {"--policy " + dir + "/none", "config.json"},
           {"--spec src/domains/crafter/crafter.yaml --fidelity lf --stochastic", "--policy"},
           {"--steps 3", "--spec and --fidelity"}}) {
    const auto r = run_cli("rollout " + args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
  }
}

TEST(CliRenderTest, AVideoWithoutAPolicyOrAPolicyWithoutARunIsRefused) {
  const std::string dir = temp_dir("render_policy_bad");
  std::ofstream(dir + "/old.mp4") << "old";
  struct Case {
    std::string args, message;
  };
  for (const Case& c :
       {Case{"--policy " + dir + "/none -o " + dir + "/old.mp4", "config.json"},
        Case{"--spec src/domains/crafter/crafter.yaml --fidelity lf -o " + dir + "/old.mp4",
             "--policy"},
        Case{"--policy " + dir + " --spec src/domains/crafter/crafter.yaml -o " + dir + "/v.mp4",
             "leave out --spec"},
        Case{"-o " + dir + "/x.png", "--spec and --fidelity"}}) {
    const auto r = run_cli("render " + c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
  }
  EXPECT_EQ(read_bytes(dir + "/old.mp4"), "old");
}
#endif

TEST(CliTransferTest, MapsTheHandcraftedCurriculumToHf) {
  const auto r = run_cli(
      "transfer --spec src/domains/crafter/crafter.yaml --curriculum "
      "src/domains/crafter/handcrafted.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["fidelity"], "hf");
  ASSERT_EQ(j["tasks"].size(), 4U);
  EXPECT_EQ(j["tasks"][0]["objects"]["arena"]["width"], 1.5);
  const auto n1 = run_cli(
      "transfer --spec src/domains/crafter/crafter.yaml --curriculum "
      "src/domains/crafter/handcrafted.json --noise --seed 3");
  const auto n2 = run_cli(
      "transfer --spec src/domains/crafter/crafter.yaml --curriculum "
      "src/domains/crafter/handcrafted.json --noise --seed 3");
  ASSERT_EQ(n1.status, 0) << n1.err;
  EXPECT_EQ(n1.out, n2.out);
  EXPECT_NE(n1.out, r.out);
  EXPECT_EQ(
      run_cli("transfer --spec src/domains/crafter/crafter.yaml --curriculum /no/c.json").status,
      2);
}

// The curriculum files of the transfer test below: the handcrafted one, edited.
std::string edited_curriculum(const std::string& dir, const std::string& name,
                              const std::function<void(nlohmann::json&)>& edit) {
  std::ifstream in(source_dir() + "/src/domains/crafter/handcrafted.json");
  nlohmann::json j = nlohmann::json::parse(in);
  edit(j);
  const std::string path = dir + "/" + name + ".json";
  std::ofstream(path) << j.dump();
  return path;
}

// transfer maps an LF curriculum that ends on the LF target: an HF one, one of an unknown
// fidelity, one whose last task is not valid or is not the target exit 2 with one line (each
// used to give a document, its last task replaced by the HF target whatever it was).
TEST(CliTransferTest, ACurriculumThatIsNotLfOrDoesNotEndOnTheTargetIsRefused) {
  const std::string dir = temp_dir("transfer_refused");
  using nlohmann::json;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {edited_curriculum(dir, "hf", [](json& j) { j["fidelity"] = "hf"; }),
       "it is an HF curriculum (\"fidelity\": \"hf\"), not an LF one"},
      {edited_curriculum(dir, "mf", [](json& j) { j["fidelity"] = "mf"; }),
       "a curriculum's \"fidelity\" is \"mf\"; valid: \"lf\", \"hf\""},
      {edited_curriculum(dir, "task_fidelity", [](json& j) { j["tasks"][0]["fidelity"] = "hf"; }),
       "tasks[0]: a task has the key 'fidelity'"},
      {edited_curriculum(dir, "invalid_last",
                         [](json& j) { j["tasks"][3]["objects"]["arena"]["width"] = 99; }),
       "LF curriculum task 4 (the last): arena.width = 99 is outside its range"},
      {edited_curriculum(dir, "not_target", [](json& j) { j["tasks"].erase(3); }),
       "LF curriculum task 3 (the last) is craft"}};
  for (const auto& [file, expect] : cases) {
    const auto r = run_cli("transfer --spec src/domains/crafter/crafter.yaml --curriculum " + file);
    EXPECT_EQ(r.status, 2) << file << ": " << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << file << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.out, "") << file;
  }
}

// --out '' (or -o '') names nothing: every command that takes one refuses it, exit 2, one line,
// before any work (generate and transfer once printed instead; train once wrote nothing).
TEST(CliErrorsTest, AnEmptyOutputPathIsRefusedByEveryCommand) {
  const std::string dir = temp_dir("empty_out");
  const std::string spec = " --spec src/domains/crafter/crafter.yaml ";
  std::vector<std::string> commands = {
      "generate" + spec + "-o ''", "generate" + spec + "--output ''",
      "transfer" + spec + "--curriculum src/domains/crafter/handcrafted.json --out ''",
      "render" + spec + "--fidelity lf -o ''", "plot " + dir + " -o ''"};
#ifdef LFGEN_WITH_TORCH
  commands.push_back("train" + spec + "--fidelity lf --steps 1000 --out ''");
  commands.push_back("optimize" + spec + "--out ''");
  commands.push_back("experiment configs/crafter.yaml --out ''");
#endif
  for (const auto& c : commands) {
    const auto r = run_cli(c);
    EXPECT_EQ(r.status, 2) << c << ": " << r.err;
    EXPECT_NE(r.err.find("an empty path names no file or folder; give one"), std::string::npos)
        << c << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c << ": " << r.err;
    EXPECT_EQ(r.out, "") << c;
  }
}

// Each reader of a JSON file the CLI takes (task, curriculum, layout) refuses a key given twice
// and bytes after the document; the mapping's reader is tested in affine_map_test.
TEST(CliErrorsTest, EveryJsonFileReaderRefusesRepeatedKeysAndTrailingBytes) {
  const std::string dir = temp_dir("readers");
  std::ifstream in(source_dir() + "/fuzz/seeds/layout/grid_target.json");
  const std::string layout((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(layout.front(), '{');
  std::ofstream(dir + "/layout.json") << layout;
  std::ofstream(dir + "/layout_twice.json") << R"({"trees": [], )" << layout.substr(1);
  std::ofstream(dir + "/layout_trailing.json") << layout << "\n[]";
  const std::string rollout =
      "rollout --spec src/domains/crafter/crafter.yaml --fidelity lf --steps 3 --layout " + dir;
  ASSERT_EQ(run_cli(rollout + "/layout.json").status, 0);
  auto r = run_cli(rollout + "/layout_twice.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("layout file '" + dir + "/layout_twice.json' has the key 'trees' twice"),
            std::string::npos)
      << r.err;
  r = run_cli(rollout + "/layout_trailing.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("is not valid JSON"), std::string::npos) << r.err;
  const std::string transfer =
      "transfer --spec src/domains/crafter/crafter.yaml --curriculum " + dir;
  std::ifstream hc(source_dir() + "/src/domains/crafter/handcrafted.json");
  const std::string curriculum((std::istreambuf_iterator<char>(hc)),
                               std::istreambuf_iterator<char>());
  std::ofstream(dir + "/c_twice.json") << R"({"about": "x", )" << curriculum.substr(1);
  std::ofstream(dir + "/c_trailing.json") << curriculum << "}";
  r = run_cli(transfer + "/c_twice.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("has the key 'about' twice in one object"), std::string::npos) << r.err;
  r = run_cli(transfer + "/c_trailing.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("is not valid JSON"), std::string::npos) << r.err;
}

#ifdef LFGEN_WITH_TORCH
TEST(CliTrainTest, TrainsWritesARunAndDoesNothingTheSecondTime) {
  const std::string dir = temp_dir("train");
  const std::string task = dir + "/task.json";
  std::ofstream(task) << R"({"goal": "navigate", "objects": {
      "arena": {"class": "wall", "width": 6, "height": 6}, "trees": {"class": "tree", "count": 1},
      "rocks": {"class": "rock", "count": 0}, "table": {"class": "crafting_table", "count": 0},
      "robot": {"class": "agent", "wood": 0, "stone": 0}}})";
  const std::string args =
      "train --spec src/domains/crafter/crafter.yaml --fidelity lf --algo ppo --steps 20000 "
      "--task " +
      task + " --out " + dir + "/run";
  const auto r = run_cli(args);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"config.json", "curve.csv", "result.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/run/" + f)) << f;
  }
  const auto mtime = std::filesystem::last_write_time(dir + "/run/curve.csv");
  const auto again = run_cli(args);
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(std::filesystem::last_write_time(dir + "/run/curve.csv"), mtime);
  // Another config in the same folder is refused, and the run stays as it was.
  const auto other = run_cli(
      "train --spec src/domains/crafter/crafter.yaml --fidelity lf --algo reinforce --steps 20000 "
      "--task " +
      task + " --out " + dir + "/run");
  EXPECT_EQ(other.status, 2);
  EXPECT_EQ(std::filesystem::last_write_time(dir + "/run/curve.csv"), mtime);
  // --eval-every writes eval.csv: the start, every 8000 steps, the end.
  const auto eval = run_cli(args + "_eval --eval-every 8000 --eval-episodes 4");
  ASSERT_EQ(eval.status, 0) << eval.err;
  std::ifstream in(dir + "/run_eval/eval.csv");
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_GE(rows, 1 + 3);
}

TEST(CliTrainTest, HerTrainsInHfAndLfAndRefusesABoxVariantOnTheDiscreteLfGrid) {
  const std::string dir = temp_dir("train_her");
  std::ofstream(dir + "/her.yaml")
      << "her: {hidden: [16, 16], batch_size: 16, gradient_steps: 2}\n";
  const auto r = run_cli(
      "train --spec src/domains/pick_place/pick_place.yaml --fidelity hf --algo her --steps 300 "
      "--config " +
      dir + "/her.yaml --eval-every 200 --eval-episodes 2 --out " + dir + "/run");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"total_steps\": 300"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/run/eval.csv"));
  // LF: Discrete actions, so DQN + HER (the default variant resolves to dqn, config.json says so).
  const auto lf = run_cli(
      "train --spec src/domains/pick_place/pick_place.yaml --fidelity lf --algo her --steps 300 "
      "--config " +
      dir + "/her.yaml --out " + dir + "/lf");
  ASSERT_EQ(lf.status, 0) << lf.err;
  std::ifstream lf_config(dir + "/lf/config.json");
  const auto lf_json = nlohmann::json::parse(lf_config);
  EXPECT_EQ(lf_json["agent"]["her"]["variant"], "dqn");
  std::ofstream(dir + "/ddpg.yaml") << "her: {variant: ddpg}\n";
  const auto box = run_cli(
      "train --spec src/domains/pick_place/pick_place.yaml --fidelity lf --algo her --config " +
      dir + "/ddpg.yaml --steps 300 --out " + dir + "/lf_ddpg");
  EXPECT_EQ(box.status, 2);
  EXPECT_NE(box.err.find("set her.variant to dqn"), std::string::npos) << box.err;
  std::ofstream(dir + "/bad.yaml") << "her: {replay: 3}\n";
  const auto bad = run_cli(
      "train --spec src/domains/pick_place/pick_place.yaml --fidelity hf --algo her --config " +
      dir + "/bad.yaml --out " + dir + "/bad");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("replay_k"), std::string::npos) << bad.err;
}

TEST(CliLockTest, AFolderBeingWrittenIsRefusedNamingItsWriter) {
  // This process holds each folder's lock, as a running lfgen would: every command that writes
  // a folder exits 2 with one line naming the folder and this PID, and writes nothing in it.
  const std::string dir = temp_dir("locked");
  const std::string spec = "--spec src/domains/crafter/crafter.yaml ";
  const std::vector<std::pair<std::string, std::string>> commands = {
      {"run", "train " + spec + "--fidelity lf --algo ppo --steps 20000 --out "},
      {"search", "optimize " + spec + "--candidates 2 --width 1 --depth 1 --out "},
      {"exp", "experiment configs/crafter.yaml --quiet --no-plot --out "}};
  for (const auto& [name, command] : commands) {
    const std::string out = dir + "/" + name;
    std::filesystem::create_directories(out);
    const FolderLock held(out);
    const auto r = run_cli(command + out);
    EXPECT_EQ(r.status, 2) << command << ": " << r.err;
    EXPECT_EQ(r.err, "lfgen: error: folder '" + out + "' is being written by process " +
                         std::to_string(::getpid()) +
                         ": wait for it to finish, or choose another --out\n")
        << command;
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(out)) {
      files.push_back(e.path().filename().string());
    }
    EXPECT_EQ(files, std::vector<std::string>{kLockFileName}) << command;
  }
}

TEST(CliLockTest, TwoTrainsStartedTogetherLeaveTheRunOfOne) {
  // Started at the same moment on one folder: one trains, the other is refused (exit 2), and
  // the run left is the one a train alone makes (one header, every row once). On a loaded
  // machine the second may start only after the first has finished (a 40k-step run takes about
  // a second); it then reads the finished run back (exit 0). Such a try proves nothing about the
  // lock, so the pair is started again, up to 6 times, until they overlap.
  const std::string dir = temp_dir("together");
  const std::string args =
      "train --spec src/domains/crafter/crafter.yaml --fidelity lf --algo ppo --steps 40000 "
      "--seed 3 --out ";
  const std::string cli = std::string("'") + LFGEN_CLI + "' ";
  auto slurp = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  // curve.csv less its wall-clock columns (10 and 11).
  auto rows = [&](const std::string& run) {
    std::istringstream in(slurp(dir + "/" + run + "/curve.csv"));
    std::string line, out;
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      std::string c;
      while (std::getline(ss, c, ',')) cells.push_back(c);
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (i != 9 && i != 10) out += cells[i] + ",";
      }
      out += "\n";
    }
    return out;
  };
  const auto alone = run_cli(args + dir + "/alone");
  ASSERT_EQ(alone.status, 0) << alone.err;
  bool overlapped = false;
  for (int attempt = 0; attempt < 6 && !overlapped; ++attempt) {
    const std::string d = dir + "/try" + std::to_string(attempt);
    std::filesystem::create_directories(d);
    const std::string both = "cd '" + source_dir() + "' && { (" + cli + args + d +
                             "/run >/dev/null 2>'" + d + "/e1'; echo $? >'" + d + "/s1') & (" +
                             cli + args + d + "/run >/dev/null 2>'" + d + "/e2'; echo $? >'" + d +
                             "/s2') & wait; }";
    ASSERT_EQ(std::system(both.c_str()), 0);
    const std::string s1 = slurp(d + "/s1"), s2 = slurp(d + "/s2");
    const std::string err = slurp(d + "/e1") + slurp(d + "/e2");
    overlapped = s1 != "0\n" || s2 != "0\n";
    if (overlapped) {
      ASSERT_TRUE((s1 == "0\n" && s2 == "2\n") || (s1 == "2\n" && s2 == "0\n")) << s1 << s2 << err;
      const std::string refusal = slurp(d + (s1 == "2\n" ? "/e1" : "/e2"));
      EXPECT_NE(refusal.find("folder '" + d + "/run' is being written by process "),
                std::string::npos)
          << refusal;
    }
    EXPECT_EQ(rows("try" + std::to_string(attempt) + "/run"), rows("alone")) << err;
  }
  EXPECT_TRUE(overlapped) << "the two trains never overlapped in 6 tries";
}

TEST(CliTrainTest, AnotherConfigIsRefusedNamingEachSettingThatDiffers) {
  const std::string dir = temp_dir("train_other");
  const std::string args =
      "train --spec src/domains/crafter/crafter.yaml --fidelity lf --algo ppo --out " + dir +
      "/run --steps ";
  const auto first = run_cli(args + "16384");
  ASSERT_EQ(first.status, 0) << first.err;
  const std::string config = dir + "/run/config.json";
  std::ifstream in(config, std::ios::binary);
  const std::string before((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // A larger --steps is refused (not a continuation), naming the budget's old and new values.
  auto r = run_cli(args + "20000");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("(budget 16384 -> 20000, tasks[0].budget 16384 -> 20000)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("not continued with a larger budget"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  std::ofstream(dir + "/agent.yaml") << "ppo: {learning_rate: 0.001}\n";
  r = run_cli(args + "16384 --config " + dir + "/agent.yaml");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("(agent.ppo.learning_rate 0.0003 -> 0.001)"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("larger budget"), std::string::npos) << r.err;
  std::ifstream again(config, std::ios::binary);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(again)), std::istreambuf_iterator<char>()),
            before);
}

TEST(CliOptimizeTest, ASpecEditedInPlaceIsNoticedOnResume) {
  // The search's nodes depend on what the spec says, not on its path: the same command after
  // the spec was edited is refused, naming the change, and the search stays as it was.
  const std::string dir = temp_dir("optimize_edited");
  std::ifstream in(source_dir() + "/src/domains/crafter/crafter.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::ofstream(dir + "/spec.yaml") << ss.str();
  const std::string args = "optimize --spec " + dir +
                           "/spec.yaml --candidates 1 --width 1 --depth 1 --source-steps 4096 "
                           "--target-steps 8192 --out " +
                           dir + "/search";
  const auto first = run_cli(args);
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/search/inputs.json"));
  const auto same = run_cli(args);
  EXPECT_EQ(same.status, 0) << same.err;
  std::ofstream(dir + "/spec.yaml", std::ios::app) << "env: {lf: {max_steps: 60}}\n";
  const auto edited = run_cli(args);
  EXPECT_EQ(edited.status, 2) << edited.err;
  EXPECT_NE(edited.err.find("holds a search made with other inputs (spec.env.lf (none) -> "
                            "{\"max_steps\":60.0})"),
            std::string::npos)
      << edited.err;
}

TEST(CliExperimentTest, AChangedSpecOrConfigIsRefusedNamingWhatChanged) {
  const std::string dir = temp_dir("experiment_edited");
  std::ifstream in(source_dir() + "/src/domains/crafter/crafter.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::ofstream(dir + "/spec.yaml") << ss.str();
  const std::string config = dir + "/exp.yaml";
  std::ofstream(config) << "spec: spec.yaml\nseeds: 1\nconditions: [scratch]\n"
                           "hf: {source_steps: 2048, target_steps: 4096, eval: {every: 4096, "
                           "episodes: 1}}\n";
  const std::string args = "experiment " + config + " --quiet --no-plot --out " + dir + "/out";
  const auto first = run_cli(args);
  ASSERT_EQ(first.status, 0) << first.err;
  std::ofstream(dir + "/spec.yaml", std::ios::app) << "env: {hf: {max_steps: 300}}\n";
  auto r = run_cli(args);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("holds an experiment made with other inputs (spec.env.hf (none) -> "
                       "{\"max_steps\":300.0})"),
            std::string::npos)
      << r.err;
  std::ofstream(config) << "spec: spec.yaml\nseeds: 2\nconditions: [scratch]\n"
                           "hf: {source_steps: 2048, target_steps: 4096, eval: {every: 4096, "
                           "episodes: 1}}\n";
  r = run_cli(args);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("made with another config (seeds [0] -> [0,1])"), std::string::npos)
      << r.err;
}

TEST(CliErrorsTest, APathThroughASymlinkLoopOrPastPathMaxExitsTwo) {
  const std::string dir = temp_dir("loops");
  std::filesystem::create_symlink(dir + "/b.yaml", dir + "/a.yaml");
  std::filesystem::create_symlink(dir + "/a.yaml", dir + "/b.yaml");
  auto r = run_cli("experiment " + dir + "/a.yaml --out " + dir + "/out");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("Too many levels of symbolic links"), std::string::npos) << r.err;
  std::string deep = dir;
  while (deep.size() < 5000) deep += "/abcdefghij";
  r = run_cli("experiment " + deep + "/c.yaml --out " + dir + "/out");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("File name too long"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // A path no check before named (std::filesystem throws): exit 2 all the same, not 3.
  r = run_cli("plot " + dir + "/a.yaml -o " + dir + "/p.png");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err, "lfgen: error: cannot use '" + dir +
                       "/a.yaml/curves.csv': Too many levels of symbolic links; check the path\n");
}

TEST(CliTrainTest, ConfigsTheMachineCannotHoldAreOneLineAndExitTwo) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer needs more address space than the cap leaves";
#else
  // Under a 3 GiB address-space cap: her.buffer_size at its documented limit is refused with
  // the figures before any work (once std::bad_alloc, exit 3); her.num_envs at its limit runs
  // MuJoCo out of memory, whose error is lfgen's (once MuJoCo's handler: "Press Enter to exit"
  // on stdout, exit 1). Neither writes MUJOCO_LOG.TXT into the current folder.
  const std::string dir = temp_dir("machine_limits");
  std::ofstream(dir + "/replay.yaml") << "her: {buffer_size: 100000000}\n";
  std::ofstream(dir + "/envs.yaml") << "her: {num_envs: 4096}\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"replay", "her.buffer_size 100000000 (a replay of 2000000 episodes of 50 steps, 11.8 GB"},
      {"envs", "MuJoCo: Could not allocate memory: there is too little memory for this many envs"}};
  for (const auto& [name, expect] : cases) {
    const std::string cmd = "cd '" + dir + "' && ulimit -v 3145728 && '" + LFGEN_CLI +
                            "' train --spec '" + source_dir() +
                            "/src/domains/pick_place/pick_place.yaml' --fidelity hf --algo her "
                            "--steps 300 --config " +
                            name + ".yaml --out " + name + " </dev/null >" + name + ".out 2>" +
                            name + ".err";
    const int raw = std::system(cmd.c_str());
    std::ifstream in(dir + "/" + name + ".err");
    const std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 2) << name << ": " << raw << " " << err;
    EXPECT_EQ(err.rfind("lfgen: error: " + expect, 0), 0U) << name << ": " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << name << ": " << err;
  }
  EXPECT_EQ(std::filesystem::file_size(dir + "/envs.out"), 0U);  // nothing on stdout
  EXPECT_FALSE(std::filesystem::exists(dir + "/MUJOCO_LOG.TXT"));
#endif
}

// A curriculum says the fidelity of its tasks: training it in the other one is refused before
// anything is written (an LF curriculum's cells once trained as HF metres).
TEST(CliTrainTest, ACurriculumOfTheOtherFidelityIsRefused) {
  const std::string dir = temp_dir("train_fidelity");
  const auto r = run_cli(
      "train --spec src/domains/crafter/crafter.yaml --fidelity hf --curriculum "
      "src/domains/crafter/handcrafted.json --steps 1000 --out " +
      dir + "/run");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("src/domains/crafter/handcrafted.json: it is an LF curriculum "
                       "(\"fidelity\": \"lf\"), not an HF one; train it with fidelity lf"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/run"));
}

// What used to be refused only once the search had run (minutes to hours) is refused before it:
// a handcrafted file that is missing (or given without --baselines), an agent that cannot learn
// in the LF env. Nothing is written: the output folder is not even made.
TEST(CliOptimizeTest, BadBaselinesAndAgentsAreRefusedBeforeTheSearch) {
  const std::string dir = temp_dir("optimize_before");
  const std::string optimize = "optimize --spec src/domains/crafter/crafter.yaml --out " + dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"/a --baselines --handcrafted /no/such/handcrafted.json", "/no/such/handcrafted.json"},
      {"/b --handcrafted src/domains/crafter/handcrafted.json",
       "a handcrafted curriculum is scored with the baselines only"},
      {"/c --algo her", "her needs a goal-conditioned env"}};
  for (const auto& [args, expect] : cases) {
    const auto r = run_cli(optimize + args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + args.substr(0, 2))) << args;
  }
}

// The experiment's checks before any work: its handcrafted file, and each stage's agent in a probe
// env of its fidelity (REINFORCE on the Panda's Box actions, HER in crafter's envs, which have no
// goals). Each once came after the LF searches or the earlier HF runs had spent their time.
TEST(CliExperimentTest, BadHandcraftedFilesAndAgentsAreRefusedBeforeAnyWork) {
  const std::string dir = temp_dir("experiment_before");
  const std::string crafter = source_dir() + "/src/domains/crafter/crafter.yaml";
  const std::string pick_place = source_dir() + "/src/domains/pick_place/pick_place.yaml";
  edited_curriculum(dir, "hf", [](nlohmann::json& j) { j["fidelity"] = "hf"; });
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"spec: " + crafter + "\nseeds: 1\nconditions: [handcrafted]\nhandcrafted: missing.json\n",
       "handcrafted: cannot read '" + dir + "/missing.json': it does not exist"},
      {"spec: " + crafter +
           "\nseeds: 1\nconditions: [scratch, handcrafted]\nhandcrafted: hf.json\n",
       "it is an HF curriculum"},
      {"spec: " + pick_place + "\nseeds: 1\nconditions: [scratch]\nhf: {algo: reinforce}\n",
       "hf: REINFORCE (the paper's) takes Discrete actions only"},
      {"spec: " + crafter + "\nseeds: 1\nconditions: [lf_curriculum]\nlf: {algo: her}\n",
       "lf: her needs a goal-conditioned env"}};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string config = dir + "/exp" + std::to_string(i) + ".yaml";
    std::ofstream(config) << cases[i].first;
    const std::string out = dir + "/out" + std::to_string(i);
    const auto r = run_cli("experiment " + config + " --quiet --no-plot --out " + out);
    EXPECT_EQ(r.status, 2) << i << ": " << r.err;
    EXPECT_NE(r.err.find(cases[i].second), std::string::npos) << i << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << i;
  }
}

TEST(CliExperimentTest, MissingConfigExitsTwo) {
  const auto r = run_cli("experiment /no/config.yaml --out /tmp/x");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
}
#endif

#ifdef LFGEN_WITH_TORCH
// A cost model as lfgen fidelity writes it: HF steps = LF steps, twice that after a curriculum.
std::string write_cost_model(const std::string& dir, const std::string& goals) {
  const std::string path = dir + "/cost_model.json";
  std::ofstream(path) << R"({"model": "log_linear", "goals": )" << goals
                      << R"(, "slopes": {"log_lf_steps": 1.0, "after_curriculum": 0.7},
    "evidence": {"rows": 0, "reached": 0, "tasks": 0, "rms_log_error": 0}})";
  return path;
}

// The priced search: crafter's LF target is out of reach at these budgets, so no curriculum's
// target reaches it and the empty curriculum, priced from scratch, is the answer.
TEST(CliOptimizeTest, APricedSearchCanAnswerNoCurriculum) {
  const std::string dir = temp_dir("optimize_priced");
  const std::string model = write_cost_model(dir, R"({"navigate": 0, "break": 0, "craft": 0})");
  const std::string optimize =
      "optimize --spec src/domains/crafter/crafter.yaml --candidates 2 --width 1 --depth 1 "
      "--source-steps 8192 --target-steps 8192 --out ";
  auto r = run_cli(optimize + dir + "/search --cost-model " + model + " --hf-source-steps 5000");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("no curriculum pays: train from scratch"), std::string::npos) << r.out;
  std::ifstream in(dir + "/search/curriculum.json");
  const auto doc = nlohmann::json::parse(in);
  EXPECT_TRUE(doc.at("no_curriculum").get<bool>());
  EXPECT_EQ(doc.at("tasks").size(), 1U);
  EXPECT_NEAR(doc.at("hf_cost").get<double>(), 8192.0, 1e-6);
  for (const auto& n : doc.at("search").at("nodes")) EXPECT_TRUE(n.contains("hf_cost"));
  // Taking the unpriced search's nodes (--share-nodes), it writes the same curriculum.json; a
  // folder that holds no search is refused before any work.
  r = run_cli(optimize + dir + "/plain");
  ASSERT_EQ(r.status, 0) << r.err;
  r = run_cli(optimize + dir + "/shared --cost-model " + model +
              " --hf-source-steps 5000 --share-nodes " + dir + "/plain");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("(3 nodes, "), std::string::npos) << r.out;
  std::ifstream shared_in(dir + "/shared/curriculum.json");
  EXPECT_EQ(nlohmann::json::parse(shared_in), doc);
  r = run_cli(optimize + dir + "/d --share-nodes " + dir + "/nothing");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("holds no search"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/d"));
  // A model without a goal of the spec, and an HF source budget without a model: refused before
  // the search, nothing written.
  const std::string partial = write_cost_model(dir, R"({"navigate": 0, "break": 0})");
  r = run_cli(optimize + dir + "/a --cost-model " + partial);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("the task space also draws craft"), std::string::npos) << r.err;
  r = run_cli(optimize + dir + "/b --hf-source-steps 100");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("give the cost model too (--cost-model)"), std::string::npos) << r.err;
  r = run_cli(optimize + dir + "/c --cost-model " + dir + "/none.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("make one with lfgen fidelity"), std::string::npos) << r.err;
  for (const char* d : {"/a", "/b", "/c"}) EXPECT_FALSE(std::filesystem::exists(dir + d)) << d;
}

// lf_priced in an experiment: its own priced search; when the empty curriculum wins, its run is
// the target from scratch (the same run as scratch's, recorded as such).
TEST(CliExperimentTest, LfPricedTrainsFromScratchWhenNoCurriculumPays) {
  const std::string dir = temp_dir("experiment_priced");
  write_cost_model(dir, R"({"navigate": 0, "break": 0, "craft": 0})");
  const std::string config = dir + "/exp.yaml";
  std::ofstream(config) << "spec: " << source_dir()
                        << "/src/domains/crafter/crafter.yaml\nseeds: 1\n"
                           "conditions: [scratch, lf_priced]\ncost_model: cost_model.json\n"
                           "lf:\n  beam: {candidates: 2, width: 1, depth: 1}\n"
                           "  source_steps: 8192\n  target_steps: 8192\n"
                           "hf:\n  source_steps: 8192\n  target_steps: 16384\n"
                           "  eval: {every: 8192, episodes: 4}\n";
  const auto r = run_cli("experiment " + config + " --quiet --no-plot --out " + dir + "/out");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(dir + "/out/summary.json");
  const auto summary = nlohmann::json::parse(in);
  const auto& priced = summary.at("lf_priced_optimization").at("seed_0");
  EXPECT_TRUE(priced.at("no_curriculum").get<bool>());
  EXPECT_EQ(priced.at("tasks").size(), 1U);
  const auto& runs = summary.at("runs");
  EXPECT_EQ(runs.at("lf_priced").at(0).at("source_steps"), 0);
  EXPECT_EQ(runs.at("lf_priced").at(0).at("final_success"),
            runs.at("scratch").at(0).at("final_success"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/lf_priced/seed_0/curriculum.json"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/lf"));  // no unpriced search was needed
  {  // Beside lf_curriculum, the priced search takes the unpriced one's nodes (here all three)
     // and finds what it found alone.
    std::ifstream c(config);
    std::string text((std::istreambuf_iterator<char>(c)), std::istreambuf_iterator<char>());
    text.replace(text.find("[scratch, lf_priced]"), 20, "[lf_curriculum, lf_priced]");
    std::ofstream(dir + "/both.yaml") << text;
    const auto b =
        run_cli("experiment " + dir + "/both.yaml --quiet --no-plot --out " + dir + "/both");
    ASSERT_EQ(b.status, 0) << b.err;
    auto read = [](const std::string& path) {
      std::ifstream f(path);
      return nlohmann::json::parse(f);
    };
    EXPECT_EQ(read(dir + "/both/lf_priced/seed_0/curriculum.json"),
              read(dir + "/out/lf_priced/seed_0/curriculum.json"));
    const auto cost = read(dir + "/both/lf_priced/seed_0/cost.json");
    EXPECT_EQ(cost.at("shared_nodes"), 3);
    EXPECT_EQ(cost.at("shared_lf_steps"), cost.at("lf_steps"));
    EXPECT_FALSE(read(dir + "/both/lf/seed_0/cost.json").contains("shared_nodes"));
    EXPECT_FALSE(read(dir + "/out/lf_priced/seed_0/cost.json").contains("shared_nodes"));
  }
  // lf_priced without a cost model, or with one that is not there: refused before any work.
  std::ofstream(dir + "/bad.yaml")
      << "spec: " << source_dir() << "/src/domains/crafter/crafter.yaml\nconditions: [lf_priced]\n";
  auto bad = run_cli("experiment " + dir + "/bad.yaml --quiet --out " + dir + "/bad");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("cost_model: missing"), std::string::npos) << bad.err;
  std::ofstream(dir + "/gone.yaml") << "spec: " << source_dir()
                                    << "/src/domains/crafter/crafter.yaml\nconditions: "
                                       "[lf_priced]\ncost_model: gone.json\n";
  bad = run_cli("experiment " + dir + "/gone.yaml --quiet --out " + dir + "/gone");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("cost_model:"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/gone"));
}
#endif

}  // namespace
}  // namespace lfgen::testing
