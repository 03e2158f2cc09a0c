#include "sketchnav/plan/astar.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <type_traits>

#include "format.hpp"

namespace sketchnav::plan {
namespace {

using internal::FieldMessage;

constexpr double kSqrt2 = 1.4142135623730951;

// The search loop is one large function; GCC's size limits otherwise leave the heap operations
// and the heuristic out of line (measured ~30 % slower).
#define SKETCHNAV_ASTAR_INLINE [[gnu::always_inline]] inline
#define SKETCHNAV_ASTAR_LAMBDA_INLINE __attribute__((always_inline))

// An open-list entry with its priority packed into two integers compared lexicographically:
// the bits of f (a non-negative double, so its bit pattern orders like its value), then the bits
// of h rounded to float (also non-negative) above the cell index. Same order as (f, h, index),
// except that h values equal after rounding to float fall through to the index.
using internal::OpenEntry;

std::uint64_t DoubleBits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// The per-cell word of AStarPlanner::key_: 0 for a cell this search has not reached,
// kClosedKey for a closed cell, KeyOf(g) for an open cell with c_acc g. KeyOf(g) = 0xfffffffe -
// bits(g): for g >= 0 (bits from 0 up to 0x7f800000 for +inf, increasing with g) it lies in
// [0x807ffffe, 0xfffffffe] and strictly decreases as g grows, so it is never 0 nor kClosedKey,
// and gv < g (as floats) exactly when KeyOf(gv) > KeyOf(g). (g < 0 only comes from a negative
// cost, which ends the search with BadInput after the expansion that met it.)
constexpr std::uint32_t kClosedKey = 0xffffffffu;
SKETCHNAV_ASTAR_INLINE std::uint32_t KeyOf(float g) {
  std::uint32_t b;
  std::memcpy(&b, &g, sizeof b);
  return 0xfffffffeu - b;
}
SKETCHNAV_ASTAR_INLINE double GOf(std::uint32_t key) {
  const std::uint32_t b = 0xfffffffeu - key;
  float g;
  std::memcpy(&g, &b, sizeof g);
  return g;
}

std::uint64_t TieKey(double h, std::int32_t index) {
  const float hf = static_cast<float>(h);
  std::uint32_t b;
  std::memcpy(&b, &hf, sizeof b);
  return (static_cast<std::uint64_t>(b) << 32) | static_cast<std::uint32_t>(index);
}

// True when a should be popped before b: (f_bits, tie) compared as one 128-bit integer, which
// compiles to a branch-free cmp + sbb (heap comparisons are unpredictable; this was the search's
// bottleneck).
__extension__ using Key128 = unsigned __int128;  // GCC / Clang: one cmp + sbb per comparison
inline Key128 Key(const OpenEntry& e) { return (static_cast<Key128>(e.f_bits) << 64) | e.tie; }
inline bool Before(const OpenEntry& a, const OpenEntry& b) { return Key(a) < Key(b); }

// The open list: a ring of kRingBuckets buckets of f, each bucket a binary min-heap under
// Before, and an overflow binary heap for entries beyond the ring. Entries are never updated in
// place: a cell whose c_acc decreases is pushed again and its older entry, popped after the cell
// is closed, is skipped by the caller (lazy deletion; no per-cell heap slots to keep up to date,
// which were random writes into the node array on every move of a heap entry).
//
// Why the pop order is exactly Before's (f, then float(h), then cell index):
// - BucketOf(f) = floor(f * inv_delta) (clamped to [0, kMaxBucket]) is non-decreasing in f:
//   the product is rounded to nearest (monotone for a positive factor), truncation of a
//   non-negative double is monotone, and so is the clamp. So an entry of a lower bucket has a
//   strictly smaller f and comes first under Before; only entries of one bucket need comparing.
// - Invariants: (I1) every ring entry has its bucket b in [cur_, cur_ + kRingBuckets) and lies in
//   slot b mod kRingBuckets (so each slot holds one bucket); (I2) every overflow entry has b >=
//   cur_ + kRingBuckets; (I3) slot cur_ is a heap. The other ring buckets are unordered.
// - Pop: by I1 and I2 the smallest entry is in the lowest non-empty bucket. If bucket cur_ is
//   empty, cur_ moves to the next non-empty ring bucket (or, the ring being empty, to the
//   overflow minimum's bucket); the overflow entries whose bucket entered the window move into
//   the ring (I1, I2: they land above the new cur_), and the new bucket is heapified (I3). Its
//   heap top is the minimum of all entries.
// - Push below cur_ (f is not monotone along the search when eps > 1, and float rounding of
//   c_acc may dent it even for eps = 1): cur_ moves down to the entry's bucket, which is empty
//   (no entry is below cur_), so it is a heap (I3); the buckets that leave the top of the window
//   move to the overflow (I2). The order stays exact for any eps and any costs.
// - front_: a push into bucket cur_ below every entry of that bucket (its heap top, or the bucket
//   is empty) is held in front_ instead of the heap; it is then the smallest entry of all, and
//   the next pop returns it. A smaller push into bucket cur_ takes its place (the old one goes
//   into the heap), and a push below cur_ first puts it back into its bucket.
// - Lazy deletion gives the expansions of a decrease-key queue: the new entry of a cell has the
//   same h and index and an f no larger than its older entries (the rounding of gv + eps h is
//   monotone in gv), so it pops first (or its twin does); a closed cell is never reopened.
// The bucket width delta is a speed choice only (the order above holds for any delta > 0).
constexpr std::size_t kRingBuckets = 1024;  // a power of two
constexpr std::size_t kRingMask = kRingBuckets - 1;
constexpr std::size_t kRingWords = kRingBuckets / 64;
constexpr std::int64_t kMaxBucket = std::int64_t{1} << 52;  // f / delta beyond: one last bucket

using Bucket = internal::OpenListBuffers::Bucket;

class OpenList {
 public:
  // Empties the buffers (a previous search may have left entries) and lays them out on first use.
  // `key`: the search's cell words (kClosedKey: closed), read to drop the older entries of
  // closed cells.
  OpenList(internal::OpenListBuffers& buffers, double inv_delta, const std::uint32_t* key)
      : buckets_(buffers.buckets),
        nonempty_(buffers.nonempty),
        overflow_(buffers.overflow),
        inv_delta_(inv_delta),
        key_(key) {
    if (buckets_.size() != kRingBuckets) {
      buckets_.clear();
      buckets_.resize(kRingBuckets);
      nonempty_.assign(kRingWords, 0);
    }
    for (std::size_t w = 0; w < kRingWords; ++w) {
      for (std::uint64_t bits = nonempty_[w]; bits != 0; bits &= bits - 1) {
        buckets_[w * 64 + static_cast<std::size_t>(__builtin_ctzll(bits))].size = 0;
      }
      nonempty_[w] = 0;
    }
    overflow_.clear();
  }
  static std::int32_t CellOf(const OpenEntry& e) {
    return static_cast<std::int32_t>(e.tie & 0xffffffffu);
  }
  // Adds the entry {bits of f, tie}. The two words are passed and stored separately: an entry
  // built on the stack and copied as one 16-byte load stalled store forwarding on every push.
  SKETCHNAV_ASTAR_INLINE void Push(double f, std::uint64_t tie) {
    const std::int64_t b = BucketOf(f);
    const std::int64_t d = b - cur_;
    const std::uint64_t f_bits = DoubleBits(f);
    if (static_cast<std::uint64_t>(d) < kRingBuckets) {  // cur_ <= b < cur_ + kRingBuckets
      Bucket& bucket = BucketAt(b);
      if (bucket.size == bucket.capacity) Grow(bucket);
      if (d == 0) {
        // Bucket cur_: an entry below all others (most often the successor of the cell just
        // expanded, on an informative heuristic) waits in front_ and is popped next.
        const OpenEntry e{f_bits, tie};
        if (has_front_) {
          if (Before(e, front_)) {
            HeapPush(bucket, front_);
            front_ = e;
          } else {
            HeapPush(bucket, e);
          }
        } else if (bucket.size == 0 || Before(e, bucket.data[0])) {
          front_ = e;
          has_front_ = true;
        } else {
          HeapPush(bucket, e);
        }
      } else {
        OpenEntry* slot = bucket.data.get() + bucket.size++;
        slot->f_bits = f_bits;
        slot->tie = tie;
      }
      SetBit(b);
      ++ring_count_;
    } else if (d > 0) {
      OverflowPush(OpenEntry{f_bits, tie});
    } else {
      PushBelow(OpenEntry{f_bits, tie}, b);
    }
  }
  // Takes the smallest entry under Before into *top; false when no entry is left (entries of
  // closed cells may be dropped unseen, so the caller still skips those it gets).
  SKETCHNAV_ASTAR_INLINE bool Pop(OpenEntry* top) {
    Bucket* bucket = &BucketAt(cur_);
    if (has_front_) {
      has_front_ = false;
      *top = front_;
      --ring_count_;
      if (bucket->size == 0) ClearBit(cur_);
      return true;
    }
    if (bucket->size == 0) {
      bucket = Advance();
      if (bucket == nullptr) return false;
    }
    *top = HeapPop(*bucket);
    --ring_count_;
    if (bucket->size == 0) ClearBit(cur_);
    return true;
  }

