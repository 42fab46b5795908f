// File: photo_texture.h
//
// ApplyPhotoTexture: a user's photo projected into an identity's UV colour map (the DC colour of
// Ā, attribute_maps.h), issue 17's texture step. For every map texel of the photo region (the
// face island and the eyeballs; not the mouth cavity or teeth, which stay procedural) the head
// posed with the fitted parameters (landmark_fit.h) gives a surface point p and normal n in the
// photo's camera:
//
//   visible   z(p) ≤ depth(π(p)) + depth_tolerance          (a z-buffer of the posed mesh)
//   weight    w = smoothstep(min_cos, full_cos, n·(−p/|p|))  (the surface's angle to the camera)
//   colour    c = photo(π(p)) / ŝ(n)                        (bilinear; ŝ below)
//
// ŝ is a low-order shading division: the luminance of the visible skin texels is fitted by
// least squares as s(n) = a₀ + a·n (first-order spherical harmonics in the camera's frame) and
// ŝ = s(n)/mean(s), so the photo's light gradient is taken out and a head turn does not carry its
// shadows around. Texels the photo sees badly take the colour of their mirror image (the texel
// nearest to (−x, y, z) on the rest head) where that one is seen better:
//
//   α = w + (1 − w)·w_m,   c = (w·c + (1 − w)·w_m·c_m) / α
//
// α is feathered over feather_texels at the region's border (the seams), and the procedural
// appearance outside the photo — neck, ears, unseen skin — is toned to the photo's skin by the
// per-channel gain mean(photo skin)/mean(procedural skin) over well-seen skin texels, so the seams
// blend. Finally rgb = lerp(procedural (toned), c, α) is written back through InverseColorDc and
// the higher SH coefficients are scaled by 1 − α (the photo has no view-dependent colour).
//
//   ASSIGN_OR_RETURN(PhotoTextureReport r, ApplyPhotoTexture(rig, k, photo, fit, generated.maps));
#pragma once

#include "absl/status/statusor.h"
#include "core/attributes/activation.h"
#include "core/attributes/attribute_maps.h"
#include "core/uv/avatar_rig.h"
#include "core/io/image_decode.h"
#include "core/photo/landmark_fit.h"

namespace gaia {

struct PhotoTextureOptions {
  double min_cos = 0.2;
  double full_cos = 0.6;
  double depth_tolerance = 0.004;  // model units (metres)
  int max_depth_side = 1024;       // the z-buffer's longest side (pixels)
  int feather_texels = 6;
  bool shading_division = true;
};

struct PhotoTextureReport {
  int region_texels = 0;     // texels that may take the photo's colour
  int seen_texels = 0;       // with w > 0
  int mirrored_texels = 0;   // whose colour came mostly (> half) from the mirror image
  Eigen::Vector4d shading = Eigen::Vector4d::Zero();  // a₀, a_x, a_y, a_z of s(n)
  Vec3d skin_gain = Vec3d::Ones();
};

// `maps` must be the rig's map resolution; `photo` the fitted image (fit.camera's size).
// INVALID_ARGUMENT otherwise, or when the photo sees no skin texel.
absl::StatusOr<PhotoTextureReport> ApplyPhotoTexture(const AvatarRig& rig, const ActivationConstants& k,
                                                     const Rgb8Image& photo, const LandmarkFit& fit,
                                                     AttributeMaps& maps, const PhotoTextureOptions& options = {});

}  // namespace gaia
