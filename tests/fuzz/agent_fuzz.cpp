// Fuzz target: a mission YAML's `agent:` section, then a short flight of an Agent with the options
// read, on the six-rooms graph (tests/data/agent): odometry that tracks the published trajectory
// perfectly, a LiDAR-like cloud every other step, a neighbour's positions, a radio that drops
// out for a second. Every option value that validates must give a stack that runs: Create is ok
// or BadInput, every Step is ok, and what the agent publishes is finite.
//
// Options whose cost is work the user asked for (a finer grid, more iterations) are capped here
// so that one input stays below a second: the static grid at 2^20 cells (a finer one is then a
// BadInput from Create, which is also tested), the local map at 2^18 voxels, A* at 2e5
// expansions, the optimiser at 50 iterations, smoothing at 100 sweeps.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_util.hpp"
#include "sketchnav/agent/agent.hpp"
#include "sketchnav/graph/io.hpp"

namespace {

using namespace sketchnav;

const graph::RegionGraph& SixRooms() {
  static const graph::RegionGraph g = [] {
    core::Result<graph::RegionGraph> r = graph::ReadGraphFile(SKETCHNAV_FUZZ_AGENT_GRAPH);
    if (!r.ok()) {
      std::fprintf(stderr, "fuzz harness: %s\n", r.status().ToString().c_str());
      std::abort();
    }
    return std::move(r).value();
  }();
  return g;
}

bool Finite(const core::Vec3& v) { return v.allFinite(); }

// Points on the faces of a vertical box [x0, x1] x [y0, y1] x [1.2, 1.8] m every 0.1 m.
std::vector<Eigen::Vector3d> BoxPoints(double x0, double x1, double y0, double y1) {
  std::vector<Eigen::Vector3d> pts;
  for (double z = 1.2; z <= 1.8 + 1e-9; z += 0.2) {
    for (double x = x0; x <= x1 + 1e-9; x += 0.1) {
      pts.emplace_back(x, y0, z);
      pts.emplace_back(x, y1, z);
    }
    for (double y = y0; y <= y1 + 1e-9; y += 0.1) {
      pts.emplace_back(x0, y, z);
      pts.emplace_back(x1, y, z);
    }
  }
  return pts;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::WriteInput(fuzz::Bytes(data, size), "mission.yaml");
  core::Result<agent::AgentOptions> read = agent::LoadAgentOptionsFile(path);
  if (!read.ok()) return 0;
  agent::AgentOptions options = *read;
  fuzz::Expect(options.Validate().ok(), "options read are valid");
  options.structural.max_cells = std::min<std::int64_t>(options.structural.max_cells, 1 << 20);
  const double voxels = static_cast<double>(options.local_map.size_xy) * options.local_map.size_xy *
                        options.local_map.size_z;
  if (voxels > (1 << 18)) return 0;
  if (options.astar.max_expansions == 0 || options.astar.max_expansions > 200000) {
    options.astar.max_expansions = 200000;
  }
  options.optimizer.max_iterations = std::min(options.optimizer.max_iterations, 50);
  options.smooth.iterations = std::min(options.smooth.iterations, 100);
  fuzz::Expect(options.Validate().ok(), "the harness's caps keep the options valid");

  const graph::RegionGraph& g = SixRooms();
  agent::AgentMission mission;
  mission.uav = 0;
  mission.num_uavs = 2;
  mission.sequence = {"r1", "r4"};
  core::Result<agent::Agent> created =
      agent::Agent::Create(g, core::Pose2::Identity(), mission, options);
  if (!created.ok()) {
    fuzz::Expect(created.status().code() == core::ErrorCode::kBadInput,
                 "Create fails only with BadInput");
    return 0;
  }
  agent::Agent& a = *created;

  const core::Vec2 start = g.FindRegion("r3")->task_point;
  agent::Odometry odo;
  odo.p_m = core::Vec3(start.x(), start.y(), a.flight_height_m());
  const std::vector<Eigen::Vector3d> box =
      BoxPoints(start.x() + 1.0, start.x() + 1.4, start.y() - 0.2, start.y() + 0.2);
  constexpr double kDt = 0.1;
  for (int k = 0; k < 40; ++k) {
    agent::AgentInputs in;
    in.t_s = k * kDt;
    in.odometry = odo;
    if (k % 2 == 0) in.cloud = agent::CloudInput{odo.p_m, box};
    in.radio_up = k < 20 || k >= 30;
    if (k % 5 == 0) {
      agent::NeighbourMessage m;
      m.uav = 1;
      m.position_m = start + core::Vec2(-1.0, 0.5 + 0.05 * k);
      in.messages.push_back(m);
    }
    core::Result<agent::AgentOutputs> out = a.Step(in);
    if (!out.ok()) std::fprintf(stderr, "%s\n", out.status().ToString().c_str());
    fuzz::Expect(out.ok(), "every Step on valid inputs is ok");
    const agent::AgentOutputs& o = *out;
    fuzz::Expect(Finite(o.command.p_m) && Finite(o.command.v_mps) && Finite(o.command.a_mps2) &&
                     std::isfinite(o.command.yaw_rad),
                 "the command is finite");
    fuzz::Expect(o.velocity_ratio >= 0.0 && o.velocity_ratio <= 1.0,
                 "the velocity ratio is in [0, 1]");
    fuzz::Expect(o.hover == (o.trace.mode != agent::AgentMode::kFlying),
                 "the hover flag is the mode's");
    if (o.mission_done) break;
    const double tn = (k + 1) * kDt;
    if (!o.hover && o.trajectory.num_pieces() > 0) {
      odo.p_m = o.trajectory.Evaluate(tn - o.trajectory_t0_s, 0);
      odo.v_mps = o.trajectory.Evaluate(tn - o.trajectory_t0_s, 1);
      odo.a_mps2 = o.trajectory.Evaluate(tn - o.trajectory_t0_s, 2);
    } else {
      odo.p_m = o.command.p_m;
      odo.v_mps = core::Vec3::Zero();
      odo.a_mps2 = core::Vec3::Zero();
    }
    odo.yaw_rad = o.command.yaw_rad;
  }
  return 0;
}
