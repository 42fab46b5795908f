// ApplyPhotoTexture against synthetic photos with a known answer: the posed procedural head
// rasterized with a colour that is a function of the rest-pose surface point, seen by a known
// camera. The texture must carry that colour back into the UV map where the photo sees the
// surface, fill the far side from the mirror image, take a shading gradient out, and leave the
// mouth cavity procedural. A camera shifted by 4 px (negative control) must fail the tolerance.
#include "core/photo/photo_texture.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/uv/avatar_rig.h"
#include "core/generator/procedural_generator.h"
#include "core/head/lbs.h"
#include "core/head/procedural_head.h"
#include "core/render/sh.h"
#include "core/uv/uv_masks.h"
#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

constexpr double kDeg = M_PI / 180.0;

// Albedo symmetric in x: a function of (|x|, y, z) of the rest head.
Vec3d Albedo(const Vec3d& rest) {
  const double a = std::abs(rest.x()), y = rest.y(), z = rest.z();
  return Vec3d(0.55 + 0.3 * std::sin(120 * y), 0.45 + 0.3 * std::cos(100 * a), 0.5 + 0.3 * std::sin(90 * z + 60 * y));
}

struct Scene {
  std::shared_ptr<const AvatarRig> rig;
  std::unique_ptr<ProceduralGenerator> generator;
  LandmarkFit fit;
  Rgb8Image photo;
};

// The head (neutral, rest pose, without its transparent hair shell) seen from `yaw`, each pixel
// the albedo of the nearest surface
// point times `shading(n)` (n: the camera-space normal of the triangle), background grey.
Scene MakeScene(double yaw, double shading_x) {
  Scene s;
  const HeadModel& head = ProceduralHead();
  s.rig = BuildAvatarRig(std::make_shared<HeadModel>(head), 128, 128).value();
  s.generator = std::make_unique<ProceduralGenerator>(s.rig);
  s.fit.camera = OrbitCamera({.yaw = yaw, .radius = 1.2, .target = Vec3d(0, 0.03, 0)}, 384, 384);
  const Camera& cam = s.fit.camera;
  const PosedHead posed = PoseHeadReference(head, s.fit.params);
  std::vector<Vec3d> c(head.num_vertices());
  for (int v = 0; v < head.num_vertices(); ++v) {
    c[v] = cam.rotation() * posed.vertices.row(v).transpose().cast<double>() + cam.translation();
  }
  std::vector<double> zbuf(384 * 384, 1e9);
  std::vector<Vec3d> colour(384 * 384, Vec3d::Constant(0.5));
  std::vector<bool> hair(head.num_vertices(), false);  // the hair shell is transparent (no hair on it yet)
  if (head.masks.count("hair")) {
    for (int v : head.masks.at("hair")) hair[v] = true;
  }
  for (int t = 0; t < head.num_faces(); ++t) {
    const int ia = head.faces(t, 0), ib = head.faces(t, 1), ic = head.faces(t, 2);
    if (hair[ia] && hair[ib] && hair[ic]) continue;
    auto px = [&](int v) { return Vec2d(cam.fx * c[v].x() / c[v].z() + cam.cx, cam.fy * c[v].y() / c[v].z() + cam.cy); };
    const Vec2d a = px(ia), b = px(ib), d = px(ic);
    const double area = (b.x() - a.x()) * (d.y() - a.y()) - (b.y() - a.y()) * (d.x() - a.x());
    if (std::abs(area) < 1e-12) continue;
    const Vec3d n = (c[ib] - c[ia]).cross(c[ic] - c[ia]).normalized();
    for (int y = std::max(0, int(std::min({a.y(), b.y(), d.y()}))); y <= std::min(383, int(std::max({a.y(), b.y(), d.y()}))); ++y) {
      for (int x = std::max(0, int(std::min({a.x(), b.x(), d.x()}))); x <= std::min(383, int(std::max({a.x(), b.x(), d.x()}))); ++x) {
        const Vec2d p(x + 0.5, y + 0.5);
        const double wa = ((b.x() - p.x()) * (d.y() - p.y()) - (b.y() - p.y()) * (d.x() - p.x())) / area;
        const double wb = ((d.x() - p.x()) * (a.y() - p.y()) - (d.y() - p.y()) * (a.x() - p.x())) / area;
        const double wc = 1 - wa - wb;
        if (wa < 0 || wb < 0 || wc < 0) continue;
        const double z = wa * c[ia].z() + wb * c[ib].z() + wc * c[ic].z();
        if (z >= zbuf[y * 384 + x]) continue;
        zbuf[y * 384 + x] = z;
        const Vec3d rest = wa * head.v_template.row(ia).transpose().cast<double>() +
                           wb * head.v_template.row(ib).transpose().cast<double>() +
                           wc * head.v_template.row(ic).transpose().cast<double>();
        colour[y * 384 + x] = Albedo(rest) * (1.0 + shading_x * n.x());
      }
    }
  }
  s.photo.width = s.photo.height = 384;
  s.photo.rgb.resize(384 * 384 * 3);
  for (int k = 0; k < 384 * 384; ++k) {
    for (int ch = 0; ch < 3; ++ch) {
      s.photo.rgb[3 * k + ch] = static_cast<uint8_t>(std::lround(255 * std::clamp(colour[k][ch], 0.0, 1.0)));
    }
  }
  return s;
}

