#include "sketchnav/align/alignment_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "common/schema_check.hpp"
#include "common/temp_dir.hpp"
#include "sketchnav/core/file_io.hpp"

namespace sketchnav::align {
namespace {

using sketchnav::testing::ValidateAgainstSchema;
using sketchnav::testing::TempDir;

const std::string kShaA(64, 'a');
const std::string kShaB(64, 'b');

AlignmentEstimate Estimate(double x, double y, double yaw, double scale, int n) {
  AlignmentEstimate e;
  e.x_m = x;
  e.y_m = y;
  e.yaw_rad = yaw;
  e.scale = scale;
  e.T_sketch_cloud = PoseMatrix(x, y, 0.0, yaw, scale);
  e.fitness = 0.912345678901;
  e.inlier_rmse_m = 0.0123456789;
  e.covariance = Eigen::MatrixXd::Identity(n, n) * 1.234567890123e-7;
  e.covariance(0, 1) = e.covariance(1, 0) = -3.3e-9;
  return e;
}

AlignmentRecord Sim2Record() {
  AlignmentRecord r;
  r.graph = {"building.graph.json", kShaA};
  r.cloud = {"scan.pcd", kShaB};
  r.band_half_m = 0.25;
  r.result.mode = AlignMode::kSim2;
  r.result.floor = "f0";
  r.result.best = Estimate(1.25, -2.5, 0.3, 1.03, 4);
  r.result.alternatives.push_back(Estimate(7.0, 3.0, 0.3 + M_PI - 2 * M_PI, 1.0, 4));
  r.result.ambiguous = true;
  r.result.evidence_z = 1.23456789;
  r.result.degenerate = true;
  r.result.weak_direction = Eigen::Vector3d(0.6, 0.8, 0.0);
  r.result.global_search = true;
  r.result.hypotheses_tried = 5;
  r.result.icp_iterations = 12;
  r.result.refine_iterations = 30;
  r.result.points_input = 20000;
  r.result.points_in_band = 15000;
  r.result.points_used = 4000;
  return r;
}

TEST(AlignmentIoTest, RoundTripIsByteStable) {
  const AlignmentRecord rec = Sim2Record();
  const std::string text = WriteAlignmentJson(rec);
  const core::Result<core::Json> j = core::ParseJson(text, "a.json");
  ASSERT_TRUE(j.ok()) << j.status().ToString();
  const core::Result<AlignmentRecord> back = AlignmentFromJson(j.value(), "a.json");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(WriteAlignmentJson(back.value()), text);
  const AlignmentResult& r = back->result;
  EXPECT_EQ(r.mode, AlignMode::kSim2);
  EXPECT_EQ(r.floor, "f0");
  EXPECT_DOUBLE_EQ(r.best.scale, 1.03);
  EXPECT_DOUBLE_EQ(r.best.fitness, 0.912345679);  // rounded to 1e-9
  EXPECT_DOUBLE_EQ(r.best.inlier_rmse_m, 0.012346);  // rounded to 1e-6 m
  EXPECT_DOUBLE_EQ(r.best.covariance(0, 0), 1.23456789e-7);  // 9 significant digits
  EXPECT_DOUBLE_EQ(r.best.covariance(1, 0), -3.3e-9);
  ASSERT_EQ(r.alternatives.size(), 1u);
  EXPECT_TRUE(r.ambiguous);
  ASSERT_TRUE(r.evidence_z.has_value());
  EXPECT_DOUBLE_EQ(*r.evidence_z, 1.234568);  // rounded to 1e-6
  EXPECT_TRUE(r.degenerate);
  EXPECT_DOUBLE_EQ(r.weak_direction.y(), 0.8);
  EXPECT_EQ(r.points_used, 4000u);
  EXPECT_EQ(back->graph.sha256, kShaA);
  ASSERT_TRUE(back->band_half_m.has_value());
  EXPECT_DOUBLE_EQ(*back->band_half_m, 0.25);
  EXPECT_FALSE(back->init.has_value());
}

TEST(AlignmentIoTest, Se2HasNoScaleAndNoZ) {
  AlignmentRecord rec;
  rec.graph = {"g", kShaA};
  rec.cloud = {"c", kShaB};
  rec.init = core::Pose2{1.0, 2.0, 0.5};
  rec.result.floor = "f0";
  rec.result.best = Estimate(1.0, 2.0, 0.5, 1.0, 3);
  const core::Json j = AlignmentToJson(rec);
  EXPECT_FALSE(j["best"]["pose"].contains("scale"));
  EXPECT_FALSE(j["best"]["pose"].contains("z_m"));
  EXPECT_EQ(j["best"]["covariance"]["parameters"], core::Json({"x_m", "y_m", "yaw_rad"}));
  EXPECT_TRUE(j["weak_direction"].is_null());
  EXPECT_DOUBLE_EQ(j["options"]["init"]["yaw_rad"].get<double>(), 0.5);
  const core::Result<AlignmentRecord> back = AlignmentFromJson(j, "");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->result.best.covariance.rows(), 3);
}

TEST(AlignmentIoTest, PoseMatrixKnownAnswer) {
  const Eigen::Matrix4d T = PoseMatrix(1.0, 2.0, 3.0, M_PI / 2, 2.0);
  const Eigen::Vector4d p = T * Eigen::Vector4d(1.0, 0.0, 5.0, 1.0);
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.y(), 4.0, 1e-12);
  EXPECT_NEAR(p.z(), 8.0, 1e-12);
}

