// File: splat.cc
//
// antimatter15 .splat reader and writer (see splat.h). Fixed 32-byte records, decoded with
// memcpy (little-endian host), every float checked.
//
//   ASSIGN_OR_RETURN(std::string bytes, SerializeSplat(cloud));
//   ASSIGN_OR_RETURN(GaussianCloud back, ParseSplat(bytes));   // degree 0, quantized colours
#include "core/io/splat.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/io/file_bytes.h"
#include "core/render/sh.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the .splat reader decodes little-endian records with memcpy");

uint8_t ToByte(double v) {
  if (!(v > 0)) return 0;  // also NaN
  if (v >= 255) return 255;
  return static_cast<uint8_t>(std::lround(v));
}

}  // namespace

absl::StatusOr<GaussianCloud> ParseSplat(std::string_view bytes) {
  if (bytes.size() % kSplatRecordBytes != 0) {
    return absl::InvalidArgumentError(
        absl::StrFormat("splat: size %d bytes is not a multiple of the %d-byte record",
                        bytes.size(), kSplatRecordBytes));
  }
  const size_t count = bytes.size() / kSplatRecordBytes;
  if (count > static_cast<size_t>(std::numeric_limits<int32_t>::max())) {
    return absl::InvalidArgumentError(absl::StrFormat("splat: %d splats, at most %d", count,
                                                      std::numeric_limits<int32_t>::max()));
  }
  const int n = static_cast<int>(count);
  GaussianCloud cloud(n, /*degree=*/0);
  static constexpr const char* kFloatNames[6] = {"position x", "position y", "position z",
                                                 "scale 0",    "scale 1",    "scale 2"};
  for (int i = 0; i < n; ++i) {
    const char* record = bytes.data() + static_cast<size_t>(i) * kSplatRecordBytes;
    float f[6];
    std::memcpy(f, record, sizeof(f));
    for (int j = 0; j < 6; ++j) {
      if (!std::isfinite(f[j])) {
        return absl::InvalidArgumentError(
            absl::StrFormat("splat: splat %d: %s = %g is not finite", i, kFloatNames[j], f[j]));
      }
      if (j >= 3 && f[j] < 0) {
        return absl::InvalidArgumentError(
            absl::StrFormat("splat: splat %d: %s = %g is negative", i, kFloatNames[j], f[j]));
      }
    }
    cloud.SetPosition(i, Vec3f(f[0], f[1], f[2]));
    cloud.SetScale(i, Vec3f(f[3], f[4], f[5]));
    uint8_t rgba[4], rot[4];
    std::memcpy(rgba, record + 24, 4);
    std::memcpy(rot, record + 28, 4);
    float* sh = cloud.sh_of(i);
    for (int c = 0; c < 3; ++c) sh[c] = static_cast<float>((rgba[c] / 255.0 - 0.5) / kShC0Double);
    cloud.opacities[i] = static_cast<float>(rgba[3] / 255.0);
    Eigen::Vector4f q;
    for (int c = 0; c < 4; ++c) q[c] = (static_cast<float>(rot[c]) - 128.0f) / 128.0f;
    cloud.SetRotation(i, q);
  }
  RETURN_IF_ERROR(ValidateGaussianCloud(cloud));
  return cloud;
}

absl::StatusOr<GaussianCloud> ReadSplat(const std::string& path) {
  ASSIGN_OR_RETURN(const std::string bytes, ReadFileBytes(path, "splat"));
  absl::StatusOr<GaussianCloud> cloud = ParseSplat(bytes);
  if (!cloud.ok()) return WithPath(cloud.status(), path);
  return cloud;
}

absl::StatusOr<std::string> SerializeSplat(const GaussianCloud& cloud) {
  RETURN_IF_ERROR(ValidateGaussianCloud(cloud));
  const int n = cloud.size();
  std::string out(static_cast<size_t>(n) * kSplatRecordBytes, '\0');
  for (int i = 0; i < n; ++i) {
    char* record = out.data() + static_cast<size_t>(i) * kSplatRecordBytes;
    std::memcpy(record, cloud.positions.data() + 3 * static_cast<size_t>(i), 12);
    std::memcpy(record + 12, cloud.scales.data() + 3 * static_cast<size_t>(i), 12);
    const float* sh = cloud.sh_of(i);
    uint8_t rgba[4], rot[4];
    for (int c = 0; c < 3; ++c) rgba[c] = ToByte((0.5 + kShC0Double * sh[c]) * 255.0);
    rgba[3] = ToByte(cloud.opacities[i] * 255.0);
    const float* q = cloud.rotations.data() + 4 * static_cast<size_t>(i);
    const double norm =
        std::sqrt(static_cast<double>(q[0]) * q[0] + static_cast<double>(q[1]) * q[1] +
                  static_cast<double>(q[2]) * q[2] + static_cast<double>(q[3]) * q[3]);
    for (int c = 0; c < 4; ++c) rot[c] = ToByte(q[c] / norm * 128.0 + 128.0);
    std::memcpy(record + 24, rgba, 4);
    std::memcpy(record + 28, rot, 4);
  }
  return out;
}

absl::Status WriteSplat(const std::string& path, const GaussianCloud& cloud) {
  ASSIGN_OR_RETURN(const std::string bytes, SerializeSplat(cloud));
  return WriteFileAtomically(path, bytes, "splat");
}

}  // namespace gaia
