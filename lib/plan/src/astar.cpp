#include "sketchnav/plan/astar.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <type_traits>

#include "sketchnav/core/internal/option_format.hpp"

namespace sketchnav::plan {
namespace {

using core::internal::FieldMessage;

constexpr double kSqrt2 = 1.4142135623730951;

// The open list's priority of a cell as one 64-bit integer: f' truncated to the precision left
// beside the cell index, above the index, so that integer order is the order (f', cell index).
// f' >= 0 (+inf included), so its bit pattern orders like its value and its sign bit is 0: the
// top 64 - b bits take the double's bits from the exponent down, b the bit width of the padded
// cell count, which keeps 53 - b mantissa bits (33 on a 1000 x 1000 grid; a float has 23).
// Truncation is monotone. (A negative f', from a negative cost, makes a key of no meaning; the
// search returns BadInput at the end of that expansion, and the index bits stay intact.)
class KeyFormat {
 public:
  explicit KeyFormat(std::size_t cells) {
    while ((std::size_t{1} << index_bits_) < cells) ++index_bits_;
    index_mask_ = (std::uint64_t{1} << index_bits_) - 1;
  }
  std::uint64_t Key(double f, std::int32_t cell) const {
    std::uint64_t b;
    std::memcpy(&b, &f, sizeof b);
    return ((b >> (index_bits_ - 1)) << index_bits_) | static_cast<std::uint64_t>(cell);
  }
  std::int32_t CellOf(std::uint64_t key) const {
    return static_cast<std::int32_t>(key & index_mask_);
  }

 private:
  int index_bits_ = 1;
  std::uint64_t index_mask_ = 1;
};

// The search loop is one large function; GCC's size limits otherwise leave the heap operations
// and the heuristic out of line, where they cost much of the loop's time.
#define SKETCHNAV_ASTAR_INLINE [[gnu::always_inline]] inline
#define SKETCHNAV_ASTAR_LAMBDA_INLINE __attribute__((always_inline))

// v, hidden from the optimiser (an empty asm that may have changed it): arithmetic on the result
// cannot be turned back into a branch on how v was computed.
[[gnu::always_inline]] inline std::size_t Opaque(std::size_t v) {
  asm("" : "+r"(v));
  return v;
}

// An indexed 8-ary min-heap of priority keys with decrease-key, behind a one-entry front slot:
// each open cell has exactly one entry (no stale duplicates to pop and skip), and
// slots[cell] is its slot (kInFront for the front entry). The front entry, when
// present, is smaller than every heap entry, so the pop order is the heap's alone; but a pushed
// entry that would be popped next (most often a successor of the cell just expanded, on a good
// heuristic) never enters the heap. A key holds its cell, and the 8 children of an entry fill one
// 64-byte line (keys_[1] starts a line), so a pop reads one line per level over a third of the
// levels of a binary heap, comparing 64-bit integers (the open list of a 1000 x 1000 search of
// plan_bench peaks at 2600-4600 cells: four levels). docs/benchmarks.md has the measurements
// against wider entries and other arities.
class OpenList {
 public:
  OpenList(std::vector<std::uint64_t>& keys, std::int32_t* slots, const KeyFormat& format)
      : key_storage_(keys), slots_(slots), format_(format) {
    Reserve(1024);
  }
  bool empty() const { return !has_front_ && size_ == 0; }
  SKETCHNAV_ASTAR_INLINE void Push(std::uint64_t key) {
    if (has_front_) {
      if (key < front_) {
        HeapPush(front_);
        SetFront(key);
      } else {
        HeapPush(key);
      }
    } else if (size_ == 0 || key < keys_[0]) {
      SetFront(key);
    } else {
      HeapPush(key);
    }
  }
  // The entry of the (open) cell of `key` gets that smaller priority.
  SKETCHNAV_ASTAR_INLINE void Decrease(std::uint64_t key) {
    const std::int32_t slot = slots_[format_.CellOf(key)];
    if (slot == kInFront) {
      front_ = key;
      return;
    }
    SiftUp(static_cast<std::size_t>(slot), key);
    if (has_front_ && keys_[0] < front_) SwapFrontAndTop();  // key is now the smallest
  }
  // The cell of the smallest entry, removed.
  SKETCHNAV_ASTAR_INLINE std::int32_t Pop() {
    if (has_front_) {
      has_front_ = false;
      return format_.CellOf(front_);
    }
    return format_.CellOf(HeapPop());
  }

