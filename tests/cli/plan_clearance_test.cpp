// Clearances that `sketchnav plan` reports are true to the plan's pixels: on an occupancy grid of
// a building rotated by 25 degrees (so region polygons are simplified diagonals that cut door
// jambs), with table legs of one pixel and a cabinet, sketch2graph then plan through two doors;
// every profile sample's clearance is compared with its distance to the nearest occupied pixel,
// computed here from the pixels themselves.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_util.hpp"

namespace sketchnav::testing {
namespace {

constexpr double kRes = 0.05;
constexpr int kCols = 340;
constexpr int kRows = 280;
constexpr double kYaw = 25.0 * M_PI / 180.0;
const Eigen::Vector2d kOffset(4.5, 0.8);  // the building's origin in the map frame

// The map frame point of building point b.
Eigen::Vector2d ToMap(const Eigen::Vector2d& b) {
  return kOffset + Eigen::Vector2d(std::cos(kYaw) * b.x() - std::sin(kYaw) * b.y(),
                                   std::sin(kYaw) * b.x() + std::cos(kYaw) * b.y());
}

// 0 free, 1 occupied, 2 unknown, of building point b: a 12 x 8 m floor with a corridor (y < 2)
// and three rooms, 0.15 m walls, 0.9 m doors from the corridor into each room, four table legs
// in the middle room and a cabinet in the last one; outside unknown.
int BuildingCell(const Eigen::Vector2d& b) {
  const double x = b.x();
  const double y = b.y();
  if (x < 0.0 || x > 12.0 || y < 0.0 || y > 8.0) return 2;
  const double t = 0.15;
  if (x < t || x > 12.0 - t || y < t || y > 8.0 - t) return 1;
  const bool door = (x > 1.5 && x < 2.4) || (x > 5.5 && x < 6.4) || (x > 9.5 && x < 10.4);
  if (y >= 2.0 && y <= 2.0 + t && !door) return 1;
  if (y > 2.0 && ((x >= 4.0 && x <= 4.0 + t) || (x >= 8.0 && x <= 8.0 + t))) return 1;
  return 0;
}

struct Map {
  std::vector<int> cell;  // row-major, row 0 at the top
  int at(int r, int c) const { return cell[static_cast<std::size_t>(r) * kCols + c]; }
};

// `door_leg`: also a one-pixel obstacle in the middle of the second door.
Map MakeMap(bool door_leg = false) {
  Map m;
  m.cell.resize(static_cast<std::size_t>(kRows) * kCols);
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kCols; ++c) {
      const Eigen::Vector2d w((c + 0.5) * kRes, (kRows - 1 - r + 0.5) * kRes);
      const Eigen::Vector2d d = w - kOffset;
      const Eigen::Vector2d b(std::cos(kYaw) * d.x() + std::sin(kYaw) * d.y(),
                              -std::sin(kYaw) * d.x() + std::cos(kYaw) * d.y());
      m.cell[static_cast<std::size_t>(r) * kCols + c] = BuildingCell(b);
    }
  }
  auto set = [&m](const Eigen::Vector2d& b) {
    const Eigen::Vector2d w = ToMap(b);
    const int c = static_cast<int>(std::floor(w.x() / kRes));
    const int r = kRows - 1 - static_cast<int>(std::floor(w.y() / kRes));
    m.cell[static_cast<std::size_t>(r) * kCols + c] = 1;
  };
  for (const Eigen::Vector2d& leg : {Eigen::Vector2d(5.2, 4.4), Eigen::Vector2d(6.8, 4.4),
                                     Eigen::Vector2d(5.2, 5.6), Eigen::Vector2d(6.8, 5.6)}) {
    set(leg);
  }
  if (door_leg) set({5.95, 2.07});
  for (double x = 10.6; x <= 11.2; x += 0.02) {
    for (double y = 5.0; y <= 5.4; y += 0.02) set({x, y});
  }
  return m;
}

std::string Pgm(const Map& m) {
  std::string s = "P5\n" + std::to_string(kCols) + " " + std::to_string(kRows) + "\n255\n";
  for (const int v : m.cell) s.push_back(static_cast<char>(v == 0 ? 254 : v == 1 ? 0 : 205));
  return s;
}

// Distance (m) from map point p to the nearest occupied pixel (its square), by brute force.
double TrueClearance(const Map& m, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kCols; ++c) {
      if (m.at(r, c) != 1) continue;
      const double x0 = c * kRes;
      const double y0 = (kRows - 1 - r) * kRes;
      const double dx = std::max({x0 - p.x(), 0.0, p.x() - (x0 + kRes)});
      const double dy = std::max({y0 - p.y(), 0.0, p.y() - (y0 + kRes)});
      best = std::min(best, std::hypot(dx, dy));
    }
  }
  return best;
}

