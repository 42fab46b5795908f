#include "tools/fit_photo_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>
#include <span>

#include "core/head/head_model_source.h"
#include "core/io/camera_json.h"
#include "core/head/lbs.h"
#include "core/io/file_bytes.h"
#include "core/photo/photo_fit.h"
#include "core/photo/photo_identity.h"
#include "core/util/status_macros.h"
#include "nlohmann/json.hpp"
#include "tools/avatar_scene.h"
#include "tools/image_io.h"

namespace gaia {
namespace {

using nlohmann::json;

constexpr double kDegreesPerRadian = 180.0 / kPi;

json PointsJson(const Landmarks68& points) {
  json out = json::array();
  for (const Vec2d& p : points) out.push_back(p.allFinite() ? json{p.x(), p.y()} : json(nullptr));
  return out;
}

json ParamsJson(const FlameParams& p) {
  return {{"shape", p.shape}, {"expr", p.expr}, {"jaw_pose", p.jaw_pose}, {"eyelids", p.eyelids}};
}

json FitJson(const std::string& photo, const PhotoFit& f) {
  const FaceBox& b = f.face.detection.box;
  FlameParams neutral;
  neutral.shape = f.fit.params.shape;
  return {{"photo", photo},
          {"width", f.image.width},
          {"height", f.image.height},
          {"detection", {{"score", f.face.detection.score}, {"box", {b.x, b.y, b.width, b.height}}}},
          {"landmarks", PointsJson(f.face.landmarks)},
          {"fitted_landmarks", PointsJson(f.fit.fitted)},
          {"rms_inner_px", f.fit.rms_inner_px},
          {"rms_jaw_px", f.fit.rms_jaw_px},
          {"face_size_px", f.fit.face_size_px},
          {"iterations", f.fit.iterations},
          {"view", {{"yaw_deg", f.fit.view.yaw * kDegreesPerRadian}, {"pitch_deg", f.fit.view.pitch * kDegreesPerRadian},
                    {"roll_deg", f.fit.view.roll * kDegreesPerRadian}}},
          {"camera", json::parse(CameraToJson(f.fit.camera))},
          {"params", ParamsJson(f.fit.params)},
          {"neutral", ParamsJson(neutral)}};
}

// The preview's frame: the face's box grown kPreviewMargin times about its centre (kept inside
// the photo), scaled to kPreviewSide pixels wide, so the mesh and points are legible at any photo
// size. to_preview maps photo pixels to preview pixels.
constexpr double kPreviewMargin = 1.8;
constexpr int kPreviewSide = 512;

struct PreviewFrame {
  double x0, y0, scale;
  int width, height;
  Vec2d to_preview(const Vec2d& p) const { return (p - Vec2d(x0, y0)) * scale; }
};

PreviewFrame FrameOf(const PhotoFit& f) {
  const FaceBox& b = f.face.detection.box;
  const double side = std::min({kPreviewMargin * std::max(b.width, b.height), double(f.image.width), double(f.image.height)});
  const double x0 = std::clamp(b.x + 0.5 * b.width - 0.5 * side, 0.0, f.image.width - side);
  const double y0 = std::clamp(b.y + 0.5 * b.height - 0.5 * side, 0.0, f.image.height - side);
  return {x0, y0, kPreviewSide / side, kPreviewSide, kPreviewSide};
}

// The frame's part of the photo (nearest sample), display-referred (its sRGB samples as they are).
RgbImage PhotoImage(const Rgb8Image& photo, const PreviewFrame& frame) {
  RgbImage out = MakeRgbImage(frame.width, frame.height, Vec3f::Zero());
  for (int y = 0; y < frame.height; ++y) {
    for (int x = 0; x < frame.width; ++x) {
      const int sx = std::clamp(static_cast<int>(frame.x0 + (x + 0.5) / frame.scale), 0, photo.width - 1);
      const int sy = std::clamp(static_cast<int>(frame.y0 + (y + 0.5) / frame.scale), 0, photo.height - 1);
      const uint8_t* p = photo.Pixel(sx, sy);
      SetPixel(out, x, y, Vec3f(p[0], p[1], p[2]) / 255.0f);
    }
  }
  return out;
}

void Blend(RgbImage& image, int x, int y, const Vec3f& colour, float alpha) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height) return;
  SetPixel(image, x, y, (1 - alpha) * PixelAt(image, x, y) + alpha * colour);
}

