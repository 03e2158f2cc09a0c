// Fuzz target, two modes on the six-rooms graph (tests/data/agent):
//
// - Options (any input not starting with byte 0x01): a mission YAML's `agent:` section, then a
//   short flight of an Agent with the options read: odometry that tracks the published
//   trajectory perfectly, a LiDAR-like cloud every other step, a neighbour's positions, a radio
//   that drops out for a second. Every option value that validates must give a stack that runs:
//   Create is ok or BadInput, every Step is ok, and what the agent publishes is finite.
// - Inputs (first byte 0x01): default options, and the rest of the bytes are the steps' inputs,
//   as a log replayed into the agent would give them: times (sometimes going back), odometry,
//   clouds (points anywhere, non-finite ones included), neighbour messages (any sender id,
//   positions, region states mutated from the agent's own: other teams, unknown steps, visits
//   by any id at any time), the radio. Every Step is ok or BadInput, the agent stays usable after
//   a BadInput, and what it publishes is finite.
//
// Options whose cost is work the user asked for (a finer grid, more iterations) are capped here
// so that one input stays below a second: the static grid at 2^20 cells (a finer one is then a
// BadInput from Create, which is also tested), the local map at 2^18 voxels, A* at 2e5
// expansions, the optimiser at 50 iterations, smoothing at 100 sweeps.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "fuzz_util.hpp"
#include "sketchnav/agent/agent.hpp"
#include "sketchnav/graph/io.hpp"
#include "sketchnav/map/region_state.hpp"

namespace {

using namespace sketchnav;

const graph::RegionGraph& SixRooms() {
  static const graph::RegionGraph g = fuzz::ReadSceneGraph(SKETCHNAV_FUZZ_AGENT_GRAPH);
  return g;
}

bool Finite(const core::Vec3& v) { return v.allFinite(); }

// UAV 0 of a team of `num_uavs`, flying r1 then r4.
agent::AgentMission Mission(int num_uavs) {
  agent::AgentMission mission;
  mission.uav = 0;
  mission.num_uavs = num_uavs;
  mission.sequence = {"r1", "r4"};
  return mission;
}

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

// What every step's outputs must satisfy.
void ExpectSaneOutputs(const agent::AgentOutputs& o) {
  fuzz::Expect(Finite(o.command.p_m) && Finite(o.command.v_mps) && Finite(o.command.a_mps2) &&
                   std::isfinite(o.command.yaw_rad),
               "the command is finite");
  fuzz::Expect(o.velocity_ratio >= 0.0 && o.velocity_ratio <= 1.0,
               "the velocity ratio is in [0, 1]");
  fuzz::Expect(o.hover == (o.trace.mode != agent::AgentMode::kFlying),
               "the hover flag is the mode's");
}

// A region state mutated from `base` by the reader: the kinds of messages another UAV, another
// team or a corrupted log could send.
map::MissionState MutatedState(const map::MissionState& base, fuzz::ByteReader& r) {
  map::MissionState m = base;
  const std::uint8_t what = r.U8();
  if (what & 1) m.num_uavs = static_cast<int>(r.U8() % 5) - 1;
  if ((what & 2) && !m.steps.empty()) m.steps.pop_back();
  if (what & 4)
    m.steps.push_back(map::MissionStep{"r" + std::to_string(r.U8() % 8), {}, false, 0.0});
  for (map::MissionStep& st : m.steps) {
    const std::uint8_t op = r.U8();
    if (op & 1) st.completed = !st.completed;
    if (op & 2) st.completed_at_s = r.Value(0.0, 100.0);
    if (op & 4) st.visits[static_cast<int>(r.U8() % 6) - 1] = r.Value(5.0, 10.0);
    if (op & 8) st.region = "r" + std::to_string(r.U8() % 8);
  }
  return m;
}

// Inputs mode (see the file comment).
int FuzzStepInputs(const std::uint8_t* data, std::size_t size) {
  const graph::RegionGraph& g = SixRooms();
  core::Result<agent::Agent> created =
      agent::Agent::Create(g, core::Pose2::Identity(), Mission(3), agent::AgentOptions{});
  fuzz::Expect(created.ok(), "the default agent builds");
  agent::Agent& a = *created;
  fuzz::ByteReader r(data, size);
  const core::Vec2 start = g.FindRegion("r3")->task_point;
  map::MissionState last_state;
  double t = 0.0;
  for (int k = 0; k < 40 && !r.done(); ++k) {
    agent::AgentInputs in;
    const std::uint8_t flags = r.U8();
    t += (flags & 1) ? -0.05 * (r.U8() % 4) : 0.01 * r.U8();
    in.t_s = (flags & 2) ? r.Value(t, 1e3) : t;
    in.odometry.p_m = core::Vec3(r.Value(start.x(), 12.0), r.Value(start.y(), 8.0),
                                 r.Value(a.flight_height_m(), 2.0));
    if (flags & 4) {
      in.odometry.v_mps = core::Vec3(r.Value(0.0, 3.0), r.Value(0.0, 3.0), r.Value(0.0, 1.0));
      in.odometry.a_mps2 = core::Vec3(r.Value(0.0, 4.0), r.Value(0.0, 4.0), r.Value(0.0, 2.0));
    }
    in.odometry.yaw_rad = r.Value(0.0, 4.0);
    if (flags & 8) {
      agent::CloudInput cloud;
      cloud.origin_m = (flags & 16) ? core::Vec3(r.Value(start.x(), 20.0), r.Value(start.y(), 20.0),
                                                 r.Value(1.5, 5.0))
                                    : in.odometry.p_m;
      const int n = r.U8();
      for (int i = 0; i < n; ++i) {
        cloud.points_m.emplace_back(r.Value(start.x(), 10.0), r.Value(start.y(), 10.0),
                                    r.Value(1.5, 1.0));
      }
      in.cloud = std::move(cloud);
    }
    in.radio_up = !(flags & 32);
    const int messages = (flags >> 6) & 3;
    for (int i = 0; i < messages; ++i) {
      agent::NeighbourMessage m;
      const std::uint8_t mf = r.U8();
      m.uav = (mf & 1) ? static_cast<int>(r.U8() % 7) - 2 : 1 + (mf >> 1) % 2;
      if (mf & 4) m.position_m = core::Vec2(r.Value(start.x(), 10.0), r.Value(start.y(), 10.0));
      if ((mf & 8) && !last_state.steps.empty()) m.mission_state = MutatedState(last_state, r);
      in.messages.push_back(std::move(m));
    }
    core::Result<agent::AgentOutputs> out = a.Step(in);
    if (!out.ok()) {
      fuzz::Expect(out.status().code() == core::ErrorCode::kBadInput,
                   "a bad step input is BadInput");
      continue;  // the agent must stay usable
    }
    ExpectSaneOutputs(*out);
    last_state = out->region_states;
    t = std::max(t, in.t_s);
  }
  return 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 0 && data[0] == 0x01) return FuzzStepInputs(data + 1, size - 1);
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
  core::Result<agent::Agent> created =
      agent::Agent::Create(g, core::Pose2::Identity(), Mission(2), options);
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
    ExpectSaneOutputs(o);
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
