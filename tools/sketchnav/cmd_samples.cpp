// sketchnav samples: regenerates the sample floor plans under samples/ from the synthetic building
// generator (lib/fixtures, synth.hpp). Flags -> buildings -> rendered files -> atomic writes.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "sketchnav/core/file_io.hpp"
#include "sketchnav/core/format.hpp"
#include "sketchnav/fixtures/synth.hpp"
#include "sketchnav/io/cloud.hpp"
#include "sketchnav/sim/lidar.hpp"

namespace sketchnav::tools {
namespace {

struct SamplesArgs {
  std::string out = "samples";
  double resolution_m = 0.05;
  uint64_t slam_seed = 42;
  std::vector<std::string> only;
};

const char* const kSampleNames[] = {"six-rooms", "narrow-room", "two-floors", "slam-office"};

std::string Join(const std::string& dir, const std::string& name) { return dir + "/" + name; }

// A plan as PNG + map_server YAML (+ DXF), queued into `out`.
core::Status AddRasterPlan(core::OutputSet& out, const std::string& dir, const std::string& stem,
                           const fixtures::SynthRender& render) {
  SKETCHNAV_ASSIGN_OR_RETURN(std::string png, fixtures::EncodeGreyImage(render.image, "png"));
  out.Add(Join(dir, stem + ".png"), std::move(png));
  out.Add(Join(dir, stem + ".yaml"),
          fixtures::MapServerYaml(stem + ".png", render.resolution_m, render.origin_m));
  return core::Status::Ok();
}

std::string Fmt(const char* format, double a, double b = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), format, a, b);
  return buf;
}

// Where the six-rooms sample scan was taken (building frame): in r2, looking towards r3.
constexpr double kScanX = 9.0;
constexpr double kScanY = 7.8;
constexpr double kScanYaw = 0.6;

// A simulated 2D LiDAR scan of `b` from (kScanX, kScanY, kScanYaw), in the sensor frame, with
// two people and a cabinet that the plan does not show; plus a walk from r2 into r3 through their
// door, as poses in the scan's frame (what `sketchnav align locate` reads).
core::Status AddSixRoomsScan(core::OutputSet& out, const std::string& dir,
                             const fixtures::SynthBuilding& b) {
  sim::World world;
  world.walls = fixtures::BuildingWallFaces(b);
  world.floor_z_m = -1.5;  // the sensor flies 1.5 m above the floor, 1.5 m below the ceiling
  world.ceiling_z_m = 1.5;
  world.cylinders = {{core::Vec2(10.5, 6.6), 0.25, -1.5, 0.3},
                     {core::Vec2(4.0, 8.0), 0.25, -1.5, 0.3}};
  world.boxes = {{Eigen::Vector3d(7.2, 9.0, -1.5), Eigen::Vector3d(8.4, 9.5, 0.5)}};
  sim::LidarOptions lidar;
  lidar.outlier_fraction = 0.10;
  lidar.seed = 7;
  SKETCHNAV_ASSIGN_OR_RETURN(sim::Lidar sensor, sim::Lidar::Create(world, lidar));
  const core::Pose3 T_world_sensor{
      Eigen::Vector3d(kScanX, kScanY, 0.0),
      Eigen::Quaterniond(Eigen::AngleAxisd(kScanYaw, Eigen::Vector3d::UnitZ()))};
  io::Cloud cloud;
  cloud.points = sensor.Cast(T_world_sensor).points_sensor;
  out.Add(Join(dir, "scan.pcd"),
          io::EncodeCloud(cloud, io::CloudEncoding::kPcdBinaryCompressed));

  // r2 (space 1) -> door r2-r3 -> r3 (space 2), 0.1 s apart at 1 m/s, in the scan's frame.
  const fixtures::SynthDoor* door = nullptr;
  for (const fixtures::SynthDoor& d : b.doors) {
    if ((d.space_a == 1 && d.space_b == 2) || (d.space_a == 2 && d.space_b == 1)) door = &d;
  }
  if (door == nullptr) return core::InternalError("six-rooms has no r2-r3 door");
  const std::vector<core::Vec2> corners = {b.spaces[1].label_at, 0.5 * (door->p0 + door->p1),
                                           b.spaces[2].label_at};
  const core::Pose2 T_world_cloud{kScanX, kScanY, kScanYaw};
  const core::Pose2 T_cloud_world = T_world_cloud.Inverse();
  std::string csv = "t,x,y,z,yaw\n";
  double t = 0.0;
  for (size_t k = 0; k + 1 < corners.size(); ++k) {
    const core::Vec2 d = corners[k + 1] - corners[k];
    const int steps = static_cast<int>(std::ceil(d.norm() / 0.1));
    const double yaw = core::WrapAngle(std::atan2(d.y(), d.x()) - kScanYaw);
    for (int i = (k == 0 ? 0 : 1); i <= steps; ++i) {
      const core::Vec2 p = T_cloud_world * (corners[k] + d * (static_cast<double>(i) / steps));
      csv += core::FormatFixed(t, 1) + "," + core::FormatFixed(p.x(), 3) + "," +
             core::FormatFixed(p.y(), 3) + ",1.500," + core::FormatFixed(yaw, 4) + "\n";
      t += 0.1;
    }
  }
  out.Add(Join(dir, "walk.csv"), std::move(csv));
  return core::Status::Ok();
}

