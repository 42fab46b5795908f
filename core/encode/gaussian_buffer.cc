#include "core/encode/gaussian_buffer.h"

#include <cstring>

#include <Eigen/Core>

#include "absl/strings/str_format.h"

namespace gaia {
namespace {

constexpr char kStaticMagic[8] = {'G', 'A', 'I', 'A', 'G', 'S', '0', '1'};
constexpr char kDynamicMagic[8] = {'G', 'A', 'I', 'A', 'G', 'D', '0', '1'};
constexpr uint32_t kVersion = 1;

// x86-64 is little-endian, so the in-memory bytes are the wire bytes.
template <typename T>
void Put(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

void PutValues(std::string& out, const float* v, size_t n, GaussianDType dtype) {
  if (dtype == GaussianDType::kF32) {
    out.append(reinterpret_cast<const char*>(v), n * sizeof(float));
    return;
  }
  for (size_t i = 0; i < n; ++i) Put(out, Eigen::half(v[i]).x);
}

class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <typename T>
  bool Get(T& v) {
    if (pos_ + sizeof(T) > bytes_.size()) return false;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool GetValues(float* v, size_t n, GaussianDType dtype) {
    const size_t item = dtype == GaussianDType::kF32 ? 4 : 2;
    if (n > (bytes_.size() - pos_) / item) return false;
    for (size_t i = 0; i < n; ++i) {
      if (dtype == GaussianDType::kF32) {
        Get(v[i]);
      } else {
        uint16_t bits = 0;
        Get(bits);
        Eigen::half h;
        h.x = bits;
        v[i] = static_cast<float>(h);
      }
    }
    return true;
  }
  bool Magic(const char (&m)[8]) {
    if (bytes_.size() - pos_ < 8 || std::memcmp(bytes_.data() + pos_, m, 8) != 0) return false;
    pos_ += 8;
    return true;
  }
  bool AtEnd() const { return pos_ == bytes_.size(); }

 private:
  std::string_view bytes_;
  size_t pos_ = 0;
};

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
  Put(out, kVersion);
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
  const int k3 = cloud.sh_coefficients() * 3;
  out.assign(kDynamicMagic, 8);
  Put(out, kVersion);
  Put(out, static_cast<uint32_t>(dtype));
  Put(out, static_cast<uint32_t>(cloud.size()));
  Put(out, static_cast<uint32_t>(dynamic_index.size()));
  Put(out, sequence);
  PutValues(out, cloud.positions.data(), cloud.positions.size(), dtype);
  PutValues(out, cloud.rotations.data(), cloud.rotations.size(), dtype);
  for (int g : dynamic_index) PutValues(out, cloud.scales.data() + 3 * g, 3, dtype);
  for (int g : dynamic_index) PutValues(out, cloud.opacities.data() + g, 1, dtype);
  for (int g : dynamic_index) PutValues(out, cloud.sh.data() + static_cast<size_t>(k3) * g, k3, dtype);
}

absl::StatusOr<GaussianStaticPart> DecodeGaussianStatic(std::string_view bytes) {
  Reader r(bytes);
  uint32_t version, dtype_value, n, degree, d;
  if (!r.Magic(kStaticMagic)) return Bad("static", "magic is not GAIAGS01");
  if (!r.Get(version) || !r.Get(dtype_value) || !r.Get(n) || !r.Get(degree) || !r.Get(d)) {
    return Bad("static", "truncated header");
  }
  if (version != kVersion) return Bad("static", absl::StrFormat("version %d, expected %d", version, kVersion));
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
  if (!r.GetValues(part.cloud.scales.data(), part.cloud.scales.size(), *dtype) ||
      !r.GetValues(part.cloud.opacities.data(), part.cloud.opacities.size(), *dtype) ||
      !r.GetValues(part.cloud.sh.data(), part.cloud.sh.size(), *dtype)) {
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
  Reader r(bytes);
  uint32_t version, dtype_value, n, d;
  uint64_t sequence;
  if (!r.Magic(kDynamicMagic)) return Bad("dynamic", "magic is not GAIAGD01");
  if (!r.Get(version) || !r.Get(dtype_value) || !r.Get(n) || !r.Get(d) || !r.Get(sequence)) {
    return Bad("dynamic", "truncated header");
  }
  if (version != kVersion) return Bad("dynamic", absl::StrFormat("version %d, expected %d", version, kVersion));
  auto dtype = CheckedDType(dtype_value, "dynamic");
  if (!dtype.ok()) return dtype.status();
  if (n != static_cast<uint32_t>(cloud.size()) || d != dynamic_index.size()) {
    return Bad("dynamic", absl::StrFormat("N = %d, D = %d do not match the static part (%d, %d)", n, d,
                                          cloud.size(), dynamic_index.size()));
  }
  const int k3 = cloud.sh_coefficients() * 3;
  bool ok = r.GetValues(cloud.positions.data(), cloud.positions.size(), *dtype) &&
            r.GetValues(cloud.rotations.data(), cloud.rotations.size(), *dtype);
  for (int g : dynamic_index) ok = ok && r.GetValues(cloud.scales.data() + 3 * g, 3, *dtype);
  for (int g : dynamic_index) ok = ok && r.GetValues(cloud.opacities.data() + g, 1, *dtype);
  for (int g : dynamic_index) ok = ok && r.GetValues(cloud.sh.data() + static_cast<size_t>(k3) * g, k3, *dtype);
  if (!ok) return Bad("dynamic", "truncated arrays");
  if (!r.AtEnd()) return Bad("dynamic", "trailing bytes");
  return sequence;
}

}  // namespace gaia
