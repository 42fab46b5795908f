// File: render_set_test.cc
//
// gaia-tool render-set (tools/render_set_command.h) and its list format (tools/render_set.h):
// each image is bit-identical to `gaia-tool render` of the same seed, params and orbit;
// renders.json carries the camera, the head transform and the landmarks (rest points shared by
// one identity, the jaw moving the lower lip, 2D points the camera's projection of the 3D ones,
// inside the image); malformed lists are refused naming the entry and the key.
#include "tools/render_set.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/io/camera_json.h"
#include "core/render/camera.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;
using nlohmann::json;

std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void WriteFile(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

TEST(RenderSet, MatchesRenderAndRecordsCameraAndLandmarks) {
  const auto dir = ScratchDir();
  WriteFile(dir / "set.json", R"([
    {"name": "a", "seed": 5},
    {"name": "b", "seed": 5, "params": {"jaw_pose": [0.3, 0, 0], "expr": [0, 1.0]}, "yaw": 0.3, "pitch": -0.1},
    {"name": "c", "seed": 5, "params": {"rotation": [0, 0.4, 0], "shape": [1.5, 0, 0, 1]}}])");
  WriteFile(dir / "b.json", R"({"jaw_pose": [0.3, 0, 0], "expr": [0, 1.0]})");
  const std::string flags = " --resolution 96 --uv-resolution 64";
  CommandResult r = RunTool("render-set " + (dir / "set.json").string() + flags + " --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunTool("render --seed 5 --params " + (dir / "b.json").string() + " --yaw 0.3 --pitch -0.1" + flags +
              " --out " + (dir / "b.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(ReadFile(dir / "out" / "b.png"), ReadFile(dir / "b.png"));

  const json doc = json::parse(ReadFile(dir / "out" / "renders.json"));
  ASSERT_EQ(doc["renders"].size(), 3u);
  const json& a = doc["renders"][0];
  const json& b = doc["renders"][1];
  const json& c = doc["renders"][2];
  EXPECT_EQ(b["name"], "b");
  EXPECT_EQ(b["image"], "b.png");
  EXPECT_EQ(a["landmarks_rest"], b["landmarks_rest"]);  // one identity (its β: the seed's own)
  EXPECT_GT(c["landmarks_rest"][16][0].get<double>(), a["landmarks_rest"][16][0].get<double>() + 0.002);  // same seed, β0 added: wider
  // The jaw lowers the inner lower lip (66) against the rest pose; the rotation turns the head.
  EXPECT_LT(b["landmarks"][66][1].get<double>(), a["landmarks"][66][1].get<double>() - 0.005);
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(a["head_to_world"][i].get<double>(), i % 5 == 0 ? 1.0 : 0.0, 1e-6) << i;
  EXPECT_NEAR(c["head_to_world"][2].get<double>(), std::sin(0.4), 1e-5);

  absl::StatusOr<Camera> camera = ParseCameraJson(b["camera"].dump());
  ASSERT_TRUE(camera.ok()) << camera.status();
  EXPECT_EQ(camera->width, 96);
  for (int i = 0; i < 68; ++i) {
    const json& p = b["landmarks"][i];
    const Vec3d w(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    const Vec3d q = camera->rotation() * w + camera->translation();
    const double u = camera->fx * q.x() / q.z() + camera->cx, v = camera->fy * q.y() / q.z() + camera->cy;
    EXPECT_NEAR(b["landmarks_2d"][i][0].get<double>(), u, 1e-6) << i;
    EXPECT_NEAR(b["landmarks_2d"][i][1].get<double>(), v, 1e-6) << i;
    EXPECT_GT(u, 0);
    EXPECT_LT(u, 96);
    EXPECT_GT(v, 0);
    EXPECT_LT(v, 96);
  }
}

TEST(RenderSet, ParsesDefaultsAndEveryKey) {
  absl::StatusOr<std::vector<RenderSetEntry>> set =
      ParseRenderSet(R"([{"name": "x"}, {"name": "y.z-1+2", "seed": 18446744073709551615, "params": {"eyelids": [1, 0.5]},
                         "yaw": -6.28, "pitch": 1}])");
  ASSERT_TRUE(set.ok()) << set.status();
  ASSERT_EQ(set->size(), 2u);
  EXPECT_EQ((*set)[0].seed, 0u);
  EXPECT_EQ((*set)[0].yaw, 0.0);
  EXPECT_EQ((*set)[1].seed, 18446744073709551615ull);
  EXPECT_EQ((*set)[1].params.eyelids[1], 0.5f);
  EXPECT_EQ((*set)[1].yaw, -6.28);
  EXPECT_TRUE(ParseRenderSet("[]").ok());
}

TEST(RenderSet, MalformedListsNameTheEntryAndKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"{}", "render set: expected a JSON array"},
      {"[1", "render set: malformed JSON"},
      {"[3]", "render set[0]: expected an object"},
      {R"([{"seed": 1}])", "render set[0].name: missing"},
      {R"([{"name": "a/b"}])", "render set[0].name: expected 1-100 characters"},
      {R"([{"name": ".."}])", "render set[0].name"},
      {R"([{"name": "a"}, {"name": "a"}])", "render set[1].name: 'a' is used twice"},
      {R"([{"name": "a", "seed": -1}])", "render set[0].seed: expected an integer"},
      {R"([{"name": "a", "seed": 1.5}])", "render set[0].seed"},
      {R"([{"name": "a", "yaw": 7}])", "render set[0].yaw: 7, must be finite with |value| ≤ 2π"},
      {R"([{"name": "a", "pitch": "up"}])", "render set[0].pitch: expected a number"},
      {R"([{"name": "a", "params": {"jaw_pose": [1]}}])", "render set[0].params: jaw_pose"},
      {R"([{"name": "a", "colour": 1}])", "render set[0].colour: unknown key"},
  };
  for (const auto& [text, want] : cases) {
    absl::Status s = ParseRenderSet(text).status();
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << text;
    EXPECT_THAT(std::string(s.message()), HasSubstr(want)) << text;
  }
}

TEST(RenderSet, CommandErrorsNameTheFlagOrEntry) {
  const auto dir = ScratchDir();
  std::string expr = "0";
  for (int i = 0; i < 100; ++i) expr += ",0";  // 101 components: the head has 100
  WriteFile(dir / "long.json", R"([{"name": "a", "params": {"expr": [)" + expr + "]}}]");
  CommandResult r = RunTool("render-set " + (dir / "long.json").string() + " --out " + (dir / "o").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("render set[0].params: expr"));
  WriteFile(dir / "bad.json", R"([{"name": "a"}, {"name": "b", "params": {"shape": [1, 2]}, "yaw": 9}])");
  r = RunTool("render-set " + (dir / "bad.json").string() + " --out " + (dir / "o").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("render set[1].yaw: 9"));
  r = RunTool("render-set " + (dir / "missing.json").string() + " --out " + (dir / "o").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("missing.json"));
  r = RunTool("render-set --out " + (dir / "o").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("render-set: expected exactly one SET.json argument"));
  r = RunTool("render-set " + (dir / "bad.json").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("--out is required"));
}

}  // namespace
}  // namespace gaia
