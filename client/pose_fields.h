// File: pose_fields.h
//
// The fixed-length per-frame fields of FlameParams, with their track names (VHAP/GaussianAvatars
// npz keys; SMIRK's `eyelids`), so the track readers and writers can walk them in one loop.
//
//   for (PoseField field : kPoseFields) {
//     std::span<float> values = PoseFieldValues(params, field);   // e.g. 3 floats of jaw_pose
//     ... PoseFieldName(field) ...                                 // "jaw_pose"
//   }
#pragma once

#include <array>
#include <span>
#include <string>

#include "core/head/flame_params.h"

namespace gaia::client {

enum class PoseField { kEyelids, kRotation, kNeckPose, kJawPose, kEyesPose, kTranslation };

inline constexpr std::array<PoseField, 6> kPoseFields = {
    PoseField::kEyelids, PoseField::kRotation, PoseField::kNeckPose,
    PoseField::kJawPose, PoseField::kEyesPose, PoseField::kTranslation};

// "eyelids", "rotation", "neck_pose", "jaw_pose", "eyes_pose", "translation".
std::string PoseFieldName(PoseField field);

// Number of values: 2 (eyelids), 6 (eyes_pose) or 3.
int PoseFieldSize(PoseField field);

std::span<float> PoseFieldValues(FlameParams& params, PoseField field);
std::span<const float> PoseFieldValues(const FlameParams& params, PoseField field);

}  // namespace gaia::client
