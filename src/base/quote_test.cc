// quote() / escape(): what a message shows of bytes a user wrote.
#include "base/quote.h"

#include <gtest/gtest.h>

#include "base/error.h"

namespace lfgen {
namespace {

TEST(Quote, KeepsPrintableTextAndQuotesIt) {
  EXPECT_EQ(quote("crafter.yaml"), "'crafter.yaml'");
  EXPECT_EQ(escape("wall.width"), "wall.width");
  EXPECT_EQ(quote("\xC3\xA9t\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x8C\xB3"),  // été € 🌳
            "'\xC3\xA9t\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x8C\xB3'");
}

TEST(Quote, EscapesEveryByteThatIsNotPrintableUtf8) {
  EXPECT_EQ(quote(std::string("a\x01"
                              "b",
                              3)),
            "'a\\x01b'");
  EXPECT_EQ(escape(std::string("\0", 1)), "\\x00");
  EXPECT_EQ(escape("tab\there\nnew"), "tab\\x09here\\x0anew");
  EXPECT_EQ(escape("\x7F"), "\\x7f");
  EXPECT_EQ(escape("\xFF\xFE"), "\\xff\\xfe");                    // never UTF-8
  EXPECT_EQ(escape("\xC3"), "\\xc3");                             // a sequence cut short
  EXPECT_EQ(escape("\xC0\xAF"), "\\xc0\\xaf");                    // overlong '/'
  EXPECT_EQ(escape("\xED\xA0\x80"), "\\xed\\xa0\\x80");           // a surrogate, U+D800
  EXPECT_EQ(escape("\xF4\x90\x80\x80"), "\\xf4\\x90\\x80\\x80");  // above U+10FFFF
  EXPECT_EQ(escape("\xC2\x85"), "\\xc2\\x85");                    // U+0085, a C1 control
  EXPECT_EQ(escape("\xC2\xA0"), "\xC2\xA0");                      // U+00A0 is printable
  // Backslashes (and quotes inside quote()) are escaped, so the output reads back one way.
  EXPECT_EQ(escape("a\\x01"), "a\\\\x01");
  EXPECT_EQ(quote("it's"), "'it\\'s'");
}

TEST(Quote, CutsLongText) {
  const std::string long_key(1000, 'k');
  const std::string q = quote(long_key);
  EXPECT_EQ(q, "'" + std::string(kQuoteMaxBytes, 'k') + "'... (800 more bytes)");
  EXPECT_EQ(escape("abcdef", 3), "abc... (3 more bytes)");
  // Never in the middle of a character.
  EXPECT_EQ(escape("ab\xE2\x82\xAC"
                   "cd",
                   3),
            "ab\xE2\x82\xAC... (2 more bytes)");
}

TEST(Utf8, FindsTheFirstInvalidByte) {
  EXPECT_EQ(first_invalid_utf8("plain\ttext\n\xC3\xA9"), std::string_view::npos);
  EXPECT_EQ(first_invalid_utf8("ab\xFF"
                               "cd"),
            2U);
  EXPECT_EQ(first_invalid_utf8("\xE2\x82"), 0U);
  EXPECT_EQ(line_and_column("a\nbc\nd", 3), "line 2, column 2");
  try {
    require_utf8("goals: [a]\nclasses: {w\xFF: {}}\n", "spec.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "spec.yaml: line 2, column 12: byte 0xff is not UTF-8 text; save the file as "
                 "UTF-8");
  }
  EXPECT_NO_THROW(require_utf8("domain: caf\xC3\xA9\n", "spec.yaml"));
}

TEST(Join, ListsNamesEscapedOrRaw) {
  EXPECT_EQ(join({"a", "b\x01"}), "a, b\\x01");
  EXPECT_EQ(join({"a", "b\x01"}, JoinNames::kRaw), "a, b\x01");
  EXPECT_EQ(join({}), "");
  EXPECT_EQ(join({}, JoinNames::kRaw, "(none)"), "(none)");
}

}  // namespace
}  // namespace lfgen
