#include "core/avatar/avatar.h"

#include <algorithm>
#include <chrono>

#include "core/avatar/skin.h"
#include "core/util/timing.h"

namespace gaia {
namespace {

// Runs `step` and stores its wall time in `ms`.
template <typename F>
void Timed(double& ms, F&& step) {
  const auto start = std::chrono::steady_clock::now();
  step();
  ms = MsSince(start);
}

}  // namespace

Avatar::Avatar(std::shared_ptr<const AvatarRig> rig, std::shared_ptr<const Identity> identity,
               const Generator& generator, ThreadPool* pool, SkinningOptions options)
    : rig_(std::move(rig)),
      identity_(std::move(identity)),
      activation_(generator.activation()),
      composition_(generator.composition()),
      options_(options),
      pool_(pool),
      branch_(generator.NewExpressionBranch(identity_->generated)),
      lbs_(*rig_->head),
      delta_(rig_->map_resolution()),
      composed_(*rig_),
      templ_(*identity_, *rig_) {
  params_.shape = identity_->generated->beta;
  cloud_.Resize(rig_->size(), 1);
  cloud_.scales = templ_.lifted.scales;
  cloud_.opacities = templ_.lifted.opacities;
  cloud_.sh = templ_.lifted.sh;
}

void Avatar::SetExpressionAppearance(bool on) {
  if (!on) std::fill(delta_.values.begin(), delta_.values.end(), 0.0f);
  expression_appearance_ = on;
}

void Avatar::SetFrame(const FlameParams& frame) {
  params_.expr = frame.expr;
  params_.eyelids = frame.eyelids;
  params_.rotation = frame.rotation;
  params_.neck_pose = frame.neck_pose;
  params_.jaw_pose = frame.jaw_pose;
  params_.eyes_pose = frame.eyes_pose;
  params_.translation = frame.translation;
}

ExpressionInput Avatar::ExpressionInputOfFrame() const {
  ExpressionInput input;
  input.expr = params_.expr;
  input.jaw_pose = params_.jaw_pose;
  input.eyelids = params_.eyelids;
  input.posed = &posed_;
  input.pool = pool_;
  return input;
}

const GaussianCloud& Avatar::Animate(const FlameParams& frame) {
  AnimateCanonical(frame);
  if (composition_ == Composition::kAgora) {
    Timed(timings_.skin_ms, [&] { SkinAgora(*rig_, templ_.lifted, posed_, options_, pool_, cloud_); });
  } else {
    Timed(timings_.skin_ms, [&] { Skin(*rig_, templ_, posed_, params_, options_, pool_, cloud_); });
  }
  return cloud_;
}

const LiftedAttributes& Avatar::AnimateCanonical(const FlameParams& frame) {
  const AttributeMaps& mean = identity_->generated->maps;
  timings_.skin_ms = 0;
  SetFrame(frame);
  Timed(timings_.lbs_ms, [&] { lbs_.Pose(params_, posed_); });
  timings_.expression_ms = 0;
  if (expression_appearance_) {
    Timed(timings_.expression_ms, [&] { branch_->Generate(ExpressionInputOfFrame(), delta_); });
  }
  if (composition_ == Composition::kAgora) {
    Timed(timings_.compose_ms, [&] { ComposeAgora(mean, delta_, *rig_, activation_, pool_, templ_.lifted); });
    timings_.lift_ms = 0;
    return templ_.lifted;
  }
  Timed(timings_.compose_ms, [&] { ComposeMaps(mean, delta_, *rig_, pool_, composed_); });
  Timed(timings_.lift_ms, [&] {
    Lift(*rig_, *identity_, composed_, activation_, posed_.v_posed, options_, pool_, templ_, cloud_);
  });
  return templ_.lifted;
}

}  // namespace gaia
