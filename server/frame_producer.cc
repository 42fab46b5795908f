#include "server/frame_producer.h"

#include <chrono>

#include "core/util/timing.h"

namespace gaia {
namespace {

using Clock = std::chrono::steady_clock;

// The avatar's split on the wire: LBS, the expression branch, compose + lift, skin.
void SetAvatarTimings(const AvatarTimings& t, v1::StageTimings& out) {
  out.set_lbs_ms(t.lbs_ms);
  out.set_expression_ms(t.expression_ms);
  out.set_lift_ms(t.compose_ms + t.lift_ms);
  out.set_skin_ms(t.skin_ms);
}

// GAUSSIANS_Q's prediction neighbourhood: the Gaussians' texels on the rig's sample grid.
GaussianQuantizedLayout QuantizedLayout(const StreamSession& s) {
  const AvatarRig& rig = s.avatar->rig();
  return {rig.bindings->resolution, rig.bindings->texel, rig.expression_gaussians};
}

// RIG's dynamic Gaussians: those whose lift an expression can change (every one under AGORA's
// composition, which recomposes them all).
GaussianQuantizedLayout RigLayout(StreamSession& s) {
  GaussianQuantizedLayout layout = QuantizedLayout(s);
  if (s.avatar->composition() != Composition::kAgora) return layout;
  if (s.every_gaussian.empty()) {
    s.every_gaussian.resize(layout.texel.size());
    for (size_t g = 0; g < s.every_gaussian.size(); ++g) s.every_gaussian[g] = static_cast<int>(g);
  }
  layout.dynamic_index = s.every_gaussian;
  return layout;
}

}  // namespace

GaussianDType DTypeOf(v1::OutputFormat format) {
  return format == v1::GAUSSIANS_F16 ? GaussianDType::kF16 : GaussianDType::kF32;
}

absl::Status ProduceFrame(Executor& executor, StreamSession& s, const FlameParams& params, v1::Frame& frame) {
  // RIG's client skins the Gaussians itself.
  const bool rig = s.output.format == v1::RIG;
  if (rig) s.avatar->AnimateCanonical(params);
  const GaussianCloud& cloud = rig ? s.avatar->cloud() : s.avatar->Animate(params);
  v1::StageTimings& timings = *frame.mutable_timings();
  SetAvatarTimings(s.avatar->timings(), timings);
  frame.set_format(s.output.format);
  std::string& payload = *frame.mutable_payload();
  if (s.output.gaussians()) {
    const auto start = Clock::now();
    const std::vector<int>& dynamic = s.avatar->rig().expression_gaussians;
    if (rig) {
      s.rig.Encode(params, s.expr_dim, s.avatar->canonical(), s.avatar->identity().lifted, RigLayout(s),
                   frame.sequence(), payload);
    } else if (s.output.format == v1::GAUSSIANS_Q) {
      s.quantized.Encode(cloud, CanonicalOf(s.avatar->canonical()), CanonicalOf(s.avatar->identity().lifted),
                         QuantizedLayout(s), frame.sequence(), payload, executor.pool());
    } else {
      EncodeGaussianDynamic(cloud, dynamic, frame.sequence(), DTypeOf(s.output.format), payload);
    }
    timings.set_render_ms(0);
    timings.set_encode_ms(MsSince(start));
    frame.set_width(0);
    frame.set_height(0);
    return absl::OkStatus();
  }
  auto start = Clock::now();
  RenderOptions options;
  options.background = s.output.background;
  executor.renderer().Render(cloud, s.camera, options, s.render);
  timings.set_render_ms(MsSince(start));
  start = Clock::now();
  if (auto st = executor.image_encoder().Encode(s.render.rgb.data(), s.camera.width, s.camera.height, s.encoding,
                                                payload);
      !st.ok()) {
    return st;
  }
  timings.set_encode_ms(MsSince(start));
  frame.set_width(s.camera.width);
  frame.set_height(s.camera.height);
  return absl::OkStatus();
}

std::string StaticGaussianPayload(StreamSession& s) {
  // The identity's canonical lift, whether or not a frame was animated first (Render encodes the
  // static part after its frame).
  const LiftedAttributes& lifted = s.avatar->identity().lifted;
  GaussianCloud canonical(s.avatar->cloud().size(), s.avatar->cloud().sh_degree);
  canonical.rotations = lifted.rotations;
  canonical.scales = lifted.scales;
  canonical.opacities = lifted.opacities;
  canonical.sh = lifted.sh;
  const std::vector<int>& dynamic = s.avatar->rig().expression_gaussians;
  if (s.output.format == v1::RIG) {
    const Avatar& avatar = *s.avatar;
    return EncodeRigStatic({.head = avatar.rig().head.get(),
                            .beta = avatar.identity().generated->beta,
                            .rig = &avatar.rig(),
                            .lifted = &lifted,
                            .dynamic_index = RigLayout(s).dynamic_index,
                            .expr_dim = s.expr_dim,
                            .composition = avatar.composition(),
                            .camera = s.camera,
                            .background = s.output.background});
  }
  if (s.output.format == v1::GAUSSIANS_Q) return EncodeGaussianQuantizedStatic(canonical, QuantizedLayout(s));
  return EncodeGaussianStatic(canonical, dynamic, DTypeOf(s.output.format));
}

}  // namespace gaia
