#include "client/replay_pictures.h"

#include <algorithm>
#include <cmath>

namespace gaia::client {
namespace {

constexpr int kGutter = 4;  // pixels of white between contact-sheet tiles
constexpr uint8_t kWhite = 255;

}  // namespace

ContactSheetFrames::ContactSheetFrames(int64_t track_frames) {
  const int64_t count = std::min<int64_t>(kContactSheetFrames, track_frames);
  for (int64_t i = 0; i < count; ++i) {
    picks_.push_back(count == 1 ? 0 : static_cast<uint64_t>(i * (track_frames - 1) / (count - 1)));
  }
}

bool ContactSheetFrames::Wants(uint64_t sequence) const {
  return next_pick_ < picks_.size() && picks_[next_pick_] <= sequence;
}

void ContactSheetFrames::Add(uint64_t sequence, Rgb8Image thumbnail) {
  if (!Wants(sequence)) return;
  while (next_pick_ < picks_.size() && picks_[next_pick_] <= sequence) ++next_pick_;
  tiles_.push_back(std::move(thumbnail));
}

Rgb8Image ContactSheetFrames::Compose() const {
  if (tiles_.empty()) return {};
  const int count = static_cast<int>(tiles_.size());
  const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count))));
  const int rows = (count + columns - 1) / columns;
  int tile_width = 0, tile_height = 0;
  for (const Rgb8Image& tile : tiles_) {
    tile_width = std::max(tile_width, tile.width);
    tile_height = std::max(tile_height, tile.height);
  }
  Rgb8Image sheet = MakeRgb8Image(columns * (tile_width + kGutter) + kGutter,
                                  rows * (tile_height + kGutter) + kGutter, kWhite, kWhite, kWhite);
  for (int i = 0; i < count; ++i) {
    Paste(tiles_[i], kGutter + (i % columns) * (tile_width + kGutter),
          kGutter + (i / columns) * (tile_height + kGutter), sheet);
  }
  return sheet;
}

GifFrames::GifFrames(int64_t track_frames)
    : stride_(static_cast<uint64_t>(
          std::max<int64_t>(1, (track_frames + kMaxGifFrames - 1) / kMaxGifFrames))) {}

bool GifFrames::Wants(uint64_t sequence) const {
  return static_cast<int64_t>(sequence / stride_) > last_window_;
}

void GifFrames::Add(uint64_t sequence, Rgb8Image thumbnail) {
  if (!Wants(sequence)) return;
  last_window_ = static_cast<int64_t>(sequence / stride_);
  frames_.push_back(std::move(thumbnail));
}

}  // namespace gaia::client