 private:
  SKETCHNAV_ASTAR_INLINE Bucket& BucketAt(std::int64_t b) {
    return buckets_[static_cast<std::size_t>(b) & kRingMask];
  }
  SKETCHNAV_ASTAR_INLINE std::int64_t BucketOf(const OpenEntry& e) const {
    double f;
    std::memcpy(&f, &e.f_bits, sizeof f);
    return BucketOf(f);
  }
  SKETCHNAV_ASTAR_INLINE std::int64_t BucketOf(double f) const {
    const double x = f * inv_delta_;
    if (x >= 0.0 && x < static_cast<double>(kMaxBucket)) return static_cast<std::int64_t>(x);
    // Beyond the last bucket (or inf), or f < 0 (a negative cost, which ends the search with
    // BadInput before the next pop) or NaN: clamped (monotone), kept valid.
    return x >= static_cast<double>(kMaxBucket) ? kMaxBucket : 0;
  }
  SKETCHNAV_ASTAR_INLINE void SetBit(std::int64_t b) {
    const std::size_t s = static_cast<std::size_t>(b) & kRingMask;
    nonempty_[s >> 6] |= std::uint64_t{1} << (s & 63);
  }
  SKETCHNAV_ASTAR_INLINE void ClearBit(std::int64_t b) {
    const std::size_t s = static_cast<std::size_t>(b) & kRingMask;
    nonempty_[s >> 6] &= ~(std::uint64_t{1} << (s & 63));
  }
  bool TestBit(std::int64_t b) const {
    const std::size_t s = static_cast<std::size_t>(b) & kRingMask;
    return ((nonempty_[s >> 6] >> (s & 63)) & 1u) != 0;
  }
  [[gnu::noinline]] static void Grow(Bucket& bucket) {
    const std::uint32_t capacity = std::max<std::uint32_t>(16, 2 * bucket.capacity);
    SKETCHNAV_CHECK(capacity > bucket.capacity);
    std::unique_ptr<OpenEntry[]> data(new OpenEntry[capacity]);
    if (bucket.size > 0)
      std::memcpy(data.get(), bucket.data.get(), bucket.size * sizeof(OpenEntry));
    bucket.data = std::move(data);
    bucket.capacity = capacity;
  }
  // Bucket cur_ is empty: moves cur_ to the lowest bucket with an entry of a cell not closed,
  // refilling the window from the overflow, and returns it heapified; nullptr when no such entry
  // is left.
  [[gnu::noinline]] Bucket* Advance() {
    for (;;) {
      if (ring_count_ == 0) {
        if (overflow_.empty()) return nullptr;
        cur_ = BucketOf(overflow_.front());
      } else {
        // The first set bit after cur_ in ring order: the scan wraps at most once (slot cur_ is
        // empty, and a set bit exists); bit j of the word at `base` is bucket base + j.
        const std::int64_t from = cur_ + 1;
        const std::size_t s = static_cast<std::size_t>(from) & kRingMask;
        std::int64_t base = from - static_cast<std::int64_t>(s & 63);
        std::size_t w = s >> 6;
        std::uint64_t bits = nonempty_[w] & (~std::uint64_t{0} << (s & 63));
        while (bits == 0) {
          base += 64;
          w = (w + 1) & (kRingWords - 1);
          bits = nonempty_[w];
        }
        cur_ = base + __builtin_ctzll(bits);
      }
      const std::int64_t end = cur_ + static_cast<std::int64_t>(kRingBuckets);
      while (!overflow_.empty()) {
        const std::int64_t b = BucketOf(overflow_.front());
        if (b >= end) break;
        Bucket& bucket = BucketAt(b);
        if (bucket.size == bucket.capacity) Grow(bucket);
        bucket.data[bucket.size++] = overflow_.front();
        SetBit(b);
        ++ring_count_;
        std::pop_heap(overflow_.begin(), overflow_.end(), After);
        overflow_.pop_back();
      }
      // Entries of cells closed since they were pushed (the older entries of cells whose c_acc
      // decreased, whose newer entries came first) are dropped here rather than heapified and
      // popped: with decreases common on uniform costs they were a third of the pops.
      Bucket& bucket = BucketAt(cur_);
      std::uint32_t kept = 0;
      for (std::uint32_t i = 0; i < bucket.size; ++i) {
        const OpenEntry e = bucket.data[i];
        bucket.data[kept] = e;
        kept += static_cast<std::uint32_t>(key_[CellOf(e)] != kClosedKey);
      }
      ring_count_ -= bucket.size - kept;
      bucket.size = kept;
      if (kept > 0) {
        MakeHeap(bucket);
        return &bucket;
      }
      ClearBit(cur_);
    }
  }
  // An entry below cur_ (b < cur_).
  [[gnu::noinline]] void PushBelow(const OpenEntry& e, std::int64_t b) {
    if (has_front_) {  // back into bucket cur_, which stops being the current one
      Bucket& current = BucketAt(cur_);
      if (current.size == current.capacity) Grow(current);
      current.data[current.size++] = front_;
      has_front_ = false;
    }
    // Buckets [max(b + kRingBuckets, cur_), cur_ + kRingBuckets) leave the window.
    const std::int64_t n = static_cast<std::int64_t>(kRingBuckets);
    for (std::int64_t a = std::max(b + n, cur_); a < cur_ + n && ring_count_ > 0; ++a) {
      if (!TestBit(a)) continue;
      Bucket& bucket = BucketAt(a);
      for (std::uint32_t i = 0; i < bucket.size; ++i) OverflowPush(bucket.data[i]);
      ring_count_ -= bucket.size;
      bucket.size = 0;
      ClearBit(a);
    }
    cur_ = b;
    Bucket& bucket = BucketAt(b);  // empty: no entry was below cur_
    if (bucket.size == bucket.capacity) Grow(bucket);
    bucket.data[bucket.size++] = e;
    SetBit(b);
    ++ring_count_;
  }
  void OverflowPush(const OpenEntry& e) {
    overflow_.push_back(e);
    std::push_heap(overflow_.begin(), overflow_.end(), After);
  }
  // std::*_heap keep the largest on top: "largest" under After is the smallest under Before.
  static bool After(const OpenEntry& a, const OpenEntry& b) { return Before(b, a); }

