// File: mesh_preview_test.cc
//
// Tests for the preview rasterizer (coverage against analytic areas, depth order, clipping,
// lighting conventions), ComposeGrid and the PNG round trip.
//
//   ./build/release/tests/gaia_tests --gtest_filter='MeshPreview*:ComposeGrid*:ImageIo*'
#include "tools/mesh_preview.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/util/rng.h"
#include "tools/image_io.h"

namespace gaia {
namespace GAIA_TEST_FILE {

struct Mesh {
  Points3f vertices;
  Faces3i faces;
  Points3f albedo;
};

// Focal length in pixels of `camera` at output resolution.
double FocalPx(const PreviewCamera& camera) {
  return 0.5 * camera.height / std::tan(0.5 * camera.fov_y_degrees * kPi / 180.0);
}

// Axis-aligned square in the plane z = `z`, centred at (cx, cy), wound counter-clockwise as
// seen from +z.
Mesh MakeSquare(float cx, float cy, float z, float half, const Vec3f& color) {
  Mesh m;
  m.vertices.resize(4, 3);
  m.vertices << cx - half, cy - half, z,  //
      cx + half, cy - half, z,            //
      cx + half, cy + half, z,            //
      cx - half, cy + half, z;
  m.faces.resize(2, 3);
  m.faces << 0, 1, 2, 0, 2, 3;
  m.albedo = color.transpose().replicate(4, 1);
  return m;
}

Mesh Concatenate(const Mesh& a, const Mesh& b) {
  Mesh m;
  const int na = static_cast<int>(a.vertices.rows());
  m.vertices.resize(na + b.vertices.rows(), 3);
  m.vertices << a.vertices, b.vertices;
  m.albedo.resize(na + b.albedo.rows(), 3);
  m.albedo << a.albedo, b.albedo;
  m.faces.resize(a.faces.rows() + b.faces.rows(), 3);
  m.faces << a.faces, (b.faces.array() + na).matrix();
  return m;
}

// Latitude-longitude sphere with poles on ±y: 2 * lon * (lat - 1) triangles.
Mesh MakeUvSphere(float radius, int lat, int lon, const Vec3f& color) {
  Mesh m;
  const int nv = 2 + (lat - 1) * lon;
  m.vertices.resize(nv, 3);
  m.vertices.row(0) << 0, radius, 0;
  m.vertices.row(nv - 1) << 0, -radius, 0;
  for (int i = 1; i < lat; ++i) {
    const double theta = kPi * i / lat;
    for (int j = 0; j < lon; ++j) {
      const double phi = 2 * kPi * j / lon;
      m.vertices.row(1 + (i - 1) * lon + j)
          << static_cast<float>(radius * std::sin(theta) * std::cos(phi)),
          static_cast<float>(radius * std::cos(theta)),
          static_cast<float>(radius * std::sin(theta) * std::sin(phi));
    }
  }
  auto ring = [lon](int i, int j) { return 1 + (i - 1) * lon + (j % lon); };
  std::vector<Eigen::Vector3i> faces;
  for (int j = 0; j < lon; ++j) {
    faces.emplace_back(0, ring(1, j + 1), ring(1, j));
    faces.emplace_back(nv - 1, ring(lat - 1, j), ring(lat - 1, j + 1));
  }
  for (int i = 1; i + 1 < lat; ++i) {
    for (int j = 0; j < lon; ++j) {
      faces.emplace_back(ring(i, j), ring(i, j + 1), ring(i + 1, j + 1));
      faces.emplace_back(ring(i, j), ring(i + 1, j + 1), ring(i + 1, j));
    }
  }
  m.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
    m.faces.row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
  m.albedo = color.transpose().replicate(nv, 1);
  return m;
}

RgbImage Render(const Mesh& m, const PreviewCamera& camera, const Vec3f& background) {
  return RenderMeshPreview(m.vertices, m.faces, m.albedo, camera, background);
}

// Pixels whose colour differs from `background` (by more than 1e-6 in any channel).
int CountCovered(const RgbImage& image, const Vec3f& background) {
  int count = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if ((PixelAt(image, x, y) - background).cwiseAbs().maxCoeff() > 1e-6f) ++count;
    }
  }
  return count;
}

