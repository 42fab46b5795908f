#include "client/pose_fields.h"

namespace gaia::client {

std::string PoseFieldName(PoseField field) {
  switch (field) {
    case PoseField::kEyelids: return "eyelids";
    case PoseField::kRotation: return "rotation";
    case PoseField::kNeckPose: return "neck_pose";
    case PoseField::kJawPose: return "jaw_pose";
    case PoseField::kEyesPose: return "eyes_pose";
    case PoseField::kTranslation: return "translation";
  }
  return "";
}

int PoseFieldSize(PoseField field) {
  return static_cast<int>(PoseFieldValues(FlameParams{}, field).size());
}

std::span<float> PoseFieldValues(FlameParams& params, PoseField field) {
  switch (field) {
    case PoseField::kEyelids: return params.eyelids;
    case PoseField::kRotation: return params.rotation;
    case PoseField::kNeckPose: return params.neck_pose;
    case PoseField::kJawPose: return params.jaw_pose;
    case PoseField::kEyesPose: return params.eyes_pose;
    case PoseField::kTranslation: return params.translation;
  }
  return {};
}

std::span<const float> PoseFieldValues(const FlameParams& params, PoseField field) {
  return PoseFieldValues(const_cast<FlameParams&>(params), field);
}

}  // namespace gaia::client
