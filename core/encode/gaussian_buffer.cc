#include "core/encode/gaussian_buffer.h"

#include <cstring>

#include <Eigen/Core>

#include "absl/strings/str_format.h"
#include "core/encode/byte_stream.h"

namespace gaia {
namespace {

constexpr char kStaticMagic[8] = {'G', 'A', 'I', 'A', 'G', 'S', '0', '1'};
constexpr char kDynamicMagic[8] = {'G', 'A', 'I', 'A', 'G', 'D', '0', '1'};
constexpr uint32_t kStaticVersion = 1;
// Version 2: every Gaussian's SH in every frame (band 1 turns with the head, as in the images).
constexpr uint32_t kDynamicVersion = 2;

void PutValues(std::string& out, const float* v, size_t n, GaussianDType dtype) {
  if (dtype == GaussianDType::kF32) {
    out.append(reinterpret_cast<const char*>(v), n * sizeof(float));
    return;
  }
  for (size_t i = 0; i < n; ++i) Put(out, Eigen::half(v[i]).x);
}

// n values of `dtype` into v; false when fewer remain.
bool GetValues(ByteReader& r, float* v, size_t n, GaussianDType dtype) {
  if (dtype == GaussianDType::kF32) return r.GetFloats(v, n);
  if (n > r.remaining() / sizeof(uint16_t)) return false;
  for (size_t i = 0; i < n; ++i) {
    Eigen::half h;
    r.Get(h.x);
    v[i] = static_cast<float>(h);
  }
  return true;
}

absl::Status Bad(const char* part, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrFormat("gaussian %s buffer: %s", part, what));
}

absl::StatusOr<GaussianDType> CheckedDType(uint32_t v, const char* part) {
  if (v != 1 && v != 2) return Bad(part, absl::StrFormat("dtype %d, expected 1 (f32) or 2 (f16)", v));
  return static_cast<GaussianDType>(v);
}

}  // namespace

std::string EncodeGaussianStatic(const GaussianCloud& cloud, const std::vector<int>& dynamic_index,
                                 GaussianDType dtype) {
  std::string out(kStaticMagic, 8);
  Put(out, kStaticVersion);
  Put(out, static_cast<uint32_t>(dtype));
  Put(out, static_cast<uint32_t>(cloud.size()));
  Put(out, static_cast<uint32_t>(cloud.sh_degree));
  Put(out, static_cast<uint32_t>(dynamic_index.size()));
  PutValues(out, cloud.scales.data(), cloud.scales.size(), dtype);
  PutValues(out, cloud.opacities.data(), cloud.opacities.size(), dtype);
  PutValues(out, cloud.sh.data(), cloud.sh.size(), dtype);
  for (int g : dynamic_index) Put(out, static_cast<uint32_t>(g));
  return out;
}

void EncodeGaussianDynamic(const GaussianCloud& cloud, const std::vector<int>& dynamic_index, uint64_t sequence,
                           GaussianDType dtype, std::string& out) {
  out.assign(kDynamicMagic, 8);
  Put(out, kDynamicVersion);
  Put(out, static_cast<uint32_t>(dtype));
  Put(out, static_cast<uint32_t>(cloud.size()));
  Put(out, static_cast<uint32_t>(dynamic_index.size()));
  Put(out, sequence);
  PutValues(out, cloud.positions.data(), cloud.positions.size(), dtype);
  PutValues(out, cloud.rotations.data(), cloud.rotations.size(), dtype);
  for (int g : dynamic_index) PutValues(out, cloud.scales.data() + 3 * g, 3, dtype);
  for (int g : dynamic_index) PutValues(out, cloud.opacities.data() + g, 1, dtype);
  PutValues(out, cloud.sh.data(), cloud.sh.size(), dtype);
}