// Anti-aliased coverage in pixels: shading does not depend on the background, so a pixel with
// coverage c renders as c*shade + (1-c)*bg and c = 1 - (white - black).
double CoverageArea(const Mesh& m, const PreviewCamera& camera) {
  const RgbImage black = Render(m, camera, Vec3f::Zero());
  const RgbImage white = Render(m, camera, Vec3f::Ones());
  double area = 0;
  for (size_t i = 0; i < black.rgb.size(); i += 3) area += 1.0 - (white.rgb[i] - black.rgb[i]);
  return area;
}

std::string TmpPath(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(GAIA_TEST_TMPDIR) / "mesh_preview";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

TEST(MeshPreview, FrontFacingSquareCoversExpectedArea) {
  PreviewCamera camera;  // eye (0, 0, 0.6), 512², 25° fov
  const float half = 0.05f;
  const Mesh square = MakeSquare(0, 0, 0, half, Vec3f(0.8f, 0.8f, 0.8f));
  const double side_px = 2 * half * FocalPx(camera) / 0.6;  // ≈ 192.5 px
  const double expected = side_px * side_px;

  camera.supersample = 1;
  const Vec3f bg(0, 0, 1);
  const RgbImage image = Render(square, camera, bg);
  ASSERT_EQ(image.width, 512);
  ASSERT_EQ(image.height, 512);
  ASSERT_EQ(image.rgb.size(), 512u * 512u * 3u);
  EXPECT_NEAR(CountCovered(image, bg), expected, 0.01 * expected);
  // Centred: the covered pixels' centroid is the image centre.
  double sx = 0, sy = 0, n = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if ((PixelAt(image, x, y) - bg).cwiseAbs().maxCoeff() > 1e-6f) {
        sx += x + 0.5;
        sy += y + 0.5;
        ++n;
      }
    }
  }
  EXPECT_NEAR(sx / n, 256.0, 0.5);
  EXPECT_NEAR(sy / n, 256.0, 0.5);

  camera.supersample = 3;
  EXPECT_NEAR(CoverageArea(square, camera), expected, 0.01 * expected);
}

TEST(MeshPreview, UvSphereRendersAsDiscOfProjectedArea) {
  PreviewCamera camera;
  const float radius = 0.1f;
  const double distance = 0.6;
  const Mesh sphere = MakeUvSphere(radius, 48, 96, Vec3f(0.7f, 0.7f, 0.7f));
  ASSERT_EQ(sphere.faces.rows(), 2 * 96 * 47);
  // The silhouette cone has half-angle asin(R/d); on the image plane its radius is f*tan(that).
  const double alpha = std::asin(radius / distance);
  const double r_px = FocalPx(camera) * std::tan(alpha);
  const double expected = kPi * r_px * r_px;

  camera.supersample = 1;
  const Vec3f bg(0, 0, 0);
  const RgbImage image = Render(sphere, camera, bg);
  EXPECT_NEAR(CountCovered(image, bg), expected, 0.02 * expected);
  // Round: the covered extent is the same horizontally and vertically, 2r wide.
  int min_x = image.width, max_x = -1, min_y = image.height, max_y = -1;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (PixelAt(image, x, y).maxCoeff() > 0) {
        min_x = std::min(min_x, x);
        max_x = std::max(max_x, x);
        min_y = std::min(min_y, y);
        max_y = std::max(max_y, y);
      }
    }
  }
  EXPECT_NEAR(max_x - min_x + 1, 2 * r_px, 2.0);
  EXPECT_NEAR(max_y - min_y + 1, 2 * r_px, 2.0);

  camera.supersample = 3;
  EXPECT_NEAR(CoverageArea(sphere, camera), expected, 0.02 * expected);
}

