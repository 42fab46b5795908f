#include "client/animated_gif.h"

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <memory>

#include "absl/strings/str_format.h"

namespace gaia::client {
namespace {

// Frames per second as the rational OpenImageIO expects, in hundredths (GIF's time unit).
OIIO::ImageSpec GifFrameSpec(const Rgb8Image& frame, double fps) {
  OIIO::ImageSpec spec(frame.width, frame.height, 3, OIIO::TypeDesc::UINT8);
  const int rate[2] = {static_cast<int>(std::lround(fps * 100)), 100};
  spec.attribute("FramesPerSecond", OIIO::TypeRational, rate);
  spec.attribute("gif:LoopCount", 0);  // forever
  return spec;
}

}  // namespace

absl::Status WriteAnimatedGif(const std::string& path, const std::vector<Rgb8Image>& frames,
                              double fps) {
  if (frames.empty()) {
    return absl::InvalidArgumentError(absl::StrFormat("'%s': no frames for the GIF", path));
  }
  for (const Rgb8Image& frame : frames) {
    if (frame.width != frames[0].width || frame.height != frames[0].height) {
      return absl::InvalidArgumentError(
          absl::StrFormat("'%s': GIF frames of different sizes (%dx%d and %dx%d)", path,
                          frames[0].width, frames[0].height, frame.width, frame.height));
    }
  }
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(path);
  if (!out) {
    return absl::InternalError(absl::StrFormat("'%s': no GIF writer: %s", path, OIIO::geterror()));
  }
  const std::vector<OIIO::ImageSpec> specs(frames.size(), GifFrameSpec(frames[0], fps));
  if (!out->open(path, static_cast<int>(specs.size()), specs.data())) {
    return absl::InternalError(absl::StrFormat("cannot open '%s': %s", path, out->geterror()));
  }
  for (size_t i = 0; i < frames.size(); ++i) {
    if (i > 0 && !out->open(path, specs[i], OIIO::ImageOutput::AppendSubimage)) {
      return absl::InternalError(absl::StrFormat("'%s': frame %d: %s", path, i, out->geterror()));
    }
    if (!out->write_image(OIIO::TypeDesc::UINT8, frames[i].rgb.data())) {
      return absl::InternalError(
          absl::StrFormat("'%s': writing frame %d failed: %s", path, i, out->geterror()));
    }
  }
  if (!out->close()) {
    return absl::InternalError(absl::StrFormat("closing '%s' failed: %s", path, out->geterror()));
  }
  return absl::OkStatus();
}

}  // namespace gaia::client