void DrawLine(RgbImage& image, const Vec2d& a, const Vec2d& b, const Vec3f& colour, float alpha) {
  const int steps = static_cast<int>(std::ceil(std::max(std::abs(b.x() - a.x()), std::abs(b.y() - a.y())))) + 1;
  if (steps > 4 * (image.width + image.height)) return;  // off-screen or degenerate
  for (int s = 0; s <= steps; ++s) {
    const Vec2d p = a + (b - a) * (static_cast<double>(s) / steps);
    Blend(image, static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())), colour, alpha);
  }
}

void DrawDot(RgbImage& image, const Vec2d& c, int radius, const Vec3f& colour) {
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      if (dx * dx + dy * dy <= radius * radius) {
        Blend(image, static_cast<int>(std::floor(c.x())) + dx, static_cast<int>(std::floor(c.y())) + dy, colour, 1.0f);
      }
    }
  }
}

// The face's frame of the photo, the fitted mesh's front-facing triangles of the "face" region
// over it, then the landmarks.
RgbImage Preview(const HeadModel& head, const PhotoFit& f) {
  const PreviewFrame frame = FrameOf(f);
  RgbImage image = PhotoImage(f.image, frame);
  LbsEngine lbs(head);
  PosedHead posed;
  lbs.Pose(f.fit.params, posed);
  const Camera& cam = f.fit.camera;
  std::vector<Vec3d> c(head.num_vertices());
  std::vector<Vec2d> uv(head.num_vertices());
  for (int v = 0; v < head.num_vertices(); ++v) {
    c[v] = cam.rotation() * posed.vertices.row(v).transpose().cast<double>() + cam.translation();
    uv[v] = frame.to_preview(Vec2d(cam.fx * c[v].x() / c[v].z() + cam.cx, cam.fy * c[v].y() / c[v].z() + cam.cy));
  }
  std::vector<bool> in_face(head.num_vertices(), false);
  if (auto it = head.masks.find("face"); it != head.masks.end()) {
    for (int v : it->second) in_face[v] = true;
  }
  const Vec3f mesh_colour(0.3f, 0.85f, 1.0f);
  for (int t = 0; t < head.num_faces(); ++t) {
    const int a = head.faces(t, 0), b = head.faces(t, 1), d = head.faces(t, 2);
    if (!in_face[a] || !in_face[b] || !in_face[d]) continue;
    const Vec3d normal = (c[b] - c[a]).cross(c[d] - c[a]);
    if (normal.dot(c[a]) >= 0) continue;  // facing away from the camera
    DrawLine(image, uv[a], uv[b], mesh_colour, 0.2f);
    DrawLine(image, uv[b], uv[d], mesh_colour, 0.2f);
    DrawLine(image, uv[d], uv[a], mesh_colour, 0.2f);
  }
  for (const Vec2d& p : f.face.landmarks) DrawDot(image, frame.to_preview(p), 4, Vec3f(0.1f, 0.9f, 0.2f));
  for (const Vec2d& p : f.fit.fitted) {
    if (p.allFinite()) DrawDot(image, frame.to_preview(p), 2, Vec3f(1.0f, 0.15f, 0.1f));
  }
  return image;
}

struct AvatarView {
  const char* name;
  FlameParams params;
  double yaw;
};

std::vector<AvatarView> AvatarViews() {
  constexpr double kTurn = 20 * M_PI / 180;
  FlameParams smile, jaw, brows, frown;
  smile.expr = {0, 1.2f};
  jaw.jaw_pose = {0.3f, 0, 0};
  brows.expr = {0, 0, 0, 1.5f};
  frown.expr = {0, 0, 1.2f, 0, 1.0f};
  return {{"neutral", {}, 0},      {"smile", smile, 0}, {"jaw_open", jaw, 0}, {"brow_raise", brows, 0},
          {"frown", frown, 0},     {"turn_left", {}, -kTurn}, {"turn_right", {}, kTurn}};
}

