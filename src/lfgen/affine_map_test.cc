#include "lfgen/affine_map.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/test_util_test.h"

namespace lfgen {
namespace {

using oomdp::Range;

oomdp::Domain lf_domain() {
  return oomdp::Domain("d", {}, {"g"},
                       {{"wall", {{"width", Range::integer(4, 12), "cells"}}},
                        {"tree", {{"count", Range::discrete({0, 1, 2}), ""}}}});
}

AffineMap sample() {
  AffineMap m;
  m.set("arena", "width", {0.25, 0.0});
  m.set("trees", "count", {1.0, 0.0});
  return m;
}

oomdp::Task lf_task(double width, double trees) {
  return oomdp::Task(
      "g", {{"arena", "wall", {{"width", width}}}, {"trees", "tree", {{"count", trees}}}});
}

TEST(AffineMapTest, ToHfAppliesKAndL) {
  AffineMap m = sample();
  EXPECT_EQ(m.to_hf(lf_task(6, 2)), lf_task(1.5, 2));
  m.set("arena", "width", {0.5, 0.25});
  EXPECT_EQ(m.to_hf(lf_task(6, 2)).value("arena", "width"), 3.25);
  EXPECT_EQ(m.to_hf(lf_task(6, 2)).goal(), "g");
}

TEST(AffineMapTest, ToHfIsExactForSteppedValues) {
  // 0.25 * 7 etc. are exact; 0.1 * 3 is not, and is snapped to 0.3.
  AffineMap m;
  m.set("arena", "width", {0.1, 0.0});
  m.set("trees", "count", {1.0, 0.0});
  EXPECT_EQ(m.to_hf(lf_task(3, 1)).value("arena", "width"), 0.3);
}

TEST(AffineMapTest, ToLfRoundsAndClamps) {
  const AffineMap m = sample();
  EXPECT_EQ(m.to_lf(lf_task(1.5, 2), lf_domain()), lf_task(6, 2));
  EXPECT_EQ(m.to_lf(lf_task(1.55, 2), lf_domain()).value("arena", "width"), 6.0);
  EXPECT_EQ(m.to_lf(lf_task(1.65, 2), lf_domain()).value("arena", "width"), 7.0);
  EXPECT_EQ(m.to_lf(lf_task(9.0, 2), lf_domain()).value("arena", "width"), 12.0);
  EXPECT_EQ(m.to_lf(lf_task(1.5, 7), lf_domain()).value("trees", "count"), 2.0);
}

TEST(AffineMapTest, UnknownEntryIsAnError) {
  const oomdp::Task t("g", {{"door", "wall", {{"width", 1.0}}}});
  EXPECT_THROW(sample().to_hf(t), Error);
}

TEST(AffineMapTest, JsonRoundTrip) {
  const Json j = sample();
  EXPECT_EQ(j.dump(), R"({"arena":{"width":{"k":0.25,"l":0}},"trees":{"count":{"k":1,"l":0}}})");
  EXPECT_EQ(affine_map_from_json(Json::parse(j.dump())), sample());
  EXPECT_THROW(affine_map_from_json(Json::parse(R"({"a": {"b": {"k": 1}}})")), Error);
}

// A mapping file is read as every user's JSON: a key given twice, bytes after the document and
// a key an entry does not have are refused, the last naming it and the valid ones.
TEST(AffineMapTest, AMappingFileWithAnUnknownOrRepeatedKeyIsRefused) {
  auto refusal = [](const std::string& text) {
    return testing::message([&] { parse_affine_map(text, "m.json"); });
  };
  EXPECT_EQ(refusal(R"({"arena": {"width": {"k": 0.25, "l": 0}}})"), "(no error)");
  EXPECT_EQ(refusal(R"({"arena": {"width": {"k": 0.25, "l": 0, "m": 2}}})"),
            "mapping file 'm.json': malformed mapping JSON: 'arena.width' has the key 'm', which "
            "a map does not have; valid: \"k\", \"l\" (HF = k * LF + l)");
  EXPECT_NE(refusal(R"({"arena": {"width": {"k": 0.25, "k": 0.5, "l": 0}}})")
                .find("has the key 'k' twice in one object"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"arena": {"width": {"k": 0.25, "l": 0}}} {})").find("not valid JSON"),
            std::string::npos);
  // An entry for each object of a task: at most 1000, refused as the 1001st is read.
  std::string big = "{";
  for (int i = 0; i <= oomdp::kMaxObjects; ++i) {
    big += (i ? ",\"o" : "\"o") + std::to_string(i) + R"(": {"w": {"k": 1, "l": 0}})";
  }
  EXPECT_NE(refusal(big + "}").find("more than 1000 members (a mapping has an entry for each "
                                    "object of a task, at most 1000)"),
            std::string::npos);
}

}  // namespace
}  // namespace lfgen
