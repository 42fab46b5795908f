// The camera JSON form (core/io/camera_json.h): exact round trip, the documented layout, every
// error names its key, files are read through the I/O seam and errors name the path.
#include "core/io/camera_json.h"

#include <filesystem>
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

TEST(CameraJson, RoundTripIsExact) {
  Camera cam = OrbitCamera(
      {.yaw = 0.1, .pitch = -0.3, .radius = 2.7, .target = Vec3d(0.1, 1.0 / 3.0, -0.7)}, 640, 480);
  cam.fx = 1234.5678901234567;
  cam.cy = 240.1;
  const std::string text = CameraToJson(cam);
  const absl::StatusOr<Camera> back = ParseCameraJson(text);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->width, cam.width);
  EXPECT_EQ(back->height, cam.height);
  EXPECT_EQ(back->fx, cam.fx);
  EXPECT_EQ(back->fy, cam.fy);
  EXPECT_EQ(back->cx, cam.cx);
  EXPECT_EQ(back->cy, cam.cy);
  EXPECT_EQ(back->camera_from_world, cam.camera_from_world);
  EXPECT_EQ(CameraToJson(*back), text);
}

TEST(CameraJson, WritesTheDocumentedForm) {
  const Camera cam = OrbitCamera({}, 4, 2);
  const nlohmann::json doc = nlohmann::json::parse(CameraToJson(cam));
  ASSERT_TRUE(doc.is_object());
  EXPECT_EQ(doc.size(), 7u);
  EXPECT_EQ(doc["width"], 4);
  EXPECT_EQ(doc["height"], 2);
  EXPECT_EQ(doc["cx"], 2.0);
  ASSERT_EQ(doc["world_to_camera"].size(), 16u);
  // Row-major: element 3 is the x translation, elements 12..15 the last row.
  EXPECT_EQ(doc["world_to_camera"][3].get<double>(), cam.camera_from_world(0, 3));
  EXPECT_EQ(doc["world_to_camera"][11].get<double>(), cam.camera_from_world(2, 3));
  EXPECT_EQ(doc["world_to_camera"][15].get<double>(), 1.0);
}

TEST(CameraJson, ParsesAHandWrittenCamera) {
  const absl::StatusOr<Camera> cam = ParseCameraJson(R"({
      "width": 64, "height": 48, "fx": 100, "fy": 110.5, "cx": 32, "cy": 24,
      "world_to_camera": [1, 0, 0, 0.5,  0, 1, 0, -1,  0, 0, 1, 3,  0, 0, 0, 1]})");
  ASSERT_TRUE(cam.ok()) << cam.status();
  EXPECT_EQ(cam->width, 64);
  EXPECT_EQ(cam->fy, 110.5);
  EXPECT_EQ(cam->translation(), Vec3d(0.5, -1, 3));
  EXPECT_LT((cam->position() - Vec3d(-0.5, 1, -3)).norm(), 1e-15);
}

TEST(CameraJson, RejectsBadDocuments) {
  const std::string ok_matrix = R"("world_to_camera":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1])";
  auto doc = [&](const std::string& fields) { return "{" + fields + "}"; };
  const std::string base = R"("width":8,"height":8,"fx":10,"fy":10,"cx":4,"cy":4,)";
  struct Case {
    std::string json;
    const char* message;
  } cases[] = {
      {"{", "malformed JSON"},
      {"[1, 2]", "expected a JSON object"},
      {doc(base + ok_matrix + R"(,"fov":1)"), "unknown key 'fov'"},
      {doc(R"("height":8,"fx":10,"fy":10,"cx":4,"cy":4,)" + ok_matrix), "missing key 'width'"},
      {doc(R"("width":8,"height":8,"fx":10,"fy":10,"cx":4,)" + ok_matrix), "missing key 'cy'"},
      {doc(base.substr(0, base.size() - 1)), "missing key 'world_to_camera'"},
      {doc(R"("width":8.5,"height":8,"fx":10,"fy":10,"cx":4,"cy":4,)" + ok_matrix),
       "width: 8.5 is not an integer"},
      {doc(R"("width":0,"height":8,"fx":10,"fy":10,"cx":4,"cy":4,)" + ok_matrix),
       "width: 0 is outside [1, 16384]"},
      {doc(R"("width":8,"height":1e12,"fx":10,"fy":10,"cx":4,"cy":4,)" + ok_matrix),
       "height: 1000000000000 is outside [1, 16384]"},
      {doc(R"("width":8,"height":8,"fx":"10","fy":10,"cx":4,"cy":4,)" + ok_matrix),
       "fx: not a number"},
      {doc(R"("width":8,"height":8,"fx":-10,"fy":10,"cx":4,"cy":4,)" + ok_matrix),
       "fx = -10 must be finite and > 0"},
      {doc(base + R"("world_to_camera":[1,0,0])"), "world_to_camera: expected an array of 16"},
      {doc(base + R"("world_to_camera":{"a":1})"), "world_to_camera: expected an array of 16"},
      {doc(base + R"("world_to_camera":[1,0,0,0,0,1,null,0,0,0,1,0,0,0,0,1])"),
       "world_to_camera[6]: not a number"},
      {doc(base + R"("world_to_camera":[2,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1])"), "not orthonormal"},
      {doc(base + R"("world_to_camera":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,1,1])"), "last row"},
  };
  for (const Case& c : cases) {
    const absl::StatusOr<Camera> cam = ParseCameraJson(c.json);
    ASSERT_FALSE(cam.ok()) << c.json;
    EXPECT_EQ(cam.status().code(), absl::StatusCode::kInvalidArgument) << c.json;
    EXPECT_THAT(std::string(cam.status().message()), HasSubstr(c.message)) << c.json;
  }
}

TEST(CameraJson, ReadsFilesAndNamesThePath) {
  const std::filesystem::path dir = ScratchDir();
  const Camera cam = OrbitCamera({.yaw = 0.5}, 32, 32);
  const std::string path = (dir / "cam.json").string();
  std::ofstream(path) << CameraToJson(cam);
  const absl::StatusOr<Camera> back = ReadCameraJson(path);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->camera_from_world, cam.camera_from_world);

  const absl::StatusOr<Camera> missing = ReadCameraJson((dir / "nope.json").string());
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(missing.status().message()), HasSubstr("nope.json"));

  const std::string bad = (dir / "bad.json").string();
  std::ofstream(bad) << R"({"width": 8})";
  const absl::StatusOr<Camera> bad_cam = ReadCameraJson(bad);
  EXPECT_EQ(bad_cam.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(bad_cam.status().message()), HasSubstr("missing key 'height'"));
  EXPECT_THAT(std::string(bad_cam.status().message()), HasSubstr("bad.json"));
}

}  // namespace
}  // namespace gaia
