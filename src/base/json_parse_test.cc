// parse_json: the one reader of users' JSON, its limits and its messages.
#include "base/json_parse.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"

namespace lfgen {
namespace {

std::string refusal(const std::string& text) {
  try {
    parse_json(text, "task file 't.json'");
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(ParseJson, ParsesAndKeepsOrder) {
  const Json j = parse_json(R"({"b": 1, "a": [1, {"c": "\u00e9"}]})", "x");
  EXPECT_EQ(j.begin().key(), "b");
  EXPECT_EQ(j["a"][1]["c"], "\xC3\xA9");
}

TEST(ParseJson, SyntaxErrorsNameTheFileAndEscapeWhatWasRead) {
  std::string m = refusal("{\"goal\": \x01\x02}");
  EXPECT_EQ(m.find("task file 't.json' is not valid JSON"), 0U) << m;
  EXPECT_EQ(m.find('\x01'), std::string::npos) << m;  // the raw byte is not in the message
  // A byte that is not UTF-8 is quoted by the parser as it was read, then escaped here.
  m = refusal(
      "{\"goal\": \"cr\xFF"
      "aft\"}");
  EXPECT_NE(m.find("not valid JSON"), std::string::npos) << m;
  EXPECT_EQ(m.find('\xFF'), std::string::npos) << m;
  EXPECT_NE(m.find("cr\\xff"), std::string::npos) << m;
}

TEST(ParseJson, RefusesDeepNestingAndHugeObjects) {
  std::string deep(kMaxJsonDepth, '[');
  deep += std::string(kMaxJsonDepth, ']');
  EXPECT_NO_THROW(parse_json(deep, "x"));
  const std::string deeper = "[" + deep + "]";
  EXPECT_NE(refusal(deeper).find("nest deeper than 64"), std::string::npos) << refusal(deeper);
  // Brackets inside strings do not count.
  EXPECT_NO_THROW(parse_json("[\"" + std::string(1000, '[') + "\"]", "x"));

  std::string big = "{";
  for (int i = 0; i < kMaxJsonMembers + 1; ++i) {
    big += (i ? ",\"k" : "\"k") + std::to_string(i) + "\":0";
  }
  big += "}";
  EXPECT_NE(refusal(big).find("more than 10000 members"), std::string::npos);
  // Long arrays are fine (they cost nothing to parse).
  std::string list = "[";
  for (int i = 0; i < 100000; ++i) list += i ? ",0" : "0";
  EXPECT_EQ(parse_json(list + "]", "x").size(), 100000U);
}

TEST(ParseJson, RefusesKeysGivenTwiceAndBytesAfterTheDocument) {
  std::string m = refusal(R"({"goal": "craft", "objects": {"a": {"k": 1, "k": 2}}})");
  EXPECT_EQ(m, "task file 't.json' has the key 'k' twice in one object: give each key once");
  m = refusal(R"({"goal": "craft", "goal": "break"})");
  EXPECT_NE(m.find("the key 'goal' twice"), std::string::npos) << m;
  // The same key in two objects is fine.
  EXPECT_NO_THROW(parse_json(R"({"a": {"k": 1}, "b": {"k": 2}})", "x"));
  m = refusal(std::string("{\"goal\": \"craft\"}") + '\0' + "garbage");
  EXPECT_NE(m.find("a NUL byte at line 1, column 18"), std::string::npos) << m;
  EXPECT_NE(refusal("{\"goal\": \"craft\"} garbage").find("not valid JSON"), std::string::npos);
  EXPECT_NE(refusal("{} {}").find("not valid JSON"), std::string::npos);
}

TEST(ParseJson, ExcerptIsShortAndSafe) {
  Json j = Json::array();
  for (int i = 0; i < 1000; ++i) j.push_back(i);
  const std::string e = json_excerpt(j);
  EXPECT_LT(e.size(), 260U);
  EXPECT_NE(e.find("more bytes"), std::string::npos);
  EXPECT_NO_THROW(json_excerpt(Json(std::string("\xFF"))));  // dump() itself would throw
}

}  // namespace
}  // namespace lfgen
