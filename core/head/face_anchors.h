// File: face_anchors.h
//
// FaceAnchors: landmarks of a head model — eye centres (the eye joints), eyeball radius, mouth
// centre and half-width (the "lips" region), nose tip and base (the "nose" region) — and a head
// frame: origin between the eyes, unit the interocular distance, axes the model's (y up, z
// forward, +x the subject's left). They depend on the head alone: the procedural painter places
// features by them (head-frame coordinates q = (p − origin)/unit work on any FLAME-like head,
// whatever its scale), and every caller frames the default camera by them (FramingOrbit).
//
//   const FaceAnchors anchors = ComputeFaceAnchors(head);
//   const Camera camera = OrbitCamera(FramingOrbit(anchors, /*yaw=*/0.3, /*pitch=*/0, 1.0), 512, 512);
#pragma once

#include <array>

#include "core/head/head_model.h"
#include "core/render/camera.h"
#include "core/util/math.h"

namespace gaia {

struct FaceAnchors {
  Vec3f origin = Vec3f::Zero();
  float unit = 0.063f;
  std::array<Vec3f, 2> eye;          // [left (+x), right], model units
  float eyeball_radius = 0.0125f;
  Vec3f mouth = Vec3f::Zero();       // centre of the lips
  float mouth_half_width = 0.025f;
  Vec3f nose_tip = Vec3f::Zero();
  float nose_base_y = 0.0f;          // lowest nose point (model y)
  float nose_half_width = 0.019f;
  Vec3f ears = Vec3f::Zero();        // midpoint between the ears (the head's vertical axis)

  Vec3f ToHead(const Vec3f& p) const { return (p - origin) / unit; }
};

// From the template (v_template) of `head`; missing regions fall back to typical proportions.
FaceAnchors ComputeFaceAnchors(const HeadModel& head);

// The default framing of a head: an orbit around its centre (below and behind the eyes) at a
// distance that fits the whole head in the frame at the normalized focal 4.2647, times
// `radius_scale`.
OrbitParams FramingOrbit(const FaceAnchors& anchors, double yaw, double pitch, double radius_scale);

}  // namespace gaia