TEST(MeshPreview, NearerQuadWinsRegardlessOfDrawOrder) {
  PreviewCamera camera;
  camera.supersample = 1;
  // Red at z = 0 shifted left, green 0.1 m nearer shifted right; they overlap in the middle.
  const Mesh red = MakeSquare(-0.02f, 0, 0.0f, 0.04f, Vec3f(1, 0, 0));
  const Mesh green = MakeSquare(0.02f, 0, 0.1f, 0.04f, Vec3f(0, 1, 0));
  const Vec3f bg(0, 0, 0);
  const RgbImage red_first = Render(Concatenate(red, green), camera, bg);
  const RgbImage green_first = Render(Concatenate(green, red), camera, bg);
  auto is_red = [](const Vec3f& c) { return c.x() > 0.2f && c.x() > 4 * c.y(); };
  auto is_green = [](const Vec3f& c) { return c.y() > 0.2f && c.y() > 4 * c.x(); };
  const double f = FocalPx(camera);
  // Overlap centre (x = 0.005 m: inside both) and a red-only point (x = -0.05 m).
  const int overlap_x = static_cast<int>(256 + 0.005 * f / 0.5);
  const int red_only_x = static_cast<int>(256 - 0.05 * f / 0.6);
  for (const RgbImage* image : {&red_first, &green_first}) {
    EXPECT_TRUE(is_green(PixelAt(*image, overlap_x, 256)))
        << PixelAt(*image, overlap_x, 256).transpose();
    EXPECT_TRUE(is_red(PixelAt(*image, red_only_x, 256)))
        << PixelAt(*image, red_only_x, 256).transpose();
  }
  EXPECT_EQ(red_first.rgb, green_first.rgb);
}

TEST(MeshPreview, TriangleBehindCameraDrawsNothing) {
  PreviewCamera camera;
  Mesh m;
  m.vertices.resize(3, 3);
  m.vertices << -0.1f, -0.1f, 0.7f,  //
      0.1f, -0.1f, 0.7f,             //
      0.0f, 0.1f, 0.9f;              // all behind the eye at z = 0.6
  m.faces.resize(1, 3);
  m.faces << 0, 1, 2;
  m.albedo = Points3f::Ones(3, 3);
  const Vec3f bg(0.25f, 0.5f, 0.75f);
  const RgbImage image = Render(m, camera, bg);
  ASSERT_EQ(image.rgb.size(), 512u * 512u * 3u);
  EXPECT_EQ(CountCovered(image, bg), 0);
  // Exactly on the eye plane, and one vertex at the eye itself: still nothing, no crash.
  m.vertices << -0.1f, -0.1f, 0.6f, 0.1f, -0.1f, 0.6f, 0.0f, 0.0f, 0.6f;
  EXPECT_EQ(CountCovered(Render(m, camera, bg), bg), 0);
}

TEST(MeshPreview, FloorCrossingNearPlaneIsClipped) {
  PreviewCamera camera;
  camera.supersample = 1;
  // A floor 0.1 m below the eye, from 0.4 m behind the camera to 10.6 m in front.
  Mesh floor;
  floor.vertices.resize(4, 3);
  floor.vertices << -5, -0.1f, 1.0f, 5, -0.1f, 1.0f, 5, -0.1f, -10.0f, -5, -0.1f, -10.0f;
  floor.faces.resize(2, 3);
  floor.faces << 0, 1, 2, 0, 2, 3;
  floor.albedo = Points3f::Constant(4, 3, 0.5f);
  const Vec3f bg(0, 0, 0);
  const RgbImage image = Render(floor, camera, bg);
  // The far edge projects 0.1 * f / 10.6 ≈ 10.9 px below the centre; below that all is floor.
  const int far_edge_row = static_cast<int>(256 + 0.1 * FocalPx(camera) / 10.6);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; x += 7) {
      const bool covered = PixelAt(image, x, y).maxCoeff() > 0;
      if (y < far_edge_row - 1) {
        ASSERT_FALSE(covered) << x << "," << y;
      } else if (y > far_edge_row + 1) {
        ASSERT_TRUE(covered) << x << "," << y;
      }
    }
  }
}

