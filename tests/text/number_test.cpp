// The one strict number parser: exact values, every rejection with its message, the NaN policy,
// integer ranges, and the list splitter.
#include "text/number.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace vireo::text {
namespace {

std::string error_of(const base::Result<double, std::string>& r) {
  return r ? "ok" : r.error();
}
std::string error_of(const base::Result<std::int64_t, std::string>& r) {
  return r ? "ok" : r.error();
}

TEST(ParseDouble, ReadsExactValues) {
  EXPECT_EQ(*parse_double("1.5"), 1.5);
  EXPECT_EQ(*parse_double("-2e-3"), -2e-3);
  EXPECT_EQ(*parse_double("+.5"), 0.5);
  EXPECT_EQ(*parse_double("0"), 0.0);
  EXPECT_EQ(*parse_double("1E3"), 1000.0);
  EXPECT_EQ(*parse_double("0.1"), 0.1);  // correctly rounded, as from_chars promises
  EXPECT_EQ(*parse_double("1.7976931348623157e308"), std::numeric_limits<double>::max());
  EXPECT_TRUE(std::signbit(*parse_double("-0")));
}

TEST(ParseDouble, RejectsWithTheTextInTheMessage) {
  EXPECT_EQ(error_of(parse_double("12x")), "'12x' is not a number");
  EXPECT_EQ(error_of(parse_double("")), "'' is not a number");
  EXPECT_EQ(error_of(parse_double(" 1")), "' 1' is not a number");
  EXPECT_EQ(error_of(parse_double("1 ")), "'1 ' is not a number");
  EXPECT_EQ(error_of(parse_double("1,5")), "'1,5' is not a number");
  EXPECT_EQ(error_of(parse_double("0x10")), "'0x10' is not a number");
  EXPECT_EQ(error_of(parse_double("+")), "'+' is not a number");
  EXPECT_EQ(error_of(parse_double("++1")), "'++1' is not a number");
  EXPECT_EQ(error_of(parse_double("+-1")), "'+-1' is not a number");
  EXPECT_EQ(error_of(parse_double("-")), "'-' is not a number");
  EXPECT_EQ(error_of(parse_double(".")), "'.' is not a number");
  EXPECT_EQ(error_of(parse_double("1e")), "'1e' is not a number");
  EXPECT_EQ(error_of(parse_double("1e999")), "'1e999' is out of range");
}

TEST(ParseDouble, NanPolicyRejectRefusesNanAndInf) {
  EXPECT_EQ(error_of(parse_double("nan")), "'nan' is not a finite number");
  EXPECT_EQ(error_of(parse_double("NaN")), "'NaN' is not a finite number");
  EXPECT_EQ(error_of(parse_double("inf")), "'inf' is not a finite number");
  EXPECT_EQ(error_of(parse_double("-inf")), "'-inf' is not a finite number");
}

TEST(ParseDouble, NanPolicyAllowNanReadsNanOnly) {
  EXPECT_TRUE(std::isnan(*parse_double("nan", NanPolicy::allow_nan)));
  EXPECT_TRUE(std::isnan(*parse_double("NAN", NanPolicy::allow_nan)));
  EXPECT_TRUE(std::isnan(*parse_double("-nan", NanPolicy::allow_nan)));
  EXPECT_EQ(error_of(parse_double("inf", NanPolicy::allow_nan)), "'inf' is not a finite number");
  EXPECT_EQ(error_of(parse_double("", NanPolicy::allow_nan)), "'' is not a number");
  EXPECT_EQ(error_of(parse_double("nanx", NanPolicy::allow_nan)), "'nanx' is not a number");
  EXPECT_EQ(*parse_double("2.5", NanPolicy::allow_nan), 2.5);
}

TEST(ParseDouble, NanPolicyAllowAllReadsInfinities) {
  EXPECT_EQ(*parse_double("inf", NanPolicy::allow_all), std::numeric_limits<double>::infinity());
  EXPECT_EQ(*parse_double("-inf", NanPolicy::allow_all), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(*parse_double("+infinity", NanPolicy::allow_all),
            std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(*parse_double("nan", NanPolicy::allow_all)));
}

TEST(ParseInt64, ReadsExactValues) {
  EXPECT_EQ(*parse_int64("12"), 12);
  EXPECT_EQ(*parse_int64("+3"), 3);
  EXPECT_EQ(*parse_int64("-1"), -1);
  EXPECT_EQ(*parse_int64("9223372036854775807"), std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(*parse_int64("-9223372036854775808"), std::numeric_limits<std::int64_t>::min());
}

TEST(ParseInt64, RejectsWithTheTextInTheMessage) {
  EXPECT_EQ(error_of(parse_int64("12x")), "'12x' is not an integer");
  EXPECT_EQ(error_of(parse_int64("")), "'' is not an integer");
  EXPECT_EQ(error_of(parse_int64("1e3")), "'1e3' is not an integer");
  EXPECT_EQ(error_of(parse_int64("1.0")), "'1.0' is not an integer");
  EXPECT_EQ(error_of(parse_int64("nan")), "'nan' is not an integer");
  EXPECT_EQ(error_of(parse_int64(" 1")), "' 1' is not an integer");
  EXPECT_EQ(error_of(parse_int64("0x10")), "'0x10' is not an integer");
}

TEST(ParseInt64, ChecksTheRange) {
  EXPECT_EQ(error_of(parse_int64("300", 0, 255)), "'300' is outside 0..255");
  EXPECT_EQ(error_of(parse_int64("-1", 0, 255)), "'-1' is outside 0..255");
  EXPECT_EQ(*parse_int64("255", 0, 255), 255);
  EXPECT_EQ(*parse_int64("0", 0, 255), 0);
  EXPECT_EQ(error_of(parse_int64("-5", 0)), "'-5' is less than 0");
  EXPECT_EQ(error_of(parse_int64("9", std::numeric_limits<std::int64_t>::min(), 8)),
            "'9' is more than 8");
  EXPECT_EQ(error_of(parse_int64("9223372036854775808", 0)),
            "'9223372036854775808' is outside 0..9223372036854775807");  // beyond int64
  EXPECT_EQ(error_of(parse_int64("-9223372036854775809", 0)),
            "'-9223372036854775809' is less than 0");
  EXPECT_EQ(error_of(parse_int64("9223372036854775808")),
            "'9223372036854775808' is outside -9223372036854775808..9223372036854775807");
}

TEST(ParseInt, NarrowsWithinIntsBounds) {
  EXPECT_EQ(*parse_int("2147483647"), 2147483647);
  EXPECT_FALSE(parse_int("2147483648"));
  EXPECT_EQ(parse_int("17", 0, 16).error(), "'17' is outside 0..16");
}

TEST(Trim, RemovesSpacesTabsAndCarriageReturns) {
  EXPECT_EQ(trim("  a b\t\r"), "a b");
  EXPECT_EQ(trim(""), "");
  EXPECT_EQ(trim(" \t "), "");
}

TEST(SplitList, TrimsEachPiece) {
  const auto v = split_list(" 1, 2 ,3,,x ");
  ASSERT_EQ(v.size(), 5u);
  EXPECT_EQ(v[0], "1");
  EXPECT_EQ(v[1], "2");
  EXPECT_EQ(v[2], "3");
  EXPECT_EQ(v[3], "");
  EXPECT_EQ(v[4], "x");
  EXPECT_EQ(split_list("").size(), 1u);
  EXPECT_EQ(split_list("a:b", ':').size(), 2u);
}

TEST(ParseDoubles, ReadsAListOrNamesTheBadPiece) {
  const auto v = parse_doubles("0.1, -2,3e1");
  ASSERT_TRUE(v);
  EXPECT_EQ(*v, (std::vector<double>{0.1, -2, 30}));
  EXPECT_EQ(parse_doubles("1,,2").error(), "'' is not a number");
  EXPECT_EQ(parse_doubles("1, nan").error(), "'nan' is not a finite number");
  EXPECT_TRUE(parse_doubles("1, nan", NanPolicy::allow_nan));
  EXPECT_EQ(parse_doubles("1,2x").error(), "'2x' is not a number");
}

}  // namespace
}  // namespace vireo::text
