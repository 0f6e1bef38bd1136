// The command-line contract of `lfgen generate` and of errors in general: outputs a user relies
// on, exit status 2 with a message naming the problem on bad input, nothing lost on failure.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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

TEST(CliErrorsTest, UnknownSubcommandOrOptionExitsTwo) {
  EXPECT_EQ(run_cli("frobnicate").status, 2);
  EXPECT_EQ(run_cli("generate src/domains/crafter/crafter.yaml --colour red").status, 2);
  EXPECT_EQ(run_cli("--help").status, 0);
}

}  // namespace
}  // namespace lfgen::testing
