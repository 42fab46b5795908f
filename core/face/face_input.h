// File: face_input.h
//
// How face-api turns an image tensor into a net's input (NetInput.toBatchTensor, ops/padToSquare,
// dom/extractFaceTensors), for a region of an RGB8 image:
//   1. padToSquare: the region (h×w) becomes S×S, S = max(h, w), with zeros on the short axis:
//      all after the image (centered = false, the detector), or split with ⌊|h − w| / 2⌋ before
//      and the rest after (centered = true, the landmark net; face-api's Math.round(diff · 0.5)
//      goes after);
//   2. tf.image.resizeBilinear to size×size (alignCorners = false, halfPixelCenters = false)
//      unless S already equals size: source coordinate r·(S / size) in float32, the four
//      neighbours clamped at the last row/column, top = tl + (tr − tl)·fx, bottom likewise, out =
//      top + (bottom − top)·fy, every step rounded to float32 (bit-identical to tfjs-backend-wasm
//      4.22, checked by the golden test);
//   3. values stay 0..255 floats; each net normalises them itself.
// The zero padding is virtual (never materialised), so a 4096² photo costs only the output.
//
//   FeatureMap x = ToBatchTensor(image, {0, 0, image.width, image.height}, 512, /*centered=*/false);
#pragma once

#include "core/face/face_box.h"
#include "core/face/feature_map.h"
#include "core/io/image_decode.h"

namespace gaia {

// `region` must lie inside `image` and be non-empty.
FeatureMap ToBatchTensor(const Rgb8Image& image, const PixelRect& region, int size, bool centered);

}  // namespace gaia
