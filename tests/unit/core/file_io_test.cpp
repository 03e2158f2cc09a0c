#include "sketchnav/core/file_io.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

namespace sketchnav::core {
namespace {

namespace fs = std::filesystem;

class FileIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("sketchnav_file_io_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  size_t EntryCount() const {
    return static_cast<size_t>(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  fs::path dir_;
};

TEST_F(FileIoTest, AtomicWriteRoundTripAndNoTempLeft) {
  const std::string path = (dir_ / "out.txt").string();
  ASSERT_TRUE(WriteFileAtomic(path, "hello").ok());
  ASSERT_TRUE(WriteFileAtomic(path, "world!").ok());
  EXPECT_EQ(ReadFile(path).value(), "world!");
  EXPECT_EQ(EntryCount(), 1u);
}

TEST_F(FileIoTest, WriteIntoMissingFolderFailsCleanly) {
  const Status st = WriteFileAtomic((dir_ / "no" / "x.txt").string(), "x");
  EXPECT_EQ(st.code(), ErrorCode::kInternal);
  EXPECT_NE(st.ToString().find("cannot create"), std::string::npos);
}

TEST_F(FileIoTest, ReadErrorsNameTheFile) {
  const Result<std::string> missing = ReadFile((dir_ / "nope").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().file(), (dir_ / "nope").string());
  EXPECT_NE(missing.status().message().find("cannot open"), std::string::npos);
  EXPECT_FALSE(ReadFile(dir_.string()).ok());
  ASSERT_TRUE(WriteFileAtomic((dir_ / "big").string(), std::string(100, 'x')).ok());
  const Result<std::string> big = ReadFile((dir_ / "big").string(), 10);
  ASSERT_FALSE(big.ok());
  EXPECT_EQ(big.status().message(), "file is 100 bytes, limit is 10");
}

TEST_F(FileIoTest, OutputSetRemovesWhatItWroteOnFailure) {
  OutputSet set;
  set.Add((dir_ / "a.txt").string(), "a");
  set.Add((dir_ / "missing" / "b.txt").string(), "b");
  EXPECT_FALSE(set.Commit().ok());
  EXPECT_EQ(EntryCount(), 0u);
  OutputSet dup;
  dup.Add((dir_ / "a.txt").string(), "a");
  dup.Add((dir_ / "a.txt").string(), "b");
  EXPECT_EQ(dup.Commit().code(), ErrorCode::kUsage);
  EXPECT_EQ(EntryCount(), 0u);
}

TEST(Sha256Test, KnownVectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(LowerExtensionTest, Cases) {
  EXPECT_EQ(LowerExtension("a/b/plan.PNG"), "png");
  EXPECT_EQ(LowerExtension("a.b/plan"), "");
  EXPECT_EQ(LowerExtension("x.tar.gz"), "gz");
}

}  // namespace
}  // namespace sketchnav::core
