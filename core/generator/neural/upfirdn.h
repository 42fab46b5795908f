// File: upfirdn.h
//
// The [1,3,3,1] FIR resampling of StyleGAN2 (stylegan2.md §1.5–1.6), separable, zero-padded,
// on HWC maps with per-axis taps f = [1,3,3,1]/4 (the up²=4 gain included):
//
//   FirAfterDeconv  out[a] = Σ_{u=0..3} f[u]·y[a+u−1] along each axis, y of extent 2H+1 → 2H
//                   (the FIR that follows the stride-2 transposed conv of conv0)
//   Upsample2d      out[2m] = (x[m−1] + 3·x[m])/4,  out[2m+1] = (3·x[m] + x[m+1])/4,
//                   x[−1] = x[H] = 0 (no edge replication)            (the skip image)
#pragma once

#include <span>

namespace gaia {

class ThreadPool;

inline constexpr float kFirTaps[4] = {0.25f, 0.75f, 0.75f, 0.25f};

// y [2h+1, 2w+1, c] → out [2h, 2w, c]; `tmp` holds [2h, 2w+1, c].
void FirAfterDeconv(const float* y, int h, int w, int c, float* tmp, float* out, ThreadPool* pool);

// x [h, w, c] → out [2h, 2w, c].
void Upsample2d(const float* x, int h, int w, int c, float* out, ThreadPool* pool);

// True when a stored resample_filter [4,4] is the normalized outer product of [1,3,3,1].
bool IsStandardResampleFilter(std::span<const float> filter);

}  // namespace gaia
