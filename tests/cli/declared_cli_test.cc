// The CLI on a declared domain (treasure.yaml: a spec and no C++), issue 39's held-out-domain
// findings: an env option the env does not have is refused by `generate` with file, line and
// key; `rollout --trace` records each reset (seed, role, layout, state) so that an episode can
// be rebuilt from the trace alone; `rollout --role` chooses the task's role.
#include <algorithm>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_cli.h"

namespace lfgen::testing {
namespace {

const std::string kTreasure = "src/domains/treasure/treasure.yaml";

std::string read(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int lines_of(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

std::vector<nlohmann::json> json_lines(const std::string& out) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

TEST(CliDeclared, GenerateRefusesAnEnvOptionTheEnvDoesNotHave) {
  const std::string dir = temp_dir("declared_options");
  // A declared env: its options are the declaration's.
  const std::string treasure = read(source_dir() + "/" + kTreasure);
  std::ofstream(dir + "/t.yaml") << treasure << "env: {lf: {key_bonsu: 5}}\n";
  auto r = run_cli("generate " + dir + "/t.yaml");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.err.find(dir + "/t.yaml:" + std::to_string(lines_of(treasure) + 1) +
                       ": env.lf.key_bonsu: declared_grid has no option 'key_bonsu'"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("max_steps, step_reward, goal_reward, key_bonus"), std::string::npos)
      << r.err;
  // A registered env: its registry entry's options.
  const std::string crafter = read(source_dir() + "/src/domains/crafter/crafter.yaml");
  std::ofstream(dir + "/c.yaml") << crafter
                                 << "env:\n  lf: {max_steps: 50}\n  hf: {max_stepz: 3}\n";
  r = run_cli("generate " + dir + "/c.yaml");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.err.find(dir + "/c.yaml:" + std::to_string(lines_of(crafter) + 3) +
                       ": env.hf.max_stepz: env 'crafter_turtlebot' has no option 'max_stepz'"),
            std::string::npos)
      << r.err;
  r = run_cli("rollout --spec " + dir + "/c.yaml --fidelity lf --steps 1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("env.hf.max_stepz"), std::string::npos) << r.err;
}

TEST(CliDeclared, TraceRecordsEachResetAndRebuildsAnEpisode) {
  const auto r =
      run_cli("rollout --spec " + kTreasure + " --fidelity lf --steps 250 --seed 3 --trace");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), 251U) << "a line a step, then the summary";
  EXPECT_EQ(lines.back()["source_task"], false);
  int resets = 0;
  for (std::size_t t = 0; t + 1 < lines.size(); ++t) {
    const auto& line = lines[t];
    EXPECT_TRUE(line.contains("counters")) << line;
    const bool first = t == 0 || lines[t - 1]["terminated"] || lines[t - 1]["truncated"];
    EXPECT_EQ(line.contains("reset"), first) << "step " << t;
    if (!first) continue;
    ++resets;
    const auto& reset = line["reset"];
    EXPECT_EQ(reset["role"], "target");
    EXPECT_TRUE(reset["seed"].is_number_unsigned());
    EXPECT_TRUE(reset["layout"].contains("agent") && reset["layout"].contains("keys") &&
                reset["layout"].contains("chests"))
        << reset;
    EXPECT_EQ(reset["state"]["counters"]["keys"], 0) << "the LF target's agent.keys";
  }
  EXPECT_GE(resets, 3);

  // The first episode again, from its trace alone: its layout fixed, its actions given.
  const std::string dir = temp_dir("declared_trace");
  std::ofstream(dir + "/layout.json") << lines[0]["reset"]["layout"].dump();
  std::string actions;
  std::size_t length = 0;
  while (length == 0 || !(lines[length - 1]["terminated"] || lines[length - 1]["truncated"])) {
    actions += (length ? "," : "") + std::to_string(lines[length]["action"].get<int>());
    ++length;
  }
  const auto again =
      run_cli("rollout --spec " + kTreasure + " --fidelity lf --trace --layout " + dir +
              "/layout.json --role " + lines[0]["reset"]["role"].get<std::string>() +
              " --actions " + actions);
  ASSERT_EQ(again.status, 0) << again.err;
  const auto replay = json_lines(again.out);
  ASSERT_EQ(replay.size(), length + 1);
  for (std::size_t t = 0; t < length; ++t) {
    EXPECT_EQ(replay[t]["observation"], lines[t]["observation"]) << "step " << t;
    EXPECT_EQ(replay[t]["reward"], lines[t]["reward"]) << "step " << t;
    EXPECT_EQ(replay[t]["counters"], lines[t]["counters"]) << "step " << t;
  }
}

TEST(CliDeclared, RoleChoosesSourceOrTarget) {
  for (const std::string role : {"source", "target"}) {
    const auto r =
        run_cli("rollout --spec " + kTreasure + " --fidelity lf --steps 2 --trace --role " + role);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto lines = json_lines(r.out);
    EXPECT_EQ(lines.front()["reset"]["role"], role);
    EXPECT_EQ(lines.back()["source_task"], role == "source");
  }
  const auto bad = run_cli("rollout --spec " + kTreasure + " --fidelity lf --role teacher");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--role"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace lfgen::testing
