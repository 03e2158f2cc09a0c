// `sketchnav samples` remakes the committed samples byte for byte, and refuses bad flags.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_util.hpp"

namespace sketchnav::testing {
namespace {

namespace fs = std::filesystem;

class SamplesCommand : public CliTest {};

TEST_F(SamplesCommand, RemakesTheCommittedSamplesExactly) {
  const RunResult r = Run({"samples", "--out", "out"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path committed = fs::path(SKETCHNAV_SOURCE_DIR) / "samples";
  int compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir_ / "out")) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), dir_ / "out");
    ASSERT_TRUE(fs::exists(committed / rel)) << rel << " is made but not committed";
    EXPECT_EQ(Slurp(e.path()), Slurp(committed / rel)) << rel << " differs from the committed file";
    ++compared;
  }
  // six-rooms 6 (with scan.pcd and walk.csv), narrow-room 4, two-floors 7, slam-office 3,
  // samples/README.md.
  EXPECT_EQ(compared, 21);
}

TEST_F(SamplesCommand, UnknownSampleIsAUsageError) {
  const RunResult r = Run({"samples", "--out", "out", "--only", "bogus"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::StartsWith("sketchnav: error: "));
  EXPECT_THAT(r.err, ::testing::HasSubstr("bogus"));
  EXPECT_EQ(LineCount(r.err), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "six-rooms"));
}

}  // namespace
}  // namespace sketchnav::testing
