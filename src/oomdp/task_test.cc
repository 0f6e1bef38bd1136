#include "oomdp/task.h"

#include <chrono>
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/test_util_test.h"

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
  const std::string path = ::testing::TempDir() + "/bad_task.json";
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

std::string task_refusal(const std::string& text) {
  return testing::message([&] { parse_task(text, "t.json"); });
}

// Every field of a task is checked: a key a task does not have (a per-task "fidelity", a
// misspelt "objetcs") is refused naming the valid ones, not ignored.
TEST(TaskTest, AKeyTasksDoNotHaveIsRefused) {
  const std::string task = Json(sample()).dump();
  EXPECT_EQ(task_refusal(task), "(no error)");
  EXPECT_EQ(task_refusal(R"({"fidelity": "hf", )" + task.substr(1)),
            "task file 't.json': a task has the key 'fidelity', which tasks do not have; valid: "
            "\"goal\", \"objects\" (a curriculum says its fidelity once, at its top level)");
  EXPECT_NE(task_refusal(R"({"objetcs": {}, )" + task.substr(1)).find("the key 'objetcs'"),
            std::string::npos);
}

// A task file (or a task from Python) of 400,000 objects is refused by the 1000-object limit as
// its 1001st object is read, in well under a second, not after parsing all of them.
TEST(TaskTest, ATaskOfTooManyObjectsIsRefusedWhileItIsRead) {
  std::string text = R"({"goal": "craft", "objects": {)";
  for (int i = 0; i < 400000; ++i) {
    text += (i ? ",\"o" : "\"o") + std::to_string(i) + R"(": {"class": "tree", "count": 1})";
  }
  text += "}}";
  const auto t0 = std::chrono::steady_clock::now();
  const std::string m = task_refusal(text);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.5);
  EXPECT_EQ(m,
            "task file 't.json' is beyond what lfgen reads: an object has more than 1000 members "
            "(a task holds at most 1000 objects)");
  // 1000 objects are fine (the domain check comes later).
  text = R"({"goal": "craft", "objects": {)";
  for (int i = 0; i < kMaxObjects; ++i) {
    text += (i ? ",\"o" : "\"o") + std::to_string(i) + R"(": {"class": "tree", "count": 1})";
  }
  EXPECT_EQ(parse_task(text + "}}", "t.json").objects().size(), 1000U);
}

}  // namespace
}  // namespace lfgen::oomdp
