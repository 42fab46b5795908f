#include "core/encode/gaussian_quantized.h"

#include <zstd.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include <Eigen/Geometry>

#include "absl/strings/str_format.h"
#include "core/render/sh_rotation.h"

namespace gaia {
namespace {

constexpr char kStaticMagic[8] = {'G', 'A', 'I', 'A', 'Q', 'S', '0', '1'};
constexpr char kFrameMagic[8] = {'G', 'A', 'I', 'A', 'Q', 'D', '0', '1'};
constexpr uint32_t kVersion = 1;
constexpr int kShDegree = 1;
constexpr int kShFloats = 12;
// The dynamic Gaussians' 8-bit channels: log s (3), opacity, SH (12).
constexpr int kChannels = 4 + kShFloats;
constexpr int kZstdLevel = 1;
constexpr float kInvSqrt2 = 0.70710678118654752f;
constexpr uint32_t kRotationBits = 10;
constexpr uint32_t kRotationMax = (1u << kRotationBits) - 1;

template <typename T>
void Put(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

size_t BodyBytes(size_t n, size_t d) { return 6 * n + 4 * n + kChannels * d; }

// x in [lo, hi] to 0..levels (0 where the range is empty).
uint32_t Quantize(float x, float lo, float hi, uint32_t levels) {
  if (!(hi > lo)) return 0;
  const float t = (x - lo) / (hi - lo) * static_cast<float>(levels);
  return static_cast<uint32_t>(std::clamp(std::lround(t), 0L, static_cast<long>(levels)));
}
float Dequantize(uint32_t q, float lo, float hi, uint32_t levels) {
  return hi > lo ? lo + static_cast<float>(q) * ((hi - lo) / static_cast<float>(levels)) : lo;
}

// Smallest three: the largest |component| made positive and dropped (its index in bits 31–30),
// the other three in order as 10 bits each over [−1/√2, 1/√2].
uint32_t PackRotation(const float* q) {
  int largest = 0;
  for (int i = 1; i < 4; ++i) {
    if (std::abs(q[i]) > std::abs(q[largest])) largest = i;
  }
  const float sign = q[largest] < 0 ? -1.0f : 1.0f;
  uint32_t packed = static_cast<uint32_t>(largest) << 30;
  int shift = 20;
  for (int i = 0; i < 4; ++i) {
    if (i == largest) continue;
    packed |= Quantize(sign * q[i], -kInvSqrt2, kInvSqrt2, kRotationMax) << shift;
    shift -= 10;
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

// The 16 dynamic channels of Gaussian g: log s, opacity, SH with band 1 turned back to canonical.
void DynamicChannels(const GaussianCloud& frame, const float* q_t, int g, float* v) {
  for (int i = 0; i < 3; ++i) v[i] = std::log(frame.scales[3 * g + i]);
  v[3] = frame.opacities[g];
  const float* sh = frame.sh_of(g);
  float* canonical = v + 4;
  for (int i = 0; i < 3; ++i) canonical[i] = sh[i];
  RotateShBand1(SkinningRotation(frame.rotations.data() + 4 * g, q_t).transpose(), sh, canonical);
}

// Delta coding along the Gaussian order, modulo the word size.
template <typename T>
void PutPlanes(const T* values, size_t n, uint8_t* out) {
  T previous = 0;
  for (size_t i = 0; i < n; ++i) {
    const T delta = static_cast<T>(values[i] - previous);
    previous = values[i];
    for (size_t b = 0; b < sizeof(T); ++b) out[b * n + i] = static_cast<uint8_t>(delta >> (8 * b));
  }
}
template <typename T>
void GetPlanes(const uint8_t* in, size_t n, T* values) {
  T previous = 0;
  for (size_t i = 0; i < n; ++i) {
    T delta = 0;
    for (size_t b = 0; b < sizeof(T); ++b) delta = static_cast<T>(delta | (static_cast<T>(in[b * n + i]) << (8 * b)));
    previous = static_cast<T>(previous + delta);
    values[i] = previous;
  }
}

class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <typename T>
  bool Get(T& v) {
    if (bytes_.size() - pos_ < sizeof(T)) return false;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool GetFloats(float* v, size_t n) {
    if (n > (bytes_.size() - pos_) / 4) return false;
    std::memcpy(v, bytes_.data() + pos_, 4 * n);
    pos_ += 4 * n;
    return true;
  }
  bool Magic(const char (&m)[8]) {
    if (bytes_.size() - pos_ < 8 || std::memcmp(bytes_.data() + pos_, m, 8) != 0) return false;
    pos_ += 8;
    return true;
  }
  std::string_view Rest() const { return bytes_.substr(pos_); }
  bool AtEnd() const { return pos_ == bytes_.size(); }

 private:
  std::string_view bytes_;
  size_t pos_ = 0;
};

absl::Status Bad(const char* part, const std::string& what) {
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

std::string EncodeGaussianQuantizedStatic(const GaussianCloud& canonical, const std::vector<int>& dynamic_index) {
  std::string out(kStaticMagic, 8);
  Put(out, kVersion);
  Put(out, static_cast<uint32_t>(canonical.size()));
  Put(out, static_cast<uint32_t>(canonical.sh_degree));
  Put(out, static_cast<uint32_t>(dynamic_index.size()));
  for (const std::vector<float>* v : {&canonical.rotations, &canonical.scales, &canonical.opacities, &canonical.sh}) {
    out.append(reinterpret_cast<const char*>(v->data()), v->size() * sizeof(float));
  }
  for (int g : dynamic_index) Put(out, static_cast<uint32_t>(g));
  return out;
}

struct GaussianQuantizedEncoder::Context {
  ZSTD_CCtx* cctx = NewCompressor();
  std::vector<uint16_t> positions;  // one axis
  std::vector<uint32_t> rotations;
  std::vector<float> channels;      // [kChannels, D]
  std::vector<uint8_t> codes;       // one channel
  ~Context() { ZSTD_freeCCtx(cctx); }
};

GaussianQuantizedEncoder::GaussianQuantizedEncoder() : context_(std::make_unique<Context>()) {}
GaussianQuantizedEncoder::~GaussianQuantizedEncoder() = default;
GaussianQuantizedEncoder::GaussianQuantizedEncoder(GaussianQuantizedEncoder&&) noexcept = default;
GaussianQuantizedEncoder& GaussianQuantizedEncoder::operator=(GaussianQuantizedEncoder&&) noexcept = default;

void GaussianQuantizedEncoder::Encode(const GaussianCloud& frame, const std::vector<float>& canonical_rotations,
                                      const std::vector<int>& dynamic_index, uint64_t sequence, std::string& out) {
  Context& c = *context_;
  const size_t n = static_cast<size_t>(frame.size());
  const size_t d = dynamic_index.size();
  float box_min[3] = {0, 0, 0}, box_max[3] = {0, 0, 0};
  for (int a = 0; a < 3 && n > 0; ++a) {
    box_min[a] = box_max[a] = frame.positions[a];
    for (size_t g = 0; g < n; ++g) {
      box_min[a] = std::min(box_min[a], frame.positions[3 * g + a]);
      box_max[a] = std::max(box_max[a], frame.positions[3 * g + a]);
    }
  }
  c.channels.resize(kChannels * d);
  float v[kChannels];
  float lo[kChannels], hi[kChannels];
  std::fill(lo, lo + kChannels, 0.0f);
  std::fill(hi, hi + kChannels, 0.0f);
  for (size_t i = 0; i < d; ++i) {
    const int g = dynamic_index[i];
    DynamicChannels(frame, canonical_rotations.data() + 4 * static_cast<size_t>(g), g, v);
    for (int k = 0; k < kChannels; ++k) {
      c.channels[k * d + i] = v[k];
      lo[k] = i == 0 ? v[k] : std::min(lo[k], v[k]);
      hi[k] = i == 0 ? v[k] : std::max(hi[k], v[k]);
    }
  }
  body_.resize(BodyBytes(n, d));
  uint8_t* body = body_.data();
  c.positions.resize(n);
  for (int a = 0; a < 3; ++a) {
    for (size_t g = 0; g < n; ++g) {
      c.positions[g] = static_cast<uint16_t>(Quantize(frame.positions[3 * g + a], box_min[a], box_max[a], 65535));
    }
    PutPlanes(c.positions.data(), n, body);
    body += 2 * n;
  }
  c.rotations.resize(n);
  for (size_t g = 0; g < n; ++g) c.rotations[g] = PackRotation(frame.rotations.data() + 4 * g);
  PutPlanes(c.rotations.data(), n, body);
  body += 4 * n;
  c.codes.resize(d);
  for (int k = 0; k < kChannels; ++k) {
    for (size_t i = 0; i < d; ++i) c.codes[i] = static_cast<uint8_t>(Quantize(c.channels[k * d + i], lo[k], hi[k], 255));
    PutPlanes(c.codes.data(), d, body);
    body += d;
  }

  out.assign(kFrameMagic, 8);
  Put(out, kVersion);
  Put(out, static_cast<uint32_t>(n));
  Put(out, static_cast<uint32_t>(d));
  Put(out, sequence);
  for (float b : box_min) Put(out, b);
  for (float b : box_max) Put(out, b);
  for (float b : lo) Put(out, b);
  for (float b : hi) Put(out, b);
  Put(out, static_cast<uint32_t>(body_.size()));
  const size_t header = out.size();
  out.resize(header + ZSTD_compressBound(body_.size()));
  const size_t packed = ZSTD_compress2(c.cctx, out.data() + header, out.size() - header, body_.data(), body_.size());
  out.resize(header + (ZSTD_isError(packed) ? 0 : packed));
}

absl::StatusOr<GaussianQuantizedStatic> DecodeGaussianQuantizedStatic(std::string_view bytes) {
  Reader r(bytes);
  uint32_t version, n, degree, d;
  if (!r.Magic(kStaticMagic)) return Bad("static", "magic is not GAIAQS01");
  if (!r.Get(version) || !r.Get(n) || !r.Get(degree) || !r.Get(d)) return Bad("static", "truncated header");
  if (version != kVersion) return Bad("static", absl::StrFormat("version %d, expected %d", version, kVersion));
  if (degree != kShDegree) return Bad("static", absl::StrFormat("sh_degree %d, expected %d", degree, kShDegree));
  const double need = (4.0 + 3 + 1 + kShFloats) * 4 * n + 4.0 * d;
  if (need != static_cast<double>(r.Rest().size())) {
    return Bad("static", absl::StrFormat("%d Gaussians and %d dynamic take %.0f bytes, not %d", n, d, need,
                                         r.Rest().size()));
  }
  GaussianQuantizedStatic part;
  part.canonical.Resize(static_cast<int>(n), kShDegree);
  for (std::vector<float>* v : {&part.canonical.rotations, &part.canonical.scales, &part.canonical.opacities,
                                &part.canonical.sh}) {
    r.GetFloats(v->data(), v->size());
    if (!AllFinite(v->data(), v->size())) return Bad("static", "non-finite attribute");
  }
  for (size_t g = 0; g < n; ++g) {
    if (std::abs(QuaternionAt(part.canonical.rotations.data() + 4 * g).norm() - 1.0f) > 1e-3f) {
      return Bad("static", absl::StrFormat("rotations[%d] is not a unit quaternion", g));
    }
  }
  part.dynamic_index.resize(d);
  for (uint32_t i = 0; i < d; ++i) {
    uint32_t g = 0;
    r.Get(g);
    if (g >= n) return Bad("static", absl::StrFormat("dynamic_index[%d] = %d ≥ N = %d", i, g, n));
    part.dynamic_index[i] = static_cast<int>(g);
  }
  return part;
}

absl::StatusOr<uint64_t> ApplyGaussianQuantized(std::string_view bytes, GaussianQuantizedStatic& part,
                                                GaussianCloud& cloud) {
  Reader r(bytes);
  uint32_t version, n, d, body_size;
  uint64_t sequence;
  float box[6], lo[kChannels], hi[kChannels];
  if (!r.Magic(kFrameMagic)) return Bad("frame", "magic is not GAIAQD01");
  if (!r.Get(version) || !r.Get(n) || !r.Get(d) || !r.Get(sequence) || !r.GetFloats(box, 6) ||
      !r.GetFloats(lo, kChannels) || !r.GetFloats(hi, kChannels) || !r.Get(body_size)) {
    return Bad("frame", "truncated header");
  }
  if (version != kVersion) return Bad("frame", absl::StrFormat("version %d, expected %d", version, kVersion));
  const size_t expected_n = static_cast<size_t>(part.canonical.size());
  if (n != expected_n || d != part.dynamic_index.size()) {
    return Bad("frame", absl::StrFormat("N = %d, D = %d do not match the static part (%d, %d)", n, d, expected_n,
                                        part.dynamic_index.size()));
  }
  if (!AllFinite(box, 6) || !AllFinite(lo, kChannels) || !AllFinite(hi, kChannels)) {
    return Bad("frame", "non-finite bounding box or channel range");
  }
  for (int a = 0; a < 3; ++a) {
    if (box[a] > box[3 + a]) return Bad("frame", absl::StrFormat("box_min[%d] > box_max[%d]", a, a));
  }
  for (int k = 0; k < kChannels; ++k) {
    if (lo[k] > hi[k]) return Bad("frame", absl::StrFormat("channel %d: lo > hi", k));
  }
  const size_t expected_body = BodyBytes(n, d);
  if (body_size != expected_body) {
    return Bad("frame", absl::StrFormat("body_size %d, expected %d for N = %d, D = %d", body_size, expected_body, n, d));
  }
  const std::string_view packed = r.Rest();
  const unsigned long long content = ZSTD_getFrameContentSize(packed.data(), packed.size());
  if (content != expected_body) return Bad("frame", "zstd frame missing, corrupt or of the wrong size");
  std::vector<uint8_t> body(expected_body);
  const size_t got = ZSTD_decompress(body.data(), body.size(), packed.data(), packed.size());
  if (ZSTD_isError(got) || got != expected_body) {
    return Bad("frame", absl::StrFormat("zstd: %s", ZSTD_isError(got) ? ZSTD_getErrorName(got) : "short body"));
  }
  cloud.Resize(static_cast<int>(n), kShDegree);
  const uint8_t* in = body.data();
  std::vector<uint16_t> axis(n);
  for (int a = 0; a < 3; ++a) {
    GetPlanes(in, n, axis.data());
    in += 2 * n;
    for (size_t g = 0; g < n; ++g) cloud.positions[3 * g + a] = Dequantize(axis[g], box[a], box[3 + a], 65535);
  }
  std::vector<uint32_t> rotations(n);
  GetPlanes(in, n, rotations.data());
  in += 4 * n;
  for (size_t g = 0; g < n; ++g) UnpackRotation(rotations[g], cloud.rotations.data() + 4 * g);
  GaussianCloud& c = part.canonical;
  std::vector<uint8_t> codes(d);
  for (int k = 0; k < kChannels; ++k) {
    GetPlanes(in, d, codes.data());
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
