#include "sketchnav/graph/walls.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "sketchnav/core/format.hpp"
#include "sketchnav/core/numeric.hpp"

namespace sketchnav::graph {
namespace {

using Interval = std::pair<double, double>;

// Two segments whose end points lie this close to each other's line count as collinear when
// removing the second copy of a shared edge (metres; far below any drawing precision, above the
// 1e-6 m rounding of graph files).
constexpr double kCollinearTolerance = 1e-4;

using core::FieldMessage;

double LineDistance(const Vec2& p, const Vec2& a, const Vec2& dir_unit) {
  const Vec2 d = p - a;
  return std::abs(dir_unit.x() * d.y() - dir_unit.y() * d.x());
}

// Removes the intervals `cuts` (parameters along the edge, any order, may overlap) from [0, 1].
std::vector<Interval> Subtract(std::vector<Interval> cuts) {
  std::sort(cuts.begin(), cuts.end());
  std::vector<Interval> kept;
  double start = 0.0;
  for (const Interval& c : cuts) {
    if (c.first > start) kept.emplace_back(start, std::min(c.first, 1.0));
    start = std::max(start, c.second);
    if (start >= 1.0) break;
  }
  if (start < 1.0) kept.emplace_back(start, 1.0);
  return kept;
}

bool PortalOnFloor(const Portal& p, const std::string& floor_id) {
  if (IsVertical(p.kind)) return false;
  return std::find(p.floors.begin(), p.floors.end(), floor_id) != p.floors.end();
}

}  // namespace

core::Status WallSegmentOptions::Validate() const {
  if (!(portal_tolerance_m > 0.0) || !std::isfinite(portal_tolerance_m)) {
    return core::BadInput(
        FieldMessage("portal_tolerance_m", portal_tolerance_m, "must be > 0 and finite"));
  }
  if (!(min_length_m >= 0.0) || !std::isfinite(min_length_m)) {
    return core::BadInput(FieldMessage("min_length_m", min_length_m, "must be >= 0 and finite"));
  }
  return core::Status::Ok();
}

WallSegmentIndex::WallSegmentIndex(double bucket_m) : bucket_m_(bucket_m) {
  SKETCHNAV_CHECK(bucket_m > 0.0 && std::isfinite(bucket_m));
}

WallSegmentIndex::WallSegmentIndex(std::vector<WallSegment> segments, double bucket_m)
    : WallSegmentIndex(bucket_m) {
  for (const WallSegment& s : segments) Add(s);
}

WallSegmentIndex::Key WallSegmentIndex::KeyOf(const Vec2& p) const {
  // Keys stay far inside int64 (+-2^52 buckets), so ring bounds and sizes never overflow;
  // coordinates beyond share the end buckets, and every candidate's real distance is checked.
  constexpr std::int64_t kLimit = std::int64_t{1} << 52;
  return {core::SaturatingCast<std::int64_t>(std::floor(p.x() / bucket_m_), -kLimit, kLimit),
          core::SaturatingCast<std::int64_t>(std::floor(p.y() / bucket_m_), -kLimit, kLimit)};
}

void WallSegmentIndex::Add(const WallSegment& s) {
  if (!s.a.allFinite() || !s.b.allFinite()) return;
  const int index = static_cast<int>(segments_.size());
  segments_.push_back(s);
  const Key lo = KeyOf(s.a.cwiseMin(s.b));
  const Key hi = KeyOf(s.a.cwiseMax(s.b));
  const double cells = (static_cast<double>(hi.first - lo.first) + 1.0) *
                       (static_cast<double>(hi.second - lo.second) + 1.0);
  if (cells > static_cast<double>(kMaxBucketsPerSegment)) {
    wide_.push_back(index);
    return;
  }
  if (min_key_.first > max_key_.first) {
    min_key_ = lo;
    max_key_ = hi;
  } else {
    min_key_ = {std::min(min_key_.first, lo.first), std::min(min_key_.second, lo.second)};
    max_key_ = {std::max(max_key_.first, hi.first), std::max(max_key_.second, hi.second)};
  }
  for (std::int64_t y = lo.second; y <= hi.second; ++y) {
    for (std::int64_t x = lo.first; x <= hi.first; ++x) buckets_[{x, y}].push_back(index);
  }
}

std::vector<int> WallSegmentIndex::Near(const core::Box2& box) const {
  std::vector<int> out;
  if (box.Empty()) return out;
  auto meets = [&](int i) {
    const WallSegment& s = segments_[static_cast<std::size_t>(i)];
    core::Box2 b;
    b.Extend(s.a);
    b.Extend(s.b);
    return b.Intersects(box);
  };
  for (const int i : wide_) {
    if (meets(i)) out.push_back(i);
  }
  if (min_key_.first <= max_key_.first) {
    const Key lo = KeyOf(box.min);
    const Key hi = KeyOf(box.max);
    const Key a{std::max(lo.first, min_key_.first), std::max(lo.second, min_key_.second)};
    const Key b{std::min(hi.first, max_key_.first), std::min(hi.second, max_key_.second)};
    if (a.first <= b.first && a.second <= b.second) {
      auto take = [&](const std::vector<int>& list) {
        for (const int i : list) {
          if (meets(i)) out.push_back(i);
        }
      };
      const double cells = (static_cast<double>(b.first - a.first) + 1.0) *
                           (static_cast<double>(b.second - a.second) + 1.0);
      if (cells > static_cast<double>(buckets_.size())) {
        for (const auto& [key, list] : buckets_) {
          if (key.first >= a.first && key.first <= b.first && key.second >= a.second &&
              key.second <= b.second) {
            take(list);
          }
        }
      } else {
        for (std::int64_t y = a.second; y <= b.second; ++y) {
          for (std::int64_t x = a.first; x <= b.first; ++x) {
            const auto it = buckets_.find({x, y});
            if (it != buckets_.end()) take(it->second);
          }
        }
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

double WallSegmentIndex::Distance(const Vec2& p) const {
  double best = std::numeric_limits<double>::infinity();
  if (!p.allFinite()) return best;
  for (const int i : wide_) {
    const WallSegment& s = segments_[static_cast<std::size_t>(i)];
    best = std::min(best, core::PointSegmentDistance(p, s.a, s.b));
  }
  if (min_key_.first > max_key_.first) return best;
  const Key k = KeyOf(p);
  // Sparse buckets far apart would make the rings long: past a budget of bucket look-ups in
  // proportion to the buckets in use, every segment is measured instead.
  const std::int64_t budget = 4 * static_cast<std::int64_t>(buckets_.size()) + 64;
  std::int64_t lookups = 0;
  auto visit = [&](std::int64_t x, std::int64_t y) {
    ++lookups;
    const auto it = buckets_.find({x, y});
    if (it == buckets_.end()) return;
    for (const int i : it->second) {
      const WallSegment& s = segments_[static_cast<std::size_t>(i)];
      best = std::min(best, core::PointSegmentDistance(p, s.a, s.b));
    }
  };
  // Rings of buckets at Chebyshev distance r from p's bucket, clipped to the buckets in use:
  // after ring r every segment not yet seen lies in buckets at least r * bucket_m from p.
  const std::int64_t first =
      std::max({std::int64_t{0}, min_key_.first - k.first, k.first - max_key_.first,
                min_key_.second - k.second, k.second - max_key_.second});
  const std::int64_t last =
      std::max({std::abs(min_key_.first - k.first), std::abs(max_key_.first - k.first),
                std::abs(min_key_.second - k.second), std::abs(max_key_.second - k.second)});
  for (std::int64_t r = first; r <= last; ++r) {
    if (r > 0 && best <= static_cast<double>(r - 1) * bucket_m_) break;
    if (lookups > budget) {
      for (const WallSegment& s : segments_) {
        best = std::min(best, core::PointSegmentDistance(p, s.a, s.b));
      }
      break;
    }
    const std::int64_t y0 = std::max(k.second - r, min_key_.second);
    const std::int64_t y1 = std::min(k.second + r, max_key_.second);
    for (std::int64_t y = y0; y <= y1; ++y) {
      if (y == k.second - r || y == k.second + r) {
        const std::int64_t x0 = std::max(k.first - r, min_key_.first);
        const std::int64_t x1 = std::min(k.first + r, max_key_.first);
        for (std::int64_t x = x0; x <= x1; ++x) visit(x, y);
      } else {
        if (k.first - r >= min_key_.first) visit(k.first - r, y);
        if (r > 0 && k.first + r <= max_key_.first) visit(k.first + r, y);
      }
    }
  }
  return best;
}

core::Result<std::vector<WallSegment>> FloorWallSegments(const RegionGraph& graph,
                                                         const std::string& floor_id,
                                                         const WallSegmentOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  if (graph.FindFloor(floor_id) == nullptr) {
    std::string known;
    for (const Floor& f : graph.floors) known += (known.empty() ? "" : ", ") + f.id;
    return core::BadInput("floor '" + floor_id + "': not in the region graph (floors: " +
                          (known.empty() ? std::string("none") : known) + ")");
  }
  std::vector<const Portal*> portals;
  for (const Portal& p : graph.portals) {
    if (PortalOnFloor(p, floor_id)) portals.push_back(&p);
  }

  // The pieces emitted so far, for finding the shared edges among them.
  WallSegmentIndex emitted;
  auto add_edge = [&](const Vec2& a, const Vec2& b) {
    const Vec2 ab = b - a;
    const double len = ab.norm();
    if (!(len > 0.0)) return;
    const Vec2 u = ab / len;
    std::vector<Interval> cuts;
    // Portal openings on this edge's line.
    for (const Portal* p : portals) {
      if (LineDistance(p->p0, a, u) > options.portal_tolerance_m ||
          LineDistance(p->p1, a, u) > options.portal_tolerance_m) {
        continue;
      }
      const double t0 = u.dot(p->p0 - a) / len;
      const double t1 = u.dot(p->p1 - a) / len;
      const double lo = std::max(0.0, std::min(t0, t1));
      const double hi = std::min(1.0, std::max(t0, t1));
      if (hi > lo) cuts.emplace_back(lo, hi);
    }
    // Parts already emitted by an adjacent region's edge on the same line (a shared edge).
    core::Box2 box;
    box.Extend(a);
    box.Extend(b);
    for (const int i : emitted.Near(box.Inflated(kCollinearTolerance))) {
      const WallSegment& s = emitted.segments()[static_cast<std::size_t>(i)];
      if (LineDistance(s.a, a, u) > kCollinearTolerance ||
          LineDistance(s.b, a, u) > kCollinearTolerance) {
        continue;
      }
      const double t0 = u.dot(s.a - a) / len;
      const double t1 = u.dot(s.b - a) / len;
      const double lo = std::max(0.0, std::min(t0, t1));
      const double hi = std::min(1.0, std::max(t0, t1));
      if (hi > lo) cuts.emplace_back(lo, hi);
    }
    for (const Interval& piece : Subtract(std::move(cuts))) {
      if ((piece.second - piece.first) * len < options.min_length_m) continue;
      if (!((piece.second - piece.first) * len > 0.0)) continue;
      WallSegment s;
      s.a = a + piece.first * ab;
      s.b = a + piece.second * ab;
      emitted.Add(s);
    }
  };
  auto add_ring = [&](const core::Ring& ring) {
    const std::size_t n = ring.size();
    if (n < 2) return;
    for (std::size_t i = 0; i < n; ++i) add_edge(ring[i], ring[(i + 1) % n]);
  };
  for (const Region& r : graph.regions) {
    if (r.floor != floor_id) continue;
    add_ring(r.polygon.outer);
    for (const core::Ring& hole : r.polygon.holes) add_ring(hole);
  }
  // The plan's own wall lines, minus what the region edges already cover (a DXF's wall faces
  // are also the edges of the rooms they bound) and minus portal openings.
  for (const Wall& w : graph.walls) {
    if (w.floor != floor_id) continue;
    for (std::size_t i = 0; i + 1 < w.points.size(); ++i) add_edge(w.points[i], w.points[i + 1]);
  }
  return emitted.segments();
}

}  // namespace sketchnav::graph