absl::StatusOr<GaussianStaticPart> DecodeGaussianStatic(std::string_view bytes) {
  ByteReader r(bytes);
  uint32_t version, dtype_value, n, degree, d;
  if (!r.Magic(kStaticMagic)) return Bad("static", "magic is not GAIAGS01");
  if (!r.Get(version) || !r.Get(dtype_value) || !r.Get(n) || !r.Get(degree) || !r.Get(d)) {
    return Bad("static", "truncated header");
  }
  if (version != kStaticVersion) {
    return Bad("static", absl::StrFormat("version %d, expected %d", version, kStaticVersion));
  }
  auto dtype = CheckedDType(dtype_value, "static");
  if (!dtype.ok()) return dtype.status();
  if (degree > static_cast<uint32_t>(kMaxShDegree)) return Bad("static", absl::StrFormat("sh_degree %d > 3", degree));
  const size_t item = *dtype == GaussianDType::kF32 ? 4 : 2;
  const size_t k = static_cast<size_t>(ShCoefficients(static_cast<int>(degree)));
  if (static_cast<double>(n) * (4 + 3 * k) * item + 4.0 * d > static_cast<double>(bytes.size())) {
    return Bad("static", absl::StrFormat("%d Gaussians and %d dynamic need more than %d bytes", n, d, bytes.size()));
  }
  GaussianStaticPart part;
  part.cloud.Resize(static_cast<int>(n), static_cast<int>(degree));
  if (!GetValues(r, part.cloud.scales.data(), part.cloud.scales.size(), *dtype) ||
      !GetValues(r, part.cloud.opacities.data(), part.cloud.opacities.size(), *dtype) ||
      !GetValues(r, part.cloud.sh.data(), part.cloud.sh.size(), *dtype)) {
    return Bad("static", "truncated arrays");
  }
  part.dynamic_index.resize(d);
  for (uint32_t i = 0; i < d; ++i) {
    uint32_t g;
    if (!r.Get(g)) return Bad("static", "truncated dynamic_index");
    if (g >= n) return Bad("static", absl::StrFormat("dynamic_index[%d] = %d ≥ N = %d", i, g, n));
    part.dynamic_index[i] = static_cast<int>(g);
  }
  if (!r.AtEnd()) return Bad("static", "trailing bytes");
  return part;
}

absl::StatusOr<uint64_t> ApplyGaussianDynamic(std::string_view bytes, const std::vector<int>& dynamic_index,
                                              GaussianCloud& cloud) {
  ByteReader r(bytes);
  uint32_t version, dtype_value, n, d;
  uint64_t sequence;
  if (!r.Magic(kDynamicMagic)) return Bad("dynamic", "magic is not GAIAGD01");
  if (!r.Get(version) || !r.Get(dtype_value) || !r.Get(n) || !r.Get(d) || !r.Get(sequence)) {
    return Bad("dynamic", "truncated header");
  }
  if (version != kDynamicVersion) {
    return Bad("dynamic", absl::StrFormat("version %d, expected %d", version, kDynamicVersion));
  }
  auto dtype = CheckedDType(dtype_value, "dynamic");
  if (!dtype.ok()) return dtype.status();
  if (n != static_cast<uint32_t>(cloud.size()) || d != dynamic_index.size()) {
    return Bad("dynamic", absl::StrFormat("N = %d, D = %d do not match the static part (%d, %d)", n, d,
                                          cloud.size(), dynamic_index.size()));
  }
  bool ok = GetValues(r, cloud.positions.data(), cloud.positions.size(), *dtype) &&
            GetValues(r, cloud.rotations.data(), cloud.rotations.size(), *dtype);
  for (int g : dynamic_index) ok = ok && GetValues(r, cloud.scales.data() + 3 * g, 3, *dtype);
  for (int g : dynamic_index) ok = ok && GetValues(r, cloud.opacities.data() + g, 1, *dtype);
  ok = ok && GetValues(r, cloud.sh.data(), cloud.sh.size(), *dtype);
  if (!ok) return Bad("dynamic", "truncated arrays");
  if (!r.AtEnd()) return Bad("dynamic", "trailing bytes");
  return sequence;
}

}  // namespace gaia