 private:
  static constexpr std::int32_t kInFront = -1;

  // The heap's top becomes the front entry and the old front joins the heap (rare: out of line,
  // so that the inlined Decrease stays small).
  [[gnu::noinline]] void SwapFrontAndTop() {
    const std::uint64_t old_front = front_;
    SetFront(HeapPop());
    HeapPush(old_front);
  }

  // Room for `capacity` entries; keeps the entries (their slots are logical indices).
  void Reserve(std::size_t capacity) {
    const std::size_t old_offset =
        keys_ == nullptr ? 0 : static_cast<std::size_t>(keys_ - key_storage_.data());
    if (key_storage_.size() < capacity + 8) key_storage_.resize(capacity + 8);
    std::uint64_t* data = key_storage_.data();
    // The first k with keys_ = data + k putting keys_[1] on a 64-byte boundary, so that the
    // children 8j+1 .. 8j+8 of every entry share a line (none if data is not 8-byte aligned:
    // then 0, which only costs speed).
    std::size_t k = 0;
    while (k < 8 && (reinterpret_cast<std::uintptr_t>(data + k + 1) & 63u) != 0) ++k;
    if (k == 8) k = 0;
    const std::size_t offset = k;
    if (size_ > 0 && offset != old_offset) {
      std::memmove(data + offset, data + old_offset, size_ * sizeof(std::uint64_t));
    }
    keys_ = data + offset;
    capacity_ = key_storage_.size() - offset;
  }
  SKETCHNAV_ASTAR_INLINE void SetFront(std::uint64_t key) {
    front_ = key;
    has_front_ = true;
    slots_[format_.CellOf(key)] = kInFront;
  }
  SKETCHNAV_ASTAR_INLINE void HeapPush(std::uint64_t key) {
    if (size_ == capacity_) Reserve(2 * capacity_);
    ++size_;
    SiftUp(size_ - 1, key);
  }
  // Bottom-up deletion: the hole left by the minimum moves down to a leaf along the smallest
  // children (7 comparisons per level), then the last entry sifts up from there (usually zero or
  // one level: it came from the bottom).
  SKETCHNAV_ASTAR_INLINE std::uint64_t HeapPop() {
    std::uint64_t* keys = keys_;
    const std::uint64_t top = keys[0];
    const std::size_t n = --size_;
    if (n == 0) return top;
    const std::uint64_t last = keys[n];
    std::size_t i = 0;
    std::size_t c = 1;
    while (c + 7 < n) {
      // The smallest of the 8 children without a branch. This loop's chain of dependent loads
      // (one level's result is the next level's address) bounds the search, so the keys are
      // loaded once (the pair minima are conditional moves) and the index is picked with masks;
      // GCC turns a select on a comparison back into a branch (mispredicted on half the levels)
      // unless the mask is Opaque.
      const std::uint64_t* k = keys + c;
      const std::size_t f01 = static_cast<std::size_t>(k[1] < k[0]);
      const std::size_t f23 = static_cast<std::size_t>(k[3] < k[2]);
      const std::size_t f45 = static_cast<std::size_t>(k[5] < k[4]);
      const std::size_t f67 = static_cast<std::size_t>(k[7] < k[6]);
      const std::size_t a = f01;
      const std::size_t b = 2 + f23;
      const std::size_t cc = 4 + f45;
      const std::size_t d = 6 + f67;
      const std::uint64_t ka = f01 ? k[1] : k[0];
      const std::uint64_t kb = f23 ? k[3] : k[2];
      const std::uint64_t kc = f45 ? k[5] : k[4];
      const std::uint64_t kd = f67 ? k[7] : k[6];
      const std::size_t ab = a ^ ((a ^ b) & Opaque(0 - static_cast<std::size_t>(kb < ka)));
      const std::size_t cd = cc ^ ((cc ^ d) & Opaque(0 - static_cast<std::size_t>(kd < kc)));
      const std::uint64_t kab = kb < ka ? kb : ka;
      const std::uint64_t kcd = kd < kc ? kd : kc;
      const std::size_t m =
          c + (ab ^ ((ab ^ cd) & Opaque(0 - static_cast<std::size_t>(kcd < kab))));
      Place(i, keys[m]);
      i = m;
      c = 8 * i + 1;
    }
    if (c < n) {  // the last level: 1 to 7 children
      std::size_t m = c;
      for (std::size_t j = c + 1; j < n; ++j) {
        if (keys[j] < keys[m]) m = j;
      }
      Place(i, keys[m]);
      i = m;
    }
    SiftUp(i, last);
    return top;
  }
  SKETCHNAV_ASTAR_INLINE void Place(std::size_t i, std::uint64_t key) {
    keys_[i] = key;
    slots_[format_.CellOf(key)] = static_cast<std::int32_t>(i);
  }
  SKETCHNAV_ASTAR_INLINE void SiftUp(std::size_t i, std::uint64_t key) {
    const std::uint64_t* keys = keys_;
    while (i > 0) {
      const std::size_t p = (i - 1) / 8;
      if (!(key < keys[p])) break;
      Place(i, keys[p]);
      i = p;
    }
    Place(i, key);
  }

