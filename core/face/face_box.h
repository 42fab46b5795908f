// File: face_box.h
//
// FaceBox: a face's box in image pixels (x right, y down, from the image's top-left corner),
// doubles as face-api's Box holds them; PixelRect: an integer region of an image; and
// ClipAtImageBorders, face-api's Box.clipAtImageBorders (the region extractFaceTensors slices):
// the box clipped to the image, then x, y, width and height each floored.
//
//   const PixelRect crop = ClipAtImageBorders(detection.box, image.width, image.height);
#pragma once

#include <algorithm>
#include <cmath>

namespace gaia {

struct FaceBox {
  double x = 0, y = 0, width = 0, height = 0;
  double right() const { return x + width; }
  double bottom() const { return y + height; }
  double area() const { return width * height; }
};

struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
};

inline PixelRect ClipAtImageBorders(const FaceBox& box, int image_width, int image_height) {
  const double x = std::max(box.x, 0.0), y = std::max(box.y, 0.0);
  const double width = std::min(box.right() - x, image_width - x);
  const double height = std::min(box.bottom() - y, image_height - y);
  return {static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y)), static_cast<int>(std::floor(width)),
          static_cast<int>(std::floor(height))};
}

}  // namespace gaia
