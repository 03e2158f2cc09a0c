#include "sketchnav/core/large_alloc.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <numeric>
#include <vector>

namespace sketchnav::core {
namespace {

bool AlignedTo(const void* p, std::size_t a) {
  return reinterpret_cast<std::uintptr_t>(p) % a == 0;
}

TEST(LargeAllocTest, LargeBlocksAreHugePageAlignedAndUsable) {
  for (const std::size_t bytes :
       {kLargeAllocBytes, kLargeAllocBytes + 1, 3 * kLargeAllocBytes + 17}) {
    void* p = AllocateLarge(bytes);
    ASSERT_NE(p, nullptr);
    EXPECT_TRUE(AlignedTo(p, kLargeAllocBytes)) << bytes;
    std::memset(p, 0xab, bytes);  // every byte asked for is ours (ASan checks the bounds)
    EXPECT_EQ(static_cast<unsigned char*>(p)[bytes - 1], 0xab);
    FreeLarge(p, bytes);
  }
}

TEST(LargeAllocTest, SmallBlocksComeFromOperatorNew) {
  for (const std::size_t bytes :
       {std::size_t{0}, std::size_t{1}, std::size_t{4096}, kLargeAllocBytes - 1}) {
    void* p = AllocateLarge(bytes);
    ASSERT_NE(p, nullptr);
    EXPECT_TRUE(AlignedTo(p, alignof(std::max_align_t))) << bytes;
    if (bytes > 0) std::memset(p, 1, bytes);
    FreeLarge(p, bytes);  // ASan reports an operator new / free mismatch if the rule differs
  }
  FreeLarge(nullptr, 0);
  FreeLarge(nullptr, kLargeAllocBytes);
}

TEST(LargeAllocTest, VectorsAndArraysKeepTheirContents) {
  std::vector<float, LargeAllocator<float>> v(1'000'000, 2.5f);  // 4 MB: huge pages
  EXPECT_TRUE(AlignedTo(v.data(), kLargeAllocBytes));
  v.resize(2'000'000, 1.0f);  // reallocation moves the contents
  EXPECT_EQ(v[999'999], 2.5f);
  EXPECT_EQ(v[1'999'999], 1.0f);
  std::vector<float, LargeAllocator<float>> small(16, 3.0f);
  EXPECT_EQ(std::accumulate(small.begin(), small.end(), 0.0f), 48.0f);
  EXPECT_TRUE(v.get_allocator() == small.get_allocator());

  LargeArray<std::int32_t> a = MakeLargeArray<std::int32_t>(1 << 20);
  EXPECT_TRUE(AlignedTo(a.get(), kLargeAllocBytes));
  for (int i = 0; i < (1 << 20); ++i) a[i] = i;
  EXPECT_EQ(a[(1 << 20) - 1], (1 << 20) - 1);
  a = MakeLargeArray<std::int32_t>(8);  // the old block is freed with its own size
  a[7] = 7;
  EXPECT_EQ(a[7], 7);
}

}  // namespace
}  // namespace sketchnav::core
