#include "sketchnav/core/format.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace sketchnav::core {
namespace {

TEST(FormatTest, NumberHasSixSignificantDigitsAndNoTrailingZeros) {
  EXPECT_EQ(FormatNumber(0.8), "0.8");
  EXPECT_EQ(FormatNumber(12.25), "12.25");
  EXPECT_EQ(FormatNumber(-3.0), "-3");
  EXPECT_EQ(FormatNumber(1.23456789), "1.23457");
  EXPECT_EQ(FormatNumber(1e7), "1e+07");
  EXPECT_EQ(FormatNumber(-0.0), "0");
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::infinity()), "inf");
}

TEST(FormatTest, FixedRoundsAndNeverWritesNegativeZero) {
  EXPECT_EQ(FormatFixed(0.8, 2), "0.80");
  EXPECT_EQ(FormatFixed(2.345, 1), "2.3");
  EXPECT_EQ(FormatFixed(-0.001, 2), "0.00");
  EXPECT_EQ(FormatFixed(-0.01, 2), "-0.01");
  EXPECT_EQ(FormatFixed(-0.0, 0), "0");
}

TEST(FormatTest, FieldMessageNamesFieldValueAndRule) {
  EXPECT_EQ(FieldMessage("beta", -1.0, "must be > 0"), "beta = -1: must be > 0");
  EXPECT_EQ(FieldMessage("Options.eps", 0.5, "must be >= 1"), "Options.eps = 0.5: must be >= 1");
}

}  // namespace
}  // namespace sketchnav::core
