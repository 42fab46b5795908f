// File: animated_gif.h
//
// Animated GIFs through OpenImageIO's GIF writer: one subimage per frame, the frame delay from
// the "FramesPerSecond" attribute (a rational; GIF stores whole centiseconds), looping forever.
//
//   RETURN_IF_ERROR(WriteAnimatedGif("replay.gif", thumbnails, /*fps=*/25));
#pragma once

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "client/rgb8_image.h"

namespace gaia::client {

// Frames of one size; `fps` > 0. INVALID_ARGUMENT for no frames or mixed sizes; errors name the
// path.
absl::Status WriteAnimatedGif(const std::string& path, const std::vector<Rgb8Image>& frames,
                              double fps);

}  // namespace gaia::client