Vec3d DcRgb(const float* texel, const ActivationConstants& k) {
  float sh[kAttrColorChannels];
  ActivateColor(texel + kAttrColor, sh, k);
  return Vec3d(kShC0 * sh[0] + 0.5, kShC0 * sh[1] + 0.5, kShC0 * sh[2] + 0.5);
}

struct TextureErrors {
  double median_seen = 0;      // |Δrgb|∞ over texels seen face-on (w = 1, away from the border)
  double median_mirrored = 0;  // over texels filled from their mirror image
  int seen = 0, mirrored = 0;
  PhotoTextureReport report;
};

TextureErrors Measure(const Scene& s, const Camera& camera, const PhotoTextureOptions& options) {
  GeneratedIdentity identity = s.generator->GenerateIdentity({.seed = 1}, nullptr).value();
  LandmarkFit fit = s.fit;
  fit.camera = camera;
  TextureErrors e;
  e.report = ApplyPhotoTexture(*s.rig, s.generator->activation(), s.photo, fit, identity.maps, options).value();
  const UvBindings& b = *s.rig->map_bindings;
  const TexelMask skin = RegionTexelMask(*s.rig->head, b, {"nose", "forehead"});
  std::vector<double> seen, mirrored;
  const Mat3d r = s.fit.camera.rotation();
  for (int g = 0; g < b.size(); ++g) {
    if (!skin[b.texel[g]]) continue;
    const Vec3d rest = InterpolateVertices(b, g, s.rig->head->v_template).cast<double>();
    const double err = (DcRgb(identity.maps.texel(b.texel[g]), s.generator->activation()) - Albedo(rest)).cwiseAbs().maxCoeff();
    // x toward the camera's side (−R.row(2) points from the head to the camera): the near side,
    // and the far side more than 2.5 cm from the midline (hidden behind the nose and cheek).
    const double toward = -r(2, 0) > 0 ? rest.x() : -rest.x();
    if (toward > 0.005) seen.push_back(err);
    if (toward < -0.025) mirrored.push_back(err);
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  e.seen = static_cast<int>(seen.size());
  e.mirrored = static_cast<int>(mirrored.size());
  e.median_seen = median(seen);
  e.median_mirrored = median(mirrored);
  return e;
}

// Every visible texel at full weight, a one-texel seam: what the photo sees is what the map gets.
PhotoTextureOptions Sharp(bool shading_division) {
  return {.min_cos = 0.0, .full_cos = 0.05, .feather_texels = 1, .shading_division = shading_division};
}

TEST(PhotoTexture, CarriesTheAlbedoIntoTheMapAndMirrorsTheFarSide) {
  const Scene s = MakeScene(50 * kDeg, 0.0);
  const TextureErrors e = Measure(s, s.fit.camera, Sharp(false));
  ASSERT_GT(e.seen, 100);
  ASSERT_GT(e.mirrored, 100);
  EXPECT_LT(e.median_seen, 0.01);      // measured 0.0011 (8-bit photo, bilinear)
  EXPECT_LT(e.median_mirrored, 0.03);  // measured 0.012 (the mirror texel is the nearest, not exact)
  EXPECT_GT(e.report.mirrored_texels, 100);
}

TEST(PhotoTexture, NegativeControlAShiftedCameraFails) {
  const Scene s = MakeScene(50 * kDeg, 0.0);
  Camera shifted = s.fit.camera;
  shifted.cx += 4;
  EXPECT_GT(Measure(s, shifted, Sharp(false)).median_seen, 0.01);
}

TEST(PhotoTexture, ShadingDivisionTakesOutALightGradient) {
  const Scene s = MakeScene(0.0, 0.5);  // light from the camera's +x: ×(1 + 0.5 n_x)
  const TextureErrors with = Measure(s, s.fit.camera, Sharp(true));
  const TextureErrors without = Measure(s, s.fit.camera, Sharp(false));
  EXPECT_GT(with.report.shading[1], 0.1);  // a_x found
  EXPECT_LT(with.median_seen, 0.75 * without.median_seen);  // measured 0.146 vs 0.240
}

TEST(PhotoTexture, LeavesTheMouthCavityProcedural) {
  const Scene s = MakeScene(0.0, 0.0);
  GeneratedIdentity before = s.generator->GenerateIdentity({.seed = 1}, nullptr).value();
  GeneratedIdentity after = before;
  ASSERT_TRUE(ApplyPhotoTexture(*s.rig, s.generator->activation(), s.photo, s.fit, after.maps).ok());
  const TexelMask cavity = RegionTexelMask(*s.rig->head, *s.rig->map_bindings, {"mouth_interior", "teeth"});
  int checked = 0;
  for (size_t t = 0; t < cavity.size(); ++t) {
    if (!cavity[t]) continue;
    ++checked;
    for (int c = 0; c < kAttrChannels; ++c) ASSERT_EQ(after.maps.texel(int(t))[c], before.maps.texel(int(t))[c]);
  }
  EXPECT_GT(checked, 50);
}

TEST(PhotoTexture, RejectsMismatchedInput) {
  const Scene s = MakeScene(0.0, 0.0);
  GeneratedIdentity identity = s.generator->GenerateIdentity({.seed = 1}, nullptr).value();
  AttributeMaps wrong(64);
  EXPECT_EQ(ApplyPhotoTexture(*s.rig, s.generator->activation(), s.photo, s.fit, wrong).status().code(),
            absl::StatusCode::kInvalidArgument);
  Rgb8Image small = s.photo;
  small.width = 100;
  EXPECT_EQ(ApplyPhotoTexture(*s.rig, s.generator->activation(), small, s.fit, identity.maps).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace gaia
