#include "common/temp_dir.hpp"
#include "sketchnav/sketch/synth.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "sketchnav/core/file_io.hpp"
#include "sketchnav/graph/naming.hpp"
#include "sketchnav/sketch/score.hpp"

namespace sketchnav::sketch {
namespace {

using core::Vec2;

const SynthLayout kLayouts[] = {SynthLayout::kOfficeCorridor,   SynthLayout::kOpenHall,
                                SynthLayout::kLShaped,          SynthLayout::kHallWithSideRooms,
                                SynthLayout::kStairwellOffices, SynthLayout::kNonConvex,
                                SynthLayout::kOfficeFloor};

using sketchnav::testing::TempDir;

// Every space reachable from space 0 through doors.
bool AllConnected(const SynthBuilding& b) {
  std::vector<bool> seen(b.spaces.size(), false);
  seen[0] = true;
  bool changed = true;
  while (changed) {
    changed = false;
    for (const SynthDoor& d : b.doors) {
      if (d.space_a < 0 || d.space_b < 0) continue;
      if (seen[d.space_a] != seen[d.space_b]) {
        seen[d.space_a] = seen[d.space_b] = true;
        changed = true;
      }
    }
  }
  for (bool s : seen) {
    if (!s) return false;
  }
  return true;
}

TEST(SynthParams, DefaultOptionsAreValid) { EXPECT_TRUE(SynthParams{}.Validate().ok()); }

TEST(SynthParams, BadValuesNameFieldValueAndRule) {
  SynthParams p;
  p.wall_thickness_m = 0.7;
  EXPECT_EQ(p.Validate().message(),
            "SynthParams.wall_thickness_m = 0.7: must be 0 (random) or in [0.05, 0.5]");
  p = SynthParams{};
  p.door_width_min_m = 1.5;
  EXPECT_EQ(p.Validate().message(),
            "SynthParams.door_width_min_m = 1.5: must be in [0.6, door_width_max_m]");
  p = SynthParams{};
  p.wings = 0;
  EXPECT_EQ(p.Validate().message(), "SynthParams.wings = 0: must be in [1, 50]");
  p = SynthParams{};
  p.furniture_fill = 0.5;
  EXPECT_EQ(p.Validate().message(), "SynthParams.furniture_fill = 0.5: must be in [0, 0.3]");
}

TEST(OffsetOrthogonalRing, SquareAndLShapeKnownAnswers) {
  const core::Ring square = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  const core::Ring in = OffsetOrthogonalRing(square, -0.5);
  ASSERT_EQ(in.size(), 4u);
  EXPECT_NEAR(core::SignedArea(in), 9.0, 1e-12);
  EXPECT_NEAR(in[0].x(), 0.5, 1e-12);
  EXPECT_NEAR(in[0].y(), 0.5, 1e-12);
  // L: 4 x 4 minus the 2 x 2 upper-right square; area 12. Grown by 0.1: perimeter 16.
  const core::Ring l = {{0, 0}, {4, 0}, {4, 2}, {2, 2}, {2, 4}, {0, 4}};
  const core::Ring out = OffsetOrthogonalRing(l, 0.1);
  // Area grows by perimeter * d + (convex - reflex corners) * d^2 = 1.6 + 4 * 0.01.
  EXPECT_NEAR(core::SignedArea(out), 12.0 + 1.6 + 0.04, 1e-9);
  EXPECT_NEAR(out[3].x(), 2.1, 1e-12);  // the reflex corner moves inward-diagonally
  EXPECT_NEAR(out[3].y(), 2.1, 1e-12);
}

TEST(GenerateBuilding, EveryLayoutIsConsistent) {
  for (SynthLayout layout : kLayouts) {
    for (uint64_t seed = 1; seed <= 6; ++seed) {
      SCOPED_TRACE(std::string(ToString(layout)) + " seed " + std::to_string(seed));
      SynthParams p;
      p.layout = layout;
      p.furniture = seed % 2 == 0;
      p.wall_furniture = seed % 4 == 0;
      const SynthBuilding b = GenerateBuilding(p, seed);
      ASSERT_GE(b.spaces.size(), 3u);
      // Centre rings tile the footprint.
      double sum = 0.0;
      for (const SynthSpace& s : b.spaces) {
        EXPECT_TRUE(core::IsSimple(s.centre_ring));
        EXPECT_GT(core::SignedArea(s.outline), 4.0);
        EXPECT_TRUE(core::RingContains(s.outline, s.label_at));
        sum += core::SignedArea(s.centre_ring);
      }
      EXPECT_NEAR(sum, core::SignedArea(b.footprint), 1e-6);
      EXPECT_TRUE(AllConnected(b));
      // Each door lies on the wall between its two spaces and has the stated width.
      for (const SynthDoor& d : b.doors) {
        EXPECT_NEAR((d.p1 - d.p0).norm(), d.width_m, 1e-9);
        const Vec2 mid = 0.5 * (d.p0 + d.p1);
        const Vec2 n = (d.p1 - d.p0).normalized();
        const Vec2 left(-n.y(), n.x());
        const double probe = 0.5 * b.wall_thickness_m + 0.05;
        for (int space : {d.space_a, d.space_b}) {
          const bool on_left = space >= 0 && core::RingContains(b.spaces[space].outline, mid + probe * left);
          const bool on_right = space >= 0 && core::RingContains(b.spaces[space].outline, mid - probe * left);
          if (space >= 0) {
            EXPECT_TRUE(on_left || on_right) << "door at " << mid.transpose();
          }
        }
      }
      for (const SynthFurniture& f : b.furniture) {
        EXPECT_TRUE(core::RingContains(b.spaces[f.space].outline, f.centre));
      }
    }
  }
}

// The office-floor set: one corridor lined with many offices, doors to it at least 0.2 m
// narrower than the corridor, wide openings (1.5-3 m) between rooms, and in the furnished maps
// furniture against the walls.
TEST(OfficeFloorTestSet, CorridorsLinedWithOfficesAndWideOpenings) {
  const std::vector<SynthCase> set = OfficeFloorTestSet();
  ASSERT_GE(set.size(), 12u);
  for (const SynthCase& c : set) {
    SCOPED_TRACE(c.name);
    const SynthBuilding b = GenerateBuilding(c.params, c.seed);
    ASSERT_EQ(b.spaces[0].kind, graph::RegionKind::kCorridor);
    EXPECT_GE(b.spaces.size(), 15u);
    const core::Box2 corridor = core::BoundingBox(b.spaces[0].outline);
    const double corridor_width =
        std::min(corridor.max.x() - corridor.min.x(), corridor.max.y() - corridor.min.y());
    int wide = 0;
    for (const SynthDoor& d : b.doors) {
      if (d.space_a == 0 || d.space_b == 0) {
        EXPECT_LE(d.width_m, corridor_width - 0.2 + 1e-9);
      } else if (d.space_a > 0 && d.space_b > 0 && d.passage) {
        EXPECT_GE(d.width_m, 1.5 - 1e-9);
        EXPECT_LE(d.width_m, 3.0 + 1e-9);
        ++wide;
      }
    }
    EXPECT_GE(wide, 1);
    if (!c.params.furniture) continue;
    int against = 0;
    for (const SynthFurniture& f : b.furniture) {
      const core::Box2 room = core::BoundingBox(b.spaces[f.space].outline);
      const Vec2 lo = f.centre - f.half_extent_m, hi = f.centre + f.half_extent_m;
      if (std::abs(lo.x() - room.min.x()) < 1e-6 || std::abs(hi.x() - room.max.x()) < 1e-6 ||
          std::abs(lo.y() - room.min.y()) < 1e-6 || std::abs(hi.y() - room.max.y()) < 1e-6) {
        ++against;
      }
    }
    EXPECT_GE(against, 10);
  }
}

TEST(GenerateBuilding, SameSeedSameBuildingOtherSeedOther) {
  SynthParams p;
  p.layout = SynthLayout::kLShaped;
  const SynthBuilding a = GenerateBuilding(p, 11);
  const SynthBuilding b = GenerateBuilding(p, 11);
  const SynthBuilding c = GenerateBuilding(p, 12);
  EXPECT_EQ(WriteBuildingDxf(a), WriteBuildingDxf(b));
  EXPECT_NE(WriteBuildingDxf(a), WriteBuildingDxf(c));
}

TEST(RenderArchitectural, SameSeedIdenticalImagesAndLabels) {
  SynthParams p;
  p.layout = SynthLayout::kOpenHall;
  p.furniture = true;
  const SynthRender a = RenderArchitectural(GenerateBuilding(p, 5), 0.05);
  const SynthRender b = RenderArchitectural(GenerateBuilding(p, 5), 0.05);
  EXPECT_EQ(a.image.pixels, b.image.pixels);
  EXPECT_EQ(a.labels.pixels, b.labels.pixels);
  EXPECT_EQ(EncodeGreyImage(a.image, "png").value(), EncodeGreyImage(b.image, "png").value());
}

TEST(RenderSlamMap, SameSeedIdenticalOtherSeedDifferentNoise) {
  SynthParams p;
  p.furniture = true;
  const SynthBuilding building = GenerateBuilding(p, 3);
  const SynthRender a = RenderSlamMap(building, 0.05, 9);
  const SynthRender b = RenderSlamMap(building, 0.05, 9);
  const SynthRender c = RenderSlamMap(building, 0.05, 10);
  EXPECT_EQ(a.image.pixels, b.image.pixels);
  EXPECT_EQ(a.labels.pixels, b.labels.pixels);
  EXPECT_NE(a.image.pixels, c.image.pixels);
  // Only the three occupancy values.
  std::set<int> values(a.image.pixels.begin(), a.image.pixels.end());
  EXPECT_EQ(values, (std::set<int>{0, 205, 254}));
}

// Ground truth: each space's label covers its free area (pixel count ~ area / res^2, less
// pillars), sits on white pixels of a drawing without symbols, is 0 in door openings, and the
// label point carries the space's label.
TEST(RenderArchitectural, LabelsMatchSpaces) {
  for (bool thick : {true, false}) {
    SCOPED_TRACE(thick ? "thick walls" : "thin walls");
    SynthParams p;
    p.layout = SynthLayout::kOpenHall;
    p.wall_thickness_m = 0.2;
    const SynthBuilding b = GenerateBuilding(p, 21);
    ArchStyle style;
    style.thick_walls = thick;
    style.door_arcs = false;
    style.text = false;
    style.dimensions = false;
    style.stair_treads = false;
    const double res = 0.05;
    const SynthRender r = RenderArchitectural(b, res, style);
    ASSERT_EQ(r.labels.width, r.image.width);
    ASSERT_EQ(r.labels.height, r.image.height);
    std::vector<int64_t> count(b.spaces.size() + 1, 0);
    for (size_t i = 0; i < r.labels.pixels.size(); ++i) {
      const uint16_t l = r.labels.pixels[i];
      ASSERT_LE(l, b.spaces.size());
      ++count[l];
      if (l != 0) {
        ASSERT_EQ(r.image.pixels[i], 255) << "labelled pixel " << i << " is not free";
      }
    }
    auto pixel = [&](const Vec2& p_m) {
      const int col = static_cast<int>(std::floor((p_m.x() - r.origin_m.x()) / res));
      const int row = r.image.height - 1 - static_cast<int>(std::floor((p_m.y() - r.origin_m.y()) / res));
      return std::make_pair(col, row);
    };
    for (size_t k = 0; k < b.spaces.size(); ++k) {
      double area = core::SignedArea(thick ? b.spaces[k].outline : b.spaces[k].centre_ring);
      for (const SynthPillar& pl : b.pillars) {
        if (pl.space == static_cast<int>(k)) {
          area -= pl.round ? M_PI * pl.half_size_m * pl.half_size_m
                           : 4.0 * pl.half_size_m * pl.half_size_m;
        }
      }
      const double pixels = static_cast<double>(count[k + 1]) * res * res;
      // Thick: exact up to boundary pixels (1 px of perimeter). Thin: the 2 px wall lines take
      // about one pixel along the perimeter.
      const double perimeter = core::Perimeter(b.spaces[k].outline);
      EXPECT_NEAR(pixels, area, (thick ? 0.6 : 1.6) * perimeter * res) << b.spaces[k].name;
      const auto [col, row] = pixel(b.spaces[k].label_at);
      EXPECT_EQ(r.labels.at(col, row), k + 1);
    }
    for (const SynthDoor& d : b.doors) {
      const auto [col, row] = pixel(0.5 * (d.p0 + d.p1));
      EXPECT_EQ(r.labels.at(col, row), 0) << "door openings are labelled 0";
      EXPECT_EQ(r.image.at(col, row), 255) << "door openings are open";
    }
    // The ground truth scores perfectly against itself.
    const SegmentationScore s = ScoreSegmentation(r.labels, r.labels);
    EXPECT_EQ(s.gt_rooms, static_cast<int>(b.spaces.size()));
    EXPECT_DOUBLE_EQ(s.recall, 1.0);
  }
}

TEST(RenderSlamMap, LabelsSitOnFreeOrClutter) {
  SynthParams p;
  p.layout = SynthLayout::kHallWithSideRooms;
  p.furniture = true;
  const SynthBuilding b = GenerateBuilding(p, 4);
  SlamStyle style;
  style.unexplored_pockets = 3;
  const SynthRender r = RenderSlamMap(b, 0.05, 4, style);
  int64_t labelled = 0, free = 0, unknown_labelled = 0;
  for (size_t i = 0; i < r.labels.pixels.size(); ++i) {
    if (r.labels.pixels[i] == 0) continue;
    ++labelled;
    if (r.image.pixels[i] == 254) ++free;
    if (r.image.pixels[i] == 205) ++unknown_labelled;
  }
  // Labelled pixels are free except furniture, speckle and misregistered faces (a few %);
  // unexplored pockets are 0 in the ground truth.
  EXPECT_GT(static_cast<double>(free) / labelled, 0.85);
  EXPECT_LT(static_cast<double>(unknown_labelled) / labelled, 0.001);
}

TEST(EncodeGreyImage, PngAndPgmRoundTripHeaderAndBadFormat) {
  GreyImage img;
  img.width = 3;
  img.height = 2;
  img.pixels = {0, 100, 200, 255, 254, 205};
  const std::string pgm = EncodeGreyImage(img, "pgm").value();
  EXPECT_EQ(pgm.substr(0, 2), "P5");
  EXPECT_EQ(pgm.substr(pgm.size() - 6), std::string("\x00\x64\xc8\xff\xfe\xcd", 6));
  const std::string png = EncodeGreyImage(img, "png").value();
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_EQ(EncodeGreyImage(img, "gif").status().message(),
            "EncodeGreyImage: format = \"gif\": must be png or pgm");
}

TEST(MapServerYaml, KnownText) {
  EXPECT_EQ(MapServerYaml("a.png", 0.05, Vec2(-2.0, -1.5)),
            "image: a.png\nresolution: 0.05\norigin: [-2, -1.5, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
}

// The sample buildings are named as intended by sketchnav's stable naming (reading order by task
// point, 1 m row tolerance): a graph with the label points as task points gets r1..r6 in order of
// the spaces' names.
TEST(FixedBuildings, SixRoomsReadsR1ToR6AndNarrowRoomHasItsDoors) {
  const SynthBuilding six = SixRoomsBuilding();
  graph::RegionGraph g;
  g.floors.push_back({});
  g.floors[0].id = "f0";
  for (size_t i = 0; i < six.spaces.size(); ++i) {
    graph::Region r;
    r.id = "tmp" + std::to_string(i);
    r.name = six.spaces[i].name;
    r.floor = "f0";
    r.polygon.outer = six.spaces[i].outline;
    // The task point the pipelines place: the pole of inaccessibility of the free area.
    r.task_point = six.spaces[i].label_at;
    g.regions.push_back(r);
  }
  graph::AssignStableIds(g);
  ASSERT_EQ(g.regions.size(), 6u);
  for (size_t i = 0; i < 6; ++i) EXPECT_EQ(g.regions[i].name, "r" + std::to_string(i + 1));
  EXPECT_TRUE(AllConnected(six));

  const SynthBuilding narrow = NarrowRoomBuilding();
  ASSERT_EQ(narrow.doors.size(), 2u);
  EXPECT_DOUBLE_EQ(narrow.doors[0].width_m, 0.8);
  EXPECT_DOUBLE_EQ(narrow.doors[1].width_m, 1.2);

  // Both floors of two-floors have the stairwell at the same place.
  const SynthBuilding f0 = TwoFloorsBuilding(0), f1 = TwoFloorsBuilding(1);
  EXPECT_EQ(f0.spaces[1].centre_ring, f1.spaces[1].centre_ring);
  EXPECT_EQ(f0.spaces[1].kind, graph::RegionKind::kStairwell);
  EXPECT_TRUE(AllConnected(f0));
  EXPECT_TRUE(AllConnected(f1));
}

TEST(QualityTestSet, TwelveOrMoreVariedMaps) {
  const std::vector<SynthCase> set = QualityTestSet();
  EXPECT_GE(set.size(), 12u);
  std::set<std::string> names;
  int slam = 0, clutter = 0;
  std::set<SynthLayout> layouts;
  for (const SynthCase& c : set) {
    names.insert(c.name);
    slam += c.slam;
    clutter += c.clutter;
    layouts.insert(c.params.layout);
  }
  EXPECT_EQ(names.size(), set.size());
  EXPECT_GE(slam, 4);
  EXPECT_GE(static_cast<int>(set.size()) - slam, 4);
  EXPECT_GE(clutter, 3);
  EXPECT_EQ(layouts.size(), 6u);
}

// The DXF writer's output is read by an independent reader (python3-ezdxf).
TEST(WriteBuildingDxf, EzdxfReadsItWithTheExpectedEntities) {
  TempDir tmp;
  SynthParams p;
  p.layout = SynthLayout::kStairwellOffices;
  p.furniture = true;
  const SynthBuilding b = GenerateBuilding(p, 2);
  int arcs = 0;
  for (const SynthDoor& d : b.doors) arcs += d.passage ? 0 : 1;
  for (bool centre : {false, true}) {
    for (bool mm : {false, true}) {
      SCOPED_TRACE(std::string(centre ? "centre lines" : "outlines") + (mm ? " mm" : " m"));
      DxfWriteOptions o;
      o.centre_lines = centre;
      o.millimetres = mm;
      const std::string path = tmp.File("plan.dxf");
      ASSERT_TRUE(core::WriteFileAtomic(path, WriteBuildingDxf(b, o)).ok());
      const std::string out = tmp.File("out.txt");
      const std::string cmd =
          "/usr/bin/python3 -c \"import ezdxf,sys; d=ezdxf.readfile(sys.argv[1]); m=d.modelspace(); "
          "q=lambda s: len(m.query(s)); "
          "print(d.header['\\$INSUNITS'], q('*[layer==\\\"A-WALL\\\"]')>0, q('ARC[layer==\\\"A-DOOR\\\"]'), "
          "q('TEXT[layer==\\\"A-ANNO\\\"]'), q('*[layer==\\\"A-FLOR-STRS\\\"]')>0)\" " +
          path + " > " + out + " 2>&1";
      ASSERT_EQ(std::system(cmd.c_str()), 0) << core::ReadFile(out).value();
      const std::string expected = std::to_string(mm ? 4 : 6) + " True " + std::to_string(arcs) +
                                   " " + std::to_string(b.spaces.size()) + " True\n";
      EXPECT_EQ(core::ReadFile(out).value(), expected);
    }
  }
}

}  // namespace
}  // namespace sketchnav::sketch
