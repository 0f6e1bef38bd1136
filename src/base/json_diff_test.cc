// json_differences: each changed setting by its path, old -> new.
#include "base/json_diff.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

namespace lfgen {
namespace {

TEST(JsonDiff, NamesEachChangedSettingWithItsOldAndNewValue) {
  const Json a = Json::parse(
      R"({"budget": 100000, "agent": {"ppo": {"learning_rate": 0.0003, "epochs": 4}},
          "tasks": [{"budget": 100000}], "seed": 1, "gone": true})");
  const Json b = Json::parse(
      R"({"budget": 120000, "agent": {"ppo": {"learning_rate": 0.001, "epochs": 4}},
          "tasks": [{"budget": 120000}], "seed": 1, "new": "x"})");
  EXPECT_EQ(json_differences(a, b),
            (std::vector<std::string>{
                "budget 100000 -> 120000", "agent.ppo.learning_rate 0.0003 -> 0.001",
                "tasks[0].budget 100000 -> 120000", "gone true -> (none)", "new (none) -> \"x\""}));
  EXPECT_TRUE(json_differences(a, a).empty());
  EXPECT_EQ(describe_differences(a, b, 2),
            "budget 100000 -> 120000, agent.ppo.learning_rate 0.0003 -> 0.001 and 3 more");
}

TEST(JsonDiff, ArraysOfAnotherLengthAndLongValuesAreShownWhole) {
  const Json a = Json::parse(R"({"seeds": [0, 1], "text": "short"})");
  Json b = Json::parse(R"({"seeds": [0, 1, 2]})");
  b["text"] = std::string(100, 'y');
  const auto d = json_differences(a, b);
  ASSERT_EQ(d.size(), 2U);
  EXPECT_EQ(d[0], "seeds [0,1] -> [0,1,2]");
  EXPECT_LT(d[1].size(), 120U) << d[1];
  EXPECT_NE(d[1].find("more bytes"), std::string::npos) << d[1];
  EXPECT_EQ(json_differences(Json(1), Json(2)),
            std::vector<std::string>{"(the whole document) 1 -> 2"});
}

}  // namespace
}  // namespace lfgen