core::Status MakeSamples(const SamplesArgs& args) {
  if (!(args.resolution_m >= 0.01 && args.resolution_m <= 0.2)) {
    return core::UsageError("--resolution " + Fmt("%g", args.resolution_m) +
                            ": must be in [0.01, 0.2] metres per pixel");
  }
  for (const std::string& name : args.only) {
    bool known = false;
    for (const char* k : kSampleNames) known = known || name == k;
    if (!known) {
      return core::UsageError("--only " + name +
                              ": no such sample; samples are six-rooms, narrow-room, two-floors, "
                              "slam-office");
    }
  }
  auto wanted = [&](const std::string& name) {
    if (args.only.empty()) return true;
    for (const std::string& n : args.only) {
      if (n == name) return true;
    }
    return false;
  };
  const std::string res = Fmt("%g", args.resolution_m * 100.0);
  const std::string how =
      "Made by `sketchnav samples --out samples/` (tools/sketchnav/cmd_samples.cpp, "
      "lib/fixtures/src/synth*.cpp) at " + res + " cm/px.";
  core::OutputSet out;
  std::vector<std::string> dirs;
  std::string index =
      "# Samples\n\nFloor plans generated by `sketchnav samples --out samples/` from the synthetic "
      "building generator (lib/fixtures/include/sketchnav/fixtures/synth.hpp); rerun it to remake "
      "them byte for byte. Raster plans come with a map_server YAML whose origin puts the graph "
      "frame on the building's own coordinates (metres), so the PNG and the DXF of a building give "
      "the same coordinates.\n\n";

  if (wanted("six-rooms")) {
    const std::string dir = Join(args.out, "six-rooms");
    dirs.push_back(dir);
    const fixtures::SynthBuilding b = fixtures::SixRoomsBuilding();
    SKETCHNAV_RETURN_IF_ERROR(
        AddRasterPlan(out, dir, "six-rooms", fixtures::RenderArchitectural(b, args.resolution_m)));
    out.Add(Join(dir, "six-rooms.dxf"), fixtures::WriteBuildingDxf(b));
    SKETCHNAV_RETURN_IF_ERROR(AddSixRoomsScan(out, dir, b));
    out.Add(Join(dir, "README.md"),
            "# six-rooms\n\nA building like docs/method.md's comparative environment: six rooms "
            "r1..r6 (19 m x 10 m, two rows of three; r1 r2 r3 on top, r4 r5 r6 below, "
            "so reading order "
            "gives r1..r6) joined by doors (r1-r4 0.9 m, r2-r5 1.0 m, r3-r6 0.9 m, r2-r3 1.0 m, "
            "r5-r6 none) and passages (r1-r2 1.6 m, r4-r5 1.6 m); start in r3, mission r1 -> r4 -> "
            "r2 -> r5 -> r3 -> r6. Files: six-rooms.png + six-rooms.yaml (architectural drawing, "
            "0.2 m walls) and six-rooms.dxf (the same building, metres, wall outlines on A-WALL, "
            "door arcs on A-DOOR, names on A-ANNO). scan.pcd (PCD binary_compressed) is a simulated "
            "2D LiDAR scan in the sensor's frame (1440 beams over 360 deg, 2 cm noise, 10 % "
            "outliers, lib/sim) taken in r2 at x " + core::FormatFixed(kScanX, 1) + " m, y " +
            core::FormatFixed(kScanY, 1) + " m, yaw " + core::FormatFixed(kScanYaw, 1) +
            " rad of the building frame, so `sketchnav align` should find T_sketch_cloud = that "
            "pose; two people and a cabinet in it are not in the plan (`--changes` finds them). "
            "walk.csv is a walk from r2 through the r2-r3 door into r3, as t,x,y,z,yaw in the "
            "scan's frame, for `sketchnav align locate`. " + how + "\n");
    index += "- `six-rooms/`: six rooms r1..r6 joined by doors and passages, as PNG + YAML and "
             "as DXF (docs/method.md's comparative environment).\n";
  }
  if (wanted("narrow-room")) {
    const std::string dir = Join(args.out, "narrow-room");
    dirs.push_back(dir);
    const fixtures::SynthBuilding b = fixtures::NarrowRoomBuilding();
    SKETCHNAV_RETURN_IF_ERROR(AddRasterPlan(out, dir, "narrow-room",
                                            fixtures::RenderArchitectural(b, args.resolution_m)));
    out.Add(Join(dir, "narrow-room.dxf"), fixtures::WriteBuildingDxf(b));
    out.Add(Join(dir, "README.md"),
            "# narrow-room\n\nOpen space r1 (8 m x 8 m), room r2 (5 m x 8 m) entered through a "
            "0.8 m door from r1 and left through a 1.2 m door into open space r3 (8 m x 8 m); "
            "0.2 m walls. Files: narrow-room.png + narrow-room.yaml, narrow-room.dxf (same "
            "building). " + how + "\n");
    index += "- `narrow-room/`: open r1, room r2 with a 0.8 m entrance and a 1.2 m exit, open r3 "
             "(PNG + YAML, DXF).\n";
  }
  if (wanted("two-floors")) {
    const std::string dir = Join(args.out, "two-floors");
    dirs.push_back(dir);
    const fixtures::SynthBuilding ground = fixtures::TwoFloorsBuilding(0);
    const fixtures::SynthBuilding first = fixtures::TwoFloorsBuilding(1);
    // No tread lines in the raster plans: the stairwell is a plain room there and floors.yaml
    // declares its kind (the DXF draws the treads on A-FLOR-STRS).
    fixtures::ArchStyle style;
    style.stair_treads = false;
    SKETCHNAV_RETURN_IF_ERROR(AddRasterPlan(
        out, dir, "ground", fixtures::RenderArchitectural(ground, args.resolution_m, style)));
    SKETCHNAV_RETURN_IF_ERROR(AddRasterPlan(
        out, dir, "first", fixtures::RenderArchitectural(first, args.resolution_m, style)));
    out.Add(Join(dir, "first.dxf"), fixtures::WriteBuildingDxf(first));
    // The stairwell is at x in [0, 4], y in [7, 12] on both floors (building frame, metres).
    out.Add(Join(dir, "floors.yaml"),
            "# Two floors joined by the stairwell at x 0-4 m, y 7-12 m (formats/floors.md).\n"
            "floors:\n"
            "  - id: ground\n    name: Ground floor\n    elevation: 0.0\n    ceiling: 3.0\n"
            "    flight_height: 1.5\n    offset: [0.0, 0.0, 0.0]\n"
            "    regions:\n      - {at: [2.0, 9.5], kind: stairwell, name: Stairs}\n"
            "  - id: first\n    name: First floor\n    elevation: 3.5\n    ceiling: 3.0\n"
            "    flight_height: 1.5\n    offset: [0.0, 0.0, 0.0]\n"
            "    regions:\n      - {at: [2.0, 9.5], kind: stairwell, name: Stairs}\n");
    out.Add(Join(dir, "README.md"),
            "# two-floors\n\nA 20 m x 12 m office building on two floors joined by a stairwell "
            "(x 0-4 m, y 7-12 m on both). Files: ground.png + ground.yaml, first.png + first.yaml "
            "(also first.dxf, the same first floor as DXF, with stair treads on A-FLOR-STRS; the PNGs "
            "draw no treads), floors.yaml (elevations 0 and 3.5 m, "
            "ceilings 3 m, flight height 1.5 m). Try `sketchnav sketch2graph ground.yaml first.dxf "
            "--floors floors.yaml -o building.graph.json`. " + how + "\n");
    index += "- `two-floors/`: two floors joined by a stairwell, PNG + YAML per floor (first also "
             "as DXF) and floors.yaml.\n";
  }
  if (wanted("slam-office")) {
    const std::string dir = Join(args.out, "slam-office");
    dirs.push_back(dir);
    fixtures::SynthParams params;
    params.layout = fixtures::SynthLayout::kOfficeCorridor;
    params.furniture = true;
    params.rooms_per_side = 5;
    const fixtures::SynthBuilding b = fixtures::GenerateBuilding(params, args.slam_seed);
    const fixtures::SynthRender r = fixtures::RenderSlamMap(b, args.resolution_m, args.slam_seed);
    SKETCHNAV_ASSIGN_OR_RETURN(std::string pgm, fixtures::EncodeGreyImage(r.image, "pgm"));
    out.Add(Join(dir, "slam-office.pgm"), std::move(pgm));
    out.Add(Join(dir, "slam-office.yaml"),
            fixtures::MapServerYaml("slam-office.pgm", r.resolution_m, r.origin_m));
    out.Add(Join(dir, "README.md"),
            "# slam-office\n\nA SLAM-style occupancy map (map_server PGM + YAML: free 254, "
            "occupied 0, unknown 205) of a generated office floor (" +
            std::to_string(b.spaces.size()) +
            " spaces: offices along a corridor) with speckle noise, broken walls (gaps under "
            "0.3 m), unknown space outside and in unexplored pockets, and furniture as occupied "
            "blobs. Generator: GenerateBuilding(office_corridor, furniture, 5 rooms per side, seed " +
            std::to_string(args.slam_seed) + ") + RenderSlamMap. " + how + "\n");
    index += "- `slam-office/`: a SLAM-style occupancy map (PGM + YAML) with noise, unknown space "
             "and furniture.\n";
  }
  if (args.only.empty()) out.Add(Join(args.out, "README.md"), index);
  for (const std::string& d : dirs) {
    std::error_code ec;
    std::filesystem::create_directories(d, ec);
    if (ec) return core::InternalError("cannot create folder " + d + ": " + ec.message());
  }
  SKETCHNAV_RETURN_IF_ERROR(out.Commit());
  for (const std::string& p : out.Paths()) std::printf("wrote %s\n", p.c_str());
  return core::Status::Ok();
}

}  // namespace

void RegisterSamples(CLI::App& app, Outcome& outcome) {
  auto args = std::make_shared<SamplesArgs>();
  CLI::App* cmd = app.add_subcommand(
      "samples",
      "Regenerate the sample floor plans (six-rooms, narrow-room, two-floors, slam-office) from "
      "the synthetic building generator; output is identical on every run.");
  cmd->add_option("--out", args->out, "Folder to write the samples into (one subfolder each)")
      ->capture_default_str();
  cmd->add_option("--resolution", args->resolution_m,
                  "Metres per pixel of the raster plans, in [0.01, 0.2]")
      ->capture_default_str();
  cmd->add_option("--slam-seed", args->slam_seed,
                  "Seed of the slam-office building and its noise")
      ->capture_default_str();
  cmd->add_option("--only", args->only,
                  "Make only these samples (default: all, plus samples/README.md)");
  cmd->callback([args, &outcome]() { outcome.status = MakeSamples(*args); });
}

}  // namespace sketchnav::tools
