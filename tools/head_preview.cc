#include "tools/head_preview.h"

#include <cmath>

#include "core/head/lbs.h"
#include "core/head/procedural_head.h"

namespace gaia {
namespace {

const Vec3f kSkin(0.62f, 0.40f, 0.30f);
const Vec3f kHair(0.09f, 0.055f, 0.035f);
const Vec3f kBrow(0.10f, 0.06f, 0.04f);
const Vec3f kLips(0.55f, 0.22f, 0.20f);
const Vec3f kSclera(0.80f, 0.78f, 0.74f);
const Vec3f kIris(0.16f, 0.30f, 0.45f);
const Vec3f kPupil(0.01f, 0.01f, 0.01f);
const Vec3f kTeeth(0.78f, 0.74f, 0.64f);
const Vec3f kMouth(0.25f, 0.05f, 0.06f);

void Paint(Points3f& albedo, const HeadModel& head, const std::string& region, const Vec3f& c) {
  auto it = head.masks.find(region);
  if (it == head.masks.end()) return;
  for (int v : it->second) albedo.row(v) = c.transpose();
}

// Iris and pupil by the angle between a vertex and the eyeball's forward axis (+z).
void PaintEye(Points3f& albedo, const HeadModel& head, const std::string& region, int joint) {
  auto it = head.masks.find(region);
  if (it == head.masks.end()) return;
  const Vec3f centre = (head.j_regressor.row(joint) * head.v_template).transpose();
  for (int v : it->second) {
    const Vec3f d = (head.v_template.row(v).transpose() - centre).normalized();
    const float angle = std::acos(Clamp(d.z(), -1.0f, 1.0f));
    const Vec3f c = angle < 0.20f ? kPupil : angle < 0.46f ? kIris : kSclera;
    albedo.row(v) = c.transpose();
  }
}

// Brows: a band of the face above each eye.
void PaintBrows(Points3f& albedo, const HeadModel& head) {
  auto it = head.masks.find("face");
  if (it == head.masks.end()) return;
  for (int v : it->second) {
    const Vec3f p = head.v_template.row(v).transpose();
    const float ax = std::abs(p.x());
    const float centre_y = 0.0485f + 0.004f * std::exp(-Square((ax - 0.030f) / 0.012f));
    if (ax > 0.011f && ax < 0.052f && std::abs(p.y() - centre_y) < 0.0042f && p.z() > 0.05f) {
      albedo.row(v) = kBrow.transpose();
    }
  }
}

FlameParams WithExpr(const HeadModel& head, int component, float value) {
  FlameParams p;
  p.expr.assign(std::min(head.n_expr, component + 1), 0.0f);
  if (component < head.n_expr) p.expr[component] = value;
  return p;
}

FlameParams WithShape(const HeadModel& head, std::initializer_list<std::pair<int, float>> betas) {
  FlameParams p;
  p.shape.assign(std::min<int>(head.n_shape, kProceduralNumSemanticShape), 0.0f);
  for (auto [k, value] : betas) {
    if (k < static_cast<int>(p.shape.size())) p.shape[k] = value;
  }
  return p;
}

}  // namespace

Points3f HeadAlbedo(const HeadModel& head) {
  Points3f albedo(head.num_vertices(), 3);
  albedo.rowwise() = kSkin.transpose();
  Paint(albedo, head, "scalp", kHair);
  Paint(albedo, head, "left_ear", kSkin * 0.95f);
  Paint(albedo, head, "right_ear", kSkin * 0.95f);
  Paint(albedo, head, "lips", kLips);
  Paint(albedo, head, "mouth_interior", kMouth);
  Paint(albedo, head, "teeth", kTeeth);
  PaintBrows(albedo, head);
  PaintEye(albedo, head, "left_eyeball", kLeftEyeJoint);
  PaintEye(albedo, head, "right_eyeball", kRightEyeJoint);
  return albedo;
}

PreviewCamera HeadPreviewCamera(int size) {
  PreviewCamera camera;
  camera.eye = Vec3f(0.16f, 0.06f, 0.62f);
  camera.target = Vec3f(0.0f, -0.005f, 0.0f);
  camera.fov_y_degrees = 25.0f;
  camera.width = camera.height = size;
  return camera;
}

std::vector<ContactSheetTile> ContactSheetTiles(const HeadModel& head) {
  std::vector<ContactSheetTile> tiles;
  tiles.push_back({"neutral", FlameParams()});
  FlameParams jaw;
  jaw.jaw_pose = {0.28f, 0.0f, 0.0f};
  tiles.push_back({"jaw open", jaw});
  tiles.push_back({"smile", WithExpr(head, kExprSmile, 1.4f)});
  tiles.push_back({"brow raise", WithExpr(head, kExprBrowRaise, 1.5f)});
  FlameParams blink;
  blink.eyelids = {1.0f, 1.0f};
  tiles.push_back({"blink", blink});
  FlameParams gaze;
  gaze.eyes_pose = {0.0f, 0.45f, 0.0f, 0.0f, 0.45f, 0.0f};
  tiles.push_back({"gaze left", gaze});
  FlameParams turned;
  turned.neck_pose = {0.05f, -0.55f, 0.0f};
  turned.jaw_pose = {0.08f, 0.0f, 0.0f};
  tiles.push_back({"head turned", turned});
  tiles.push_back({"identity B", WithShape(head, {{kShapeHeadWidth, 1.8f}, {kShapeJawWidth, 1.5f},
                                                  {kShapeNoseWidth, 1.5f}, {kShapeChin, -1.0f},
                                                  {kShapeEyeSpacing, 1.0f}})});
  tiles.push_back({"identity C", WithShape(head, {{kShapeHeadWidth, -1.5f}, {kShapeFaceLength, 1.6f},
                                                  {kShapeNoseLength, 1.8f}, {kShapeChin, 1.5f},
                                                  {kShapeCheekbones, 1.5f}, {kShapeLipFullness, 1.5f}})});
  return tiles;
}

RgbImage RenderHeadContactSheet(const HeadModel& head, int tile_size) {
  const Points3f albedo = HeadAlbedo(head);
  const PreviewCamera camera = HeadPreviewCamera(tile_size);
  LbsEngine lbs(head);
  PosedHead posed;
  std::vector<RgbImage> images;
  for (const ContactSheetTile& tile : ContactSheetTiles(head)) {
    lbs.Pose(tile.params, posed);
    images.push_back(RenderMeshPreview(posed.vertices, head.faces, albedo, camera,
                                       Vec3f(0.93f, 0.93f, 0.93f)));
  }
  return ComposeGrid(images, 3, Vec3f(1, 1, 1), 4);
}

}  // namespace gaia
