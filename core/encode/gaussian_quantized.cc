#include "core/encode/gaussian_quantized.h"

#include <zstd.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>

#include <Eigen/Geometry>

#include "absl/strings/str_format.h"
#include "core/encode/byte_stream.h"
#include "core/encode/texel_prediction.h"
#include "core/render/sh_rotation.h"

namespace gaia {
namespace {

constexpr char kQuantizedStaticMagic[8] = {'G', 'A', 'I', 'A', 'Q', 'S', '0', '1'};
constexpr char kQuantizedFrameMagic[8] = {'G', 'A', 'I', 'A', 'Q', 'D', '0', '1'};
constexpr uint32_t kVersion = 2;
constexpr int kShDegree = 1;
constexpr int kShFloats = 12;
// The dynamic Gaussians' 8-bit channels: log s (3), opacity, SH (12).
constexpr int kChannels = 4 + kShFloats;
constexpr int kZstdLevel = 1;
constexpr float kInvSqrt2 = 0.70710678118654752f;
constexpr uint32_t kRotationBits = 10;
constexpr uint32_t kRotationMax = (1u << kRotationBits) - 1;

// Positions 3 × 2 planes, the largest component's index, the other three 3 × 2 planes, the
// dynamic channels one plane each.
size_t BodyBytes(size_t n, size_t d) { return 6 * n + n + 6 * n + kChannels * d; }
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
  static constexpr int kKept[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  int largest = 0;
  float magnitude = std::abs(q[0]);
  for (int i = 1; i < 4; ++i) {
    const bool larger = std::abs(q[i]) > magnitude;
    largest = larger ? i : largest;
    magnitude = larger ? std::abs(q[i]) : magnitude;
  }
  const float sign = q[largest] < 0 ? -1.0f : 1.0f;
  const float scale = QuantizeScale(-kInvSqrt2, kInvSqrt2, kRotationMax);
  uint32_t packed = static_cast<uint32_t>(largest) << 30;
  for (int i = 0; i < 3; ++i) {
    packed |= Quantize(sign * q[kKept[largest][i]], -kInvSqrt2, scale, kRotationMax) << (20 - 10 * i);
  }
  return packed;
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

// The SH channels (4–15) of Gaussian g: its SH with band 1 turned back to canonical axes.
void CanonicalSh(const GaussianCloud& frame, const float* q_t, int g, float* canonical) {
  const float* sh = frame.sh_of(g);
  for (int i = 0; i < 3; ++i) canonical[i] = sh[i];
  RotateShBand1(SkinningRotation(frame.rotations.data() + 4 * g, q_t).transpose(), sh, canonical);
}

// A u16 array as two byte planes (least significant first), and back.
void PutPlanes(std::span<const uint16_t> z, uint8_t* out) {
  const size_t n = z.size();
  for (size_t i = 0; i < n; ++i) {
    out[i] = static_cast<uint8_t>(z[i]);
    out[n + i] = static_cast<uint8_t>(z[i] >> 8);
  }
}
void GetPlanes(const uint8_t* in, std::span<uint16_t> z) {
  const size_t n = z.size();
  for (size_t i = 0; i < n; ++i) z[i] = static_cast<uint16_t>(in[i] | (in[n + i] << 8));
}

// The rotations' prediction: the item above counts only where its largest component is the same.
void RotationAbove(std::span<const int> above, std::span<const uint8_t> largest, std::vector<int>& out) {
  out.resize(above.size());
  for (size_t k = 0; k < above.size(); ++k) {
    const int u = above[k];
    out[k] = u >= 0 && largest[static_cast<size_t>(u)] == largest[k] ? u : -1;
  }
}

// The dynamic Gaussians' texels (for their own prediction table).
std::vector<int> DynamicTexels(std::span<const int> texel, std::span<const int> dynamic_index) {
  std::vector<int> t(dynamic_index.size());
  for (size_t i = 0; i < t.size(); ++i) t[i] = texel[static_cast<size_t>(dynamic_index[i])];
  return t;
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

// Level kZstdLevel, with the frame's content size and checksum (corrupt bytes are caught).
ZSTD_CCtx* NewCompressor() {
  ZSTD_CCtx* c = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(c, ZSTD_c_compressionLevel, kZstdLevel);
  ZSTD_CCtx_setParameter(c, ZSTD_c_checksumFlag, 1);
  return c;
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

struct GaussianQuantizedEncoder::Context {
  ZSTD_CCtx* cctx = NewCompressor();
  // The layout the prediction tables were built for.
  int resolution = -1;
  std::vector<int> texel, dynamic_index, above, dynamic_above;
  std::vector<int> rotation_above;
  std::vector<uint16_t> values, residuals;  // one u16 field
  std::vector<uint32_t> rotations;
  std::vector<uint8_t> largest;
  std::vector<float> channels;              // [kChannels, D]
  std::vector<uint8_t> codes, code_residuals;  // one channel
  std::vector<uint8_t> packed;                 // the zstd frame
  // ln s of the dynamic Gaussians [D, 3] and the bits of the s they are of: an expression moves
  // few scales, so most logs are the last frame's.
  std::vector<uint32_t> scale_bits;
  std::vector<float> log_scale;
  ~Context() { ZSTD_freeCCtx(cctx); }

  void Prepare(const GaussianQuantizedLayout& layout) {
    if (layout.resolution == resolution && std::ranges::equal(layout.texel, texel) &&
        std::ranges::equal(layout.dynamic_index, dynamic_index)) {
      return;
    }
    resolution = layout.resolution;
    texel.assign(layout.texel.begin(), layout.texel.end());
    dynamic_index.assign(layout.dynamic_index.begin(), layout.dynamic_index.end());
    above = ItemsAbove(texel, resolution);
    dynamic_above = ItemsAbove(DynamicTexels(texel, dynamic_index), resolution);
    scale_bits.assign(3 * dynamic_index.size(), ~0u);
    log_scale.assign(3 * dynamic_index.size(), 0.0f);
  }

  // The 16 dynamic channels, channel-major into `channels`: ln s, opacity, canonical SH.
  void DynamicChannels(const GaussianCloud& frame, const std::vector<float>& canonical_rotations) {
    const size_t d = dynamic_index.size();
    float sh[kShFloats];
    for (size_t i = 0; i < d; ++i) {
      const size_t g = static_cast<size_t>(dynamic_index[i]);
      for (size_t a = 0; a < 3; ++a) {
        const float s = frame.scales[3 * g + a];
        uint32_t bits;
        std::memcpy(&bits, &s, 4);
        if (bits != scale_bits[3 * i + a]) {
          scale_bits[3 * i + a] = bits;
          log_scale[3 * i + a] = std::log(s);
        }
        channels[a * d + i] = log_scale[3 * i + a];
      }
      channels[3 * d + i] = frame.opacities[g];
      CanonicalSh(frame, canonical_rotations.data() + 4 * g, static_cast<int>(g), sh);
      for (int k = 0; k < kShFloats; ++k) channels[(4 + k) * d + i] = sh[k];
    }
  }
};



GaussianQuantizedEncoder::GaussianQuantizedEncoder() : context_(std::make_unique<Context>()) {}
GaussianQuantizedEncoder::~GaussianQuantizedEncoder() = default;
GaussianQuantizedEncoder::GaussianQuantizedEncoder(GaussianQuantizedEncoder&&) noexcept = default;
GaussianQuantizedEncoder& GaussianQuantizedEncoder::operator=(GaussianQuantizedEncoder&&) noexcept = default;

void GaussianQuantizedEncoder::Encode(const GaussianCloud& frame, const std::vector<float>& canonical_rotations,
                                      const GaussianQuantizedLayout& layout, uint64_t sequence, std::string& out) {
  Context& c = *context_;
  c.Prepare(layout);
  const size_t n = static_cast<size_t>(frame.size());
  const size_t d = c.dynamic_index.size();
  float box_min[3] = {0, 0, 0}, box_max[3] = {0, 0, 0};
  if (n > 0) {
    for (int a = 0; a < 3; ++a) box_min[a] = box_max[a] = frame.positions[a];
    for (size_t g = 0; g < n; ++g) {
      for (int a = 0; a < 3; ++a) {
        box_min[a] = std::min(box_min[a], frame.positions[3 * g + a]);
        box_max[a] = std::max(box_max[a], frame.positions[3 * g + a]);
      }
    }
  }
  c.channels.resize(kChannels * d);
  c.DynamicChannels(frame, canonical_rotations);
  float lo[kChannels], hi[kChannels];
  for (int k = 0; k < kChannels; ++k) {
    const float* channel = c.channels.data() + k * d;
    lo[k] = hi[k] = d > 0 ? channel[0] : 0.0f;
    for (size_t i = 0; i < d; ++i) {
      lo[k] = std::min(lo[k], channel[i]);
      hi[k] = std::max(hi[k], channel[i]);
    }
  }
  body_.resize(BodyBytes(n, d));
  uint8_t* body = body_.data();
  c.values.resize(n);
  c.residuals.resize(n);
  for (int a = 0; a < 3; ++a) {
    const float scale = QuantizeScale(box_min[a], box_max[a], 65535);
    const float* p = frame.positions.data() + a;
    for (size_t g = 0; g < n; ++g) c.values[g] = static_cast<uint16_t>(Quantize(p[3 * g], box_min[a], scale, 65535));
    PredictResiduals(c.values, c.above, 16, c.residuals);
    PutPlanes(c.residuals, body);
    body += 2 * n;
  }
  c.rotations.resize(n);
  c.largest.resize(n);
  for (size_t g = 0; g < n; ++g) {
    c.rotations[g] = PackRotation(frame.rotations.data() + 4 * g);
    c.largest[g] = static_cast<uint8_t>(c.rotations[g] >> 30);
  }
  std::copy(c.largest.begin(), c.largest.end(), body);
  body += n;
  RotationAbove(c.above, c.largest, c.rotation_above);
  for (int shift = 20; shift >= 0; shift -= 10) {
    for (size_t g = 0; g < n; ++g) c.values[g] = static_cast<uint16_t>((c.rotations[g] >> shift) & kRotationMax);
    PredictResiduals(c.values, c.rotation_above, kRotationBits, c.residuals);
    PutPlanes(c.residuals, body);
    body += 2 * n;
  }
  c.codes.resize(d);
  c.code_residuals.resize(d);
  for (int k = 0; k < kChannels; ++k) {
    const float scale = QuantizeScale(lo[k], hi[k], 255);
    const float* channel = c.channels.data() + k * d;
    for (size_t i = 0; i < d; ++i) c.codes[i] = static_cast<uint8_t>(Quantize(channel[i], lo[k], scale, 255));
    PredictResiduals(c.codes, c.dynamic_above, c.code_residuals);
    std::copy(c.code_residuals.begin(), c.code_residuals.end(), body);
    body += d;
  }

  out.assign(kQuantizedFrameMagic, 8);
  Put(out, kVersion);
  Put(out, static_cast<uint32_t>(n));
  Put(out, static_cast<uint32_t>(d));
  Put(out, sequence);
  for (float b : box_min) Put(out, b);
  for (float b : box_max) Put(out, b);
  for (float b : lo) Put(out, b);
  for (float b : hi) Put(out, b);
  Put(out, static_cast<uint32_t>(body_.size()));
  // Into a buffer that keeps its size (a string would zero the bound on every frame).
  c.packed.resize(std::max(c.packed.size(), ZSTD_compressBound(body_.size())));
  const size_t packed = ZSTD_compress2(c.cctx, c.packed.data(), c.packed.size(), body_.data(), body_.size());
  if (!ZSTD_isError(packed)) out.append(reinterpret_cast<const char*>(c.packed.data()), packed);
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
  part.dynamic_above = ItemsAbove(DynamicTexels(part.texel, part.dynamic_index), part.resolution);
  return part;
}

absl::StatusOr<uint64_t> ApplyGaussianQuantized(std::string_view bytes, GaussianQuantizedStatic& part,
                                                GaussianCloud& cloud) {
  ByteReader r(bytes);
  uint32_t version, n, d, body_size;
  uint64_t sequence;
  float box[6], lo[kChannels], hi[kChannels];
  if (!r.Magic(kQuantizedFrameMagic)) return Invalid("frame", "magic is not GAIAQD01");
  if (!r.Get(version)) return Invalid("frame", "truncated header");
  if (version != kVersion) return Invalid("frame", absl::StrFormat("version %d, expected %d", version, kVersion));
  if (!r.Get(n) || !r.Get(d) || !r.Get(sequence) || !r.GetFloats(box, 6) || !r.GetFloats(lo, kChannels) ||
      !r.GetFloats(hi, kChannels) || !r.Get(body_size)) {
    return Invalid("frame", "truncated header");
  }
  const size_t expected_n = static_cast<size_t>(part.canonical.size());
  if (n != expected_n || d != part.dynamic_index.size()) {
    return Invalid("frame", absl::StrFormat("N = %d, D = %d do not match the static part (%d, %d)", n, d, expected_n,
                                        part.dynamic_index.size()));
  }
  if (!AllFinite(box, 6) || !AllFinite(lo, kChannels) || !AllFinite(hi, kChannels)) {
    return Invalid("frame", "non-finite bounding box or channel range");
  }
  for (int a = 0; a < 3; ++a) {
    if (box[a] > box[3 + a]) return Invalid("frame", absl::StrFormat("box_min[%d] > box_max[%d]", a, a));
  }
  for (int k = 0; k < kChannels; ++k) {
    if (lo[k] > hi[k]) return Invalid("frame", absl::StrFormat("channel %d: lo > hi", k));
  }
  const size_t expected_body = BodyBytes(n, d);
  if (body_size != expected_body) {
    return Invalid("frame", absl::StrFormat("body_size %d, expected %d for N = %d, D = %d", body_size, expected_body, n, d));
  }
  const std::string_view packed = r.Rest();
  const unsigned long long content = ZSTD_getFrameContentSize(packed.data(), packed.size());
  if (content != expected_body) return Invalid("frame", "zstd frame missing, corrupt or of the wrong size");
  std::vector<uint8_t> body(expected_body);
  const size_t got = ZSTD_decompress(body.data(), body.size(), packed.data(), packed.size());
  if (ZSTD_isError(got) || got != expected_body) {
    return Invalid("frame", absl::StrFormat("zstd: %s", ZSTD_isError(got) ? ZSTD_getErrorName(got) : "short body"));
  }
  cloud.Resize(static_cast<int>(n), kShDegree);
  const uint8_t* in = body.data();
  std::vector<uint16_t> residuals(n), values(n);
  for (int a = 0; a < 3; ++a) {
    GetPlanes(in, residuals);
    in += 2 * n;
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
    GetPlanes(in, residuals);
    in += 2 * n;
    ReconstructFromResiduals(residuals, rotation_above, kRotationBits, values);
    for (size_t g = 0; g < n; ++g) rotations[g] |= static_cast<uint32_t>(values[g]) << shift;
  }
  for (size_t g = 0; g < n; ++g) UnpackRotation(rotations[g], cloud.rotations.data() + 4 * g);
  GaussianCloud& c = part.canonical;
  std::vector<uint8_t> codes(d);
  for (int k = 0; k < kChannels; ++k) {
    ReconstructFromResiduals(std::span<const uint8_t>(in, d), part.dynamic_above, codes);
    in += d;
    for (size_t i = 0; i < d; ++i) {
      const float v = Dequantize(codes[i], lo[k], hi[k], 255);
      const size_t g = static_cast<size_t>(part.dynamic_index[i]);
      if (k < 3) {
        c.scales[3 * g + k] = std::exp(v);
      } else if (k == 3) {
        c.opacities[g] = v;
      } else {
        c.sh[kShFloats * g + (k - 4)] = v;
      }
    }
  }
  cloud.scales = c.scales;
  cloud.opacities = c.opacities;
  for (size_t g = 0; g < n; ++g) {
    const float* sh_t = c.sh.data() + kShFloats * g;
    float* sh = cloud.sh.data() + kShFloats * g;
    for (int i = 0; i < 3; ++i) sh[i] = sh_t[i];
    RotateShBand1(SkinningRotation(cloud.rotations.data() + 4 * g, c.rotations.data() + 4 * g), sh_t, sh);
  }
  return sequence;
}

}  // namespace gaia
