// File: replay_pictures.h
//
// Which received frames go into the pictures summarizing a replay, kept as thumbnails (at most
// kThumbnailSide pixels a side): a contact sheet of up to 16 evenly spaced frames, and the frames
// of an animated GIF (every frame, or every k-th sequence window of a long track so that the GIF
// keeps at most kMaxGifFrames). Both tolerate frames the server dropped (LATEST policy): a pick
// goes to the first frame received at or after its place.
//
//   ContactSheetFrames sheet(track.num_frames());
//   if (sheet.Wants(sequence)) sheet.Add(sequence, FitWithin(frame, kThumbnailSide));
//   RETURN_IF_ERROR(WritePngImage("sheet.png", sheet.Compose()));
#pragma once

#include <cstdint>
#include <vector>

#include "client/rgb8_image.h"

namespace gaia::client {

inline constexpr int kThumbnailSide = 256;
inline constexpr int kContactSheetFrames = 16;
inline constexpr int kMaxGifFrames = 500;

class ContactSheetFrames {
 public:
  // Picks min(16, track_frames) sequences evenly spaced over [0, track_frames − 1].
  explicit ContactSheetFrames(int64_t track_frames);

  // Whether frame `sequence` fills the next pick.
  bool Wants(uint64_t sequence) const;
  // Keeps `thumbnail` for every pick at or before `sequence` not yet filled.
  void Add(uint64_t sequence, Rgb8Image thumbnail);

  bool empty() const { return tiles_.empty(); }
  // The kept thumbnails in a near-square grid (row-major), white around and between them.
  Rgb8Image Compose() const;

 private:
  std::vector<uint64_t> picks_;  // ascending sequences
  size_t next_pick_ = 0;
  std::vector<Rgb8Image> tiles_;
};

class GifFrames {
 public:
  // Every `stride`-th sequence window, stride = ceil(track_frames / kMaxGifFrames).
  explicit GifFrames(int64_t track_frames);

  // Whether frame `sequence` is the first received in a window not yet filled.
  bool Wants(uint64_t sequence) const;
  void Add(uint64_t sequence, Rgb8Image thumbnail);

  const std::vector<Rgb8Image>& frames() const { return frames_; }
  // The GIF's frame rate for a track played at `track_rate`.
  double FrameRate(double track_rate) const { return track_rate / static_cast<double>(stride_); }

 private:
  uint64_t stride_;
  int64_t last_window_ = -1;
  std::vector<Rgb8Image> frames_;
};

}  // namespace gaia::client
