// File: in_process_avatar.h — what gaia-server should send for one identity, computed in the test
// process by the offline tools' pipeline (tools/avatar_scene.h) at the server's UV resolution: the
// posed Gaussians of a frame (SH band 1 turned with the head, as every output carries it:
// docs/gaussian-buffers.md) and the image of a frame as the 8-bit pixels a PNG stores. Frames and
// cameras are built by the tests themselves, not through server/proto_convert, so a wrong field
// mapping there shows as a difference.
//
//   auto expected = InProcessAvatar::Create(64, {.seed = 5});
//   client::Rgb8Image want = expected->Image(params, camera, background);
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "client/rgb8_image.h"
#include "core/avatar/avatar.h"
#include "core/head/flame_params.h"
#include "core/render/camera.h"
#include "gtest/gtest.h"
#include "tools/avatar_scene.h"

namespace gaia {

// Float RGB in [0, 1] to 8 bits as the server's image encoder stores it: clamped, NaN → 0,
// round(v·255).
inline client::Rgb8Image Quantized(const RgbImage& image) {
  client::Rgb8Image out;
  out.width = image.width;
  out.height = image.height;
  out.rgb.resize(image.rgb.size());
  for (size_t i = 0; i < image.rgb.size(); ++i) {
    const float v = std::isnan(image.rgb[i]) ? 0.0f : std::clamp(image.rgb[i], 0.0f, 1.0f);
    out.rgb[i] = static_cast<uint8_t>(std::lround(v * 255.0f));
  }
  return out;
}

// Mean squared error of two same-sized 8-bit images, in 8-bit units².
inline double MeanSquaredError(const client::Rgb8Image& a, const client::Rgb8Image& b) {
  double sum = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) sum += (a.rgb[i] - b.rgb[i]) * (a.rgb[i] - b.rgb[i]);
  return sum / static_cast<double>(a.rgb.size());
}

inline double PsnrDb(const client::Rgb8Image& a, const client::Rgb8Image& b) {
  return 10 * std::log10(255.0 * 255.0 / std::max(MeanSquaredError(a, b), 1e-12));
}

// "equal", or how the images differ (sizes; pixels that differ and the largest difference).
inline std::string ImageDifference(const client::Rgb8Image& got, const client::Rgb8Image& want) {
  if (got.width != want.width || got.height != want.height || got.rgb.size() != want.rgb.size()) {
    return "size " + std::to_string(got.width) + "x" + std::to_string(got.height) + ", expected " +
           std::to_string(want.width) + "x" + std::to_string(want.height);
  }
  int differing = 0, largest = 0;
  for (size_t p = 0; p < want.rgb.size(); p += 3) {
    int d = 0;
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(got.rgb[p + c] - want.rgb[p + c]));
    differing += d > 0;
    largest = std::max(largest, d);
  }
  if (differing == 0) return "equal";
  return std::to_string(differing) + " of " + std::to_string(want.rgb.size() / 3) + " pixels differ, by up to " +
         std::to_string(largest) + "/255";
}

// Fraction of the pixels whose colour is not `background` (the head's share of the frame).
inline double CoveredFraction(const client::Rgb8Image& image, const Vec3f& background) {
  RgbImage flat = MakeRgbImage(1, 1, background);
  const client::Rgb8Image bg = Quantized(flat);
  size_t covered = 0;
  for (size_t p = 0; p < image.rgb.size(); p += 3) {
    covered += !std::equal(bg.rgb.begin(), bg.rgb.end(), image.rgb.begin() + static_cast<ptrdiff_t>(p));
  }
  return image.rgb.empty() ? 0.0 : static_cast<double>(covered) / static_cast<double>(image.rgb.size() / 3);
}

class InProcessAvatar {
 public:
  // nullptr (with a test failure) if the scene or the identity cannot be made.
  static std::unique_ptr<InProcessAvatar> Create(int uv_resolution, const IdentitySpec& spec) {
    auto scene = AvatarScene::Create("procedural", uv_resolution);
    if (!scene.ok()) {
      ADD_FAILURE() << scene.status();
      return nullptr;
    }
    auto identity = (*scene)->NewIdentity(spec);
    if (!identity.ok()) {
      ADD_FAILURE() << identity.status();
      return nullptr;
    }
    std::unique_ptr<InProcessAvatar> a(new InProcessAvatar());
    a->gaussian_avatar_ = (*scene)->NewAvatar(*identity);
    a->image_avatar_ = (*scene)->NewAvatar(*identity);
    a->neutral_avatar_ = (*scene)->NewAvatar(*identity);
    a->neutral_avatar_->SetExpressionAppearance(false);
    a->scene_ = *std::move(scene);
    return a;
  }

  // The posed Gaussians a GAUSSIANS_* stream carries for `frame` (valid until the next call).
  const GaussianCloud& Gaussians(const FlameParams& frame) { return gaussian_avatar_->Animate(frame); }
  // The same with OutputConfig.neutral_appearance (no expression branch).
  const GaussianCloud& NeutralGaussians(const FlameParams& frame) { return neutral_avatar_->Animate(frame); }

  // The pixels of the PNG the server sends for `frame`.
  client::Rgb8Image Image(const FlameParams& frame, const Camera& camera, const Vec3f& background) {
    return Quantized(scene_->Render(image_avatar_->Animate(frame), camera, background));
  }

  // The server's orbit camera (yaw, pitch, radius as in gaia.v1.Camera.Orbit; radius 1 = default).
  Camera Orbit(double yaw, double pitch, double radius, int width, int height) const {
    return OrbitCamera(scene_->DefaultOrbit(yaw, pitch, radius), width, height);
  }

 private:
  InProcessAvatar() = default;
  std::unique_ptr<AvatarScene> scene_;
  std::unique_ptr<Avatar> gaussian_avatar_, image_avatar_, neutral_avatar_;
};

}  // namespace gaia
