// parse_json: the one reader of users' JSON, its limits and its messages.
#include "base/json_parse.h"

#include <chrono>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/test_util_test.h"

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

// The memory bound: a document of more values than kMaxJsonValues is refused as the first one
// past it is read (a 63 MiB array of zeros once took 1 GB; see docs/guarantees.md).
TEST(ParseJson, RefusesADocumentOfMoreValuesThanTheBound) {
  std::string list = "[0";
  for (long long i = 1; i < kMaxJsonValues - 1; ++i) list += ",0";
  EXPECT_EQ(parse_json(list + "]", "x").size(), static_cast<std::size_t>(kMaxJsonValues - 1));
  EXPECT_EQ(refusal(list + ",0]"),
            "task file 't.json' is beyond what lfgen reads: more than 1000000 values");
  // Values inside arrays and objects count too.
  EXPECT_NE(refusal("[" + list.substr(1) + ",[{\"a\": 0}]]").find("more than 1000000 values"),
            std::string::npos);
}

// A reader lowers the member limit for its kind of document (a task holds at most 1000
// objects) and the message says why; the document is refused when the member past it is read,
// not after the rest: an object of 400,000 members takes well under a second to refuse.
TEST(ParseJson, AReadersMemberLimitIsCountedWhileReading) {
  const JsonLimits limits{1000, "a task holds at most 1000 objects"};
  auto object = [](int members) {
    std::string text = "{";
    for (int i = 0; i < members; ++i) {
      text += (i ? ",\"o" : "\"o") + std::to_string(i) + "\": {\"class\": \"tree\", \"count\": 1}";
    }
    return text + "}";
  };
  EXPECT_EQ(parse_json(object(1000), "x", limits).size(), 1000U);
  const std::string big = object(400000);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(testing::message([&] { parse_json(big, "task file 't.json'", limits); }),
            "task file 't.json' is beyond what lfgen reads: an object has more than 1000 members "
            "(a task holds at most 1000 objects)");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(seconds, 0.5) << "refused only after reading all of it?";
}

// The events a Python value gives (python/core/convert.cc) meet the same limits and messages.
TEST(JsonBuilder, BuildsFromEventsAndRefusesWithTheReadersMessages) {
  JsonBuilder b("the task");
  ASSERT_TRUE(b.start_object());
  ASSERT_TRUE(b.key("goal"));
  ASSERT_TRUE(b.string("craft"));
  ASSERT_TRUE(b.key("n"));
  ASSERT_TRUE(b.start_array());
  ASSERT_TRUE(b.number_integer(-3));
  ASSERT_TRUE(b.number_unsigned(18446744073709551615ULL));
  ASSERT_TRUE(b.number_float(0.5));
  ASSERT_TRUE(b.boolean(true));
  ASSERT_TRUE(b.null());
  ASSERT_TRUE(b.end_array());
  ASSERT_TRUE(b.end_object());
  EXPECT_EQ(b.take().dump(), R"({"goal":"craft","n":[-3,18446744073709551615,0.5,true,null]})");

  JsonBuilder twice("the task");
  ASSERT_TRUE(twice.start_object());
  ASSERT_TRUE(twice.key("goal"));
  ASSERT_TRUE(twice.string("craft"));
  EXPECT_FALSE(twice.key("goal"));
  EXPECT_FALSE(twice.string("break"));  // refused: every later event is too
  EXPECT_EQ(twice.error(), "the task has the key 'goal' twice in one object: give each key once");
  EXPECT_THROW(twice.take(), Error);

  JsonBuilder deep("the mapping");
  bool ok = true;
  for (int i = 0; i <= kMaxJsonDepth && ok; ++i) ok = deep.start_array();
  EXPECT_FALSE(ok);
  EXPECT_EQ(
      deep.error(),
      "the mapping is beyond what lfgen reads: arrays and objects nest deeper than 64 levels");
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