TEST(MeshPreview, CameraConventionRightAndUpOnScreen) {
  PreviewCamera camera;
  camera.supersample = 1;
  // A small square at +x, +y must appear in the upper right quadrant.
  const Mesh m = MakeSquare(0.05f, 0.05f, 0, 0.01f, Vec3f(1, 1, 1));
  const RgbImage image = Render(m, camera, Vec3f::Zero());
  const int cx = static_cast<int>(256 + 0.05 * FocalPx(camera) / 0.6);
  const int cy = static_cast<int>(256 - 0.05 * FocalPx(camera) / 0.6);
  EXPECT_GT(PixelAt(image, cx, cy).maxCoeff(), 0.1f);
  EXPECT_EQ(PixelAt(image, 512 - cx, cy).maxCoeff(), 0.0f);
  EXPECT_EQ(PixelAt(image, cx, 512 - cy).maxCoeff(), 0.0f);
  // Looking from -z at the same square mirrors x: it lands in the upper left.
  camera.eye = Vec3f(0, 0, -0.6f);
  const RgbImage back = Render(m, camera, Vec3f::Zero());
  EXPECT_GT(PixelAt(back, 512 - cx, cy).maxCoeff(), 0.1f);
  EXPECT_EQ(PixelAt(back, cx, cy).maxCoeff(), 0.0f);
}

TEST(MeshPreview, TwoSidedLightingIgnoresWinding) {
  PreviewCamera camera;
  camera.supersample = 2;
  const Mesh front = MakeSquare(0, 0, 0, 0.05f, Vec3f(0.8f, 0.8f, 0.8f));
  Mesh back = front;
  back.faces.col(1).swap(back.faces.col(2));  // normals now point away from the camera
  const RgbImage a = Render(front, camera, Vec3f::Zero());
  const RgbImage b = Render(back, camera, Vec3f::Zero());
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  for (size_t i = 0; i < a.rgb.size(); ++i) ASSERT_NEAR(a.rgb[i], b.rgb[i], 1e-5f) << i;
  // And it is lit by more than the ambient term.
  EXPECT_GT(PixelAt(b, 256, 256).x(), 0.4f);
}

TEST(MeshPreview, KeyLightComesFromUpperLeft) {
  PreviewCamera camera;
  camera.supersample = 1;
  const Mesh sphere = MakeUvSphere(0.1f, 32, 64, Vec3f(0.7f, 0.7f, 0.7f));
  const RgbImage image = Render(sphere, camera, Vec3f::Zero());
  const int d = 80;  // ≈ 0.4 of the projected radius
  const float upper_left = PixelAt(image, 256 - d, 256 - d).sum();
  const float lower_right = PixelAt(image, 256 + d, 256 + d).sum();
  EXPECT_GT(upper_left, 1.5f * lower_right);
  EXPECT_GT(lower_right, 0.0f);  // fill and ambient keep the shadow side visible
  for (float v : image.rgb) {
    ASSERT_GE(v, 0.0f);
    ASSERT_LE(v, 1.0f);
  }
  // Winding does not matter for shading: smooth normals are flipped along with the faces.
  Mesh flipped = sphere;
  flipped.faces.col(1).swap(flipped.faces.col(2));
  const RgbImage flipped_image = Render(flipped, camera, Vec3f::Zero());
  for (size_t i = 0; i < image.rgb.size(); ++i)
    ASSERT_NEAR(flipped_image.rgb[i], image.rgb[i], 1e-5f);
}

