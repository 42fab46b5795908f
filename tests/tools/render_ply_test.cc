// Runs the real gaia-tool binary: `render-ply` renders a small .ply / .splat scene from a
// camera JSON into a PNG of the camera's size, writes the renderer's display-referred colours
// without an sRGB transfer, prints median_ms_per_frame with --repeat, and exits 2 with a
// message naming the flag on bad input.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>

#include "core/io/camera_json.h"
#include "core/io/ply.h"
#include "core/io/splat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"
#include "tools/image_io.h"
#include "tools/render_ply_command.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

constexpr double kC0 = 0.28209479177387814;


// One opaque red Gaussian at the origin (about 5 px σ at 64×48 from the default orbit) and a
// faint degree-1 halo of small ones around it.
GaussianCloud Scene() {
  GaussianCloud cloud(9, 1);
  for (int i = 0; i < cloud.size(); ++i) {
    const float a = static_cast<float>(i);
    cloud.SetPosition(
        i, i == 0 ? Vec3f::Zero() : Vec3f(0.05f * std::cos(a), 0.05f * std::sin(a), 0.02f));
    cloud.SetScale(i, i == 0 ? Vec3f(0.05f, 0.05f, 0.05f) : Vec3f(0.005f, 0.005f, 0.005f));
    cloud.SetRotation(i, Eigen::Vector4f(1, 0.1f * a, 0, 0));
    cloud.opacities[i] = i == 0 ? 0.999f : 0.2f;
    float* sh = cloud.sh_of(i);
    sh[0] = static_cast<float>(0.5 / kC0);
    sh[1] = sh[2] = static_cast<float>(-0.5 / kC0);
    for (int j = 3; j < 12; ++j) sh[j] = i == 0 ? 0.0f : 0.1f;
  }
  return cloud;
}

struct Files {
  std::filesystem::path dir;
  std::string ply, splat, camera;
};

Files WriteInputs() {
  Files f;
  f.dir = ScratchDir();
  f.ply = (f.dir / "scene.ply").string();
  f.splat = (f.dir / "scene.splat").string();
  f.camera = (f.dir / "cam.json").string();
  EXPECT_TRUE(WriteGaussianPly(f.ply, Scene()).ok());
  EXPECT_TRUE(WriteSplat(f.splat, Scene()).ok());
  std::ofstream(f.camera) << CameraToJson(OrbitCamera({.yaw = 0.2, .pitch = 0.1}, 64, 48));
  return f;
}

