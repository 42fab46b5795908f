#include "client/output_format.h"

#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace gaia::client {

const std::vector<std::string>& OutputFormatNames() {
  static const std::vector<std::string> names = {"jpeg", "png", "gaussians-f16", "gaussians-f32", "gaussians-q", "rig"};
  return names;
}

absl::StatusOr<gaia::v1::OutputFormat> ParseOutputFormat(const std::string& name) {
  if (name == "jpeg") return gaia::v1::JPEG;
  if (name == "png") return gaia::v1::PNG;
  if (name == "gaussians-f16") return gaia::v1::GAUSSIANS_F16;
  if (name == "gaussians-f32") return gaia::v1::GAUSSIANS_F32;
  if (name == "gaussians-q") return gaia::v1::GAUSSIANS_Q;
  if (name == "rig") return gaia::v1::RIG;
  return absl::InvalidArgumentError(absl::StrFormat(
      "--format: expected one of %s, got '%s'", absl::StrJoin(OutputFormatNames(), ", "), name));
}

std::string OutputFormatName(gaia::v1::OutputFormat format) {
  switch (format) {
    case gaia::v1::PNG: return "png";
    case gaia::v1::GAUSSIANS_F16: return "gaussians-f16";
    case gaia::v1::GAUSSIANS_F32: return "gaussians-f32";
    case gaia::v1::GAUSSIANS_Q: return "gaussians-q";
    case gaia::v1::RIG: return "rig";
    default: return "jpeg";
  }
}

bool IsImageFormat(gaia::v1::OutputFormat format) {
  return format != gaia::v1::GAUSSIANS_F16 && format != gaia::v1::GAUSSIANS_F32 && format != gaia::v1::GAUSSIANS_Q &&
         format != gaia::v1::RIG;
}

std::string FrameFileExtension(gaia::v1::OutputFormat format) {
  if (!IsImageFormat(format)) return ".bin";
  return format == gaia::v1::PNG ? ".png" : ".jpg";
}

gaia::v1::OutputConfig MakeOutputConfig(gaia::v1::OutputFormat format, int resolution) {
  gaia::v1::OutputConfig output;
  output.set_format(format);
  output.set_width(resolution);
  output.set_height(resolution);
  output.set_jpeg_quality(kJpegQuality);
  return output;
}

}  // namespace gaia::client