  // Binary min-heaps under Before in a bucket. Precondition of HeapPush: size < capacity.
  SKETCHNAV_ASTAR_INLINE static void HeapPush(Bucket& h, const OpenEntry& e) {
    OpenEntry* d = h.data.get();
    std::size_t i = h.size++;
    while (i > 0) {
      const std::size_t p = (i - 1) / 2;
      if (!Before(e, d[p])) break;
      d[i] = d[p];
      i = p;
    }
    d[i] = e;
  }
  // Bottom-up deletion: the hole left by the top moves down along the smaller children to a
  // leaf, then the last entry sifts up from there (usually little: it came from the bottom).
  SKETCHNAV_ASTAR_INLINE static OpenEntry HeapPop(Bucket& h) {
    OpenEntry* d = h.data.get();
    const OpenEntry top = d[0];
    const std::size_t n = --h.size;
    if (n == 0) return top;
    const OpenEntry last = d[n];
    std::size_t i = 0;
    std::size_t c = 1;
    while (c + 1 < n) {
      c += static_cast<std::size_t>(Before(d[c + 1], d[c]));
      d[i] = d[c];
      i = c;
      c = 2 * i + 1;
    }
    if (c < n) {
      d[i] = d[c];
      i = c;
    }
    while (i > 0) {
      const std::size_t p = (i - 1) / 2;
      if (!Before(last, d[p])) break;
      d[i] = d[p];
      i = p;
    }
    d[i] = last;
    return top;
  }
  static void MakeHeap(Bucket& h) {
    OpenEntry* d = h.data.get();
    const std::size_t n = h.size;
    for (std::size_t k = n / 2; k-- > 0;) {
      const OpenEntry e = d[k];
      std::size_t i = k;
      for (std::size_t c = 2 * i + 1; c < n; c = 2 * i + 1) {
        if (c + 1 < n && Before(d[c + 1], d[c])) ++c;
        if (!Before(d[c], e)) break;
        d[i] = d[c];
        i = c;
      }
      d[i] = e;
    }
  }

