#include "sketchnav/core/status.hpp"

#include <gtest/gtest.h>

namespace sketchnav::core {
namespace {

Result<int> Half(int x) {
  if (x % 2 != 0) return BadInput("x = " + std::to_string(x) + ": must be even");
  return x / 2;
}

Result<int> Quarter(int x) {
  SKETCHNAV_ASSIGN_OR_RETURN(int h, Half(x));
  SKETCHNAV_ASSIGN_OR_RETURN(int q, Half(h));
  return q;
}

TEST(StatusTest, OkByDefault) {
  Status st;
  EXPECT_TRUE(st.ok());
  EXPECT_EQ(st.code(), ErrorCode::kOk);
}

TEST(StatusTest, ToStringNamesFileAndLine) {
  EXPECT_EQ(BadInput("bad").ToString(), "bad");
  EXPECT_EQ(BadInput("bad").WithFile("a.yaml").ToString(), "a.yaml: bad");
  EXPECT_EQ(BadInput("bad").WithFile("a.yaml", 7).ToString(), "a.yaml:7: bad");
  // The first file named wins: inner errors know more precisely where they are.
  EXPECT_EQ(BadInput("bad").WithFile("inner").WithFile("outer").file(), "inner");
  EXPECT_EQ(BadInput("bad").WithContext("floor f1").ToString(), "floor f1: bad");
}

TEST(StatusTest, ExitCodesAreTheDocumentedOnes) {
  EXPECT_EQ(static_cast<int>(UsageError("").code()), 2);
  EXPECT_EQ(static_cast<int>(BadInput("").code()), 3);
  EXPECT_EQ(static_cast<int>(Infeasible("").code()), 4);
  EXPECT_EQ(static_cast<int>(InternalError("").code()), 5);
}

TEST(ResultTest, PropagatesErrors) {
  EXPECT_EQ(Quarter(8).value(), 2);
  const Result<int> r = Quarter(6);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "x = 3: must be even");
}

TEST(CheckDeathTest, AbortsWithFileAndCondition) {
  EXPECT_DEATH(SKETCHNAV_CHECK(1 + 1 == 3), "check failed: 1 \\+ 1 == 3");
  const Result<int> r = Half(3);
  EXPECT_DEATH((void)r.value(), "value\\(\\) of a failed Result");
}

}  // namespace
}  // namespace sketchnav::core
