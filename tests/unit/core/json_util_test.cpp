#include "sketchnav/core/json_util.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace sketchnav::core {
namespace {

TEST(JsonObjectTest, ReadsTypedFieldsAndRejectsUnknownKeys) {
  const Json j = ParseJson(R"({"a": 1.5, "b": "x", "c": true, "d": [1, 2], "zz": 0})", "t.json").value();
  JsonObject o = JsonObject::Make(j, "root").value();
  EXPECT_DOUBLE_EQ(o.Number("a").value(), 1.5);
  EXPECT_EQ(o.String("b").value(), "x");
  EXPECT_TRUE(o.Bool("c", false).value());
  EXPECT_DOUBLE_EQ(o.Number("missing", 4.0).value(), 4.0);
  EXPECT_TRUE(JsonPoint(*o.Get("d").value(), o.PathOf("d")).value().isApprox(Eigen::Vector2d(1, 2)));
  const Status st = o.Finish();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "root.zz: unknown key");
}

TEST(JsonObjectTest, TypeErrorsNameThePath) {
  const Json j = ParseJson(R"({"a": "1.5"})", "t.json").value();
  JsonObject o = JsonObject::Make(j, "regions[3]").value();
  EXPECT_EQ(o.Number("a").status().message(), "regions[3].a: expected a number");
  EXPECT_EQ(o.Number("b").status().message(), "regions[3].b: missing");
}

TEST(JsonTest, ParseErrorNamesSource) {
  const Result<Json> r = ParseJson("{not json", "g.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().file(), "g.json");
}

TEST(JsonTest, NumberBeyondDoubleIsBadInputNotAnException) {
  // nlohmann throws out_of_range, not parse_error, for this (found by tests/fuzz/graph_fuzz).
  const Result<Json> r = ParseJson(R"({"width_m": 1e999})", "g.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::kBadInput);
  EXPECT_EQ(r.status().file(), "g.json");
  EXPECT_THAT(r.status().message(), ::testing::HasSubstr("number overflow parsing '1e999'"));
}

TEST(YamlMapTest, ReadsAndRejectsUnknownKeys) {
  const YAML::Node n = YAML::Load("resolution: 0.05\nnegate: 0\nimage: map.pgm\norigin: [1, 2, 0]\nextra: 1\n");
  YamlMap m = YamlMap::Make(n, "").value();
  EXPECT_DOUBLE_EQ(m.Number("resolution").value(), 0.05);
  EXPECT_FALSE(m.Bool("negate", true).value());
  EXPECT_EQ(m.String("image").value(), "map.pgm");
  EXPECT_EQ(YamlNumbers(m.Get("origin").value(), "origin").value().size(), 3u);
  EXPECT_EQ(m.Finish().message(), "extra: unknown key");
  EXPECT_EQ(m.Number("free_thresh").status().message(), "free_thresh: missing");
}

TEST(YamlMapTest, NonNumbersAreNamed) {
  const YAML::Node n = YAML::Load("resolution: fast\n");
  YamlMap m = YamlMap::Make(n, "map").value();
  EXPECT_EQ(m.Number("resolution").status().message(),
            "map.resolution: expected a number, got \"fast\"");
}

}  // namespace
}  // namespace sketchnav::core
