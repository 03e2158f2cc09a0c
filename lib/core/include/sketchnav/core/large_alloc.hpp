#pragma once
/// @file
/// Memory for large arrays (grids, search buffers) on transparent huge pages where the kernel
/// grants them. A search over a whole floor touches its cells along a long frontier, in no
/// page-friendly order; a 1000 x 1000 grid's A* arrays alone are 13 MB, more than 4 KB pages
/// cover in the TLB. Measured (plan_bench, paired runs): A* across a 1000 x 1000 floor plan 21 %
/// faster, the random-cost grids unchanged. Blocks of at least kLargeAllocBytes are 2 MB
/// aligned, rounded up to whole 2 MB pages and advised MADV_HUGEPAGE before first touch; smaller
/// ones come from operator new. Contents and results are unaffected: only where the bytes live
/// changes.

#include <cstddef>
#include <memory>
#include <new>
#include <type_traits>

namespace sketchnav::core {

/// Blocks at least this large go on huge pages (2 MB, one x86-64 huge page).
inline constexpr std::size_t kLargeAllocBytes = std::size_t{2} << 20;

/// `bytes` of uninitialised memory, aligned for any object (and to 2 MB when large). Throws
/// std::bad_alloc when none is left. Free with FreeLarge(p, bytes), the same `bytes`.
void* AllocateLarge(std::size_t bytes);
void FreeLarge(void* p, std::size_t bytes) noexcept;

/// A standard allocator over AllocateLarge, for std::vector of large arrays.
template <typename T>
struct LargeAllocator {
  using value_type = T;
  LargeAllocator() noexcept = default;
  template <typename U>
  LargeAllocator(const LargeAllocator<U>& /*other*/) noexcept {}  // NOLINT: allocator rebind
  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_alloc();
    return static_cast<T*>(AllocateLarge(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept { FreeLarge(p, n * sizeof(T)); }
  template <typename U>
  bool operator==(const LargeAllocator<U>& /*other*/) const noexcept {
    return true;
  }
  template <typename U>
  bool operator!=(const LargeAllocator<U>& /*other*/) const noexcept {
    return false;
  }
};

/// Frees a LargeArray's block (FreeLarge needs the size it was allocated with).
template <typename T>
struct LargeDeleter {
  std::size_t bytes = 0;
  void operator()(T* p) const noexcept { FreeLarge(p, bytes); }
};
template <typename T>
using LargeArray = std::unique_ptr<T[], LargeDeleter<T>>;
/// An uninitialised array of n trivial T from AllocateLarge (for buffers that are written before
/// they are read, so a fresh one costs no pass over its pages).
template <typename T>
LargeArray<T> MakeLargeArray(std::size_t n) {
  static_assert(std::is_trivially_default_constructible_v<T> &&
                std::is_trivially_destructible_v<T>);
  return LargeArray<T>(LargeAllocator<T>{}.allocate(n), LargeDeleter<T>{n * sizeof(T)});
}

}  // namespace sketchnav::core
