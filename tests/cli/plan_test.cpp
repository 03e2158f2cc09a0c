// End-to-end runs of `sketchnav plan` on the six-rooms and two-floors samples: outputs, summary,
// schema conformance, byte-identical reruns, and every bad input (message, exit code, no output).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "sketchnav/core/file_io.hpp"
#include "sketchnav/core/format.hpp"

namespace sketchnav::testing {
namespace {

using ::testing::HasSubstr;

const std::string kSamples = std::string(SKETCHNAV_SOURCE_DIR) + "/samples/";

class PlanRun : public CliTest {
 protected:
  // Region graphs of the samples, made by sketch2graph in the test folder.
  void SixRooms() {
    const RunResult r =
        Run({"sketch2graph", kSamples + "six-rooms/six-rooms.yaml", "-o", "six.graph.json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  void TwoFloors() {
    const RunResult r = Run({"sketch2graph", kSamples + "two-floors/ground.yaml",
                             kSamples + "two-floors/first.yaml", "--floors",
                             kSamples + "two-floors/floors.yaml", "-o", "two.graph.json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  // A failing run: exactly `message` on stderr, `code`, and no file besides the inputs.
  void ExpectFailure(const std::vector<std::string>& args, int code, const std::string& message,
                     const std::vector<std::string>& inputs) {
    const RunResult r = Run(args);
    EXPECT_EQ(r.exit_code, code) << r.out << r.err;
    EXPECT_EQ(r.err, "sketchnav: error: " + message + "\n");
    EXPECT_THAT(NewFiles(inputs), ::testing::IsEmpty());
  }
};

TEST_F(PlanRun, SixRoomsPlanAndPicture) {
  SixRooms();
  const RunResult r = Run({"plan", "--graph", "six.graph.json", "--from", "16.4,7.4", "--to", "r4",
                           "-o", "plan.json", "--png", "plan.png"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_THAT(r.out, HasSubstr("route: r3 -> r2 -> r1 -> r4 (1 legs)\n"));
  EXPECT_THAT(r.out, HasSubstr("goal: task of r4 at (2.48, 2.42), entering through d2\n"));
  EXPECT_THAT(r.out, HasSubstr("length "));
  EXPECT_THAT(r.out, HasSubstr("min clearance "));
  EXPECT_THAT(r.out, HasSubstr("wrote plan.json, plan.png\n"));
  EXPECT_THAT(NewFiles({"six.graph.json"}), ::testing::ElementsAre("plan.json", "plan.png"));
  EXPECT_EQ(ValidateAgainstSchema("plan.schema.json", {Path("plan.json")}), 0);
  const nlohmann::json j = nlohmann::json::parse(Slurp(Path("plan.json")));
  EXPECT_EQ(j["route"]["portals"], nlohmann::json::array({"d3", "d1", "d2"}));
  ASSERT_EQ(j["legs"].size(), 1u);
  const nlohmann::json& leg = j["legs"][0];
  EXPECT_EQ(leg["safety"]["verdict"], "accept");
  EXPECT_EQ(leg["crossings"].size(), 3u);
  // Ends at rest at the start and at the task point, at flight height.
  const nlohmann::json& samples = j["profile"]["samples"];
  ASSERT_GE(samples.size(), 50u);
  EXPECT_EQ(samples.front()[1], 16.4);
  EXPECT_EQ(samples.front()[4], 0.0);
  EXPECT_NEAR(samples.back()[1].get<double>(), 2.475, 1e-6);
  EXPECT_NEAR(samples.back()[3].get<double>(), 1.5, 1e-6);
  EXPECT_NEAR(samples.back()[4].get<double>(), 0.0, 1e-6);
  // The path is longer than the straight line and near the guide's length; speeds up to the
  // limit, never above (time stretched where the penalty J_feas overshot); clearance above the
  // emergency threshold.
  const nlohmann::json& s = j["summary"];
  EXPECT_GT(s["length_m"].get<double>(), (Eigen::Vector2d(16.4, 7.4) - Eigen::Vector2d(2.475, 2.425)).norm());
  EXPECT_NEAR(s["length_m"].get<double>(), leg["guide_length_m"].get<double>(), 1.0);
  EXPECT_LE(s["max_speed_mps"].get<double>(), 1.5);
  EXPECT_LE(s["max_accel_mps2"].get<double>(), 2.0);
  // The written pieces themselves, 200 samples per piece: |v| <= 1.5, |a| <= 2 (1e-9 relative:
  // the check leaves a 1e-9 margin, and coefficients are written at full precision).
  {
    const nlohmann::json& tj = leg["trajectory"];
    double v_peak = 0.0, a_peak = 0.0;
    for (std::size_t i = 0; i < tj["durations_s"].size(); ++i) {
      const double T = tj["durations_s"][i].get<double>();
      const nlohmann::json& c = tj["coefficients"][i];
      for (int n = 0; n <= 200; ++n) {
        const double t = T * n / 200.0;
        Eigen::Vector3d v = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
        for (int k = 1; k < 6; ++k) {
          for (int d = 0; d < 3; ++d) {
            const double ck = c[static_cast<std::size_t>(k)][static_cast<std::size_t>(d)];
            v[d] += k * ck * std::pow(t, k - 1);
            if (k >= 2) a[d] += k * (k - 1) * ck * std::pow(t, k - 2);
          }
        }
        v_peak = std::max(v_peak, v.norm());
        a_peak = std::max(a_peak, a.norm());
      }
    }
    EXPECT_LE(v_peak, 1.5 * (1 + 1e-9));
    EXPECT_LE(a_peak, 2.0 * (1 + 1e-9));
    // The optimum overshot (J_feas is a penalty) and was stretched by k = peak / limit.
    const nlohmann::json& o = leg["optimizer"];
    EXPECT_EQ(o["time_scaled"], true);
    const double k = std::max(o["peak_speed_before_mps"].get<double>() / 1.5,
                              std::sqrt(o["peak_accel_before_mps2"].get<double>() / 2.0));
    EXPECT_NEAR(o["time_scale"].get<double>(), k, 2e-6);  // both rounded to 1e-6
  }
  EXPECT_GE(s["max_speed_mps"].get<double>(), 1.2);
  EXPECT_GE(s["min_clearance_m"].get<double>(), 0.15);
  const std::string png = Slurp(Path("plan.png"));
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST_F(PlanRun, TwoFloorsGoesUpTheStairs) {
  TwoFloors();
  const RunResult r = Run({"plan", "--graph", "two.graph.json", "--from", "18,2,ground", "--to",
                           "r13", "-o", "plan.json", "--png", "plan.png"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("route: r8 -> r5 -> r1 -> r9 -> r12 -> r13 (3 legs)\n"));
  EXPECT_EQ(ValidateAgainstSchema("plan.schema.json", {Path("plan.json")}), 0);
  const nlohmann::json j = nlohmann::json::parse(Slurp(Path("plan.json")));
  ASSERT_EQ(j["legs"].size(), 3u);
  EXPECT_EQ(j["legs"][0]["kind"], "guide");
  EXPECT_EQ(j["legs"][0]["floor"], "ground");
  const nlohmann::json& up = j["legs"][1];
  EXPECT_EQ(up["kind"], "vertical");
  EXPECT_EQ(up["portal"], "s1");
  EXPECT_EQ(up["to_floor"], "first");
  // From the ground's flight height 1.5 m to the first floor's 3.5 + 1.5 m, at one x, y.
  EXPECT_EQ(up["from"][2], 1.5);
  EXPECT_EQ(up["to"][2], 5.0);
  EXPECT_EQ(up["from"][0], up["to"][0]);
  EXPECT_EQ(up["from"][1], up["to"][1]);
  EXPECT_EQ(j["legs"][0]["to"], up["from"]);
  EXPECT_EQ(j["legs"][2]["floor"], "first");
  EXPECT_EQ(j["legs"][2]["from"], up["to"]);
  // Global time runs on across the legs.
  const double t1 = j["legs"][1]["trajectory"]["start_time_s"].get<double>();
  const double t2 = j["legs"][2]["trajectory"]["start_time_s"].get<double>();
  EXPECT_GT(t1, 0.0);
  EXPECT_GT(t2, t1);
  EXPECT_NEAR(j["summary"]["duration_s"].get<double>(),
              j["profile"]["samples"].back()[0].get<double>(), 1e-6);
}

TEST_F(PlanRun, SameInputsGiveTheSameBytes) {
  SixRooms();
  Write("o.yaml", "obstacles:\n  - box: {min: [9.0, 6.6], max: [10.0, 8.4]}\n");
  const std::vector<std::string> args = {"plan", "--graph", "six.graph.json", "--from", "16.4,7.4",
                                         "--to", "r4", "--obstacles", "o.yaml", "-o", "a.json",
                                         "--png", "a.png"};
  ASSERT_EQ(Run(args).exit_code, 0);
  std::vector<std::string> again = args;
  again[10] = "b.json";
  again[12] = "b.png";
  ASSERT_EQ(Run(again).exit_code, 0);
  EXPECT_EQ(Slurp(Path("a.json")), Slurp(Path("b.json")));
  EXPECT_EQ(Slurp(Path("a.png")), Slurp(Path("b.png")));
  // The obstacle changed the plan: it is counted and the guide avoids its box.
  const nlohmann::json j = nlohmann::json::parse(Slurp(Path("a.json")));
  EXPECT_EQ(j["request"]["obstacles"], 1);
  for (const auto& p : j["legs"][0]["guide"]) {
    const double x = p[0].get<double>(), y = p[1].get<double>();
    EXPECT_FALSE(x > 9.0 && x < 10.0 && y > 6.6 && y < 8.4) << x << ", " << y;
  }
}

// An alignment file (formats/alignment.md) whose T_sketch_cloud is a rotation by yaw about z and
// a translation (x, y); graph_sha256 names the graph it was made for.
std::string AlignmentJson(const std::string& graph_sha256, double x, double y, double yaw,
                          double scale = 1.0) {
  const double c = scale * std::cos(yaw), s = scale * std::sin(yaw);
  nlohmann::ordered_json j;
  j["format"] = "sketchnav.alignment";
  j["version"] = 1;
  j["graph"] = {{"file", "six.graph.json"}, {"sha256", graph_sha256}};
  j["cloud"] = {{"file", "scan.xyz"}, {"sha256", graph_sha256}, {"points_input", 10},
                {"points_in_band", 10}, {"points_used", 10}};
  j["floor"] = "f0";
  j["mode"] = scale == 1.0 ? "se2" : "sim2";
  j["options"] = {{"inlier_dist_m", 0.1}, {"voxel_m", 0.05}, {"band_half_m", nullptr},
                  {"init", nullptr}};
  j["search"] = {{"global", true}, {"hypotheses_tried", 1}, {"icp_iterations", 1},
                 {"refine_iterations", 1}};
  nlohmann::ordered_json pose = {{"x_m", x}, {"y_m", y}, {"yaw_rad", yaw},
                                 {"yaw_deg", yaw * 180.0 / M_PI}};
  nlohmann::ordered_json params = {"x_m", "y_m", "yaw_rad"};
  if (scale != 1.0) {
    pose["scale"] = scale;
    params.push_back("scale");
  }
  j["best"] = {{"T_sketch_cloud", {{c, -s, 0.0, x}, {s, c, 0.0, y}, {0.0, 0.0, 1.0, 0.0},
                                   {0.0, 0.0, 0.0, 1.0}}},
               {"pose", pose},
               {"fitness", 0.9},
               {"inlier_rmse_m", 0.01},
               {"covariance", {{"parameters", params}, {"matrix", nlohmann::ordered_json::array()}}}};
  j["degenerate"] = false;
  j["weak_direction"] = nullptr;
  j["ambiguous"] = false;
  j["alternatives"] = nlohmann::ordered_json::array();
  return j.dump(2) + "\n";
}

// --align: the sketch placed in the world (cloud) frame by T_world_sketch = T_sketch_cloud^-1.
// T_sketch_cloud = yaw 90 deg, (20, -3): a sketch point p is at world R(-90) (p - (20, -3)), so
// the start (16.4, 7.4) of the graph-frame plan is the world point (10.4, 3.6) and the task point
// (2.475, 2.425) of r4 is (5.425, 17.525).
TEST_F(PlanRun, WorldFrameFromAnAlignment) {
  SixRooms();
  const std::string sha = core::Sha256Hex(Slurp(Path("six.graph.json")));
  Write("a.align.json", AlignmentJson(sha, 20.0, -3.0, M_PI / 2));
  const RunResult g = Run({"plan", "--graph", "six.graph.json", "--from", "16.4,7.4", "--to",
                           "r4", "-o", "graph.json"});
  ASSERT_EQ(g.exit_code, 0) << g.err;
  const RunResult w = Run({"plan", "--graph", "six.graph.json", "--from", "10.4,3.6", "--to",
                           "r4", "--align", "a.align.json", "-o", "world.json", "--png", "w.png"});
  ASSERT_EQ(w.exit_code, 0) << w.err;
  EXPECT_THAT(w.out, HasSubstr("goal: task of r4 at (5.42, 17.53), entering through d2\n"));
  EXPECT_EQ(ValidateAgainstSchema("plan.schema.json", {Path("world.json"), Path("graph.json")}), 0);
  const nlohmann::json jg = nlohmann::json::parse(Slurp(Path("graph.json")));
  const nlohmann::json jw = nlohmann::json::parse(Slurp(Path("world.json")));
  EXPECT_EQ(jg["frame"]["name"], "graph");
  EXPECT_EQ(jg["frame"]["alignment"], nullptr);
  EXPECT_EQ(jw["frame"]["name"], "world");
  EXPECT_EQ(jw["frame"]["alignment"]["file"], "a.align.json");
  EXPECT_EQ(jw["frame"]["alignment"]["sha256"], core::Sha256Hex(Slurp(Path("a.align.json"))));
  // T_world_sketch = [R(-90) | -R(-90) (20, -3)] = [[0 1 | 3], [-1 0 | 20]].
  const nlohmann::json T = {{0.0, 1.0, 0.0, 3.0}, {-1.0, 0.0, 0.0, 20.0}, {0.0, 0.0, 1.0, 0.0},
                            {0.0, 0.0, 0.0, 1.0}};
  EXPECT_EQ(jw["frame"]["T_world_sketch"], T);
  EXPECT_EQ(jw["frame"]["scale"], 1.0);
  // The same route and goal, in world coordinates; the profile starts at the world start.
  EXPECT_EQ(jw["route"]["regions"], jg["route"]["regions"]);
  EXPECT_EQ(jw["route"]["portals"], jg["route"]["portals"]);
  EXPECT_NEAR(jw["route"]["goal"]["point"][0].get<double>(), 5.425, 1e-6);
  EXPECT_NEAR(jw["route"]["goal"]["point"][1].get<double>(), 17.525, 1e-6);
  const nlohmann::json& s0 = jw["profile"]["samples"].front();
  EXPECT_NEAR(s0[1].get<double>(), 10.4, 1e-6);
  EXPECT_NEAR(s0[2].get<double>(), 3.6, 1e-6);
  const nlohmann::json& s1 = jw["profile"]["samples"].back();
  EXPECT_NEAR(s1[1].get<double>(), 5.425, 1e-6);
  EXPECT_NEAR(s1[2].get<double>(), 17.525, 1e-6);
  // The crossings are the graph-frame door points, moved: d3 at (13.075, 7.475) -> (10.475, 6.925).
  EXPECT_NEAR(jw["legs"][0]["crossings"][0]["point"][0].get<double>(), 10.475, 1e-6);
  EXPECT_NEAR(jw["legs"][0]["crossings"][0]["point"][1].get<double>(), 6.925, 1e-6);
  // The grid is rasterised in the world frame (cells fall differently): lengths agree to 5 cm.
  EXPECT_NEAR(jw["summary"]["length_m"].get<double>(), jg["summary"]["length_m"].get<double>(),
              0.05);
  EXPECT_LE(jw["summary"]["max_speed_mps"].get<double>(), 1.5);
}

// --align with a sim2 alignment (the sketch not drawn to scale): T_sketch_cloud = [s R | t] with
// s = 0.5, yaw 90 deg, t = (20, -3), so a sketch point p is at world 2 R(-90) (p - t): the
// building is twice the size of its sketch. The start (16.4, 7.4) is then (20.8, 7.2), the task
// point of r4 (2.475, 2.425) is (10.85, 35.05) and the crossing of door d3 (13.075, 7.475) is
// (20.95, 13.85).
TEST_F(PlanRun, Sim2AlignmentScalesTheSketchIntoTheWorld) {
  SixRooms();
  const std::string sha = core::Sha256Hex(Slurp(Path("six.graph.json")));
  Write("s.align.json", AlignmentJson(sha, 20.0, -3.0, M_PI / 2, 0.5));
  const RunResult w = Run({"plan", "--graph", "six.graph.json", "--from", "20.8,7.2", "--to",
                           "r4", "--align", "s.align.json", "-o", "world.json", "--png", "w.png"});
  ASSERT_EQ(w.exit_code, 0) << w.err;
  EXPECT_THAT(w.out, HasSubstr("goal: task of r4 at (10.85, 35.05), entering through d2\n"));
  EXPECT_EQ(ValidateAgainstSchema("plan.schema.json", {Path("world.json")}), 0);
  const nlohmann::json jw = nlohmann::json::parse(Slurp(Path("world.json")));
  // T_world_sketch = [R(-90) / s | -R(-90) t / s] = [[0 2 | 6], [-2 0 | 40]].
  const nlohmann::json T = {{0.0, 2.0, 0.0, 6.0}, {-2.0, 0.0, 0.0, 40.0}, {0.0, 0.0, 1.0, 0.0},
                            {0.0, 0.0, 0.0, 1.0}};
  EXPECT_EQ(jw["frame"]["T_world_sketch"], T);
  EXPECT_EQ(jw["frame"]["scale"], 2.0);
  const nlohmann::json& s0 = jw["profile"]["samples"].front();
  EXPECT_NEAR(s0[1].get<double>(), 20.8, 1e-6);
  EXPECT_NEAR(s0[2].get<double>(), 7.2, 1e-6);
  const nlohmann::json& s1 = jw["profile"]["samples"].back();
  EXPECT_NEAR(s1[1].get<double>(), 10.85, 1e-6);
  EXPECT_NEAR(s1[2].get<double>(), 35.05, 1e-6);
  // The guide crosses the (twice as wide) door d3 where the graph-frame guide crosses it, moved,
  // to within a grid cell: the grid is rasterised in the world frame.
  EXPECT_EQ(jw["legs"][0]["crossings"][0]["portal"], "d3");
  EXPECT_NEAR(jw["legs"][0]["crossings"][0]["point"][0].get<double>(), 20.95, 0.05);
  EXPECT_NEAR(jw["legs"][0]["crossings"][0]["point"][1].get<double>(), 13.85, 0.05);
  // Twice the graph-frame route (the UAV's clearance does not scale, so not exactly twice).
  const RunResult g = Run({"plan", "--graph", "six.graph.json", "--from", "16.4,7.4", "--to",
                           "r4", "-o", "graph.json"});
  ASSERT_EQ(g.exit_code, 0) << g.err;
  const nlohmann::json jg = nlohmann::json::parse(Slurp(Path("graph.json")));
  EXPECT_EQ(jw["route"]["portals"], jg["route"]["portals"]);
  EXPECT_NEAR(jw["summary"]["length_m"].get<double>(),
              2.0 * jg["summary"]["length_m"].get<double>(),
              0.05 * jg["summary"]["length_m"].get<double>());
}

TEST_F(PlanRun, BadAlignmentFileFailsWithOneLineAndNoOutput) {
  SixRooms();
  const std::string sha = core::Sha256Hex(Slurp(Path("six.graph.json")));
  std::vector<std::string> in = {"six.graph.json"};
  auto plan = [](const std::string& align) {
    return std::vector<std::string>{"plan", "--graph", "six.graph.json", "--from", "10.4,3.6",
                                    "--to", "r4", "--align", align, "-o", "p.json", "--png",
                                    "p.png"};
  };
  ExpectFailure(plan("missing.json"), 3, "missing.json: cannot open: No such file or directory",
                in);
  Write("plan.json", "{\"format\": \"sketchnav.plan\"}\n");
  in.push_back("plan.json");
  ExpectFailure(plan("plan.json"), 3,
                "plan.json: format: \"sketchnav.plan\" is not \"sketchnav.alignment\"", in);
  Write("other.json", AlignmentJson(std::string(64, '0'), 20.0, -3.0, M_PI / 2));
  in.push_back("other.json");
  ExpectFailure(plan("other.json"), 3,
                "other.json: aligned to another graph (six.graph.json, sha256 000000000000...), "
                "not six.graph.json (sha256 " + sha.substr(0, 12) + "...)",
                in);
}

TEST_F(PlanRun, ObstacleOutsideTheMapIsAWarning) {
  SixRooms();
  // In the graph frame the first box is inside the map and the second 100 m away (as when an
  // obstacles file meant for another frame is given).
  Write("o.yaml",
        "obstacles:\n  - box: {min: [9.0, 6.8], max: [10.0, 8.2]}\n"
        "  - box: {min: [109.0, 106.8], max: [110.0, 108.2]}\n");
  const RunResult r = Run({"plan", "--graph", "six.graph.json", "--from", "16.4,7.4", "--to", "r4",
                           "--obstacles", "o.yaml", "-o", "plan.json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, ::testing::StartsWith(
                         "sketchnav: warning: o.yaml: obstacles[1] covers no cell of floor f0's "
                         "map (x "));
  EXPECT_THAT(r.err, ::testing::EndsWith(" m) and has no effect\n"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_THAT(r.out, HasSubstr("wrote plan.json\n"));
}

TEST_F(PlanRun, InvalidGraphIsRefusedAsAlignRefusesIt) {
  SixRooms();
  // The first door's width made negative: reading checks types only, so the file reads, but it
  // breaks a rule of formats/region_graph.md, which `plan` checks as `align` does.
  std::string text = Slurp(Path("six.graph.json"));
  const std::size_t at = text.find("\"width_m\": ");
  ASSERT_NE(at, std::string::npos);
  const std::size_t end = text.find_first_of(",\n}", at);
  text.replace(at, end - at, "\"width_m\": -1.0");
  Write("bad.graph.json", text);
  const RunResult r = Run({"plan", "--graph", "bad.graph.json", "--from", "16.4,7.4", "--to",
                           "r4", "-o", "p.json", "--png", "p.png"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, ::testing::StartsWith(
                         "sketchnav: error: bad.graph.json: invalid region graph (1 error; first: "
                         "portals[0] "));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_THAT(NewFiles({"six.graph.json", "bad.graph.json"}), ::testing::IsEmpty());
}

// --resolution sets the planning grid's cell size: a coarser grid plans the same route with fewer
// A* expansions, and plan.json records the size.
TEST_F(PlanRun, ResolutionSetsThePlanningGrid) {
  SixRooms();
  auto plan = [&](const std::string& out, const std::vector<std::string>& extra) {
    std::vector<std::string> a = {
        "plan", "--graph", "six.graph.json", "--from", "16.4,7.4", "--to", "r4", "-o", out};
    a.insert(a.end(), extra.begin(), extra.end());
    const RunResult r = Run(a);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_THAT(r.out, HasSubstr("route: r3 -> r2 -> r1 -> r4 (1 legs)\n"));
    EXPECT_EQ(ValidateAgainstSchema("plan.schema.json", {Path(out)}), 0);
    return nlohmann::json::parse(Slurp(Path(out)));
  };
  const nlohmann::json fine = plan("fine.json", {});
  const nlohmann::json coarse = plan("coarse.json", {"--resolution", "0.1"});
  EXPECT_EQ(fine["request"]["resolution_m"], 0.05);
  EXPECT_EQ(coarse["request"]["resolution_m"], 0.1);
  const std::int64_t fine_expansions = fine["legs"][0]["astar"]["expansions"];
  const std::int64_t coarse_expansions = coarse["legs"][0]["astar"]["expansions"];
  EXPECT_LT(coarse_expansions, fine_expansions / 2);
  EXPECT_NEAR(coarse["summary"]["length_m"].get<double>(),
              fine["summary"]["length_m"].get<double>(), 0.5);
  // The grid cap is a flag too; the default grid of this floor (396 x 216 cells) fits.
  plan("capped.json", {"--max-cells", "85536"});
}

// A floor whose grid at the default resolution exceeds --max-cells is planned at the finest
// resolution that fits, with one warning naming it; --resolution given keeps the error (see
// BadInputsFailWithOneLineAndNoOutput).
TEST_F(PlanRun, FloorTooLargeForTheCapIsPlannedCoarserWithAWarning) {
  SixRooms();
  const RunResult r = Run({"plan", "--graph", "six.graph.json", "--from", "16.4,7.4", "--to", "r4",
                           "--max-cells", "20000", "-o", "p.json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("route: r3 -> r2 -> r1 -> r4 (1 legs)\n"));
  // 396 x 216 cells at 0.05 m; at 0.104 m the grid is 191 x 104 = 19864 cells (0.103 m: 20200).
  EXPECT_EQ(r.err,
            "sketchnav: warning: floor f0 needs a grid of 396 x 216 cells at the default "
            "resolution 0.05 m, more than --max-cells 20000: planning at 0.104 m (--resolution "
            "sets the resolution; a larger --max-cells keeps 0.05 m)\n");
  const nlohmann::json j = nlohmann::json::parse(Slurp(Path("p.json")));
  EXPECT_EQ(j["request"]["resolution_m"], 0.104);
  EXPECT_EQ(ValidateAgainstSchema("plan.schema.json", {Path("p.json")}), 0);
}

// Cells wider than half the narrowest door: the plan is made, with a warning naming the door.
TEST_F(PlanRun, CellsWiderThanHalfTheNarrowestDoorAreWarnedAbout) {
  SixRooms();
  const nlohmann::json graph = nlohmann::json::parse(Slurp(Path("six.graph.json")));
  double narrowest = 1e9;
  std::string id;
  for (const auto& p : graph["portals"]) {
    if (p["kind"] == "door" || p["kind"] == "opening") {
      if (p["width_m"].get<double>() < narrowest) {
        narrowest = p["width_m"].get<double>();
        id = p["id"].get<std::string>();
      }
    }
  }
  ASSERT_FALSE(id.empty());
  auto run = [&](const std::string& resolution) {
    return Run({"plan", "--graph", "six.graph.json", "--from", "16.4,7.4", "--to", "r4",
                "--resolution", resolution, "-o", "p.json"});
  };
  const RunResult fine = run("0.1");
  ASSERT_EQ(fine.exit_code, 0) << fine.err;
  EXPECT_EQ(fine.err, "");
  const RunResult coarse = run("0.5");
  ASSERT_EQ(coarse.exit_code, 0) << coarse.err;
  EXPECT_EQ(coarse.err, "sketchnav: warning: --resolution 0.5 m leaves portal " + id + " (" +
                            sketchnav::core::FormatNumber(narrowest) +
                            " m wide, the narrowest) fewer than 2 cells across: the grid may close "
                            "or open it by rasterisation alone (--resolution " +
                            sketchnav::core::FormatNumber(narrowest / 2) + " or finer keeps it)\n");
}

TEST_F(PlanRun, BadInputsFailWithOneLineAndNoOutput) {
  SixRooms();
  const std::vector<std::string> in = {"six.graph.json"};
  auto plan = [](const std::string& from, const std::string& to,
                 const std::vector<std::string>& extra = {}) {
    std::vector<std::string> a = {"plan", "--graph", "six.graph.json", "--from", from,
                                  "--to", to,      "-o",    "p.json",         "--png", "p.png"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  ExpectFailure(plan("16.4,x", "r4"), 2, "--from \"16.4,x\": expected x,y or x,y,floor (metres)",
                in);
  ExpectFailure(plan("16.4", "r4"), 2, "--from \"16.4\": expected x,y or x,y,floor (metres)", in);
  ExpectFailure(plan("6.1,5", "r4"), 3,
                "--from: start (6.1, 5) on floor f0 is in a wall or obstacle, or closer to one "
                "than the UAV's radius",
                in);
  ExpectFailure(plan("16.4,7.4,f1", "r4"), 3,
                "--from: floor \"f1\" is not in six.graph.json (floors: f0)", in);
  ExpectFailure(plan("16.4,7.4", "r9"), 3,
                "--to: region \"r9\": no such region; regions are r1, r2, r3, r4, r5, r6", in);
  Write("bad.yaml", "obstacles:\n  - circle: {center: [4.0, 7.5], radius: -0.5}\n");
  ExpectFailure(plan("16.4,7.4", "r4", {"--obstacles", "bad.yaml"}), 3,
                "bad.yaml: obstacles[0].circle.radius: -0.5 must be > 0", {"six.graph.json", "bad.yaml"});
  Write("typo.yaml", "obstacles:\n  - {box: {min: [1, 1], max: [2, 2]}, flor: f0}\n");
  const RunResult typo = Run(plan("16.4,7.4", "r4", {"--obstacles", "typo.yaml"}));
  EXPECT_EQ(typo.exit_code, 3);
  EXPECT_THAT(typo.err, HasSubstr("typo.yaml"));
  EXPECT_THAT(typo.err, HasSubstr("obstacles[0].flor"));
  // A box across the door of r3 (its only ways out are d3 and d5 -> r6, a dead end): unreachable
  // is "infeasible", exit 4.
  Write("wall.yaml", "obstacles:\n  - box: {min: [12.5, 6.0], max: [13.6, 9.0]}\n");
  ExpectFailure(plan("16.4,7.4", "r4", {"--obstacles", "wall.yaml"}), 4,
                "cannot reach r4: no entrance of region r4: portal d2: not reachable from the "
                "start; portal d6: not reachable from the start",
                {"six.graph.json", "bad.yaml", "typo.yaml", "wall.yaml"});
  ExpectFailure(plan("16.4,7.4", "r4", {"--dt", "0"}), 2, "--dt: dt_s = 0: must be > 0 and finite",
                {"six.graph.json", "bad.yaml", "typo.yaml", "wall.yaml"});
  const std::vector<std::string> all_in = {"six.graph.json", "bad.yaml", "typo.yaml", "wall.yaml"};
  ExpectFailure(plan("16.4,7.4", "r4", {"--resolution", "0"}), 2,
                "--resolution: resolution_m = 0: must be > 0 and finite", all_in);
  ExpectFailure(plan("16.4,7.4", "r4", {"--resolution", "-0.05"}), 2,
                "--resolution: resolution_m = -0.05: must be > 0 and finite", all_in);
  ExpectFailure(plan("16.4,7.4", "r4", {"--max-cells", "0"}), 2,
                "--max-cells: max_cells = 0: must be in [1, 2^31 - 1]", all_in);
  // With --resolution given, a grid over --max-cells is refused (without it, coarsened: below).
  ExpectFailure(plan("16.4,7.4", "r4", {"--resolution", "0.05", "--max-cells", "85535"}), 3,
                "floor 'f0': grid of 396 x 216 cells at resolution_m = 0.05 exceeds max_cells = "
                "85535 (is the graph in metres? else coarsen the resolution)",
                all_in);
  EXPECT_THAT(NewFiles({"six.graph.json", "bad.yaml", "typo.yaml", "wall.yaml"}),
              ::testing::IsEmpty());
}

}  // namespace
}  // namespace sketchnav::testing
