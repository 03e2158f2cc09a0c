#pragma once
/// @file
/// The wall geometry of one floor as line segments: what a range sensor would see of the sketch.
/// Used as the alignment model (lib/align) and as the simulated world's walls (lib/sim).

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"

namespace sketchnav::graph {

/// A straight wall piece, metres, graph frame.
struct WallSegment {
  Vec2 a = Vec2::Zero();
  Vec2 b = Vec2::Zero();
};

/// Parameters of FloorWallSegments.
struct WallSegmentOptions {
  /// A portal cuts a region edge when both its end points lie within this distance of the edge's
  /// line, metres; > 0. Default 0.15 m, the tolerance within which validation requires a portal
  /// to lie on both regions' boundaries (ValidationOptions::portal_tolerance_m): a raster plan's
  /// portal runs along the wall's centre line, its regions' edges along the wall faces.
  double portal_tolerance_m = 0.15;
  /// Pieces shorter than this after cutting are dropped, metres; >= 0. Default 0.02 m.
  double min_length_m = 0.02;
  /// Ok, or the first violated rule: "<field> = <value>: <rule>".
  core::Status Validate() const;
};

/// Segments in a uniform grid of square buckets, for the distance from a point to the nearest of
/// them and for the segments near a box. A segment is listed in every bucket its bounding box
/// meets; one whose box meets more than kMaxBucketsPerSegment buckets (a wall line across a
/// whole site) is kept in a list that every query scans. Deterministic: queries visit buckets in
/// a fixed order, and results do not depend on it.
class WallSegmentIndex {
 public:
  static constexpr std::int64_t kMaxBucketsPerSegment = 4096;

  /// `bucket_m`: bucket edge, metres; > 0 and finite (checked). Default 1 m: indoor walls are a
  /// few metres long and a vehicle's clearance is found within a bucket or two.
  explicit WallSegmentIndex(double bucket_m = 1.0);
  WallSegmentIndex(std::vector<WallSegment> segments, double bucket_m = 1.0);

  /// Adds `s` (non-finite end points are ignored); its index is size() before the call.
  void Add(const WallSegment& s);
  std::size_t size() const { return segments_.size(); }
  const std::vector<WallSegment>& segments() const { return segments_; }

  /// Indices (ascending) of the segments whose bounding boxes meet `box`.
  std::vector<int> Near(const core::Box2& box) const;
  /// Distance from `p` to the nearest segment, metres; +infinity without segments or for a
  /// non-finite `p`.
  double Distance(const Vec2& p) const;

 private:
  using Key = std::pair<std::int64_t, std::int64_t>;
  Key KeyOf(const Vec2& p) const;

  double bucket_m_;
  std::vector<WallSegment> segments_;
  std::map<Key, std::vector<int>> buckets_;
  std::vector<int> wide_;  // segments listed in no bucket
  // Range of bucket keys in use (empty while min > max).
  Key min_key_{1, 1};
  Key max_key_{0, 0};
};

/// The walls of floor `floor_id`: every region boundary edge (outer rings and holes) and every
/// segment of the graph's `walls` polylines of that floor, minus the openings of the floor's
/// horizontal portals. Every stretch of wall appears once: a part of an edge or wall line that
/// an earlier one already covers (the shared edge of two adjacent regions, a DXF wall face that is
/// also a room's edge; collinear within 0.1 mm, either direction) is left out. Order is
/// deterministic: regions, then rings, then edges in graph order, then `walls`.
/// Bad input (unknown floor) -> error naming the floor.
core::Result<std::vector<WallSegment>> FloorWallSegments(const RegionGraph& graph,
                                                         const std::string& floor_id,
                                                         const WallSegmentOptions& options = {});

}  // namespace sketchnav::graph
