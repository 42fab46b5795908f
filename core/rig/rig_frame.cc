#include "core/rig/rig_frame.h"

#include <algorithm>
#include <array>
#include <type_traits>
#include <utility>
#include <cmath>
#include <span>

#include "absl/strings/str_format.h"
#include "core/encode/byte_stream.h"
#include "core/encode/delta_channels.h"
#include "core/encode/texel_prediction.h"

namespace gaia {
namespace {

constexpr char kRigFrameMagic[8] = {'G', 'A', 'I', 'A', 'R', 'D', '0', '1'};
constexpr uint32_t kFrameVersion = 1;
// eyelids 2, rotation 3, neck 3, jaw 3, eyes 6, translation 3 after the E ψ.
constexpr int kPoseFloats = 20;
// The channels' first components: offsets, ln scales, rotations, opacity, SH.
constexpr int kOffset = 0, kLogScale = 3, kRotation = 6, kOpacity = 10, kSh = 11;

absl::Status InvalidFrame(const std::string& what) { return absl::InvalidArgumentError("RIG frame: " + what); }

// The pose arrays of a frame, in wire order.
template <typename Params, typename Float = std::remove_reference_t<decltype(*std::declval<Params&>().eyelids.data())>>
std::array<std::span<Float>, 6> PoseArrays(Params& p) {
  return {std::span<Float>(p.eyelids), std::span<Float>(p.rotation), std::span<Float>(p.neck_pose),
          std::span<Float>(p.jaw_pose), std::span<Float>(p.eyes_pose), std::span<Float>(p.translation)};
}

// Channel k of Gaussian g's change from the identity.
float ChangeOf(const LiftedAttributes& current, const LiftedAttributes& identity, size_t g, int k) {
  if (k < kLogScale) return current.offsets[3 * g + k] - identity.offsets[3 * g + k];
  if (k < kRotation) {
    const float s = current.scales[3 * g + k - kLogScale], s_identity = identity.scales[3 * g + k - kLogScale];
    return s == s_identity ? 0.0f : std::log(s / s_identity);
  }
  if (k < kOpacity) return current.rotations[4 * g + k - kRotation] - identity.rotations[4 * g + k - kRotation];
  if (k == kOpacity) return current.opacities[g] - identity.opacities[g];
  return current.sh[kShDegree1Floats * g + k - kSh] - identity.sh[kShDegree1Floats * g + k - kSh];
}

// Gaussian g's lift: the identity's changed by `delta` (its 23 channels).
void ApplyChange(const LiftedAttributes& identity, const float* delta, size_t g, LiftedAttributes& lifted) {
  for (int i = 0; i < 3; ++i) {
    lifted.offsets[3 * g + i] = identity.offsets[3 * g + i] + delta[kOffset + i];
    lifted.scales[3 * g + i] = identity.scales[3 * g + i] * std::exp(delta[kLogScale + i]);
  }
  const float* q_t = identity.rotations.data() + 4 * g;
  float* q = lifted.rotations.data() + 4 * g;
  float norm = 0;
  for (int i = 0; i < 4; ++i) {
    q[i] = q_t[i] + delta[kRotation + i];
    norm += q[i] * q[i];
  }
  const bool turned = delta[kRotation] != 0 || delta[kRotation + 1] != 0 || delta[kRotation + 2] != 0 ||
                      delta[kRotation + 3] != 0;
  if (turned && norm > 0) {
    const float inverse = 1.0f / std::sqrt(norm);
    for (int i = 0; i < 4; ++i) q[i] *= inverse;
  }
  lifted.opacities[g] = identity.opacities[g] + delta[kOpacity];
  for (int i = 0; i < kShDegree1Floats; ++i) {
    lifted.sh[kShDegree1Floats * g + i] = identity.sh[kShDegree1Floats * g + i] + delta[kSh + i];
  }
}

}  // namespace

RigFrameEncoder::RigFrameEncoder() : zstd_(NewFastCompressor()) {}

void RigFrameEncoder::Encode(const FlameParams& frame, int expr_dim, const LiftedAttributes& current,
                             const LiftedAttributes& identity, const GaussianQuantizedLayout& layout,
                             uint64_t sequence, std::string& out) {
  layout_.Update(layout);
  const size_t d = layout_.dynamic_index.size();
  deltas_.resize(kRigChannels * d);
  for (size_t i = 0; i < d; ++i) {
    const size_t g = static_cast<size_t>(layout_.dynamic_index[i]);
    for (int k = 0; k < kRigChannels; ++k) deltas_[k * d + i] = ChangeOf(current, identity, g, k);
  }
  body_.resize(kRigChannels * d);
  DeltaLevels levels[kRigChannels];
  size_t coded = 0;
  for (int k = 0; k < kRigChannels; ++k) {
    levels[k] = PutDeltaChannel(std::span<const float>(deltas_.data() + k * d, d), layout_.dynamic_above, codes_,
                                body_.data() + coded * d);
    if (levels[k].step > 0) ++coded;
  }
  body_.resize(coded * d);

  out.assign(kRigFrameMagic, 8);
  Put(out, kFrameVersion);
  Put(out, static_cast<uint32_t>(identity.size()));
  Put(out, static_cast<uint32_t>(d));
  Put(out, static_cast<uint32_t>(expr_dim));
  Put(out, sequence);
  for (int l = 0; l < expr_dim; ++l) Put(out, l < static_cast<int>(frame.expr.size()) ? frame.expr[l] : 0.0f);
  for (std::span<const float> a : PoseArrays(frame)) {
    for (float x : a) Put(out, x);
  }
  for (const DeltaLevels& l : levels) Put(out, l.step);
  for (const DeltaLevels& l : levels) Put(out, l.zero);
  Put(out, static_cast<uint32_t>(body_.size()));
  if (!body_.empty()) AppendCompressed(zstd_.get(), body_.data(), body_.size(), scratch_, out);
}

absl::StatusOr<uint64_t> ApplyRigFrame(std::string_view bytes, const RigStatic& part, FlameParams& params,
                                       LiftedAttributes& lifted) {
  ByteReader r(bytes);
  uint32_t version, n, d, e, body_size;
  uint64_t sequence;
  if (!r.Magic(kRigFrameMagic)) return InvalidFrame("magic is not GAIARD01");
  if (!r.Get(version)) return InvalidFrame("truncated header");
  if (version != kFrameVersion) return InvalidFrame(absl::StrFormat("version %d, expected %d", version, kFrameVersion));
  if (!r.Get(n) || !r.Get(d) || !r.Get(e) || !r.Get(sequence)) return InvalidFrame("truncated header");
  if (n != static_cast<uint32_t>(part.size()) || d != part.dynamic_index.size() ||
      e != static_cast<uint32_t>(part.expr_dim())) {
    return InvalidFrame(absl::StrFormat("N = %d, D = %d, E = %d do not match the static part (%d, %d, %d)", n, d, e,
                                   part.size(), part.dynamic_index.size(), part.expr_dim()));
  }
  params.shape.clear();
  params.expr.resize(e);
  bool finite = r.GetFloats(params.expr.data(), e);
  for (std::span<float> a : PoseArrays(params)) finite = finite && r.GetFloats(a.data(), a.size());
  DeltaLevels levels[kRigChannels];
  float step[kRigChannels];
  if (!finite || !r.GetFloats(step, kRigChannels)) return InvalidFrame("truncated header");
  for (int k = 0; k < kRigChannels; ++k) {
    if (!r.Get(levels[k].zero)) return InvalidFrame("truncated header");
    if (!std::isfinite(step[k]) || step[k] < 0) return InvalidFrame(absl::StrFormat("channel %d: step is not ≥ 0", k));
    levels[k].step = step[k];
  }
  if (!r.Get(body_size)) return InvalidFrame("truncated header");
  for (float x : params.expr) finite = finite && std::isfinite(x);
  for (std::span<float> a : PoseArrays(params)) {
    for (float x : a) finite = finite && std::isfinite(x);
  }
  if (!finite) return InvalidFrame("non-finite parameter");
  const size_t coded = static_cast<size_t>(std::count_if(step, step + kRigChannels, [](float s) { return s > 0; }));
  if (body_size != coded * d) {
    return InvalidFrame(absl::StrFormat("body_size %d, expected %d (%d coded channels × D = %d)", body_size, coded * d,
                                   coded, d));
  }
  std::vector<uint8_t> body;
  if (body_size > 0) {
    if (absl::Status s = DecompressFrames(r.Rest(), body_size, body); !s.ok()) return InvalidFrame(std::string(s.message()));
  } else if (!r.AtEnd()) {
    return InvalidFrame("bytes after a frame without a body");
  }
  std::vector<float> deltas(kRigChannels * static_cast<size_t>(d));
  std::vector<uint8_t> codes;
  const uint8_t* plane = body.data();
  for (int k = 0; k < kRigChannels; ++k) {
    const bool has_plane = levels[k].step > 0;
    GetDeltaChannel(has_plane ? plane : nullptr, part.dynamic_above, levels[k], codes);
    if (has_plane) plane += d;
    for (size_t i = 0; i < d; ++i) deltas[kRigChannels * i + k] = DequantizeDelta(codes[i], levels[k]);
  }
  for (size_t i = 0; i < d; ++i) {
    ApplyChange(part.identity, deltas.data() + kRigChannels * i, static_cast<size_t>(part.dynamic_index[i]), lifted);
  }
  return sequence;
}

}  // namespace gaia