  std::vector<std::uint64_t>& key_storage_;
  std::int32_t* slots_;  // per padded cell: the heap slot of its entry
  const KeyFormat format_;
  std::uint64_t* keys_ = nullptr;  // keys_[0, size_): the heap; in key_storage_
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
  std::uint64_t front_ = 0;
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
    return core::BadInput("cell " + CellText(b) + " has negative cost " + core::internal::Num(cb) +
                          ": costs must be >= 0");
  }
  return core::BadInput(FieldMessage("cost_lower_bound", bound,
                                     "must not exceed any non-lethal cell cost (cell " +
                                         CellText(b) + " costs " + core::internal::Num(cb) + ")"));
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
    return core::BadInput(
        FieldMessage("cost_lower_bound", cost_lower_bound,
                     "must be < c_lethal (" + core::internal::Num(c_lethal) + ")"));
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
                     core::internal::Num(costs.at(start)) + ")";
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
    result.message = "goal cell " + CellText(goal) + " is lethal (cost " +
                     core::internal::Num(costs.at(goal)) + ")";
    return result;
  }

  const int w = geo.width;
  const int h = geo.height;
  const double res = geo.resolution_m;
  // The search runs on arrays padded by one blocked cell on every side, so neighbour steps are
  // constant index offsets without bounds checks. Padded index p = (y + 1) * pw + (x + 1).
  const std::int32_t pw = w + 2;
  const std::size_t np = static_cast<std::size_t>(pw) * static_cast<std::size_t>(h + 2);
  SKETCHNAV_CHECK(np < static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()));
  // One byte per cell (the hot array stays in cache): bits 0-1 the state, bits 2-4 the direction
  // of the step that reached the cell (its parent is the cell minus that step's offset). g and
  // the heap slot are only read for cells that are open or closed, so they need no set-up.
  // kUnknown cells have not been looked at by this search; a look classifies them as lethal
  // (kBlocked) or opens them, and adds them to touched_, which the next search resets.
  constexpr std::uint8_t kUnknown = 0;
  constexpr std::uint8_t kOpen = 1;
  constexpr std::uint8_t kClosed = 2;
  constexpr std::uint8_t kBlocked = 3;
  constexpr std::uint8_t kStateMask = 3;
  if (pw != padded_width_ || state_.size() != np) {
    // Not initialised: a fresh planner touches only the pages of the cells it reaches. Each cell
    // is added to touched_ at most once per search, and node data is read only for open or
    // closed cells.
    touched_ = core::MakeLargeArray<std::int32_t>(np);
    g_ = core::MakeLargeArray<double>(np);
    heap_slot_ = core::MakeLargeArray<std::int32_t>(np);
    state_.assign(np, kUnknown);
    std::fill(state_.begin(), state_.begin() + pw, kBlocked);
    std::fill(state_.end() - pw, state_.end(), kBlocked);
    for (std::size_t y = 1; y + 1 < np / static_cast<std::size_t>(pw); ++y) {
      state_[y * static_cast<std::size_t>(pw)] = kBlocked;
      state_[y * static_cast<std::size_t>(pw) + static_cast<std::size_t>(pw) - 1] = kBlocked;
    }
    padded_width_ = pw;
  } else {
    for (std::size_t i = 0; i < touched_count_; ++i) {
      state_[static_cast<std::size_t>(touched_[i])] = kUnknown;
    }
  }
  touched_count_ = 0;
  std::uint8_t* state = state_.data();
  // touched_ through a local pointer and count (kept in registers: the byte stores to `state`
  // may alias any member), written back on every return.
  std::int32_t* const touched = touched_.get();
  std::size_t n_touched = 0;
  auto touch = [&](std::int32_t p) SKETCHNAV_ASTAR_LAMBDA_INLINE { touched[n_touched++] = p; };
  struct WriteBack {
    std::size_t& to;
    const std::size_t& from;
    ~WriteBack() { to = from; }
  } write_back{touched_count_, n_touched};
  const float* cost = costs.data().data();
  // The heuristic's cost floor: the caller's bound, or the smallest non-lethal cost of the grid
  // (O(cells)). Negative costs are refused when the search looks at them (below), so the floor
  // is kept >= 0.
  const float floor_cost = options.cost_lower_bound >= 0.0
                               ? static_cast<float>(options.cost_lower_bound)
                               : std::max(0.0f, MinFreeCost(cost, geo.Size(), lethal));
  const double h_scale = res * static_cast<double>(floor_cost);
  // The heuristic's weight: eps, raised by a relative 2^-20 so that among cells of equal
  // c_acc + eps h the one with the smaller h (the deeper one) comes first (the cell index breaks
  // the remaining ties; astar.hpp).
  const double eps_tie = options.eps * (1.0 + kAStarTieBreak);
  const int gx = goal.x;
  const int gy = goal.y;
  auto heuristic = [h_scale, gx, gy](int x, int y) SKETCHNAV_ASTAR_LAMBDA_INLINE {
    const int dx = std::abs(x - gx);
    const int dy = std::abs(y - gy);
    // lo = min(dx, dy), hi = max(dx, dy) without a branch (std::min / max compiled to one,
    // mispredicted on ~0.6 of the expansions on a floor plan).
    const int d = dx - dy;
    const int neg = d & (d >> 31);  // d if dx < dy, else 0
    const int lo = dy + neg;
    const int hi = dx - neg;
    return h_scale * ((hi - lo) + kSqrt2 * lo);
  };
  double* const g = g_.get();
  const KeyFormat key(np);
  OpenList open(open_, heap_slot_.get(), key);

  const std::int32_t start_p = (start.y + 1) * pw + start.x + 1;
  const std::int32_t goal_p = (goal.y + 1) * pw + goal.x + 1;
  g[start_p] = 0.0;
  state[start_p] = kOpen;
  touch(start_p);
  {
    const double h0 = heuristic(start.x, start.y);
    open.Push(key.Key(eps_tie * h0, start_p));
  }
  // Orthogonal steps first, then diagonals; (dx, dy), the padded offset and the offset in
  // `costs` of each. The orthogonal steps of an expansion classify every orthogonal neighbour,
  // so the diagonal steps' corner test reads classified states.
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  std::int32_t offset[8];
  std::int32_t cost_offset[8];
  for (int k = 0; k < 8; ++k) {
    offset[k] = kDy[k] * pw + kDx[k];
    cost_offset[k] = kDy[k] * w + kDx[k];
  }
  const double step_m[2] = {res, kSqrt2 * res};
  // u / pw for 0 <= u < 2^31 as a multiply and a shift (the division was on the critical path of
  // every expansion): m = floor(2^(31 + l) / pw) + 1 with 2^l >= pw gives floor(u * m / 2^(31 + l))
  // = floor(u / pw) exactly, since the error u * (m - 2^(31 + l) / pw) / 2^(31 + l) is below
  // 1 / pw for u < 2^31; u * m < 2^31 * 2^33 fits in 64 bits.
  int div_pw_l = 0;
  while ((std::int64_t{1} << div_pw_l) < pw) ++div_pw_l;
  const int div_pw_shift = 31 + div_pw_l;
  const std::uint64_t div_pw_mul =
      ((std::uint64_t{1} << div_pw_shift) / static_cast<std::uint64_t>(pw)) + 1;
  const std::int64_t max_expansions = options.max_expansions > 0
                                          ? options.max_expansions
                                          : std::numeric_limits<std::int64_t>::max();
  std::int32_t below_floor = -1;  // a cell (index into `costs`) below floor_cost: BadInput
  bool found = false;
  while (!open.empty()) {
    const std::int32_t u = open.Pop();
    state[u] = static_cast<std::uint8_t>((state[u] & ~kStateMask) | kClosed);
    ++result.expansions;
    if (u == goal_p) {
      found = true;
      break;
    }
    if (result.expansions >= max_expansions) {
      result.termination = AStarTermination::kExpansionLimit;
      result.message = "stopped after " + std::to_string(result.expansions) + " expansions";
      return result;
    }
    const int uy =
        static_cast<int>((static_cast<std::uint64_t>(u) * div_pw_mul) >> div_pw_shift) - 1;
    const int ux = u - (uy + 1) * pw - 1;
    const std::int32_t u_orig = uy * w + ux;  // index into `costs`
    const double gu = g[u];
    // One step k; instantiated for each of the 8 steps so direction, length and the diagonal
    // test are compile-time constants.
    auto relax = [&](auto step) SKETCHNAV_ASTAR_LAMBDA_INLINE {
      constexpr int k = decltype(step)::value;
      constexpr bool kDiagonal = k >= 4;
      const std::int32_t v = u + offset[k];
      const std::uint8_t sv = state[v] & kStateMask;
      if (sv >= kClosed) return;  // closed, lethal or padding
      // No corner cutting: both orthogonal neighbours of a diagonal step must be non-lethal.
      if (kDiagonal && (((state[u + kDx[k]] & kStateMask) == kBlocked) |
                        ((state[u + offset[k] - kDx[k]] & kStateMask) == kBlocked))) {
        return;
      }
      const float cv = cost[u_orig + cost_offset[k]];
      // docs/method.md sec. 4, c_acc: summed Cbar
      const double gv = gu + step_m[kDiagonal] * cv;
      // The entry of v with c_acc gv (docs/method.md sec. 4, f = c_acc + eps h).
      auto entry = [&]() SKETCHNAV_ASTAR_LAMBDA_INLINE {
        g[v] = gv;
        state[v] = static_cast<std::uint8_t>((k << 2) | kOpen);
        const double hv = heuristic(ux + kDx[k], uy + kDy[k]);
        return key.Key(gv + eps_tie * hv, v);
      };
      // One branch on whether v is new (the outcome follows no pattern across expansions).
      if (sv == kUnknown) {
        touch(v);
        if (!(cv < lethal)) {  // lethal (or NaN)
          state[v] = kBlocked;
          return;
        }
        if (cv < floor_cost) below_floor = u_orig + cost_offset[k];
        open.Push(entry());
      } else if (gv < g[v]) {
        open.Decrease(entry());
      }
    };
    relax(std::integral_constant<int, 0>{});
    relax(std::integral_constant<int, 1>{});
    relax(std::integral_constant<int, 2>{});
    relax(std::integral_constant<int, 3>{});
    relax(std::integral_constant<int, 4>{});
    relax(std::integral_constant<int, 5>{});
    relax(std::integral_constant<int, 6>{});
    relax(std::integral_constant<int, 7>{});
    if (below_floor >= 0) return BelowFloor(costs, below_floor, options.cost_lower_bound);
  }
  if (!found) {
    result.termination = AStarTermination::kNoPath;
    result.message = "goal cell " + CellText(goal) + " is not reachable from start cell " +
                     CellText(start) + " (" + std::to_string(result.expansions) +
                     " cells expanded)";
    return result;
  }
  for (std::int32_t i = goal_p;; i -= offset[state[i] >> 2]) {
    const int y = static_cast<int>((static_cast<std::uint64_t>(i) * div_pw_mul) >> div_pw_shift);
    result.path_cells.push_back({i - y * pw - 1, y - 1});
    if (i == start_p) break;
  }
  std::reverse(result.path_cells.begin(), result.path_cells.end());
  result.path_m.reserve(result.path_cells.size());
  for (const map::Cell& c : result.path_cells) result.path_m.push_back(geo.CellCenter(c));
  // The reported cost is summed along the path (the same steps as c_acc, in path order).
  result.cost = CellPathCost(costs, result.path_cells);
  result.termination = AStarTermination::kFound;
  result.message = "path of " + std::to_string(result.path_cells.size()) + " cells, cost " +
                   core::internal::Num(result.cost);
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
