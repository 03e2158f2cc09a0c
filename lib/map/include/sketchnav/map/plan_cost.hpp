#pragma once
/// @file
/// The planning cost of docs/method.md sec. 4: C_plan = w_s * C_struct + w_d * C_dyn + c_n,
/// saturated at C_lethal (Cbar). Deterministic.

#include "sketchnav/core/status.hpp"
#include "sketchnav/map/grid2d.hpp"

namespace sketchnav::map {

/// Weights of the planning cost (docs/method.md sec. 4).
struct PlanCostOptions {
  /// Weight w_s of the structural layer; >= 0. Default 1.
  double w_s = 1.0;
  /// Weight w_d of the dynamic layer; >= 0. Default 1.
  double w_d = 1.0;
  /// Neutral traversal cost c_n of every cell; > 0 keeps the A* heuristic informative and
  /// makes shorter paths cheaper on free space; in [0, c_lethal). Default 1.
  double c_n = 1.0;
  /// Lethal cost C_lethal; > 0. Default 254.
  double c_lethal = kDefaultLethalCost;

  /// Ok, or the first violated rule: "<field> = <value>: <rule>".
  core::Status Validate() const;
};

/// docs/method.md sec. 4: Cbar = min(C_lethal, w_s * C_struct + w_d * C_dyn + c_n). A cell lethal
/// in either layer (cost >= c_lethal) is lethal whatever the weights: without this rule w_s < 1
/// would make walls traversable. Precondition: options valid (not re-checked).
double PlanCost(double c_struct, double c_dyn, const PlanCostOptions& options);

/// PlanCost over two grids of the same geometry. Returns BadInput if the geometries differ or the
/// options are invalid.
core::Result<CostGrid> ComputePlanCost(const CostGrid& c_struct, const CostGrid& c_dyn,
                                       const PlanCostOptions& options);

}  // namespace sketchnav::map