  std::vector<Bucket>& buckets_;
  std::vector<std::uint64_t>& nonempty_;
  std::vector<OpenEntry>& overflow_;  // a binary heap under After
  const double inv_delta_;
  const std::uint32_t* key_;
  std::int64_t cur_ = 0;        // the lowest bucket that may be non-empty (I1-I3)
  std::size_t ring_count_ = 0;  // entries in the ring (front_ included)
  // With has_front_: an entry of bucket cur_ below all others, kept out of its heap.
  OpenEntry front_{0, 0};
  bool has_front_ = false;
};

std::string CellText(const map::Cell& c) {
  return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")";
}

// The smallest cost < lethal of cost[0, n) (+inf if none; NaN is not < lethal), 16 floats per
// step in four independent vectors (GCC / Clang vector extensions: the loop vectoriser leaves the
// scalar form alone); min is exact, so the order in which the lanes are combined does not matter.
// Not inlined: inside the search function it compiled to scalar code 5x slower.
[[gnu::noinline]] float MinFreeCost(const float* cost, std::size_t n, float lethal) {
  constexpr float kInfF = std::numeric_limits<float>::infinity();
  typedef float V4 __attribute__((vector_size(16)));
  const V4 inf = {kInfF, kInfF, kInfF, kInfF};
  const V4 lim = {lethal, lethal, lethal, lethal};
  V4 acc[4] = {inf, inf, inf, inf};
  std::size_t i = 0;
  for (; i + 16 <= n; i += 16) {
    for (int l = 0; l < 4; ++l) {
      V4 c;
      std::memcpy(&c, cost + i + 4 * l, sizeof c);
      const V4 m = c < lim ? c : inf;
      acc[l] = m < acc[l] ? m : acc[l];
    }
  }
  float min_cost = kInfF;
  for (int l = 0; l < 4; ++l) {
    for (int j = 0; j < 4; ++j) min_cost = std::min(min_cost, acc[l][j]);
  }
  for (; i < n; ++i) {
    if (cost[i] < lethal) min_cost = std::min(min_cost, cost[i]);
  }
  return min_cost;
}

// The BadInput of a search that looked at cell `index` (into `costs`), whose cost is negative or
// below the caller's bound.
core::Status BelowFloor(const map::CostGrid& costs, std::int32_t index, double bound) {
  const map::Cell b = costs.geometry().CellOf(static_cast<std::size_t>(index));
  const float cb = costs[static_cast<std::size_t>(index)];
  if (cb < 0.0f) {
    return core::BadInput("cell " + CellText(b) + " has negative cost " + internal::Num(cb) +
                          ": costs must be >= 0");
  }
  return core::BadInput(FieldMessage("cost_lower_bound", bound,
                                     "must not exceed any non-lethal cell cost (cell " +
                                         CellText(b) + " costs " + internal::Num(cb) + ")"));
}

}  // namespace

core::Status AStarOptions::Validate() const {
  if (!(eps >= 1.0) || !std::isfinite(eps)) {
    return core::BadInput(FieldMessage("eps", eps, "must be >= 1"));
  }
  if (!(c_lethal > 0.0) || !std::isfinite(c_lethal)) {
    return core::BadInput(FieldMessage("c_lethal", c_lethal, "must be > 0 and finite"));
  }
  if (!(cost_lower_bound < c_lethal)) {
    return core::BadInput(FieldMessage("cost_lower_bound", cost_lower_bound,
                                       "must be < c_lethal (" + internal::Num(c_lethal) + ")"));
  }
  if (max_expansions < 0) {
    return core::BadInput(
        FieldMessage("max_expansions", static_cast<double>(max_expansions), "must be >= 0"));
  }
  return core::Status::Ok();
}

const char* ToString(AStarTermination termination) {
  switch (termination) {
    case AStarTermination::kFound:
      return "found";
    case AStarTermination::kNoPath:
      return "no_path";
    case AStarTermination::kStartBlocked:
      return "start_blocked";
    case AStarTermination::kGoalBlocked:
      return "goal_blocked";
    case AStarTermination::kExpansionLimit:
      return "expansion_limit";
  }
  return "unknown";
}

core::Result<AStarResult> PlanAStar(const map::CostGrid& costs, const map::Cell& start,
                                    const map::Cell& goal, const AStarOptions& options) {
  AStarPlanner planner;
  return planner.Plan(costs, start, goal, options);
}

core::Result<AStarResult> AStarPlanner::Plan(const map::CostGrid& costs, const map::Cell& start,
                                             const map::Cell& goal, const AStarOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  const map::GridGeometry& geo = costs.geometry();
  const float lethal = static_cast<float>(options.c_lethal);
  AStarResult result;
  if (!geo.InBounds(start)) {
    result.termination = AStarTermination::kStartBlocked;
    result.message = "start cell " + CellText(start) + " is outside the " +
                     std::to_string(geo.width) + " x " + std::to_string(geo.height) + " grid";
    return result;
  }
  if (!(costs.at(start) < lethal)) {  // lethal or NaN
    result.termination = AStarTermination::kStartBlocked;
    result.message = "start cell " + CellText(start) + " is lethal (cost " +
                     internal::Num(costs.at(start)) + ")";
    return result;
  }
  if (!geo.InBounds(goal)) {
    result.termination = AStarTermination::kGoalBlocked;
    result.message = "goal cell " + CellText(goal) + " is outside the " +
                     std::to_string(geo.width) + " x " + std::to_string(geo.height) + " grid";
    return result;
  }
  if (!(costs.at(goal) < lethal)) {  // lethal or NaN
    result.termination = AStarTermination::kGoalBlocked;
    result.message =
        "goal cell " + CellText(goal) + " is lethal (cost " + internal::Num(costs.at(goal)) + ")";
    return result;
  }

  const int w = geo.width;
  const int h = geo.height;
  const double res = geo.resolution_m;
  const std::size_t n_cells = geo.Size();
  SKETCHNAV_CHECK(n_cells < static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()));
  // Per cell (index y * w + x, as in `costs`) one 32-bit word, kept between searches and reset
  // through touched_: 0 not reached by this search, kClosedKey closed, otherwise the cell is
  // open with c_acc g and word KeyOf(g), which decreases as g grows. So "gv improves on the
  // cell" is one unsigned comparison KeyOf(gv) > word, true for a cell not reached yet and false
  // for a closed one: the relaxation needs neither a state array nor a branch on the state. The
  // direction of the step that reached a cell (its parent is the cell minus that step) is in
  // parent_dir_, written when the word is; every cell whose word is written is in touched_.
  // calloc: a fresh planner gets zero pages from the system and touches only those it reaches.
  if (w != grid_width_ || n_cells != grid_cells_) {
    key_.reset(static_cast<std::uint32_t*>(std::calloc(n_cells, sizeof(std::uint32_t))));
    parent_dir_.reset(new internal::StepDir[n_cells]);
    touched_.reset(new std::int32_t[n_cells + 1]);  // + 1: the relaxation stores one ahead
    SKETCHNAV_CHECK(key_ != nullptr);
    grid_width_ = w;
    grid_cells_ = n_cells;
  } else {
    for (std::size_t i = 0; i < touched_count_; ++i)
      key_[static_cast<std::size_t>(touched_[i])] = 0;
  }
  touched_count_ = 0;
  std::uint32_t* const key = key_.get();
  internal::StepDir* const parent_dir = parent_dir_.get();
  // touched_ through a local pointer and count (kept in a register: no reference to it may
  // escape, or every store of the search could alias it), written back before every return
  // once the search has started.
  std::int32_t* const touched = touched_.get();
  std::size_t n_touched = 0;
  const float* cost = costs.data().data();
  // The heuristic's cost floor: the caller's bound, or the smallest non-lethal cost of the grid
  // (O(cells)). Negative costs are refused when the search looks at them (below), so the floor
  // is kept >= 0.
  const float floor_cost = options.cost_lower_bound >= 0.0
                               ? static_cast<float>(options.cost_lower_bound)
                               : std::max(0.0f, MinFreeCost(cost, n_cells, lethal));
  const double h_scale = res * static_cast<double>(floor_cost);
  const double eps = options.eps;
  const int gx = goal.x;
  const int gy = goal.y;
  auto heuristic = [h_scale, gx, gy](int x, int y) SKETCHNAV_ASTAR_LAMBDA_INLINE {
    const int dx = std::abs(x - gx);
    const int dy = std::abs(y - gy);
    // lo = min(dx, dy), hi = max(dx, dy) without a branch (the compiler emitted one).
    const int d = dx - dy;
    const int neg = d & (d >> 31);  // d if dx < dy, else 0
    const int lo = dy + neg;
    const int hi = dx - neg;
    return h_scale * ((hi - lo) + kSqrt2 * lo);
  };
  // Bucket width: 1 / kBucketsPerStep of the heuristic's drop along one straight step (a free
  // cell's step cost; res when the floor is 0). A speed choice only (see OpenList).
  constexpr double kBucketsPerStep = 16.0;
  const double step_scale = h_scale > 0.0 ? h_scale : res;
  OpenList open(open_, kBucketsPerStep / step_scale, key);

