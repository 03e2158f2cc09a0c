#pragma once
/// @file
/// A regular 2D grid over one floor: geometry (origin, resolution, size) and a row-major value
/// array. Cell (x, y) covers [origin + x*res, origin + (x+1)*res) x [origin + y*res, ...) in the
/// world frame (metres); its index is `y * width + x`, so iteration order is deterministic.
///
/// Cost convention (chosen once for lib/map and lib/plan): costs are `float`, in [0, c_lethal];
/// a cell whose cost is >= c_lethal is lethal (never traversed). c_lethal is an option of each
/// component (default 254, nav2's LETHAL_OBSTACLE), not a global. Float rather than uint8 keeps
/// the exponential inflation and the trend term exact enough to test against hand values, and
/// lets weighted sums (docs/method.md sec. 4) exceed 255 before saturation.

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sketchnav/core/check.hpp"
#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/large_alloc.hpp"
#include "sketchnav/core/status.hpp"

namespace sketchnav::map {

/// Default lethal cost (nav2's LETHAL_OBSTACLE).
inline constexpr float kDefaultLethalCost = 254.0f;

/// Integer cell coordinates; x along +x (columns), y along +y (rows).
struct Cell {
  int x = 0;
  int y = 0;
  friend bool operator==(const Cell& a, const Cell& b) { return a.x == b.x && a.y == b.y; }
  friend bool operator!=(const Cell& a, const Cell& b) { return !(a == b); }
};

/// A half-open rectangle of cells [x_min, x_max) x [y_min, y_max). Empty when a max <= its min.
struct CellWindow {
  int x_min = 0;
  int y_min = 0;
  int x_max = 0;
  int y_max = 0;

  bool Empty() const { return x_max <= x_min || y_max <= y_min; }
  /// Grown by `cells` on every side (not clipped).
  CellWindow Inflated(int cells) const {
    return {x_min - cells, y_min - cells, x_max + cells, y_max + cells};
  }
};

/// Where a grid lies in the world frame and how many cells it has.
struct GridGeometry {
  /// World position of the outer corner of cell (0, 0) (its minimum x and y), metres.
  core::Vec2 origin_m = core::Vec2::Zero();
  /// Edge length of a square cell, metres; > 0. Default 0.05 m.
  double resolution_m = 0.05;
  /// Cells along x; > 0.
  int width = 0;
  /// Cells along y; > 0.
  int height = 0;

  /// Ok when resolution_m > 0 and finite, width and height > 0, width*height < 2^31 and the
  /// origin is finite. Messages name the field, its value and the rule.
  core::Status Validate() const;

  /// Same origin, resolution and size (exact comparison).
  friend bool operator==(const GridGeometry& a, const GridGeometry& b) {
    return a.origin_m == b.origin_m && a.resolution_m == b.resolution_m && a.width == b.width &&
           a.height == b.height;
  }
  friend bool operator!=(const GridGeometry& a, const GridGeometry& b) { return !(a == b); }

  /// Number of cells, width * height.
  std::size_t Size() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
  bool InBounds(const Cell& c) const { return c.x >= 0 && c.y >= 0 && c.x < width && c.y < height; }
  /// Row-major index `y * width + x`. Precondition: InBounds(c) (checked).
  std::size_t Index(const Cell& c) const {
    SKETCHNAV_CHECK(InBounds(c));
    return static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(c.x);
  }
  /// Inverse of Index. Precondition: index < Size() (checked).
  Cell CellOf(std::size_t index) const {
    SKETCHNAV_CHECK(index < Size());
    return {static_cast<int>(index % static_cast<std::size_t>(width)),
            static_cast<int>(index / static_cast<std::size_t>(width))};
  }
  /// The cell containing world point `p_m` (floor of the scaled offset); may be out of bounds.
  Cell WorldToCell(const core::Vec2& p_m) const;
  /// World position of the centre of cell `c`, metres (defined for out-of-bounds cells too).
  core::Vec2 CellCenter(const Cell& c) const {
    return origin_m + core::Vec2((c.x + 0.5) * resolution_m, (c.y + 0.5) * resolution_m);
  }
  /// True when `p_m` lies inside the grid's extent.
  bool ContainsWorld(const core::Vec2& p_m) const { return InBounds(WorldToCell(p_m)); }
  /// The whole grid as a window.
  CellWindow Full() const { return {0, 0, width, height}; }
  /// `w` intersected with the grid (possibly empty).
  CellWindow Clip(const CellWindow& w) const;
  /// The smallest window containing every cell that the world box [min_m, max_m] touches, clipped.
  CellWindow WindowOf(const core::Vec2& min_m, const core::Vec2& max_m) const;
  /// The grid's world extent for messages: "(x <min> .. <max> m, y <min> .. <max> m)".
  std::string ExtentText() const;
};

/// A grid of values of type T over a GridGeometry, row-major (see GridGeometry::Index). Grids of
/// 2 MB and more live on transparent huge pages (core/large_alloc.hpp).
template <typename T>
class Grid2D {
 public:
  using Storage = std::vector<T, core::LargeAllocator<T>>;
  /// An empty 0 x 0 grid.
  Grid2D() = default;
  /// A grid over `geometry`, every cell `fill`. Precondition: geometry.Validate() ok (checked);
  /// use Create() for geometry that comes from outside.
  explicit Grid2D(const GridGeometry& geometry, T fill = T{})
      : geometry_(geometry), data_(CheckedSize(geometry), fill) {}

  /// As the constructor, but returns the geometry's validation error instead of aborting.
  static core::Result<Grid2D> Create(const GridGeometry& geometry, T fill = T{}) {
    core::Status st = geometry.Validate();
    if (!st.ok()) return st;
    return Grid2D(geometry, fill);
  }

  const GridGeometry& geometry() const { return geometry_; }
  int width() const { return geometry_.width; }
  int height() const { return geometry_.height; }
  double resolution_m() const { return geometry_.resolution_m; }
  std::size_t size() const { return data_.size(); }
  bool InBounds(const Cell& c) const { return geometry_.InBounds(c); }

  /// Value at cell `c`. Precondition: InBounds(c) (checked).
  const T& at(const Cell& c) const { return data_[geometry_.Index(c)]; }
  T& at(const Cell& c) { return data_[geometry_.Index(c)]; }
  const T& at(int x, int y) const { return at(Cell{x, y}); }
  T& at(int x, int y) { return at(Cell{x, y}); }
  /// Value at row-major index `i`, unchecked beyond the vector's own debug checks.
  const T& operator[](std::size_t i) const { return data_[i]; }
  T& operator[](std::size_t i) { return data_[i]; }

  const Storage& data() const { return data_; }
  Storage& data() { return data_; }
  void Fill(T value) { data_.assign(data_.size(), value); }

 private:
  static std::size_t CheckedSize(const GridGeometry& geometry) {
    SKETCHNAV_CHECK(geometry.Validate().ok());
    return geometry.Size();
  }

  GridGeometry geometry_;
  Storage data_;
};

/// Costs in [0, c_lethal] (see the file comment); >= c_lethal is lethal.
using CostGrid = Grid2D<float>;
/// Occupancy: 0 free, anything else occupied.
using OccupancyGrid = Grid2D<std::uint8_t>;

}  // namespace sketchnav::map
