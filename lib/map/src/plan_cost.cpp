#include "sketchnav/map/plan_cost.hpp"

#include <algorithm>
#include <cmath>

#include "sketchnav/core/internal/option_format.hpp"

namespace sketchnav::map {

using core::internal::FieldMessage;

core::Status PlanCostOptions::Validate() const {
  if (!(w_s >= 0.0) || !std::isfinite(w_s)) {
    return core::BadInput(FieldMessage("w_s", w_s, "must be >= 0 and finite"));
  }
  if (!(w_d >= 0.0) || !std::isfinite(w_d)) {
    return core::BadInput(FieldMessage("w_d", w_d, "must be >= 0 and finite"));
  }
  if (!(c_lethal > 0.0) || !std::isfinite(c_lethal)) {
    return core::BadInput(FieldMessage("c_lethal", c_lethal, "must be > 0 and finite"));
  }
  if (!(c_n >= 0.0) || !(c_n < c_lethal)) {
    return core::BadInput(FieldMessage(
        "c_n", c_n, "must be in [0, c_lethal) = [0, " + core::internal::Num(c_lethal) + ")"));
  }
  return core::Status::Ok();
}

double PlanCost(double c_struct, double c_dyn, const PlanCostOptions& options) {
  if (c_struct >= options.c_lethal || c_dyn >= options.c_lethal) return options.c_lethal;
  // docs/method.md sec. 4, C_plan and Cbar
  const double c_plan = options.w_s * c_struct + options.w_d * c_dyn + options.c_n;
  return std::min(c_plan, options.c_lethal);
}

core::Result<CostGrid> ComputePlanCost(const CostGrid& c_struct, const CostGrid& c_dyn,
                                       const PlanCostOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  const GridGeometry& a = c_struct.geometry();
  const GridGeometry& b = c_dyn.geometry();
  if (a != b) {
    return core::BadInput("c_dyn: grid geometry differs from c_struct's");
  }
  CostGrid out(a, 0.0f);
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = static_cast<float>(PlanCost(c_struct[i], c_dyn[i], options));
  }
  return out;
}

}  // namespace sketchnav::map