TEST(MeshPreview, SubdividedQuadIsWatertight) {
  PreviewCamera camera;
  camera.supersample = 1;
  // A 20×20 grid of cells with jittered interior vertices: no pixel inside may be missed.
  const int n = 20;
  const float half = 0.08f;
  Mesh m;
  m.vertices.resize((n + 1) * (n + 1), 3);
  SplitMix64 rng(7);
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      float x = -half + 2 * half * j / n, y = -half + 2 * half * i / n;
      if (i > 0 && i < n && j > 0 && j < n) {
        x += static_cast<float>(rng.Uniform(-0.3, 0.3)) * 2 * half / n;
        y += static_cast<float>(rng.Uniform(-0.3, 0.3)) * 2 * half / n;
      }
      m.vertices.row(i * (n + 1) + j) << x, y, static_cast<float>(rng.Uniform(-0.002, 0.002));
    }
  }
  m.faces.resize(2 * n * n, 3);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const int a = i * (n + 1) + j, b = a + 1, c = a + n + 2, d = a + n + 1;
      m.faces.row(2 * (i * n + j)) << a, b, c;
      m.faces.row(2 * (i * n + j) + 1) << a, c, d;
    }
  }
  m.albedo = Points3f::Constant(m.vertices.rows(), 3, 0.6f);
  const RgbImage image = Render(m, camera, Vec3f::Zero());
  const int inner = static_cast<int>(half * FocalPx(camera) / 0.6) - 3;
  for (int y = 256 - inner; y < 256 + inner; ++y) {
    for (int x = 256 - inner; x < 256 + inner; ++x) {
      ASSERT_GT(PixelAt(image, x, y).maxCoeff(), 0.0f) << "crack at " << x << "," << y;
    }
  }
}

TEST(MeshPreview, SkipsFacesWithOutOfRangeIndices) {
  PreviewCamera camera;
  camera.supersample = 1;
  Mesh m = MakeSquare(0, 0, 0, 0.05f, Vec3f(1, 1, 1));
  const RgbImage reference = Render(m, camera, Vec3f::Zero());
  Faces3i faces(5, 3);
  faces << m.faces, -1, 0, 1, 0, 1, 4, 2, 3, 1000000;
  const RgbImage image = RenderMeshPreview(m.vertices, faces, m.albedo, camera, Vec3f::Zero());
  EXPECT_EQ(image.rgb, reference.rgb);
  // Missing albedo falls back to grey instead of reading out of bounds.
  const RgbImage grey = RenderMeshPreview(m.vertices, m.faces, Points3f(), camera, Vec3f::Zero());
  EXPECT_GT(CountCovered(grey, Vec3f::Zero()), 0);
  // Degenerate inputs give an empty image rather than crashing.
  PreviewCamera bad = camera;
  bad.target = bad.eye;
  EXPECT_EQ(RenderMeshPreview(m.vertices, m.faces, m.albedo, bad, Vec3f::Zero()).width, 0);
  bad = camera;
  bad.width = 0;
  EXPECT_TRUE(RenderMeshPreview(m.vertices, m.faces, m.albedo, bad, Vec3f::Zero()).rgb.empty());
}

TEST(ComposeGrid, SizeAndTileOffsets) {
  std::vector<RgbImage> tiles;
  for (int k = 0; k < 5; ++k) {
    RgbImage tile = MakeRgbImage(7, 4, Vec3f(0.1f * k, 0, 0));
    SetPixel(tile, 2, 3, Vec3f(k, 1, 0.5f));
    tiles.push_back(tile);
  }
  const Vec3f gap(0, 0, 1);
  const RgbImage grid = ComposeGrid(tiles, 3, gap, 2);
  ASSERT_EQ(grid.width, 3 * 7 + 4 * 2);
  ASSERT_EQ(grid.height, 2 * 4 + 3 * 2);
  ASSERT_EQ(grid.rgb.size(), static_cast<size_t>(grid.width) * grid.height * 3);
  for (int k = 0; k < 5; ++k) {
    const int x0 = 2 + (k % 3) * (7 + 2), y0 = 2 + (k / 3) * (4 + 2);
    EXPECT_EQ(PixelAt(grid, x0 + 2, y0 + 3), Vec3f(k, 1, 0.5f)) << k;
    EXPECT_EQ(PixelAt(grid, x0, y0), Vec3f(0.1f * k, 0, 0)) << k;
    EXPECT_EQ(PixelAt(grid, x0 - 1, y0 - 1), gap) << k;  // gap above-left of every tile
  }
  EXPECT_EQ(PixelAt(grid, grid.width - 1, grid.height - 1), gap);
  EXPECT_EQ(PixelAt(grid, 2 + 2 * 9 + 3, 2 + 6 + 1), gap);  // the unused sixth cell
}

