// File: avatar_rig.h
//
// AvatarRig: what every identity on one head model and map resolution shares — the head, the
// UV bindings of the Gaussians (sample grid) and of the maps, the masks M / mouth / eyeballs on
// the map grid (and M's texels as a list), each Gaussian's bilinear taps into the maps, and its
// skinning data (Eq. 10):
// blend weights W_g = Σ_k b_k·W[v_k], whether W_g is a single joint, the nearest vertex for the
// ablation, and the interpolated eyelid blendshapes. Built once, shared read-only.
//
//   ASSIGN_OR_RETURN(auto rig, BuildAvatarRig(head, /*sample_resolution=*/256, /*map_resolution=*/256));
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <tuple>
#include <vector>

#include "absl/status/statusor.h"
#include "core/head/head_model.h"
#include "core/uv/bilinear.h"
#include "core/uv/uv_bindings.h"
#include "core/uv/uv_masks.h"

namespace gaia {

struct EyelidBinding {
  int gaussian;
  Vec3f left, right;  // I'(l_eyelid), I'(r_eyelid) at the Gaussian
};

struct AvatarRig {
  std::shared_ptr<const HeadModel> head;
  std::shared_ptr<const UvBindings> bindings;      // Gaussians (sample grid)
  std::shared_ptr<const UvBindings> map_bindings;  // texels of the maps (same object when equal)
  UvMasks masks;                                   // on the map grid
  std::vector<int> mask_texels;                    // texels of M, increasing: what Eq. 6 composes
  std::vector<int> mask_slot;                      // [T·T] index into mask_texels, −1 outside M
  std::vector<BilinearTaps> taps;                  // [G] into the maps
  // Gaussians whose taps read a texel of M: the only ones an expression can change (Eq. 6).
  std::vector<int> expression_gaussians;
  std::vector<Eigen::Matrix<float, kNumJoints, 1>> blend_weights;  // [G] W_g
  std::vector<int> single_joint;   // [G] j when W_g is one-hot (to 1e-6), else −1
  std::vector<int> nearest_vertex; // [G] the binding's vertex of largest barycentric weight
  std::vector<EyelidBinding> eyelids;  // Gaussians with a nonzero eyelid blendshape

  int size() const { return bindings->size(); }
  int map_resolution() const { return map_bindings->resolution; }
};

// INVALID_ARGUMENT for resolutions out of range or a layout that binds nothing.
absl::StatusOr<std::shared_ptr<const AvatarRig>> BuildAvatarRig(std::shared_ptr<const HeadModel> head,
                                                                 int sample_resolution,
                                                                 int map_resolution);

// A rig over given bindings (e.g. a checkpoint's own sample grid); `map_bindings` fixes the map
// resolution and carries the masks. Both must come from `head`.
std::shared_ptr<const AvatarRig> AssembleAvatarRig(std::shared_ptr<const HeadModel> head,
                                                   std::shared_ptr<const UvBindings> bindings,
                                                   std::shared_ptr<const UvBindings> map_bindings);

// Rigs (and so bindings) built once per (head model, sample and map resolution) and shared;
// thread-safe. The cache keeps each model alive while it holds its rig.
class AvatarRigCache {
 public:
  absl::StatusOr<std::shared_ptr<const AvatarRig>> Get(std::shared_ptr<const HeadModel> head,
                                                       int sample_resolution, int map_resolution);

 private:
  std::mutex mu_;
  std::map<std::tuple<const HeadModel*, int, int>, std::shared_ptr<const AvatarRig>> rigs_;
};

}  // namespace gaia
