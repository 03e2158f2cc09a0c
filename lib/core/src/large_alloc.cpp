#include "sketchnav/core/large_alloc.hpp"

#include <cstdlib>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace sketchnav::core {
namespace {

std::size_t RoundedToHugePages(std::size_t bytes) {
  return (bytes + kLargeAllocBytes - 1) / kLargeAllocBytes * kLargeAllocBytes;
}

}  // namespace

void* AllocateLarge(std::size_t bytes) {
  if (bytes < kLargeAllocBytes) return ::operator new(bytes == 0 ? 1 : bytes);
  if (bytes > static_cast<std::size_t>(-1) - kLargeAllocBytes) throw std::bad_alloc();
  const std::size_t size = RoundedToHugePages(bytes);
  void* p = std::aligned_alloc(kLargeAllocBytes, size);
  if (p == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  // Advice only: without transparent huge pages (or with them off) the call fails or does
  // nothing, and the block stays on ordinary pages.
  (void)madvise(p, size, MADV_HUGEPAGE);
#endif
  return p;
}

void FreeLarge(void* p, std::size_t bytes) noexcept {
  if (p == nullptr) return;
  if (bytes < kLargeAllocBytes) {
    ::operator delete(p);
  } else {
    std::free(p);
  }
}

}  // namespace sketchnav::core