class PlanClearance : public CliTest {};

TEST_F(PlanClearance, ReportedClearancesAreTrueToTheOccupiedPixels) {
  const Map map = MakeMap();
  Write("rotated.pgm", Pgm(map));
  Write("rotated.yaml",
        "image: rotated.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const RunResult s = Run({"sketch2graph", "rotated.yaml", "-o", "g.json"});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const nlohmann::json g = nlohmann::json::parse(Slurp(Path("g.json")));

  // Every wall point lies on an occupied pixel (its centre, or within the pixel).
  int wall_points = 0;
  for (const auto& w : g["walls"]) {
    for (const auto& p : w["points"]) {
      const int c = static_cast<int>(std::floor(p[0].get<double>() / kRes));
      const int r = kRows - 1 - static_cast<int>(std::floor(p[1].get<double>() / kRes));
      ASSERT_TRUE(r >= 0 && r < kRows && c >= 0 && c < kCols);
      EXPECT_EQ(map.at(r, c), 1) << p.dump();
      ++wall_points;
    }
  }
  EXPECT_GT(wall_points, 100);

  // From the first room through the corridor into the last: the region whose task point is
  // nearest the last room's middle.
  const Eigen::Vector2d from = ToMap({2.0, 5.0});
  const Eigen::Vector2d goal = ToMap({10.0, 6.5});
  std::string to;
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& r : g["regions"]) {
    const Eigen::Vector2d t(r["task_point"][0].get<double>(), r["task_point"][1].get<double>());
    if ((t - goal).norm() < nearest) {
      nearest = (t - goal).norm();
      to = r["id"].get<std::string>();
    }
  }
  ASSERT_LT(nearest, 2.0);
  const RunResult p = Run({"plan", "--graph", "g.json", "--from",
                           std::to_string(from.x()) + "," + std::to_string(from.y()), "--to", to,
                           "-o", "plan.json"});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const nlohmann::json plan = nlohmann::json::parse(Slurp(Path("plan.json")));
  ASSERT_GE(plan["route"]["portals"].size(), 2u);

  double true_min = std::numeric_limits<double>::infinity();
  double wall_min = std::numeric_limits<double>::infinity();
  for (const auto& row : plan["profile"]["samples"]) {
    const Eigen::Vector2d q(row[1].get<double>(), row[2].get<double>());
    const double z = row[3].get<double>();
    const double truth = std::min({TrueClearance(map, q), z, 3.0 - z});
    true_min = std::min(true_min, truth);
    ASSERT_FALSE(row[6].is_null());
    ASSERT_FALSE(row[7].is_null());
    const double grid = row[6].get<double>();
    const double wall = row[7].get<double>();
    wall_min = std::min(wall_min, wall);
    // The grid's field is within a cell of the truth; the walls run through the boundary pixels'
    // centres, so they are at least as far as the pixels and at most one pixel farther.
    EXPECT_LE(grid, truth + kRes) << q.transpose();
    EXPECT_GE(wall, truth - 1e-6) << q.transpose();
    EXPECT_LE(wall, truth + kRes) << q.transpose();
  }
  EXPECT_EQ(plan["summary"]["min_wall_clearance_m"].get<double>(), wall_min);
  // The trajectory keeps the emergency clearance (0.15 m) from the pixels, less one cell.
  EXPECT_GE(true_min, 0.15 - kRes);
}

// An obstacle in a doorway is kept (the map shows it) and said: one warning naming the portal.
TEST_F(PlanClearance, ObstacleInADoorwayIsWarnedAbout) {
  Write("rotated.pgm", Pgm(MakeMap(true)));
  Write("rotated.yaml",
        "image: rotated.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const RunResult s = Run({"sketch2graph", "rotated.yaml", "-o", "g.json"});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_THAT(s.err, ::testing::MatchesRegex(
                         ".*warning: 1 of [0-9]+ portals have occupied pixels across their "
                         "opening \\(d[0-9]+\\): plans treat them as obstacles.*"));
  Write("rotated.pgm", Pgm(MakeMap(false)));
  const RunResult without = Run({"sketch2graph", "rotated.yaml", "-o", "g2.json"});
  ASSERT_EQ(without.exit_code, 0) << without.err;
  EXPECT_EQ(without.err.find("across their opening"), std::string::npos) << without.err;
}

}  // namespace
}  // namespace sketchnav::testing