TEST(ComposeGrid, RejectsInvalidInput) {
  std::vector<RgbImage> tiles = {MakeRgbImage(4, 4, Vec3f::Zero()),
                                 MakeRgbImage(4, 5, Vec3f::Zero())};
  EXPECT_EQ(ComposeGrid(tiles, 2, Vec3f::Ones(), 1).width, 0);
  EXPECT_EQ(ComposeGrid({}, 2, Vec3f::Ones(), 1).width, 0);
  tiles.pop_back();
  EXPECT_EQ(ComposeGrid(tiles, 0, Vec3f::Ones(), 1).width, 0);
  const RgbImage one = ComposeGrid(tiles, 1, Vec3f::Ones(), 0);
  EXPECT_EQ(one.width, 4);
  EXPECT_EQ(one.rgb, tiles[0].rgb);
}

TEST(ImageIo, SrgbTransferFunctionsAreInverse) {
  for (int i = 0; i <= 1000; ++i) {
    const float x = i / 1000.0f;
    EXPECT_NEAR(SrgbToLinear(LinearToSrgb(x)), x, 1e-5f);
  }
  EXPECT_NEAR(LinearToSrgb(0.5f), 0.735357f, 1e-5f);
  EXPECT_FLOAT_EQ(LinearToSrgb(1.0f), 1.0f);
}

TEST(ImageIo, PngRoundTripWithinOneStep) {
  RgbImage image = MakeRgbImage(37, 23, Vec3f::Zero());
  SplitMix64 rng(42);
  for (float& v : image.rgb) v = static_cast<float>(rng.Uniform());
  image.rgb[0] = 0.0f;
  image.rgb[1] = 1.0f;
  image.rgb[2] = 1.5f;  // clamps to 1
  const std::string path = TmpPath("round_trip.png");
  ASSERT_TRUE(WritePng(path, image).ok());
  const absl::StatusOr<RgbImage> back = ReadImage(path);
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->width, 37);
  ASSERT_EQ(back->height, 23);
  ASSERT_EQ(back->rgb.size(), image.rgb.size());
  for (size_t i = 0; i < image.rgb.size(); ++i) {
    const float expected = LinearToSrgb(Clamp(image.rgb[i], 0.0f, 1.0f));
    ASSERT_NEAR(LinearToSrgb(back->rgb[i]), expected, 1.0f / 255) << i;
  }
  EXPECT_EQ(back->rgb[0], 0.0f);
  EXPECT_NEAR(back->rgb[1], 1.0f, 1e-6f);
  EXPECT_NEAR(back->rgb[2], 1.0f, 1e-6f);
}

TEST(ImageIo, ErrorsNameThePath) {
  const RgbImage image = MakeRgbImage(2, 2, Vec3f::Ones());
  const std::string bad_dir = TmpPath("no_such_dir") + "/x.png";
  const absl::Status status = WritePng(bad_dir, image);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find(bad_dir), std::string::npos) << status;
  EXPECT_FALSE(WritePng(TmpPath("wrong_extension.jpg"), image).ok());
  EXPECT_FALSE(WritePng(TmpPath("empty.png"), RgbImage{}).ok());
  const std::string missing = TmpPath("missing.png");
  std::filesystem::remove(missing);
  const absl::StatusOr<RgbImage> read = ReadImage(missing);
  EXPECT_FALSE(read.ok());
  EXPECT_NE(read.status().message().find(missing), std::string::npos) << read.status();
}

}  // namespace
}  // namespace gaia