// The photo's identity rendered in AvatarViews(), each file and the sheet.
absl::Status WriteAvatarRenders(const FitPhotoOptions& o, PhotoFit fit) {
  std::error_code ec;
  std::filesystem::create_directories(o.avatar_dir, ec);
  if (ec) return absl::NotFoundError("--avatar: cannot create '" + o.avatar_dir + "': " + ec.message());
  ASSIGN_OR_RETURN(auto scene, AvatarScene::Create(o.head_model, 256));
  IdentitySpec spec;
  spec.seed = o.seed;
  ASSIGN_OR_RETURN(const PhotoIdentity photo,
                   CreatePhotoIdentityFromFit(scene->rig(), scene->generator(), std::move(fit), spec, nullptr));
  auto avatar = scene->NewAvatar(photo.identity);
  constexpr int kSide = 512;
  const std::vector<AvatarView> views = AvatarViews();
  const Vec3f background(1, 1, 1);
  RgbImage sheet = MakeRgbImage(kSide * static_cast<int>(views.size()), kSide, background);
  for (size_t v = 0; v < views.size(); ++v) {
    const Camera camera = OrbitCamera(scene->DefaultOrbit(views[v].yaw, 0.0), kSide, kSide);
    const RgbImage image = scene->Render(avatar->Animate(views[v].params), camera, background);
    RETURN_IF_ERROR(WritePngDisplay(o.avatar_dir + "/" + views[v].name + ".png", image));
    for (int y = 0; y < kSide; ++y) {
      for (int x = 0; x < kSide; ++x) SetPixel(sheet, static_cast<int>(v) * kSide + x, y, PixelAt(image, x, y));
    }
  }
  const IdentitySpec::PhotoAppearance& look = photo.appearance;
  std::printf("fit-photo: avatar: %d photo texels (%d seen, %d mirrored), skin %.2f %.2f %.2f, hair %s%.2f %.2f %.2f, "
              "skin gain %.2f %.2f %.2f -> %s\n",
              photo.texture.region_texels, photo.texture.seen_texels, photo.texture.mirrored_texels, look.skin[0],
              look.skin[1], look.skin[2], look.hair_seen ? "" : "(not seen, drawn kept) ", look.hair[0], look.hair[1],
              look.hair[2], photo.texture.skin_gain.x(), photo.texture.skin_gain.y(), photo.texture.skin_gain.z(),
              o.avatar_dir.c_str());
  return WritePngDisplay(o.avatar_dir + "/sheet.png", sheet);
}


}  // namespace

absl::Status RunFitPhoto(const FitPhotoOptions& o) {
  if (o.out_path.empty()) return absl::InvalidArgumentError("--out is required");
  ASSIGN_OR_RETURN(const std::string bytes, ReadFileBytes(o.photo_path, "photo"));
  absl::StatusOr<FaceModels> models = LoadFaceModels(o.face_models, {.threads = 1});
  if (!models.ok()) return absl::Status(models.status().code(), "--face-models: " + std::string(models.status().message()));
  ASSIGN_OR_RETURN(auto head, LoadHeadModel(o.head_model));
  ASSIGN_OR_RETURN(PhotoFit fit,
                   FitPhoto(*models, *head, {reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()}, "photo"));
  RETURN_IF_ERROR(WriteFileAtomically(o.out_path, FitJson(o.photo_path, fit).dump(1) + "\n", "--out"));
  if (!o.preview_path.empty()) RETURN_IF_ERROR(WritePngDisplay(o.preview_path, Preview(*head, fit)));
  std::printf("fit-photo: face %.0f×%.0f px (score %.3f), yaw %.1f° pitch %.1f° roll %.1f°, rms %.2f px -> %s\n",
              fit.face.detection.box.width, fit.face.detection.box.height, fit.face.detection.score,
              fit.fit.view.yaw * kDegreesPerRadian, fit.fit.view.pitch * kDegreesPerRadian, fit.fit.view.roll * kDegreesPerRadian, fit.fit.rms_inner_px,
              o.out_path.c_str());
  if (!o.avatar_dir.empty()) return WriteAvatarRenders(o, std::move(fit));
  return absl::OkStatus();
}

}  // namespace gaia
