#include "oomdp/range.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"

namespace lfgen::oomdp {
namespace {

TEST(RangeTest, ContinuousHasInfiniteCardinalityAndClamps) {
  const Range r = Range::continuous(1.0, 3.0);
  EXPECT_TRUE(std::isinf(r.cardinality()));
  EXPECT_TRUE(r.contains(1.0));
  EXPECT_TRUE(r.contains(2.37));
  EXPECT_FALSE(r.contains(3.0001));
  EXPECT_FALSE(r.contains(std::nan("")));
  EXPECT_DOUBLE_EQ(r.clamp(5.0), 3.0);
  EXPECT_DOUBLE_EQ(r.clamp(-1.0), 1.0);
  EXPECT_DOUBLE_EQ(r.clamp(2.5), 2.5);
  EXPECT_FALSE(r.is_integral());
  EXPECT_TRUE(std::isinf(Range::continuous(2.0, 2.0).cardinality()));
}

TEST(RangeTest, IntegerCountsItsValuesAndRoundsWhenClamping) {
  const Range r = Range::integer(4, 12);
  EXPECT_EQ(r.cardinality(), 9.0);
  EXPECT_TRUE(r.contains(4));
  EXPECT_TRUE(r.contains(12));
  EXPECT_FALSE(r.contains(12.5));
  EXPECT_FALSE(r.contains(13));
  EXPECT_EQ(r.clamp(7.4), 7.0);
  EXPECT_EQ(r.clamp(7.6), 8.0);
  EXPECT_EQ(r.clamp(100), 12.0);
  EXPECT_EQ(r.at(0), 4.0);
  EXPECT_EQ(r.at(8), 12.0);
  EXPECT_TRUE(r.is_integral());
}

TEST(RangeTest, DiscreteSortsAndClampsToNearestMember) {
  const Range r = Range::discrete({3, 0, 1});
  EXPECT_EQ(r.cardinality(), 3.0);
  EXPECT_EQ(r.values(), (std::vector<double>{0, 1, 3}));
  EXPECT_TRUE(r.contains(3));
  EXPECT_FALSE(r.contains(2));
  EXPECT_EQ(r.clamp(2.2), 3.0);
  EXPECT_EQ(r.clamp(1.9), 1.0);
  EXPECT_EQ(r.clamp(2.0), 1.0);  // ties go to the smaller value
  EXPECT_EQ(r.clamp(-4), 0.0);
  EXPECT_TRUE(r.is_integral());
  EXPECT_FALSE(Range::discrete({0.5, 1.0}).is_integral());
}

TEST(RangeTest, RefusesBadBounds) {
  EXPECT_THROW(Range::continuous(3.0, 1.0), Error);
  EXPECT_THROW(Range::continuous(std::nan(""), 1.0), Error);
  EXPECT_THROW(Range::continuous(0.0, std::numeric_limits<double>::infinity()), Error);
  EXPECT_THROW(Range::integer(5, 4), Error);
  EXPECT_THROW(Range::discrete({}), Error);
  EXPECT_THROW(Range::discrete({1, 1}), Error);
  EXPECT_THROW(Range::discrete({std::nan("")}), Error);
}

TEST(RangeTest, JsonRoundTrip) {
  for (const Range& r :
       {Range::continuous(0.05, 0.4), Range::integer(1, 8), Range::discrete({0, 1, 2})}) {
    const Json j = r;
    EXPECT_EQ(range_from_json(Json::parse(j.dump())), r) << j.dump();
  }
  EXPECT_EQ(Json(Range::integer(4, 12)).dump(), R"({"range":[4,12],"integer":true})");
  EXPECT_EQ(Json(Range::discrete({0, 1})).dump(), R"({"values":[0,1]})");
}

TEST(RangeTest, DescribeIsReadable) {
  EXPECT_EQ(Range::continuous(1, 3).describe(), "[1, 3]");
  EXPECT_EQ(Range::integer(4, 12).describe(), "integers 4..12");
  EXPECT_EQ(Range::discrete({0, 1, 2}).describe(), "{0, 1, 2}");
}

}  // namespace
}  // namespace lfgen::oomdp
