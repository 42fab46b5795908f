#include "core/rig/rig_animator.h"

#include <chrono>

#include "core/avatar/skin.h"
#include "core/rig/rig_frame.h"
#include "core/util/timing.h"

namespace gaia {

RigAnimator::RigAnimator(std::shared_ptr<const RigStatic> part, ThreadPool* pool)
    : part_(std::move(part)), pool_(pool), lbs_(*part_->head), templ_(part_->identity) {
  cloud_.Resize(part_->size(), 1);
  cloud_.scales = templ_.lifted.scales;
  cloud_.opacities = templ_.lifted.opacities;
  cloud_.sh = templ_.lifted.sh;
}

absl::StatusOr<uint64_t> RigAnimator::Apply(std::string_view frame) {
  using Clock = std::chrono::steady_clock;
  auto start = Clock::now();
  FlameParams params = params_;
  absl::StatusOr<uint64_t> sequence = ApplyRigFrame(frame, *part_, params, templ_.lifted);
  if (!sequence.ok()) return sequence.status();
  params_ = std::move(params);
  timings_.decode_ms = MsSince(start);
  start = Clock::now();
  lbs_.Pose(params_, posed_);
  timings_.lbs_ms = MsSince(start);
  start = Clock::now();
  const AvatarRig& rig = *part_->rig;
  const SkinningOptions options;  // the server's: band 1 turns with the head
  if (part_->composition == Composition::kAgora) {
    SkinAgora(rig, templ_.lifted, posed_, options, pool_, cloud_);
  } else {
    // What the server's lift passes through skinning unchanged: s and o (SH is turned by Skin).
    for (int g : part_->dynamic_index) {
      for (int i = 0; i < 3; ++i) cloud_.scales[3 * g + i] = templ_.lifted.scales[3 * g + i];
      cloud_.opacities[g] = templ_.lifted.opacities[g];
    }
    TemplatePositions(*rig.bindings, posed_.v_posed, templ_.lifted.offsets, pool_, templ_.positions);
    Skin(rig, templ_, posed_, params_, options, pool_, cloud_);
  }
  timings_.skin_ms = MsSince(start);
  return sequence;
}

}  // namespace gaia
