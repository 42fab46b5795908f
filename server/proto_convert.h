// File: proto_convert.h
//
// The edge of the server: gaia.v1 messages → core types, validating every field once.
// Errors are INVALID_ARGUMENT naming the field (as the client spelled it, e.g.
// "output.width: 8, must be in [16, 2048] (--max-resolution)") and the limit (proto_fields.h).
// FlameFrame → FlameParams is ParamsFromFrame, shared with the clients (common/flame_frame.h).
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/flame_frame.h"
#include "core/head/face_anchors.h"
#include "core/head/flame_params.h"
#include "core/render/camera.h"
#include "gaia/v1/avatar.pb.h"
#include "server/identity_id.h"

namespace gaia {

struct ServerLimits {
  int shape_dim = 0, expr_dim = 0, z_dim = 0;
  int max_resolution = 2048;
  std::vector<std::string> generators;
};

struct OutputSpec {
  v1::OutputFormat format = v1::JPEG;
  int width = 512, height = 512;
  int jpeg_quality = 90;
  Vec3f background = Vec3f::Ones();
  bool neutral_appearance = false;
  // Raw outputs: a static part once, then buffers (RIG's: parameters and lift changes).
  bool gaussians() const {
    return format == v1::GAUSSIANS_F32 || format == v1::GAUSSIANS_F16 || format == v1::GAUSSIANS_Q ||
           format == v1::RIG;
  }
};

// The largest spec.photo accepted (ImageDecodeLimits' default, core/io/image_decode.h).
inline constexpr size_t kMaxPhotoBytes = 10 * 1024 * 1024;

absl::StatusOr<ServerIdentitySpec> SpecFromProto(const v1::IdentitySpec& proto, const ServerLimits& limits);
void SpecToProto(const ServerIdentitySpec& spec, v1::IdentitySpec* proto);

absl::StatusOr<OutputSpec> OutputFromProto(const v1::OutputConfig& proto, const ServerLimits& limits,
                                           const std::string& field);
void OutputToProto(const OutputSpec& spec, v1::OutputConfig* proto);

// An unset camera is the default framing orbit.
absl::StatusOr<Camera> CameraFromProto(const v1::Camera& proto, int width, int height, const FaceAnchors& anchors,
                                       const std::string& field);

// "latest" unless LOSSLESS.
bool IsLossless(v1::DeliveryPolicy policy);

}  // namespace gaia
