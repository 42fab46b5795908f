// File: flame_params.h
//
// FlameParams: one frame of FLAME-style parameters, with the names of the VHAP/GaussianAvatars
// track npz (`shape`, `expr`, `rotation`, `neck_pose`, `jaw_pose`, `eyes_pose`, `translation`)
// plus SMIRK's `eyelids`. Angles are axis-angle radians; translation is in model units (metres).
//
//   FlameParams p;
//   p.expr = {1.5f};           // ψ_0; missing components are zero
//   p.jaw_pose = {0.3f, 0, 0};  // open the jaw
//   RETURN_IF_ERROR(ValidateFlameParams(p, model));
#pragma once

#include <array>
#include <vector>

#include "absl/status/status.h"

namespace gaia {

struct HeadModel;

struct FlameParams {
  std::vector<float> shape;               // β, at most HeadModel::n_shape (zero-padded)
  std::vector<float> expr;                // ψ, at most HeadModel::n_expr (zero-padded)
  std::array<float, 2> eyelids{};         // SMIRK eyelid closure: [left, right], 0 open … 1 closed
  std::array<float, 3> rotation{};        // global (root joint 0) axis-angle
  std::array<float, 3> neck_pose{};       // joint 1 axis-angle
  std::array<float, 3> jaw_pose{};        // joint 2 axis-angle
  std::array<float, 6> eyes_pose{};       // joints 3 (left eye) then 4 (right eye), axis-angle
  std::array<float, 3> translation{};     // added after skinning
};

// Largest |axis-angle| component and |translation| component accepted (radians / model units):
// far beyond any plausible head pose, small enough that float math stays finite.
inline constexpr float kMaxPoseComponent = 100.0f;
inline constexpr float kMaxTranslationComponent = 1000.0f;
// Largest |β|, |ψ| or |eyelid| coefficient accepted.
inline constexpr float kMaxCoefficient = 1000.0f;

// Checks dimensions against `model` and that every number is finite and within the limits above.
// Returns INVALID_ARGUMENT naming the field, the index and the limit, e.g.
// "expr: 120 values, the model has at most 100" or "jaw_pose[1]: not finite".
absl::Status ValidateFlameParams(const FlameParams& params, const HeadModel& model);

}  // namespace gaia
