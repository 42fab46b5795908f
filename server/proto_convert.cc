#include "server/proto_convert.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_format.h"
#include "common/proto_fields.h"

namespace gaia {

bool IsLossless(v1::DeliveryPolicy policy) { return policy == v1::LOSSLESS; }

absl::StatusOr<ServerIdentitySpec> SpecFromProto(const v1::IdentitySpec& p, const ServerLimits& limits) {
  ServerIdentitySpec s;
  s.generator = p.generator().empty() ? limits.generators.front() : p.generator();  // empty: the served one
  if (std::find(limits.generators.begin(), limits.generators.end(), s.generator) == limits.generators.end()) {
    return InvalidField("spec.generator", "'" + s.generator + "' is not served here (see GetModelInfo.generators)");
  }
  if (p.z_size() != 0 && p.z_size() != limits.z_dim) {
    return InvalidField("spec.z", absl::StrFormat("%d values, expected 0 or z_dim = %d", p.z_size(), limits.z_dim));
  }
  if (auto st = CheckFinite(p.z(), "spec.z", "", 1e4); !st.ok()) return st;
  if (p.shape_size() > limits.shape_dim) {
    return InvalidField("spec.shape", absl::StrFormat("%d values, the model has at most %d", p.shape_size(), limits.shape_dim));
  }
  if (auto st = CheckFinite(p.shape(), "spec.shape", "", kMaxCoefficient); !st.ok()) return st;
  if (!std::isfinite(p.truncation()) || p.truncation() < 0 || p.truncation() > 1) {
    return InvalidField("spec.truncation", absl::StrFormat("%g, must be in [0, 1] (0 = default 0.7)", p.truncation()));
  }
  s.spec.seed = p.z_size() ? 0 : p.seed();
  s.spec.z.assign(p.z().begin(), p.z().end());
  s.spec.beta.assign(p.shape().begin(), p.shape().end());
  while (!s.spec.beta.empty() && s.spec.beta.back() == 0.0f) s.spec.beta.pop_back();
  s.spec.truncation = p.truncation() == 0 ? 0.7f : p.truncation();
  if (!p.photo_sha256().empty()) return InvalidField("spec.photo_sha256", "output only: send the photo's bytes in spec.photo");
  if (p.photo().size() > kMaxPhotoBytes) {
    return InvalidField("spec.photo", absl::StrFormat("%d bytes, at most %d (10 MiB)", p.photo().size(), kMaxPhotoBytes));
  }
  if (!p.photo().empty()) {
    s.photo = p.photo();
    s.photo_sha256 = Sha256Hex(s.photo);
    s.spec.beta.clear();  // the photo's fit gives β
  }
  return s;
}

void SpecToProto(const ServerIdentitySpec& s, v1::IdentitySpec* p) {
  p->set_generator(s.generator);
  p->set_seed(s.spec.seed);
  p->mutable_z()->Assign(s.spec.z.begin(), s.spec.z.end());
  p->mutable_shape()->Assign(s.spec.beta.begin(), s.spec.beta.end());
  p->set_truncation(s.spec.truncation);
  p->set_photo_sha256(s.photo_sha256);
}

absl::StatusOr<OutputSpec> OutputFromProto(const v1::OutputConfig& p, const ServerLimits& limits,
                                           const std::string& field) {
  OutputSpec o;
  if (!v1::OutputFormat_IsValid(p.format())) return InvalidField(field + ".format", absl::StrFormat("unknown value %d", p.format()));
  o.format = p.format() == v1::OUTPUT_FORMAT_UNSPECIFIED ? v1::JPEG : p.format();
  o.width = p.width() == 0 ? 512 : p.width();
  o.height = p.height() == 0 ? o.width : p.height();
  for (const auto& [name, v] : {std::pair{".width", o.width}, {".height", o.height}}) {
    if (v < 16 || v > limits.max_resolution) {
      return InvalidField(field + name, absl::StrFormat("%d, must be in [16, %d] (--max-resolution)", v, limits.max_resolution));
    }
  }
  o.jpeg_quality = p.jpeg_quality() == 0 ? 90 : p.jpeg_quality();
  if (o.jpeg_quality < 1 || o.jpeg_quality > 100) {
    return InvalidField(field + ".jpeg_quality", absl::StrFormat("%d, must be in [1, 100]", p.jpeg_quality()));
  }
  if (p.background_size() != 0 && p.background_size() != 3) {
    return InvalidField(field + ".background", absl::StrFormat("%d values, expected 0 or 3", p.background_size()));
  }
  for (int c = 0; c < p.background_size(); ++c) {
    if (!(p.background(c) >= 0 && p.background(c) <= 1)) {
      return InvalidField(absl::StrFormat("%s.background[%d]", field, c), "must be in [0, 1]");
    }
    o.background[c] = p.background(c);
  }
  o.neutral_appearance = p.neutral_appearance();
  return o;
}

void OutputToProto(const OutputSpec& o, v1::OutputConfig* p) {
  p->set_format(o.format);
  p->set_width(o.width);
  p->set_height(o.height);
  p->set_jpeg_quality(o.jpeg_quality);
  p->clear_background();
  for (int c = 0; c < 3; ++c) p->add_background(o.background[c]);
  p->set_neutral_appearance(o.neutral_appearance);
}

absl::StatusOr<Camera> CameraFromProto(const v1::Camera& p, int width, int height, const FaceAnchors& anchors,
                                       const std::string& field) {
  if (p.has_pinhole()) {
    const v1::Camera::Pinhole& h = p.pinhole();
    if (h.world_to_camera_size() != 16) {
      return InvalidField(field + ".pinhole.world_to_camera", absl::StrFormat("%d values, expected 16", h.world_to_camera_size()));
    }
    Camera c;
    c.width = width;
    c.height = height;
    c.fx = h.fx();
    c.fy = h.fy();
    c.cx = h.cx();
    c.cy = h.cy();
    for (int i = 0; i < 16; ++i) c.camera_from_world(i / 4, i % 4) = h.world_to_camera(i);
    if (auto s = ValidateCamera(c); !s.ok()) return InvalidField(field + ".pinhole", std::string(s.message()));
    return c;
  }
  const v1::Camera::Orbit& o = p.orbit();
  for (const auto& [name, v] : {std::pair{".orbit.yaw", o.yaw()}, {".orbit.pitch", o.pitch()}}) {
    if (!std::isfinite(v) || std::abs(v) > 2 * kPi) return InvalidField(field + name, "must be finite with |value| ≤ 2π");
  }
  const double radius = o.radius() == 0 ? 1.0 : o.radius();
  if (!std::isfinite(radius) || radius < 0.05 || radius > 100) {
    return InvalidField(field + ".orbit.radius", absl::StrFormat("%g, must be in [0.05, 100] (0 = 1)", o.radius()));
  }
  return OrbitCamera(FramingOrbit(anchors, o.yaw(), o.pitch(), radius), width, height);
}

}  // namespace gaia
