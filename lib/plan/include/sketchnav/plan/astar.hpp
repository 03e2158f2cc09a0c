#pragma once
/// @file
/// Weighted A* on the 8-connected grid of planning costs (docs/method.md sec. 4):
/// f = c_acc + eps * h.
///
/// Cost model: entering cell v along a step of length l (resolution, or sqrt(2) * resolution on a
/// diagonal) adds l * Cbar(v) to c_acc, so path costs are in cost units x metres and a free cell of
/// cost c_n costs c_n per metre. Lethal cells (cost >= c_lethal) are never expanded or entered,
/// and a diagonal step is allowed only when both cells it squeezes between are non-lethal (no
/// corner cutting). The heuristic is the octile distance to the goal (metres) times a lower bound
/// of the non-lethal cell costs (AStarOptions::cost_lower_bound, or the smallest non-lethal cell
/// cost of the grid when no bound is given), so it is consistent and, with eps = 1, the returned
/// cost is optimal within the tie factor below. c_acc is summed in double (in float, the rounding
/// of a long sum outweighs the tie factor, and ties across a uniform room are lost to noise);
/// AStarResult::cost is summed again along the returned path.
///
/// Order of expansion (deterministic: the result is a pure function of the inputs): by
/// f' = c_acc + eps (1 + kAStarTieBreak) h, then by cell index (row-major). f' is compared with
/// 53 - b bits of mantissa, b the bit width of the padded cell count (w + 2) (h + 2): its
/// double's low b - 1 mantissa bits are cleared (33 bits are left on a 1000 x 1000 grid, 22 at
/// the 2^31-cell limit). The factor 1 + 2^-20 breaks ties in f toward the cell nearer the goal
/// (the deeper one), which keeps a search across a uniform-cost room from expanding every cell of
/// equal f; it makes the returned cost at most (1 + 2^-20) x eps x the optimum.
///
/// Costs are >= 0 (lib/map's convention); a negative or NaN cost is treated as follows: NaN is
/// lethal; a negative cost the search would enter is refused (BadInput), as it would make the
/// heuristic inadmissible.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/large_alloc.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/map/grid2d.hpp"

namespace sketchnav::plan {

/// The search weighs h by eps * (1 + kAStarTieBreak) (the file comment: ties in f).
inline constexpr double kAStarTieBreak = 1.0 / (1 << 20);

/// Options of PlanAStar.
struct AStarOptions {
  /// Heuristic weight eps; >= 1. 1 gives optimal paths; larger values expand fewer cells and
  /// return paths at most eps times the optimal cost. Default 1.
  double eps = 1.0;
  /// Cells with cost >= c_lethal are obstacles; > 0. Default 254 (map::kDefaultLethalCost).
  double c_lethal = map::kDefaultLethalCost;
  /// Stop after this many expansions (0: no limit). Default 0.
  std::int64_t max_expansions = 0;
  /// A known lower bound of every non-lethal cell cost of the grid (cost units; e.g. the
  /// neutral cost c_n that map::PlanCost adds to every cell), compared after rounding to float
  /// as the grid stores costs. It scales the heuristic; a bound equal to the grid's smallest
  /// non-lethal cost gives the same search as no bound. Negative: unknown, and each search
  /// first scans the whole grid for the minimum (O(cells); with a bound the set-up of a search
  /// is O(cells touched)). A cell the search reads below the bound makes the search return
  /// BadInput naming it (cells it does not read are not checked: the bound is the caller's
  /// promise). Must be < c_lethal. Default -1 (unknown).
  double cost_lower_bound = -1.0;

  /// Ok, or "<field> = <value>: <rule>" (e.g. "eps = 0.5: must be >= 1").
  core::Status Validate() const;
};

/// How a search ended.
enum class AStarTermination {
  kFound,           ///< A path was found.
  kNoPath,          ///< The goal is not reachable from the start.
  kStartBlocked,    ///< The start cell is lethal or outside the grid.
  kGoalBlocked,     ///< The goal cell is lethal or outside the grid.
  kExpansionLimit,  ///< max_expansions was reached first.
};

/// "found", "no_path", "start_blocked", "goal_blocked", "expansion_limit".
const char* ToString(AStarTermination termination);

/// What PlanAStar returns. The path is empty unless termination == kFound.
struct AStarResult {
  AStarTermination termination = AStarTermination::kNoPath;
  /// One sentence saying why (names the cells).
  std::string message;
  /// Cells from start to goal inclusive, 8-connected.
  std::vector<map::Cell> path_cells;
  /// The cell centres of path_cells, world frame, metres.
  std::vector<core::Vec2> path_m;
  /// c_acc of the goal: sum of step length (m) x cost of the entered cell.
  double cost = 0.0;
  /// Cells taken off the open list and closed.
  std::int64_t expansions = 0;

  bool found() const { return termination == AStarTermination::kFound; }
};

/// The search of PlanAStar with buffers kept between calls: repeated searches (a replanning loop)
/// skip the O(cells) allocations and the page faults of fresh memory, and reset only the cells
/// the previous search touched (the per-call set-up is O(cells) only on the first call, when the
/// grid's cell count changes, or when no AStarOptions::cost_lower_bound is given). Results are
/// identical to PlanAStar's. Not thread-safe: use one planner per thread.
class AStarPlanner {
 public:
  /// As PlanAStar.
  core::Result<AStarResult> Plan(const map::CostGrid& costs, const map::Cell& start,
                                 const map::Cell& goal, const AStarOptions& options = {});

 private:
  std::int32_t padded_width_ = 0;  // the padded grid state_ is laid out for (0: none yet)
  // Per padded cell: state and the direction to the parent. The one-cell border is blocked;
  // inside, cells not in touched_ are 0 (not looked at by this search).
  std::vector<std::uint8_t, core::LargeAllocator<std::uint8_t>> state_;
  // [0, touched_count_): the padded cells whose state_ is not 0 (room for every cell).
  core::LargeArray<std::int32_t> touched_;
  std::size_t touched_count_ = 0;
  // Per padded cell, valid for open / closed cells only: c_acc, and the slot of the cell's
  // open-list entry.
  core::LargeArray<double> g_;
  core::LargeArray<std::int32_t> heap_slot_;
  std::vector<std::uint64_t> open_;  // the open list's storage (keys: see astar.cpp)
};

/// Searches from `start` to `goal` on `costs`. Returns BadInput for invalid options, a negative
/// cost, or a cell below options.cost_lower_bound; blocked or unreachable endpoints are
/// terminations with a message. Memory O(cells). Deterministic.
core::Result<AStarResult> PlanAStar(const map::CostGrid& costs, const map::Cell& start,
                                    const map::Cell& goal, const AStarOptions& options = {});

/// Cost of a cell path under PlanAStar's cost model (the start cell is free). Precondition: the
/// cells are in bounds and consecutive cells are 8-neighbours (checked).
double CellPathCost(const map::CostGrid& costs, const std::vector<map::Cell>& path);

}  // namespace sketchnav::plan