TEST(RenderPly, WritesThePngAtTheCameraSize) {
  const Files f = WriteInputs();
  const std::string out = (f.dir / "out.png").string();
  const CommandResult r = RunTool("render-ply " + f.ply + " --camera " + f.camera +
                           " --background 0.2,0.4,0.6 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("median_ms_per_frame="));
  const absl::StatusOr<RgbImage> image = ReadImage(out);
  ASSERT_TRUE(image.ok()) << image.status();
  EXPECT_EQ(image->width, 64);
  EXPECT_EQ(image->height, 48);
  // The target projects to the image centre: the opaque red Gaussian.
  const Vec3f centre = PixelAt(*image, 32, 24);
  EXPECT_GT(centre.x(), 0.9f);
  EXPECT_LT(centre.y(), 0.05f);
  EXPECT_LT(centre.z(), 0.05f);
  // The corner is the background, written as display values: the PNG holds round(0.2·255), so
  // ReadImage's sRGB decode gives SrgbToLinear(0.2), not 0.2.
  const Vec3f corner = PixelAt(*image, 0, 0);
  EXPECT_NEAR(corner.x(), SrgbToLinear(51 / 255.0f), 1e-4);
  EXPECT_NEAR(corner.y(), SrgbToLinear(102 / 255.0f), 1e-4);
  EXPECT_NEAR(corner.z(), SrgbToLinear(153 / 255.0f), 1e-4);
}

TEST(RenderPly, ThreadCountDoesNotChangeTheImage) {
  const Files f = WriteInputs();
  const std::string one = (f.dir / "one.png").string(), all = (f.dir / "all.png").string();
  ASSERT_EQ(RunTool("render-ply " + f.ply + " --camera " + f.camera + " --threads 1 --out " + one).exit_code, 0);
  ASSERT_EQ(RunTool("render-ply " + f.ply + " --camera " + f.camera + " --out " + all).exit_code, 0);
  auto read = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string a = read(one), b = read(all);
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
}

TEST(RenderPly, RepeatPrintsTheMedianFrameTime) {
  const Files f = WriteInputs();
  const std::string out = (f.dir / "out.png").string();
  const CommandResult r = RunTool("render-ply " + f.ply + " --camera " + f.camera +
                           " --repeat 5 --sh-degree 0 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::smatch match;
  ASSERT_TRUE(std::regex_search(r.output, match, std::regex(R"(median_ms_per_frame=([0-9.]+))")))
      << r.output;
  const double ms = std::stod(match[1].str());
  EXPECT_GE(ms, 0.0);
  EXPECT_LT(ms, 10000.0);
  EXPECT_THAT(r.output, HasSubstr("frames=5"));
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST(RenderPly, RendersSplatScenesLikeThePly) {
  const Files f = WriteInputs();
  const std::string from_ply = (f.dir / "ply.png").string();
  const std::string from_splat = (f.dir / "splat.png").string();
  ASSERT_EQ(
      RunTool("render-ply " + f.ply + " --sh-degree 0 --camera " + f.camera + " --out " + from_ply)
          .exit_code,
      0);
  const CommandResult r =
      RunTool("render-ply " + f.splat + " --camera " + f.camera + " --out " + from_splat);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const absl::StatusOr<RgbImage> a = ReadImage(from_ply);
  const absl::StatusOr<RgbImage> b = ReadImage(from_splat);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->rgb.size(), b->rgb.size());
  float max_diff = 0;
  for (size_t i = 0; i < a->rgb.size(); ++i)
    max_diff = std::max(max_diff, std::abs(a->rgb[i] - b->rgb[i]));
  EXPECT_LT(max_diff, 0.05f) << "the .splat quantization changes colours only slightly";
}

TEST(RenderPly, RejectsBadFlagsAndInputs) {
  const Files f = WriteInputs();
  const std::string out = (f.dir / "bad.png").string();
  const std::string good = " --camera " + f.camera + " --out " + out;
  const std::string bad_camera = (f.dir / "bad_cam.json").string();
  std::ofstream(bad_camera) << R"({"width": 64})";
  const std::string bad_ply = (f.dir / "bad.ply").string();
  std::ofstream(bad_ply) << "ply\nformat binary_big_endian 1.0\nend_header\n";
  struct Case {
    std::string args;
    const char* message;
  } cases[] = {
      {"render-ply" + good, "expected exactly one SCENE.ply or SCENE.splat argument"},
      {"render-ply " + f.ply + " " + f.ply + good, "expected exactly one SCENE.ply"},
      {"render-ply " + f.ply + " --out " + out, "--camera is required"},
      {"render-ply " + f.ply + " --camera " + f.camera, "--out is required"},
      {"render-ply " + f.ply + " --camera " + f.camera + " --out " + f.dir.string() + "/x.jpg",
       "--out: '"},
      {"render-ply " + f.dir.string() + "/scene.obj" + good, "must end in .ply or .splat"},
      {"render-ply " + f.ply + good + " --repeat 0", "--repeat: 0 must be in [1, 10000]"},
      {"render-ply " + f.ply + good + " --repeat 10001", "--repeat: 10001 must be in [1, 10000]"},
      {"render-ply " + f.ply + good + " --threads -1", "--threads: -1 must be in [0, 256]"},
      {"render-ply " + f.ply + good + " --sh-degree 4", "--sh-degree: 4 must be in [0, 3]"},
      {"render-ply " + f.ply + good + " --background 1,1", "--background: '1,1' must be three"},
      {"render-ply " + f.ply + good + " --background 1,nan,0",
       "--background: component 1 'nan' is not a finite number"},
      {"render-ply " + f.ply + good + " --background 1,x,0", "component 1 'x'"},
      {"render-ply " + f.dir.string() + "/missing.ply" + good, "missing.ply"},
      {"render-ply " + bad_ply + good, "binary_big_endian is not supported"},
      {"render-ply " + f.ply + " --camera " + bad_camera + " --out " + out, "missing key 'height'"},
      {"render-ply " + f.ply + " --camera " + f.dir.string() + "/nocam.json --out " + out,
       "nocam.json"},
  };
  for (const Case& c : cases) {
    const CommandResult r = RunTool(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.message)) << c.args;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  // The other commands keep their dispatch.
  EXPECT_THAT(RunTool("frobnicate").output, HasSubstr("unknown command 'frobnicate'"));
}

TEST(RenderPly, ParsesBackgrounds) {
  const absl::StatusOr<Vec3f> rgb = ParseBackground("0.25,1,-2");
  ASSERT_TRUE(rgb.ok()) << rgb.status();
  EXPECT_EQ(*rgb, Vec3f(0.25f, 1, -2));
  EXPECT_FALSE(ParseBackground("").ok());
  EXPECT_FALSE(ParseBackground("1,2,3,4").ok());
  EXPECT_FALSE(ParseBackground("1,inf,3").ok());
}

TEST(RenderPlyPng, WritePngDisplayWritesValuesWithoutTheSrgbCurve) {
  const std::filesystem::path dir = ScratchDir();
  RgbImage image = MakeRgbImage(2, 1, Vec3f(0.2f, 0.5f, 1.5f));
  SetPixel(image, 1, 0, Vec3f(-1, NAN, 1));
  const std::string display = (dir / "display.png").string();
  const std::string linear = (dir / "linear.png").string();
  ASSERT_TRUE(WritePngDisplay(display, image).ok());
  ASSERT_TRUE(WritePng(linear, image).ok());
  const absl::StatusOr<RgbImage> d = ReadImage(display);
  const absl::StatusOr<RgbImage> l = ReadImage(linear);
  ASSERT_TRUE(d.ok() && l.ok());
  // Display: the byte is round(v·255); ReadImage decodes it as sRGB.
  EXPECT_NEAR(PixelAt(*d, 0, 0).x(), SrgbToLinear(51 / 255.0f), 1e-5);
  EXPECT_NEAR(PixelAt(*d, 0, 0).y(), SrgbToLinear(128 / 255.0f), 1e-5);
  EXPECT_NEAR(PixelAt(*d, 0, 0).z(), 1.0f, 1e-6);
  EXPECT_EQ(PixelAt(*d, 1, 0), Vec3f(0, 0, 1));
  // WritePng is unchanged: linear in, linear back.
  EXPECT_NEAR(PixelAt(*l, 0, 0).x(), 0.2f, 3e-3);
  EXPECT_FALSE(WritePngDisplay((dir / "x.jpg").string(), image).ok());
}

}  // namespace
}  // namespace gaia
