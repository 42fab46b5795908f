#include "core/encode/gaussian_quantized.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>

#include <Eigen/Geometry>

#include "absl/strings/str_format.h"
#include "core/encode/byte_stream.h"
#include "core/encode/delta_channels.h"
#include "core/encode/texel_prediction.h"
#include "core/encode/zstd_frames.h"
#include "core/render/sh_rotation.h"

namespace gaia {
namespace {

constexpr char kQuantizedStaticMagic[8] = {'G', 'A', 'I', 'A', 'Q', 'S', '0', '1'};
constexpr char kQuantizedFrameMagic[8] = {'G', 'A', 'I', 'A', 'Q', 'D', '0', '1'};
constexpr uint32_t kVersion = 3;
constexpr int kShDegree = 1;
constexpr int kShFloats = 12;
// The dynamic Gaussians' 8-bit channels, each a change from the identity's value: ln s (3),
// opacity, canonical SH (12).
constexpr int kChannels = 4 + kShFloats;
// The zstd frames the encoder splits the body into (the decoder takes any number).
constexpr int kZstdFrames = 2;
constexpr float kInvSqrt2 = 0.70710678118654752f;
constexpr uint32_t kRotationBits = 10;
constexpr uint32_t kRotationMax = (1u << kRotationBits) - 1;

// The planes: positions 3 × N, the largest component's index N, the other three components
// 3 × N, one of D for each of the `coded` dynamic channels (those with a step: a channel the frame
// leaves at the identity's values has none); then the six u16 fields' escapes, 2 bytes each.
constexpr int kEscapedFields = 6;
size_t PlaneBytes(size_t n, size_t d, size_t coded) { return 7 * n + coded * d; }
size_t CodedChannels(const float* step) { return static_cast<size_t>(std::count_if(step, step + kChannels, [](float s) { return s > 0; })); }
constexpr size_t kStaticHeader = 28;
// T² and every texel fit in 32 bits.
constexpr uint32_t kMaxResolution = 65535;
size_t StaticBytes(size_t n, size_t d) { return kStaticHeader + (4 + 3 + 1 + kShFloats) * 4 * n + 4 * d + 4 * n; }

// x in [lo, hi] to 0..levels: round((x − lo)·(levels / (hi − lo))), 0 where the range is empty
// (scale 0). Branch-free, so the loops over Gaussians vectorize.
float QuantizeScale(float lo, float hi, uint32_t levels) {
  return hi > lo ? static_cast<float>(levels) / (hi - lo) : 0.0f;
}
uint32_t Quantize(float x, float lo, float scale, float levels) {
  return static_cast<uint32_t>(std::min(levels, std::max(0.0f, (x - lo) * scale)) + 0.5f);  // NaN → 0
}
float Dequantize(uint32_t q, float lo, float hi, uint32_t levels) {
  return hi > lo ? lo + static_cast<float>(q) * ((hi - lo) / static_cast<float>(levels)) : lo;
}

// Smallest three: the largest |component| (the first of equals) made positive and dropped (its
// index in bits 31–30), the other three in order as 10 bits each over [−1/√2, 1/√2]. Selects, not
// branches: which component is largest is as good as random from one Gaussian to the next.
uint32_t PackRotation(const float* q) {
  int largest = 0;
  float magnitude = std::abs(q[0]);
  for (int i = 1; i < 4; ++i) {
    const bool larger = std::abs(q[i]) > magnitude;
    largest = larger ? i : largest;
    magnitude = larger ? std::abs(q[i]) : magnitude;
  }
  const float sign = q[largest] < 0 ? -1.0f : 1.0f;
  const float scale = QuantizeScale(-kInvSqrt2, kInvSqrt2, kRotationMax);
  uint32_t c[4];
  for (int i = 0; i < 4; ++i) c[i] = Quantize(sign * q[i], -kInvSqrt2, scale, kRotationMax);
  // The three besides `largest`, in order.
  const uint32_t kept0 = largest == 0 ? c[1] : c[0];
  const uint32_t kept1 = largest <= 1 ? c[2] : c[1];
  const uint32_t kept2 = largest <= 2 ? c[3] : c[2];
  return static_cast<uint32_t>(largest) << 30 | kept0 << 20 | kept1 << 10 | kept2;
}
void UnpackRotation(uint32_t packed, float* q) {
  const int largest = static_cast<int>(packed >> 30);
  float sum = 0;
  int shift = 20;
  for (int i = 0; i < 4; ++i) {
    if (i == largest) continue;
    q[i] = Dequantize((packed >> shift) & kRotationMax, -kInvSqrt2, kInvSqrt2, kRotationMax);
    sum += q[i] * q[i];
    shift -= 10;
  }
  q[largest] = std::sqrt(std::max(0.0f, 1.0f - sum));
  const float norm = std::sqrt(sum + q[largest] * q[largest]);
  for (int i = 0; i < 4; ++i) q[i] /= norm;
}

Eigen::Quaternionf QuaternionAt(const float* q) { return Eigen::Quaternionf(q[0], q[1], q[2], q[3]); }

// The skinning rotation R = q ⊗ q_T⁻¹ of a Gaussian with posed rotation q and template q_T.
Mat3f SkinningRotation(const float* q, const float* q_t) {
  return (QuaternionAt(q) * QuaternionAt(q_t).conjugate()).normalized().toRotationMatrix();
}

// The rotations' prediction: the item above counts only where its largest component is the same.
void RotationAbove(std::span<const int> above, std::span<const uint8_t> largest, std::vector<int>& out) {
  out.resize(above.size());
  for (size_t k = 0; k < above.size(); ++k) {
    const int u = above[k];
    out[k] = u >= 0 && largest[static_cast<size_t>(u)] == largest[k] ? u : -1;
  }
}

absl::Status Invalid(const char* part, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrFormat("GAUSSIANS_Q %s: %s", part, what));
}

bool AllFinite(const float* v, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace

std::string EncodeGaussianQuantizedStatic(const GaussianCloud& canonical, const GaussianQuantizedLayout& layout) {
  std::string out(kQuantizedStaticMagic, 8);
  Put(out, kVersion);
  Put(out, static_cast<uint32_t>(canonical.size()));
  Put(out, static_cast<uint32_t>(canonical.sh_degree));
  Put(out, static_cast<uint32_t>(layout.dynamic_index.size()));
  Put(out, static_cast<uint32_t>(layout.resolution));
  for (const std::vector<float>* v : {&canonical.rotations, &canonical.scales, &canonical.opacities, &canonical.sh}) {
    out.append(reinterpret_cast<const char*>(v->data()), v->size() * sizeof(float));
  }
  for (int g : layout.dynamic_index) Put(out, static_cast<uint32_t>(g));
  for (int t : layout.texel) Put(out, static_cast<uint32_t>(t));
  return out;
}

void GaussianQuantizedTables::Update(const GaussianQuantizedLayout& layout) {
  if (layout.resolution == resolution && std::ranges::equal(layout.texel, texel) &&
      std::ranges::equal(layout.dynamic_index, dynamic_index)) {
    return;
  }
  resolution = layout.resolution;
  texel.assign(layout.texel.begin(), layout.texel.end());
  dynamic_index.assign(layout.dynamic_index.begin(), layout.dynamic_index.end());
  above = ItemsAbove(texel, resolution);
  dynamic_above = SubsetItemsAbove(texel, dynamic_index, resolution);
}

// The layout (and its prediction tables) and the scratch of one stream's frames.
struct GaussianQuantizedEncoder::Context : GaussianQuantizedTables {
  // The body is compressed as kZstdFrames frames of consecutive parts, concurrently on a pool.
  ZstdCompressor cctx[kZstdFrames] = {NewFastCompressor(), NewFastCompressor()};
  std::vector<uint16_t> values[kEscapedFields];  // positions x, y, z; the kept rotation components
  std::vector<uint16_t> escapes[kEscapedFields];
  std::vector<uint8_t> largest;
  std::vector<float> deltas;                   // [kChannels, D]
  std::vector<uint8_t> codes[2];               // one channel's codes, for each of the two PutDynamic parts
  std::vector<uint8_t> scratch[kZstdFrames];   // zstd's output buffers
  std::string packed[kZstdFrames];             // the zstd frames

  // Channels [first, last)'s changes, channel-major into `deltas`: ln(s / s_identity) (0
  // without a log where s did not change), o − o_identity, sh − sh_identity.
  void DynamicDeltas(const CanonicalAttributes& current, const CanonicalAttributes& identity, int first, int last) {
    const size_t d = dynamic_index.size();
    for (size_t i = 0; i < d; ++i) {
      const size_t g = static_cast<size_t>(dynamic_index[i]);
      for (int k = first; k < std::min(last, 3); ++k) {
        const float s = current.scales[3 * g + k], s_identity = identity.scales[3 * g + k];
        deltas[k * d + i] = s == s_identity ? 0.0f : std::log(s / s_identity);
      }
      if (first <= 3 && 3 < last) deltas[3 * d + i] = current.opacities[g] - identity.opacities[g];
      for (int k = std::max(first, 4); k < last; ++k) {
        deltas[k * d + i] = current.sh[kShFloats * g + (k - 4)] - identity.sh[kShFloats * g + (k - 4)];
      }
    }
  }

  // Channels [first, last) as 8-bit codes of their changes (levels[k]), predicted over the
  // dynamic Gaussians; channel k's plane at planes + k·D where it is coded.
  // `q`: this part's scratch codes (the parts run concurrently).
  void PutDynamic(const CanonicalAttributes& current, const CanonicalAttributes& identity, int first, int last,
                  DeltaLevels* levels, uint8_t* planes, std::vector<uint8_t>& q) {
    const size_t d = dynamic_index.size();
    DynamicDeltas(current, identity, first, last);
    for (int k = first; k < last; ++k) {
      levels[k] = PutDeltaChannel(std::span<const float>(deltas.data() + k * d, d), dynamic_above, q, planes + k * d);
    }
  }

  // Positions as 16-bit fixed point in the box, the three axes predicted in one pass (the fast
  // path of PredictResiduals), into planes at `planes` (3 × N) and escapes 0–2.
  void PutPositions(const GaussianCloud& frame, const float* box_min, const float* box_max, uint8_t* planes) {
    const size_t n = static_cast<size_t>(frame.size());
    float scale[3];
    uint32_t previous[3] = {0, 0, 0};
    for (int a = 0; a < 3; ++a) scale[a] = QuantizeScale(box_min[a], box_max[a], 65535);
    // Plain pointers: the byte stores could alias a vector's own fields.
    const float* p = frame.positions.data();
    const int* up_of = above.data();
    uint16_t* q_of[3] = {values[0].data(), values[1].data(), values[2].data()};
    for (size_t g = 0; g < n; ++g) {
      const size_t u = AboveIndex(up_of[g]);
      const uint32_t keep = AboveMask(up_of[g], 0xFFFF);
      for (int a = 0; a < 3; ++a) {
        const uint32_t q = Quantize(p[3 * g + a], box_min[a], scale[a], 65535);
        q_of[a][g] = static_cast<uint16_t>(q);
        const uint32_t v = (q - (q_of[a][u] & keep)) & 0xFFFF;
        PutEscaped(ZigZag((v - previous[a]) & 0xFFFF, 16), planes[a * n + g], escapes[a]);
        previous[a] = v;
      }
    }
  }

  // Rotations as smallest three: the largest components' plane at `planes` (N), then the three
  // kept components predicted over the items above with the same largest one (3 × N, escapes
  // 3–5).
  void PutRotations(const GaussianCloud& frame, uint8_t* planes) {
    const size_t n = static_cast<size_t>(frame.size());
    uint8_t* largest_plane = planes;
    planes += n;
    uint32_t previous[3] = {0, 0, 0};
    const float* rotation = frame.rotations.data();
    const int* up_of = above.data();
    uint16_t* q_of[3] = {values[3].data(), values[4].data(), values[5].data()};
    for (size_t g = 0; g < n; ++g) {
      const uint32_t packed = PackRotation(rotation + 4 * g);
      const uint8_t largest = static_cast<uint8_t>(packed >> 30);
      largest_plane[g] = largest;
      const int above_g = up_of[g];
      const int up = largest_plane[AboveIndex(above_g)] == largest ? above_g : -1;
      const size_t u = AboveIndex(up);
      const uint32_t keep = AboveMask(up, kRotationMax);
      for (int i = 0; i < 3; ++i) {
        const uint32_t q = (packed >> (20 - 10 * i)) & kRotationMax;
        q_of[i][g] = static_cast<uint16_t>(q);
        const uint32_t v = (q - (q_of[i][u] & keep)) & kRotationMax;
        PutEscaped(ZigZag((v - previous[i]) & kRotationMax, kRotationBits), planes[i * n + g], escapes[3 + i]);
        previous[i] = v;
      }
    }
  }
};

GaussianQuantizedEncoder::GaussianQuantizedEncoder() : context_(std::make_unique<Context>()) {}
GaussianQuantizedEncoder::~GaussianQuantizedEncoder() = default;
GaussianQuantizedEncoder::GaussianQuantizedEncoder(GaussianQuantizedEncoder&&) noexcept = default;
GaussianQuantizedEncoder& GaussianQuantizedEncoder::operator=(GaussianQuantizedEncoder&&) noexcept = default;

void GaussianQuantizedEncoder::Encode(const GaussianCloud& frame, const CanonicalAttributes& current,
                                      const CanonicalAttributes& identity, const GaussianQuantizedLayout& layout,
                                      uint64_t sequence, std::string& out, ThreadPool* pool) {
  Context& c = *context_;
  c.Update(layout);
  const size_t n = static_cast<size_t>(frame.size());
  const size_t d = c.dynamic_index.size();
  float box_min[3], box_max[3];
  PeriodicMinMax(frame.positions.data(), 3 * n, 3, box_min, box_max);
  for (int f = 0; f < kEscapedFields; ++f) {
    c.values[f].resize(n);
    c.escapes[f].clear();
  }
  // Every channel's plane has its place, the uncoded ones dropped after.
  body_.resize(PlaneBytes(n, d, kChannels));
  c.deltas.resize(kChannels * d);
  DeltaLevels levels[kChannels];
  // Four independent parts into disjoint parts of the body: rotations, positions, the dynamic
  // scales, opacity and DC colour (channels 0–6), SH band 1 (7–15).
  constexpr int kBand1 = 7;
  uint8_t* dynamic_planes = body_.data() + 7 * n;
  auto part = [&](int item, int) {
    if (item == 0) c.PutRotations(frame, body_.data() + 3 * n);
    if (item == 1) c.PutPositions(frame, box_min, box_max, body_.data());
    if (item == 2) c.PutDynamic(current, identity, 0, kBand1, levels, dynamic_planes, c.codes[0]);
    if (item == 3) c.PutDynamic(current, identity, kBand1, kChannels, levels, dynamic_planes, c.codes[1]);
  };
  if (pool != nullptr) {
    pool->ParallelFor(4, part);
  } else {
    for (int item = 0; item < 4; ++item) part(item, 0);
  }
  size_t coded = 0;
  for (int k = 0; k < kChannels; ++k) {
    if (!(levels[k].step > 0)) continue;
    if (coded != static_cast<size_t>(k)) std::memmove(dynamic_planes + coded * d, dynamic_planes + k * d, d);
    ++coded;
  }
  body_.resize(PlaneBytes(n, d, coded));
  for (const std::vector<uint16_t>& e : c.escapes) {
    const size_t at = body_.size();
    body_.resize(at + 2 * e.size());
    std::memcpy(body_.data() + at, e.data(), 2 * e.size());  // little-endian
  }

  out.assign(kQuantizedFrameMagic, 8);
  Put(out, kVersion);
  Put(out, static_cast<uint32_t>(n));
  Put(out, static_cast<uint32_t>(d));
  Put(out, sequence);
  for (float b : box_min) Put(out, b);
  for (float b : box_max) Put(out, b);
  for (const DeltaLevels& l : levels) Put(out, l.step);
  for (const DeltaLevels& l : levels) Put(out, l.zero);
  Put(out, static_cast<uint32_t>(body_.size()));
  // Frame f holds bytes [f·B/F, (f + 1)·B/F) of the body.
  auto compress = [&](int f, int) {
    const size_t begin = body_.size() * f / kZstdFrames, end = body_.size() * (f + 1) / kZstdFrames;
    c.packed[f].clear();
    AppendCompressed(c.cctx[f].get(), body_.data() + begin, end - begin, c.scratch[f], c.packed[f]);
  };
  if (pool != nullptr) {
    pool->ParallelFor(kZstdFrames, compress);
  } else {
    for (int f = 0; f < kZstdFrames; ++f) compress(f, 0);
  }
  for (const std::string& p : c.packed) out.append(p);
}

namespace {

// Strictly increasing and below `limit`.
bool Increasing(const std::vector<int>& v, int64_t limit) {
  for (size_t i = 0; i < v.size(); ++i) {
    if (v[i] < 0 || v[i] >= limit || (i > 0 && v[i] <= v[i - 1])) return false;
  }
  return true;
}

}  // namespace

absl::StatusOr<GaussianQuantizedStatic> DecodeGaussianQuantizedStatic(std::string_view bytes) {
  ByteReader r(bytes);
  uint32_t version, n, degree, d, resolution;
  if (!r.Magic(kQuantizedStaticMagic)) return Invalid("static", "magic is not GAIAQS01");
  if (!r.Get(version)) return Invalid("static", "truncated header");
  if (version != kVersion) return Invalid("static", absl::StrFormat("version %d, expected %d", version, kVersion));
  if (!r.Get(n) || !r.Get(degree) || !r.Get(d) || !r.Get(resolution)) return Invalid("static", "truncated header");
  if (degree != kShDegree) return Invalid("static", absl::StrFormat("sh_degree %d, expected %d", degree, kShDegree));
  if (resolution < 1 || resolution > kMaxResolution) {
    return Invalid("static", absl::StrFormat("T = %d, expected 1 to %d", resolution, kMaxResolution));
  }
  const double need = static_cast<double>(StaticBytes(n, d)) - kStaticHeader;
  if (need != static_cast<double>(r.Rest().size())) {
    return Invalid("static", absl::StrFormat("%d Gaussians and %d dynamic take %.0f bytes, not %d", n, d, need,
                                         r.Rest().size()));
  }
  GaussianQuantizedStatic part;
  part.canonical.Resize(static_cast<int>(n), kShDegree);
  for (std::vector<float>* v : {&part.canonical.rotations, &part.canonical.scales, &part.canonical.opacities,
                                &part.canonical.sh}) {
    r.GetFloats(v->data(), v->size());
    if (!AllFinite(v->data(), v->size())) return Invalid("static", "non-finite attribute");
  }
  for (size_t g = 0; g < n; ++g) {
    if (std::abs(QuaternionAt(part.canonical.rotations.data() + 4 * g).norm() - 1.0f) > 1e-3f) {
      return Invalid("static", absl::StrFormat("rotations[%d] is not a unit quaternion", g));
    }
  }
  for (std::vector<int>* v : {&part.dynamic_index, &part.texel}) {
    v->resize(v == &part.texel ? n : d);
    for (int& x : *v) {
      uint32_t u = 0;
      r.Get(u);
      x = static_cast<int>(std::min<uint32_t>(u, INT32_MAX));
    }
  }
  if (!Increasing(part.dynamic_index, n)) {
    return Invalid("static", absl::StrFormat("dynamic_index is not increasing below N = %d", n));
  }
  const int64_t texels = static_cast<int64_t>(resolution) * resolution;
  if (!Increasing(part.texel, texels)) {
    return Invalid("static", absl::StrFormat("texel is not increasing below T² = %d (T = %d)", texels, resolution));
  }
  part.resolution = static_cast<int>(resolution);
  part.above = ItemsAbove(part.texel, part.resolution);
  part.dynamic_above = SubsetItemsAbove(part.texel, part.dynamic_index, part.resolution);
  return part;
}

absl::StatusOr<uint64_t> ApplyGaussianQuantized(std::string_view bytes, const GaussianQuantizedStatic& part,
                                                GaussianCloud& cloud) {
  ByteReader r(bytes);
  uint32_t version, n, d, body_size;
  uint64_t sequence;
  float box[6], step[kChannels];
  uint8_t zero[kChannels] = {};
  if (!r.Magic(kQuantizedFrameMagic)) return Invalid("frame", "magic is not GAIAQD01");
  if (!r.Get(version)) return Invalid("frame", "truncated header");
  if (version != kVersion) return Invalid("frame", absl::StrFormat("version %d, expected %d", version, kVersion));
  if (!r.Get(n) || !r.Get(d) || !r.Get(sequence) || !r.GetFloats(box, 6) || !r.GetFloats(step, kChannels)) {
    return Invalid("frame", "truncated header");
  }
  for (uint8_t& z : zero) r.Get(z);
  if (!r.Get(body_size)) {
    return Invalid("frame", "truncated header");
  }
  const size_t expected_n = static_cast<size_t>(part.canonical.size());
  if (n != expected_n || d != part.dynamic_index.size()) {
    return Invalid("frame", absl::StrFormat("N = %d, D = %d do not match the static part (%d, %d)", n, d, expected_n,
                                        part.dynamic_index.size()));
  }
  if (!AllFinite(box, 6) || !AllFinite(step, kChannels)) {
    return Invalid("frame", "non-finite bounding box or channel step");
  }
  for (int a = 0; a < 3; ++a) {
    if (box[a] > box[3 + a]) return Invalid("frame", absl::StrFormat("box_min[%d] > box_max[%d]", a, a));
  }
  for (int k = 0; k < kChannels; ++k) {
    if (step[k] < 0) return Invalid("frame", absl::StrFormat("channel %d: step < 0", k));
  }
  const size_t coded = CodedChannels(step);
  // The planes, then 2 bytes for each escape: at most one per item of each escaped field.
  const size_t planes = PlaneBytes(n, d, coded);
  const size_t max_escapes = kEscapedFields * static_cast<size_t>(n);
  if (body_size < planes || (body_size - planes) % 2 != 0 || (body_size - planes) / 2 > max_escapes) {
    return Invalid("frame", absl::StrFormat("body_size %d is not %d plane bytes (N = %d, D = %d, %d coded channels) "
                                            "and up to %d two-byte escapes",
                                            body_size, planes, n, d, coded, max_escapes));
  }
  std::vector<uint8_t> body;
  if (absl::Status inflated = DecompressFrames(r.Rest(), body_size, body); !inflated.ok()) {
    return Invalid("frame", std::string(inflated.message()));
  }
  std::vector<uint16_t> escapes((body_size - planes) / 2);
  std::memcpy(escapes.data(), body.data() + planes, 2 * escapes.size());  // little-endian
  size_t next_escape = 0;
  const auto get_field = [&](const uint8_t* plane, std::span<uint16_t> residuals) {
    return GetEscaped(std::span<const uint8_t>(plane, n), escapes, next_escape, residuals);
  };
  cloud.Resize(static_cast<int>(n), kShDegree);
  const uint8_t* in = body.data();
  std::vector<uint16_t> residuals(n), values(n);
  for (int a = 0; a < 3; ++a) {
    if (!get_field(in, residuals)) return Invalid("frame", "fewer escapes than the planes name");
    in += n;
    ReconstructFromResiduals(residuals, part.above, 16, values);
    for (size_t g = 0; g < n; ++g) cloud.positions[3 * g + a] = Dequantize(values[g], box[a], box[3 + a], 65535);
  }
  const std::span<const uint8_t> largest(in, n);
  in += n;
  for (size_t g = 0; g < n; ++g) {
    if (largest[g] > 3) return Invalid("frame", absl::StrFormat("rotation %d: largest component index %d > 3", g, largest[g]));
  }
  std::vector<int> rotation_above;
  RotationAbove(part.above, largest, rotation_above);
  std::vector<uint32_t> rotations(n);
  for (size_t g = 0; g < n; ++g) rotations[g] = static_cast<uint32_t>(largest[g]) << 30;
  for (int shift = 20; shift >= 0; shift -= 10) {
    if (!get_field(in, residuals)) return Invalid("frame", "fewer escapes than the planes name");
    in += n;
    ReconstructFromResiduals(residuals, rotation_above, kRotationBits, values);
    for (size_t g = 0; g < n; ++g) rotations[g] |= static_cast<uint32_t>(values[g]) << shift;
  }
  if (next_escape != escapes.size()) {
    return Invalid("frame", absl::StrFormat("%d escapes, the planes name %d", escapes.size(), next_escape));
  }
  for (size_t g = 0; g < n; ++g) UnpackRotation(rotations[g], cloud.rotations.data() + 4 * g);
  const GaussianCloud& identity = part.canonical;
  cloud.scales = identity.scales;
  cloud.opacities = identity.opacities;
  // The dynamic Gaussians' canonical SH [D, 12]; the others' is the identity's.
  std::vector<float> dynamic_sh(kShFloats * d);
  std::vector<uint8_t> codes(d);
  for (int k = 0; k < kChannels; ++k) {
    const DeltaLevels levels{step[k], zero[k]};
    GetDeltaChannel(step[k] > 0 ? in : nullptr, part.dynamic_above, levels, codes);
    if (step[k] > 0) in += d;
    for (size_t i = 0; i < d; ++i) {
      const float delta = DequantizeDelta(codes[i], levels);
      const size_t g = static_cast<size_t>(part.dynamic_index[i]);
      if (k < 3) {
        cloud.scales[3 * g + k] = identity.scales[3 * g + k] * std::exp(delta);
      } else if (k == 3) {
        cloud.opacities[g] = identity.opacities[g] + delta;
      } else {
        dynamic_sh[kShFloats * i + (k - 4)] = identity.sh[kShFloats * g + (k - 4)] + delta;
      }
    }
  }
  size_t next_dynamic = 0;
  for (size_t g = 0; g < n; ++g) {
    const bool dynamic = next_dynamic < d && static_cast<size_t>(part.dynamic_index[next_dynamic]) == g;
    const float* sh_t = dynamic ? dynamic_sh.data() + kShFloats * next_dynamic++ : identity.sh.data() + kShFloats * g;
    float* sh = cloud.sh.data() + kShFloats * g;
    for (int i = 0; i < 3; ++i) sh[i] = sh_t[i];
    RotateShBand1(SkinningRotation(cloud.rotations.data() + 4 * g, identity.rotations.data() + 4 * g), sh_t, sh);
  }
  return sequence;
}

}  // namespace gaia
