// File: output_format.h
//
// The --format names of gaia-client and what they mean on the wire and on disk.
//
//   ASSIGN_OR_RETURN(gaia::v1::OutputFormat f, ParseOutputFormat("gaussians-f16"));
//   IsImageFormat(f);           // false: raw Gaussian buffers
//   FrameFileExtension(f);      // ".bin"
//   gaia::v1::OutputConfig output = MakeOutputConfig(f, 512);
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "gaia/v1/avatar.pb.h"

namespace gaia::client {

// "jpeg", "png", "gaussians-f16", "gaussians-f32", "gaussians-q", "rig".
const std::vector<std::string>& OutputFormatNames();

// INVALID_ARGUMENT "--format: expected one of ..., got 'gif'" for another name.
absl::StatusOr<gaia::v1::OutputFormat> ParseOutputFormat(const std::string& name);

// The --format name of a wire format (OUTPUT_FORMAT_UNSPECIFIED is JPEG).
std::string OutputFormatName(gaia::v1::OutputFormat format);

// JPEG and PNG (and unspecified) are images; the Gaussian formats and RIG are raw buffers.
bool IsImageFormat(gaia::v1::OutputFormat format);

// ".jpg", ".png" or ".bin".
std::string FrameFileExtension(gaia::v1::OutputFormat format);

inline constexpr int kJpegQuality = 90;

// A square `resolution`² output in `format` (JPEG quality kJpegQuality, default background).
gaia::v1::OutputConfig MakeOutputConfig(gaia::v1::OutputFormat format, int resolution);

}  // namespace gaia::client
