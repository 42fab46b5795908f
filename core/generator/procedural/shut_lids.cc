#include "core/generator/procedural/shut_lids.h"

#include <cmath>
#include <optional>

#include "core/generator/procedural/baked_light.h"
#include "core/generator/procedural/texel_surface.h"
#include "core/render/sh.h"

namespace gaia {
namespace {

// The frame of a triangle with vertices p (TriangleFrame, texel_surface.h).
std::optional<Mat3f> CornerFrame(const std::array<Vec3f, 3>& p, const Eigen::Matrix2f& uv_inverse) {
  Eigen::Matrix<float, 3, 2> e3;
  e3 << p[1] - p[0], p[2] - p[0];
  return TriangleFrame(e3 * uv_inverse);
}

// The lid's painted DC display colour and band-1 component along its open normal, which the
// relight scales and lays along the outer normal each frame.
void PaintedColour(ShutLidTexel& lid, const ActivationConstants& k) {
  float sh[kAttrColorChannels];
  ActivateColor(lid.colour.data(), sh, k);
  for (int c = 0; c < 3; ++c) {
    lid.dc[c] = kShC0 * sh[c] + 0.5f;
    // (x, y, z) of the band-1 vector from its (y, −z, x) coefficients: painted along the painted
    // normal (WriteRaw).
    lid.band1_along[c] = Vec3f(sh[9 + c], sh[3 + c], -sh[6 + c]).dot(lid.open_frame.col(2));
  }
}

}  // namespace

std::vector<std::pair<int, ShutLidTexel>> ShutLidTexels(const ProceduralGenerator& generator,
                                                         const GeneratedIdentity& identity, const Points3f& neutral) {
  std::vector<std::pair<int, ShutLidTexel>> out;
  const HeadModel& head = *generator.rig().head;
  if (!head.has_eyelids()) return out;
  const UvBindings& b = *generator.rig().map_bindings;
  const std::vector<int>& mask = generator.mask_gaussians();
  for (size_t m = 0; m < mask.size(); ++m) {
    const int g = mask[m];
    if (!generator.shut_lid()[g]) continue;
    ShutLidTexel lid;
    const int face = b.face[g];
    float left = 0, right = 0;
    for (int k = 0; k < 3; ++k) {
      const int v = head.faces(face, k);
      left += head.l_eyelid.row(v).norm();
      right += head.r_eyelid.row(v).norm();
    }
    lid.eye = left >= right ? 0 : 1;
    const Points3f& closing = lid.eye == 0 ? head.l_eyelid : head.r_eyelid;
    Eigen::Matrix2f e2;
    for (int k = 0; k < 3; ++k) {
      const int v = head.faces(face, k);
      lid.corner[k] = neutral.row(v).transpose();
      lid.closing[k] = closing.row(v).transpose();
    }
    for (int k = 1; k <= 2; ++k) {
      e2.col(k - 1) = (head.uv.row(head.uv_faces(face, k)) - head.uv.row(head.uv_faces(face, 0))).transpose();
    }
    if (std::abs(e2.determinant()) < 1e-12f) continue;
    lid.uv_inverse = e2.inverse();
    const std::optional<Mat3f> frame = CornerFrame(lid.corner, lid.uv_inverse);
    if (!frame) continue;
    lid.open_frame = *frame;
    const float* a = identity.maps.texel(b.texel[g]);
    for (int c = 0; c < 3; ++c) lid.rotation[c] = a[kAttrRotation + c];
    for (int c = 0; c < kAttrColorChannels; ++c) lid.colour[c] = a[kAttrColor + c];
    // The normal the texel was painted and lit with: its Gaussian's third axis (WriteRaw).
    const Eigen::Vector4f q = ActivateRotation(lid.rotation.data(), generator.activation());
    lid.painted_rotation = Eigen::Quaternionf(q[0], q[1], q[2], q[3]);
    const Vec3f painted = lid.painted_rotation.toRotationMatrix().col(2);
    lid.open_occlusion = generator.occlusion()[g];
    lid.shut_occlusion = generator.shut_occlusion()[g];
    lid.open_light = BakedLight(painted) * lid.open_occlusion;
    // Orient the triangle's frame to the painted normal's side.
    lid.flipped = lid.open_frame.col(2).dot(painted) < 0;
    if (lid.flipped) lid.open_frame.col(1) *= -1, lid.open_frame.col(2) *= -1;
    PaintedColour(lid, generator.activation());
    out.emplace_back(static_cast<int>(m), lid);
  }
  return out;
}

void TurnShutLid(const ShutLidTexel& lid, const std::array<float, 2>& eyelids, float shade,
                 const ActivationConstants& k, float* delta) {
  const float e = eyelids[lid.eye];
  if (e == 0.0f) return;
  std::array<Vec3f, 3> now;
  for (int i = 0; i < 3; ++i) now[i] = lid.corner[i] + e * lid.closing[i];
  std::optional<Mat3f> frame = CornerFrame(now, lid.uv_inverse);
  if (!frame) return;
  // The skin's outer side now: its triangle's own normal (the mesh winds outward). A flipped
  // triangle lies folded over in the open lid, painted with the fold's outer normal; it unfolds as
  // the lid closes, so its turned frame faces into the eye and must not light it.
  const Vec3f outer = frame->col(2);
  if (lid.flipped) frame->col(1) *= -1, frame->col(2) *= -1;
  const Mat3f turn = *frame * lid.open_frame.transpose();
  const Eigen::Quaternionf q = Eigen::Quaternionf(turn) * lid.painted_rotation;
  const Vec3f rotation = InverseRotation(q, k);
  for (int c = 0; c < 3; ++c) delta[kAttrRotation + c] = rotation[c] - lid.rotation[c];
  // Relit by the outer normal: the DC's display colour and band 1 scaled by the gain, band 1 (a
  // vector along the painted normal, procedural_generator.cc) laid along the outer normal.
  const float occlusion = lid.open_occlusion + e * (lid.shut_occlusion - lid.open_occlusion);
  const float relight = lid.open_light > 0 ? BakedLight(outer) * occlusion / lid.open_light : 1.0f;
  const float gain = (1.0f + shade) * relight;
  for (int c = 0; c < 3; ++c) {
    delta[kAttrColor + c] = InverseColorDc(gain * lid.dc[c], k) - lid.colour[c];
    const Vec3f band1 = gain * lid.band1_along[c] * outer;
    const float turned[3] = {band1.y(), -band1.z(), band1.x()};
    for (int b = 0; b < 3; ++b) {
      delta[kAttrColor + 3 * (b + 1) + c] = InverseColorCoefficient(turned[b], k) - lid.colour[3 * (b + 1) + c];
    }
  }
}

}  // namespace gaia