TEST(AlignmentIoTest, RoundSignificant) {
  EXPECT_DOUBLE_EQ(RoundSignificant(1.23456789012e-7, 9), 1.23456789e-7);
  EXPECT_DOUBLE_EQ(RoundSignificant(-98765.4321, 3), -98800.0);
  EXPECT_EQ(std::signbit(RoundSignificant(-0.0, 9)), false);
  EXPECT_DOUBLE_EQ(RoundSignificant(0.0, 9), 0.0);
}

// The reader's message for `mutate` applied to a valid document.
template <typename F>
std::string ErrorOf(F mutate) {
  core::Json j = AlignmentToJson(Sim2Record());
  mutate(j);
  const core::Result<AlignmentRecord> r = AlignmentFromJson(j, "a.json");
  return r.ok() ? std::string("ok") : r.status().ToString();
}

TEST(AlignmentIoTest, BadDocumentsAreNamed) {
  EXPECT_EQ(ErrorOf([](core::Json& j) { j["format"] = "sketchnav.region_graph"; }),
            "a.json: format: \"sketchnav.region_graph\" is not \"sketchnav.alignment\"");
  EXPECT_EQ(ErrorOf([](core::Json& j) { j["version"] = 2; }),
            "a.json: version: 2 is not supported (this build reads 1)");
  EXPECT_EQ(ErrorOf([](core::Json& j) { j["best"]["colour"] = 1; }),
            "a.json: best.colour: unknown key");
  EXPECT_EQ(ErrorOf([](core::Json& j) { j["graph"]["sha256"] = "abc"; }),
            "a.json: graph.sha256 = \"abc\": expected 64 lowercase hex digits");
  EXPECT_EQ(ErrorOf([](core::Json& j) { j["mode"] = "se3"; }),
            "a.json: mode: \"se3\" is not one of se2, sim2, xyz-yaw");
  EXPECT_EQ(ErrorOf([](core::Json& j) { j["best"]["T_sketch_cloud"][0][3] = 1.5; }),
            "a.json: best.T_sketch_cloud: disagrees with best.pose by 0.25 (limit 1e-05)");
  EXPECT_EQ(ErrorOf([](core::Json& j) { j["best"]["T_sketch_cloud"].erase(3); }),
            "a.json: best.T_sketch_cloud: expected 4 rows of 4 numbers");
  EXPECT_EQ(ErrorOf([](core::Json& j) { j["alternatives"][0]["fitness"] = 1.5; }),
            "a.json: alternatives[0].fitness = 1.5: must be in [0, 1]");
  EXPECT_EQ(ErrorOf([](core::Json& j) { j["best"]["pose"]["scale"] = 0; }),
            "a.json: best.pose.scale = 0: must be > 0");
  EXPECT_EQ(ErrorOf([](core::Json& j) { j["best"]["covariance"]["matrix"].erase(0); }),
            "a.json: best.covariance.matrix: expected [] or 4 rows of 4 numbers");
  EXPECT_EQ(ErrorOf([](core::Json& j) { j["weak_direction"] = nullptr; }),
            "a.json: weak_direction: expected [x, y, z] when degenerate is true");
  EXPECT_EQ(ErrorOf([](core::Json& j) { j.erase("ambiguous"); }),
            "a.json: ambiguous: missing");
  EXPECT_EQ(ErrorOf([](core::Json& j) { j["evidence_z"] = "high"; }),
            "a.json: evidence_z: expected a finite number or null");
  // Files written before evidence_z was recorded (and a null one) still read.
  EXPECT_EQ(ErrorOf([](core::Json& j) { j.erase("evidence_z"); }), "ok");
  EXPECT_EQ(ErrorOf([](core::Json& j) { j["evidence_z"] = nullptr; }), "ok");
  EXPECT_EQ(ErrorOf([](core::Json& j) { j["cloud"]["points_used"] = -1; }),
            "a.json: cloud.points_used = -1: must be >= 0");
}

TEST(AlignmentIoTest, ReadAlignmentFileNamesTheFile) {
  TempDir dir;
  const std::string path = dir.Write("x.align.json", "{\"format\": 3}");
  const core::Result<AlignmentRecord> r = ReadAlignmentFile(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().ToString(), path + ": format: expected a string");
  EXPECT_FALSE(ReadAlignmentFile(dir.File("missing.json")).ok());
}

TEST(AlignmentSchemaTest, WrittenFilesValidateAndBadOnesDoNot) {
  TempDir dir;
  const std::string good = dir.File("good.align.json");
  ASSERT_TRUE(core::WriteFileAtomic(good, WriteAlignmentJson(Sim2Record())).ok());
  EXPECT_EQ(ValidateAgainstSchema("alignment.schema.json", {good}), 0);
  core::Json j = AlignmentToJson(Sim2Record());
  j["best"]["pose"].erase("scale");  // sim2 needs a scale
  const std::string bad = dir.File("bad.align.json");
  ASSERT_TRUE(core::WriteFileAtomic(bad, core::DumpJson(j)).ok());
  EXPECT_EQ(ValidateAgainstSchema("alignment.schema.json", {bad}), 1);
}

}  // namespace
}  // namespace sketchnav::align
