// The one translation unit of the DXF pipeline that includes CGAL (it takes ~30 s to compile).

#include "dxf_arrangement.hpp"

// GCC 12 with the sanitizers reports a false -Wmaybe-uninitialized inside CGAL's
// Epic_converter (a default-constructed Line_2 returned with `false`); the warning is emitted
// where CGAL templates are instantiated, i.e. anywhere in this file.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <CGAL/Arr_consolidated_curve_data_traits_2.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <algorithm>
#include <map>
#include <unordered_map>
#include <utility>

namespace sketchnav::sketch::dxf {
namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using SegmentTraits = CGAL::Arr_segment_traits_2<Kernel>;
using Traits = CGAL::Arr_consolidated_curve_data_traits_2<SegmentTraits, int>;
using Arrangement = CGAL::Arrangement_2<Traits>;
using Point = Kernel::Point_2;
using Segment = Kernel::Segment_2;

core::Vec2 ToVec(const Point& p) { return {CGAL::to_double(p.x()), CGAL::to_double(p.y())}; }

// Splits a closed walk (vertex ids and positions, without the closing repeat) at repeated vertices
// into simple loops; loops of fewer than three vertices are dropped.
std::vector<core::Ring> SplitWalk(const std::vector<const void*>& ids,
                                  const std::vector<core::Vec2>& points) {
  std::vector<core::Ring> loops;
  std::vector<const void*> stack_ids;
  std::vector<core::Vec2> stack_points;
  std::map<const void*, size_t> position;  // lookups only; never iterated
  for (size_t i = 0; i < ids.size(); ++i) {
    auto it = position.find(ids[i]);
    if (it != position.end()) {
      const size_t start = it->second;
      core::Ring loop(stack_points.begin() + static_cast<std::ptrdiff_t>(start),
                      stack_points.end());
      for (size_t k = start + 1; k < stack_ids.size(); ++k) position.erase(stack_ids[k]);
      stack_ids.resize(start + 1);
      stack_points.resize(start + 1);
      if (loop.size() >= 3) loops.push_back(std::move(loop));
      continue;
    }
    position[ids[i]] = stack_ids.size();
    stack_ids.push_back(ids[i]);
    stack_points.push_back(points[i]);
  }
  if (stack_points.size() >= 3) loops.push_back(std::move(stack_points));
  return loops;
}

// The vertices of one connected component of a face boundary, skipping halfedges whose twin
// bounds the same face (antennas: both sides belong to the face).
template <typename Circulator>
std::vector<core::Ring> CcbLoops(Circulator first) {
  std::vector<const void*> ids;
  std::vector<core::Vec2> points;
  Circulator c = first;
  do {
    if (c->twin()->face() != c->face()) {
      ids.push_back(&*c->source());
      points.push_back(ToVec(c->source()->point()));
    }
  } while (++c != first);
  return SplitWalk(ids, points);
}

}  // namespace

ArrangementResult BuildArrangement(const std::vector<ArrSegment>& segments) {
  std::vector<Traits::Curve_2> curves;
  curves.reserve(segments.size());
  for (const ArrSegment& s : segments) {
    const Point a(s.a.x(), s.a.y());
    const Point b(s.b.x(), s.b.y());
    if (a == b) continue;
    curves.emplace_back(Segment(a, b), s.chord);
  }
  Arrangement arr;
  CGAL::insert(arr, curves.begin(), curves.end());

  ArrangementResult out;
  std::unordered_map<const void*, int> face_index;  // lookups only; never iterated
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
    if (f->is_unbounded()) continue;
    ArrFace face;
    std::vector<core::Ring> loops = CcbLoops(f->outer_ccb());
    for (auto h = f->inner_ccbs_begin(); h != f->inner_ccbs_end(); ++h) {
      std::vector<core::Ring> inner = CcbLoops(*h);
      loops.insert(loops.end(), inner.begin(), inner.end());
    }
    // The outer ring is the counter-clockwise loop of largest area; clockwise loops are holes.
    int outer = -1;
    double outer_area = 0.0;
    for (size_t i = 0; i < loops.size(); ++i) {
      const double a = core::SignedArea(loops[i]);
      if (a > outer_area) {
        outer_area = a;
        outer = static_cast<int>(i);
      }
    }
    face_index[&*f] = static_cast<int>(out.faces.size());
    if (outer >= 0) {
      face.polygon.outer = loops[static_cast<size_t>(outer)];
      for (size_t i = 0; i < loops.size(); ++i) {
        if (core::SignedArea(loops[i]) < 0.0) face.polygon.holes.push_back(loops[i]);
      }
    }
    out.faces.push_back(std::move(face));
  }
  for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e) {
    const auto& data = e->curve().data();
    if (std::find(data.begin(), data.end(), -1) != data.end()) continue;  // a wall overlaps it
    auto face_of = [&](const auto& face) {
      if (face->is_unbounded()) return -1;
      return face_index.at(&*face);
    };
    for (int chord : data) {
      ArrChordEdge edge;
      edge.chord = chord;
      edge.left = face_of(e->face());
      edge.right = face_of(e->twin()->face());
      edge.p0 = ToVec(e->source()->point());
      edge.p1 = ToVec(e->target()->point());
      out.chord_edges.push_back(edge);
    }
  }
  // Chord ids in increasing order per edge list position keeps output independent of the data
  // container's internal order.
  std::stable_sort(out.chord_edges.begin(), out.chord_edges.end(),
                   [](const ArrChordEdge& x, const ArrChordEdge& y) { return x.chord < y.chord; });
  return out;
}

}  // namespace sketchnav::sketch::dxf
