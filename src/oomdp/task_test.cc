#include "oomdp/task.h"

#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"

namespace lfgen::oomdp {
namespace {

Domain crafter_like() {
  return Domain("crafter", {{"lf", "crafter_grid"}}, {"navigate", "craft"},
                {{"wall", {{"width", Range::continuous(1, 3), "m"}}},
                 {"tree", {{"count", Range::discrete({0, 1, 2, 3}), ""}}}});
}

Task sample() {
  return Task("craft", {{"arena", "wall", {{"width", 2.5}}},
                        {"trees", "tree", {{"count", 2}}},
                        {"more_trees", "tree", {{"count", 1}}}});
}

TEST(TaskTest, JsonRoundTripKeepsOrderAndValues) {
  const Task t = sample();
  const Json j = t;
  EXPECT_EQ(j.dump(),
            R"({"goal":"craft","objects":{"arena":{"class":"wall","width":2.5},)"
            R"("trees":{"class":"tree","count":2},"more_trees":{"class":"tree","count":1}}})");
  EXPECT_EQ(task_from_json(Json::parse(j.dump())), t);
}

TEST(TaskTest, ClassTotalSumsOverObjectsOfTheClass) {
  EXPECT_EQ(sample().class_total("tree", "count"), 3.0);
  EXPECT_EQ(sample().class_total("rock", "count"), 0.0);
  EXPECT_EQ(sample().first_of_class("tree")->name, "trees");
}

TEST(TaskTest, WithValueAndWithGoalCopy) {
  const Task t = sample();
  const Task u = t.with_value("arena", "width", 1.5).with_goal("navigate");
  EXPECT_EQ(u.value("arena", "width"), 1.5);
  EXPECT_EQ(u.goal(), "navigate");
  EXPECT_EQ(t.value("arena", "width"), 2.5);
  EXPECT_THROW(t.with_value("arena", "depth", 1.0), Error);
  EXPECT_THROW(t.value("nothing", "width"), Error);
}

TEST(TaskTest, ValidateNamesTheProblem) {
  const Domain d = crafter_like();
  EXPECT_NO_THROW(sample().validate(d));
  auto message = [&](const Task& t) {
    try {
      t.validate(d, "T");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(sample().with_goal("fly")).find("goal 'fly'"), std::string::npos);
  EXPECT_NE(message(sample().with_value("arena", "width", 3.5)).find("outside its range"),
            std::string::npos);
  EXPECT_NE(message(sample().with_value("trees", "count", 1.5)).find("not an integer"),
            std::string::npos);
  EXPECT_NE(message(Task("craft", {{"x", "boat", {}}})).find("unknown class 'boat'"),
            std::string::npos);
  EXPECT_NE(message(Task("craft", {{"arena", "wall", {}}})).find("lacks parameter 'width'"),
            std::string::npos);
}

TEST(TaskTest, LoadTaskReportsMissingAndMalformedFiles) {
  EXPECT_THROW(load_task("/nonexistent/task.json"), Error);
  const std::string path = testing::TempDir() + "/bad_task.json";
  std::ofstream(path) << "{not json";
  try {
    load_task(path);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  std::ofstream(path) << Json(sample()).dump();
  EXPECT_EQ(load_task(path), sample());
  std::remove(path.c_str());
}

}  // namespace
}  // namespace lfgen::oomdp
