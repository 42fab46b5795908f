#include "tools/render_set_command.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

#include "absl/strings/str_format.h"
#include "core/head/landmark_embedding.h"
#include "core/head/lbs.h"
#include "core/io/camera_json.h"
#include "core/io/file_bytes.h"
#include "core/util/status_macros.h"
#include "nlohmann/json.hpp"
#include "tools/avatar_scene.h"
#include "tools/render_ply_command.h"
#include "tools/render_set.h"

namespace gaia {
namespace {

using nlohmann::json;

json PointsJson(const Points3f& points) {
  json out = json::array();
  for (int i = 0; i < points.rows(); ++i) {
    if (!points.row(i).allFinite()) {
      out.push_back(nullptr);
      continue;
    }
    out.push_back({points(i, 0), points(i, 1), points(i, 2)});
  }
  return out;
}

// u = fx·x/z + cx, v = fy·y/z + cy in the camera's OpenCV axes (camera.h).
json ProjectedJson(const Points3f& world, const Camera& camera) {
  json out = json::array();
  for (int i = 0; i < world.rows(); ++i) {
    if (!world.row(i).allFinite()) {
      out.push_back(nullptr);
      continue;
    }
    const Vec3d p = camera.rotation() * world.row(i).transpose().cast<double>() + camera.translation();
    out.push_back({camera.fx * p.x() / p.z() + camera.cx, camera.fy * p.y() / p.z() + camera.cy});
  }
  return out;
}

// A_1 (the neck joint's transform, which carries the root's) plus the frame's translation.
json HeadToWorldJson(const PosedHead& posed) {
  Mat4f m = posed.joint_transforms[kNeckJoint];
  m.topRightCorner<3, 1>() += posed.translation;
  json out = json::array();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out.push_back(m(r, c));
  }
  return out;
}

// One identity at a time: consecutive entries with the same seed and β reuse it.
class IdentityRun {
 public:
  explicit IdentityRun(AvatarScene& scene) : scene_(scene), lbs_(*scene.rig().head) {}

  absl::Status Select(uint64_t seed, const std::vector<float>& beta) {
    if (avatar_ && seed == seed_ && beta == beta_) return absl::OkStatus();
    IdentitySpec spec;
    spec.seed = seed;
    spec.beta = beta;
    ASSIGN_OR_RETURN(auto identity, scene_.NewIdentity(spec));
    avatar_ = scene_.NewAvatar(identity);
    seed_ = seed;
    beta_ = beta;
    FlameParams rest;
    rest.shape = identity->generated->beta;
    PosedHead posed;
    lbs_.Pose(rest, posed);
    const HeadModel& head = *scene_.rig().head;
    rest_landmarks_ = LandmarkPoints(head.landmarks, head.faces, posed.vertices);
    return absl::OkStatus();
  }

  Avatar& avatar() { return *avatar_; }
  const Points3f& rest_landmarks() const { return rest_landmarks_; }

 private:
  AvatarScene& scene_;
  LbsEngine lbs_;
  std::unique_ptr<Avatar> avatar_;
  uint64_t seed_ = 0;
  std::vector<float> beta_;
  Points3f rest_landmarks_;
};


}  // namespace

absl::Status RunRenderSet(const std::string& set_path, const AvatarCommandOptions& options) {
  RETURN_IF_ERROR(ValidateAvatarCommandOptions(options));
  ASSIGN_OR_RETURN(const std::string text, ReadFileBytes(set_path, "render set"));
  ASSIGN_OR_RETURN(const std::vector<RenderSetEntry> set, ParseRenderSet(text));
  ASSIGN_OR_RETURN(const Vec3f background, ParseBackground(options.background));
  ASSIGN_OR_RETURN(auto scene, AvatarScene::Create(options.head_model, options.uv_resolution, options.generator,
                                                   options.weights, options.expression_approx));
  const HeadModel& head = *scene->rig().head;
  for (size_t i = 0; i < set.size(); ++i) {
    if (absl::Status s = ValidateFlameParams(set[i].params, head); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrFormat("render set[%d].params: %s", i, s.message()));
    }
  }
  std::error_code ec;
  std::filesystem::create_directories(options.out_path, ec);
  if (ec) return absl::NotFoundError("--out: cannot create '" + options.out_path + "': " + ec.message());

  IdentityRun run(*scene);
  json renders = json::array();
  for (const RenderSetEntry& e : set) {
    RETURN_IF_ERROR(run.Select(e.seed, e.params.shape));
    const GaussianCloud& cloud = run.avatar().Animate(e.params);
    const Camera camera = OrbitCamera(scene->DefaultOrbit(e.yaw, e.pitch), options.resolution, options.resolution);
    const std::string image = e.name + ".png";
    RETURN_IF_ERROR(WritePngDisplay(options.out_path + "/" + image, scene->Render(cloud, camera, background)));
    const Points3f landmarks = LandmarkPoints(head.landmarks, head.faces, run.avatar().posed().vertices);
    renders.push_back({{"name", e.name},
                       {"image", image},
                       {"seed", e.seed},
                       {"yaw", e.yaw},
                       {"pitch", e.pitch},
                       {"camera", json::parse(CameraToJson(camera))},
                       {"head_to_world", HeadToWorldJson(run.avatar().posed())},
                       {"landmarks", PointsJson(landmarks)},
                       {"landmarks_rest", PointsJson(run.rest_landmarks())},
                       {"landmarks_2d", ProjectedJson(landmarks, camera)}});
  }
  const json doc = {{"head_model", options.head_model},
                    {"generator", options.generator},
                    {"resolution", options.resolution},
                    {"renders", renders}};
  RETURN_IF_ERROR(WriteFileAtomically(options.out_path + "/renders.json", doc.dump(1) + "\n", "--out"));
  std::printf("render-set: wrote %zu renders to %s\n", set.size(), options.out_path.c_str());
  return absl::OkStatus();
}

}  // namespace gaia
