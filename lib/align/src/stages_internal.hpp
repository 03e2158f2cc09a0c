#pragma once
// Private helpers shared by the stage implementations of lib/align (no PCL / Ceres types).

#include <memory>
#include <vector>

#include "stages.hpp"

namespace sketchnav::align::internal {

/// The k-d tree over the model points for RunIcp (src/icp_pcl.cpp).
std::shared_ptr<const IcpTarget> BuildIcpTarget(const WallModel& model);

/// "<field> = <value>: <rule>".
std::string FieldMessage(const std::string& field, double value, const std::string& rule);

}  // namespace sketchnav::align::internal