  const std::int32_t start_i = start.y * w + start.x;
  const std::int32_t goal_i = goal.y * w + goal.x;
  key[start_i] = KeyOf(0.0f);
  touched[n_touched++] = start_i;
  {
    const double h0 = heuristic(start.x, start.y);
    open.Push(eps * h0, TieKey(h0, start_i));
  }
  // Orthogonal steps first, then diagonals; (dx, dy) and the index offset of each.
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  std::int32_t offset[8];
  for (int k = 0; k < 8; ++k) offset[k] = kDy[k] * w + kDx[k];
  const double step_m[2] = {res, kSqrt2 * res};
  // u / w for 0 <= u < 2^31 as a multiply and a shift (the division was on the critical path of
  // every expansion): m = floor(2^(31 + l) / w) + 1 with 2^l >= w gives floor(u * m / 2^(31 + l))
  // = floor(u / w) exactly, since the error u * (m - 2^(31 + l) / w) / 2^(31 + l) is below
  // 1 / w for u < 2^31; u * m < 2^31 * 2^33 fits in 64 bits.
  int div_w_l = 0;
  while ((std::int64_t{1} << div_w_l) < w) ++div_w_l;
  const int div_w_shift = 31 + div_w_l;
  const std::uint64_t div_w_mul =
      ((std::uint64_t{1} << div_w_shift) / static_cast<std::uint64_t>(w)) + 1;
  auto row_of = [div_w_mul, div_w_shift](std::int32_t i) SKETCHNAV_ASTAR_LAMBDA_INLINE {
    return static_cast<int>((static_cast<std::uint64_t>(i) * div_w_mul) >> div_w_shift);
  };
  const std::int64_t max_expansions = options.max_expansions > 0
                                          ? options.max_expansions
                                          : std::numeric_limits<std::int64_t>::max();
  // Cells with 1 <= x <= w - 2 and 1 <= y <= h - 2 have all 8 neighbours in the grid.
  const std::uint32_t inner_w = static_cast<std::uint32_t>(std::max(0, w - 2));
  const std::uint32_t inner_h = static_cast<std::uint32_t>(std::max(0, h - 2));
  std::int32_t below_floor = -1;  // a cell (index) below floor_cost: BadInput
  bool found = false;
  OpenEntry top;
  while (open.Pop(&top)) {
    const std::int32_t u = OpenList::CellOf(top);
    const std::uint32_t key_u = key[u];
    if (key_u == kClosedKey) continue;  // an older entry of a closed cell
    key[u] = kClosedKey;
    ++result.expansions;
    if (u == goal_i) {
      found = true;
      break;
    }
    if (result.expansions >= max_expansions) {
      result.termination = AStarTermination::kExpansionLimit;
      result.message = "stopped after " + std::to_string(result.expansions) + " expansions";
      touched_count_ = n_touched;
      return result;
    }
    const int uy = row_of(u);
    const int ux = u - uy * w;
    const double gu = GOf(key_u);
    // Bit k: orthogonal neighbour k is in the grid and non-lethal, for the diagonals' corner test
    // (a mask, not a bool array: byte stores read back as wider words stalled store forwarding).
    unsigned free_orth = 0;
    // One step k; instantiated for each of the 8 steps so direction, length and the diagonal
    // test are compile-time constants. kInner: u is an inner cell (no bounds tests). A step does
    // not branch on the cell's state (closed, lethal, not reached, open: those branches were
    // mispredicted about a third of the time); its stores are unconditional (a word rewritten
    // with its own value when nothing improves, a list slot overwritten by the next one).
    auto relax = [&](auto step, auto inner) SKETCHNAV_ASTAR_LAMBDA_INLINE {
      constexpr int k = decltype(step)::value;
      constexpr bool kDiagonal = k >= 4;
      constexpr bool kInner = decltype(inner)::value;
      if (!kInner) {
        const int vx = ux + kDx[k];
        const int vy = uy + kDy[k];
        if (vx < 0 || vy < 0 || vx >= w || vy >= h) return;
      }
      const std::int32_t v = u + offset[k];
      const std::uint32_t key_v = key[v];
      const float cv = cost[v];
      unsigned ok = static_cast<unsigned>(cv < lethal);  // non-lethal (NaN is lethal)
      if (kDiagonal) {
        // No corner cutting: both orthogonal neighbours of a diagonal step must be non-lethal.
        constexpr int kOrthX = kDx[k] > 0 ? 0 : 1;
        constexpr int kOrthY = kDy[k] > 0 ? 2 : 3;
        ok &= (free_orth >> kOrthX) & (free_orth >> kOrthY);
      } else {
        free_orth |= ok << k;
      }
      // METHOD.md sec. 4, c_acc: summed Cbar
      const float gv = static_cast<float>(gu + step_m[kDiagonal] * cv);
      const std::uint32_t key_gv = KeyOf(gv);
      const unsigned first = static_cast<unsigned>(key_v == 0);
      // A cell looked at for the first time below the floor: BadInput after this expansion.
      below_floor = (ok & first & static_cast<unsigned>(cv < floor_cost)) != 0 ? v : below_floor;
      // Not closed, and reached for the first time or with a smaller c_acc.
      const unsigned improves = ok & static_cast<unsigned>(key_gv > key_v);
      touched[n_touched] = v;
      n_touched += improves & first;
      if (improves) {
        key[v] = key_gv;
        parent_dir[v] = static_cast<internal::StepDir>(k);
        const double hv = heuristic(ux + kDx[k], uy + kDy[k]);
        // METHOD.md sec. 4, f = c_acc + eps h
        open.Push(gv + eps * hv, TieKey(hv, v));
      }
    };
    auto relax_all = [&](auto inner) SKETCHNAV_ASTAR_LAMBDA_INLINE {
      relax(std::integral_constant<int, 0>{}, inner);
      relax(std::integral_constant<int, 1>{}, inner);
      relax(std::integral_constant<int, 2>{}, inner);
      relax(std::integral_constant<int, 3>{}, inner);
      relax(std::integral_constant<int, 4>{}, inner);
      relax(std::integral_constant<int, 5>{}, inner);
      relax(std::integral_constant<int, 6>{}, inner);
      relax(std::integral_constant<int, 7>{}, inner);
    };
    if (static_cast<std::uint32_t>(ux - 1) < inner_w &&
        static_cast<std::uint32_t>(uy - 1) < inner_h) {
      relax_all(std::true_type{});
    } else {
      relax_all(std::false_type{});
    }
    if (below_floor >= 0) {
      touched_count_ = n_touched;
      return BelowFloor(costs, below_floor, options.cost_lower_bound);
    }
  }
  touched_count_ = n_touched;
  if (!found) {
    result.termination = AStarTermination::kNoPath;
    result.message = "goal cell " + CellText(goal) + " is not reachable from start cell " +
                     CellText(start) + " (" + std::to_string(result.expansions) +
                     " cells expanded)";
    return result;
  }
  for (std::int32_t i = goal_i;; i -= offset[static_cast<int>(parent_dir[i])]) {
    const int y = row_of(i);
    result.path_cells.push_back({i - y * w, y});
    if (i == start_i) break;
  }
  std::reverse(result.path_cells.begin(), result.path_cells.end());
  result.path_m.reserve(result.path_cells.size());
  for (const map::Cell& c : result.path_cells) result.path_m.push_back(geo.CellCenter(c));
  // The search compares costs in float; the reported cost is summed in double along the path.
  result.cost = CellPathCost(costs, result.path_cells);
  result.termination = AStarTermination::kFound;
  result.message = "path of " + std::to_string(result.path_cells.size()) + " cells, cost " +
                   internal::Num(result.cost);
  return result;
}

double CellPathCost(const map::CostGrid& costs, const std::vector<map::Cell>& path) {
  double total = 0.0;
  const double res = costs.resolution_m();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const int dx = std::abs(path[i].x - path[i - 1].x);
    const int dy = std::abs(path[i].y - path[i - 1].y);
    SKETCHNAV_CHECK(dx <= 1 && dy <= 1 && dx + dy > 0);
    total += (dx + dy == 2 ? kSqrt2 : 1.0) * res * costs.at(path[i]);
  }
  return total;
}

}  // namespace sketchnav::plan
