#include "core/face/face_input.h"

#include <algorithm>
#include <cmath>

namespace gaia {
namespace {

// padToSquare's output as a view: S×S, the region at (offset_y, offset_x), zeros elsewhere.
struct SquarePadded {
  const Rgb8Image& image;
  const PixelRect& region;
  int size, offset_x, offset_y;

  float at(int y, int x, int c) const {
    const int ry = y - offset_y, rx = x - offset_x;
    if (ry < 0 || rx < 0 || ry >= region.height || rx >= region.width) return 0.0f;
    return image.Pixel(region.x + rx, region.y + ry)[c];
  }
};

SquarePadded PadToSquare(const Rgb8Image& image, const PixelRect& region, bool centered) {
  const int size = std::max(region.width, region.height);
  const int before = centered ? std::abs(region.width - region.height) / 2 : 0;
  return {image, region, size, region.width < region.height ? before : 0, region.height < region.width ? before : 0};
}

// tf.image.resizeBilinear(x, [out, out], false, false) along one axis: the two source indices and
// the fraction of the second.
struct BilinearTap {
  int lo = 0, hi = 0;
  float frac = 0;
};

BilinearTap TapFor(int out_index, float scale, int in_size) {
  const float source = static_cast<float>(out_index) * scale;
  const int lo = static_cast<int>(std::floor(source));
  return {lo, std::min(in_size - 1, static_cast<int>(std::ceil(source))), source - static_cast<float>(lo)};
}

FeatureMap ResizeBilinear(const SquarePadded& x, int size) {
  FeatureMap y = FeatureMap::Uninitialized(size, size, 3);
  const float scale = static_cast<float>(x.size) / static_cast<float>(size);
  for (int oy = 0; oy < size; ++oy) {
    const BilinearTap ty = TapFor(oy, scale, x.size);
    for (int ox = 0; ox < size; ++ox) {
      const BilinearTap tx = TapFor(ox, scale, x.size);
      for (int c = 0; c < 3; ++c) {
        const float top_left = x.at(ty.lo, tx.lo, c), top_right = x.at(ty.lo, tx.hi, c);
        const float bottom_left = x.at(ty.hi, tx.lo, c), bottom_right = x.at(ty.hi, tx.hi, c);
        const float top = top_left + (top_right - top_left) * tx.frac;
        const float bottom = bottom_left + (bottom_right - bottom_left) * tx.frac;
        y.at(oy, ox, c) = top + (bottom - top) * ty.frac;
      }
    }
  }
  return y;
}

FeatureMap Materialise(const SquarePadded& x) {
  FeatureMap y = FeatureMap::Uninitialized(x.size, x.size, 3);
  for (int py = 0; py < x.size; ++py) {
    for (int px = 0; px < x.size; ++px) {
      for (int c = 0; c < 3; ++c) y.at(py, px, c) = x.at(py, px, c);
    }
  }
  return y;
}

}  // namespace

FeatureMap ToBatchTensor(const Rgb8Image& image, const PixelRect& region, int size, bool centered) {
  const SquarePadded square = PadToSquare(image, region, centered);
  return square.size == size ? Materialise(square) : ResizeBilinear(square, size);
}

}  // namespace gaia
