#include "sketchnav/core/numeric.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

namespace sketchnav::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(SaturatingCastTest, InRangeRoundsTowardZero) {
  EXPECT_EQ(SaturatingCast<int>(7.9, -10, 10), 7);
  EXPECT_EQ(SaturatingCast<int>(-7.9, -10, 10), -7);
  EXPECT_EQ(SaturatingCast<int>(10.0, -10, 10), 10);
  EXPECT_EQ(SaturatingCast<int>(-10.0, -10, 10), -10);
  EXPECT_EQ(SaturatingCast<int>(0.5, 0, 3), 0);
}

TEST(SaturatingCastTest, OutOfRangeNaNAndInfinitySaturate) {
  EXPECT_EQ(SaturatingCast<int>(10.5, -10, 10), 10);
  EXPECT_EQ(SaturatingCast<int>(-10.5, -10, 10), -10);
  EXPECT_EQ(SaturatingCast<int>(1e300, 0, 99), 99);
  EXPECT_EQ(SaturatingCast<int>(-1e300, 0, 99), 0);
  EXPECT_EQ(SaturatingCast<int>(kInf, 0, 99), 99);
  EXPECT_EQ(SaturatingCast<int>(-kInf, 0, 99), 0);
  EXPECT_EQ(SaturatingCast<int>(kNaN, 3, 99), 3);
}

TEST(SaturatingCastTest, LimitsAtTheEndsOfTheType) {
  // INT64_MAX is not a double: it rounds up to 2^63, which must not be cast.
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
  EXPECT_EQ(SaturatingCast<std::int64_t>(9.3e18, kMin, kMax), kMax);
  EXPECT_EQ(SaturatingCast<std::int64_t>(-9.3e18, kMin, kMax), kMin);
  EXPECT_EQ(SaturatingCast<std::int64_t>(4.0e18, kMin, kMax), std::int64_t{4000000000000000000});
  EXPECT_EQ(SaturatingCast<std::uint8_t>(300.0, 0, 255), 255);
}

TEST(SaturatingFloorTest, FloorsAndSaturates) {
  EXPECT_EQ(SaturatingFloor(2.5), 2);
  EXPECT_EQ(SaturatingFloor(-2.5), -3);
  EXPECT_EQ(SaturatingFloor(-0.0), 0);
  EXPECT_EQ(SaturatingFloor(1e300), kSaturatingFloorLimit);
  EXPECT_EQ(SaturatingFloor(-1e300), -kSaturatingFloorLimit);
  EXPECT_EQ(SaturatingFloor(kNaN), -kSaturatingFloorLimit);
  EXPECT_EQ(SaturatingFloor(kInf), kSaturatingFloorLimit);
}

}  // namespace
}  // namespace sketchnav::core
