// File: raster_kernel.h (internal; included by exactly the raster_avx*.cc translation units)
//
// The tile kernel written once over a SIMD traits class S (lanes, arithmetic, masks, exp), and
// instantiated per instruction set.
#pragma once

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/render/internal/raster.h"
#include "core/render/internal/transpose8.h"
#include "core/render/render_constants.h"

namespace gaia::render_internal {

// 2^f on [0, 1) by a degree-5 polynomial, highest power first (splatting.md §4 trick 4); e^x is
// then 2^(x·log2 e) split into 2^n·2^f.
inline constexpr float kExp2Poly[6] = {1.8775767e-3f, 8.9893397e-3f, 5.5826318e-2f,
                                       2.4015361e-1f, 6.9315308e-1f, 9.9999994e-1f};
inline constexpr float kLog2E = 1.44269504088896341f;

template <class S>
typename S::V Exp2Fraction(const typename S::V& f) {
  typename S::V p = S::Set1(kExp2Poly[0]);
  for (int i = 1; i < 6; ++i) p = S::Fma(p, f, S::Set1(kExp2Poly[i]));
  return p;
}

// Tile gather layout (RasterScratch::tile.f[...]): the record's fields in record order.
enum TileField { kU, kV, kA, kB, kC, kLevel, kLogO, kR, kG, kBl, kZ, kInvA, kDet, kYLo, kYHi, kNumTileFields };
static_assert(offsetof(SplatRecord, conic_a) == kA * sizeof(float) && offsetof(SplatRecord, level) == kLevel * sizeof(float) &&
              offsetof(SplatRecord, r) == kR * sizeof(float) && offsetof(SplatRecord, depth) == kZ * sizeof(float) &&
              offsetof(SplatRecord, det) == kDet * sizeof(float) && offsetof(SplatRecord, y_hi) == kYHi * sizeof(float));

// Gathers entries [begin, end) of the tile's list of n splats into the tile SoA (the tile fields
// are the record's first 15 floats, in order: eight records at a time by two 8×8 transposes);
// once the whole list is in, pads it to whole vectors with splats that cull themselves (empty
// extent, level −1).
template <class S>
void GatherRange(const RasterJob& job, int tile, RasterScratch& scratch, int begin, int end, int n) {
  static_assert(kNumTileFields == 15 && sizeof(SplatRecord) == 16 * sizeof(float));
  auto& t = scratch.tile.f;
  const int32_t* entries = job.lists->entries.data() + job.lists->offsets[tile];
  const SplatRecord* records = job.splats->records.data();
  constexpr int kPrefetchAhead = 24;  // records are scattered in memory: hide the misses
  auto prefetch = [&](int k) {
    if (k + kPrefetchAhead < n) __builtin_prefetch(&records[entries[k + kPrefetchAhead]]);
  };
  int k = begin;
  for (; k + 8 <= end; k += 8) {
    for (int l = 0; l < 8; ++l) prefetch(k + l);
    for (int half = 0; half < 2; ++half) {
      __m256 r[8];
      for (int l = 0; l < 8; ++l) {
        r[l] = _mm256_load_ps(reinterpret_cast<const float*>(&records[entries[k + l]]) + 8 * half);
      }
      Transpose8(r);
      for (int f = 0; f < 8 && 8 * half + f < kNumTileFields; ++f) _mm256_storeu_ps(&t[8 * half + f][k], r[f]);
    }
  }
  for (; k < end; ++k) {
    prefetch(k);
    const float* rec = reinterpret_cast<const float*>(&records[entries[k]]);
    for (int f = 0; f < kNumTileFields; ++f) t[f][k] = rec[f];
  }
  if (end < n) return;
  for (int k = n; k < n + S::kLanes; ++k) {
    for (auto& v : t) v[k] = 0.0f;
    t[kA][k] = t[kInvA][k] = 1.0f;
    t[kLevel][k] = -1.0f;
    t[kYLo][k] = 1.0f;  // empty vertical extent: y_lo > y_hi
    t[kYHi][k] = -1.0f;
  }
}

// Rows are blended in bands of S::kRows (2 for AVX2, 4 for AVX-512: four independent T chains
// per broadcast splat either way). A splat is kept for the band if its α ≥ 1/255 region meets
// one of the band's rows at a pixel centre within [x_lo, x_hi]:
// A·dx² + 2B·dx·dy + C·dy² ≤ L  ⇔  dx ∈ (−B·dy ± sqrt(A·L − det·dy²)) / A.
// Band layout (RasterScratch::row.f[...]): centre x, −A/2, colour, depth, then per row −B·dy and
// −C/2·dy² + ln o.
enum BandField { kBandU, kBandA2, kBandR, kBandG, kBandB, kBandZ, kBandRows };
inline constexpr int BandQ1(int row) { return kBandRows + 2 * row; }
inline constexpr int BandQ0(int row) { return kBandRows + 2 * row + 1; }

template <class S>
typename S::M RowTest(const typename S::V& a, const typename S::V& b, const typename S::V& u,
                      const typename S::V& level, const typename S::V& det,
                      const typename S::V& inv_a, const typename S::V& dy, float x_lo, float x_hi) {
  using V = typename S::V;
  const V zero = S::Set1(0.0f);
  const V disc = S::Fms(a, level, S::Mul(det, S::Mul(dy, dy)));
  const V half = S::Mul(S::Sqrt(S::Max(disc, zero)), inv_a);
  const V centre = S::Add(u, S::Mul(S::Mul(b, dy), inv_a));  // pixel x = u − dx
  return S::And(S::Ge(disc, zero), S::And(S::Le(S::Sub(centre, half), S::Set1(x_hi)),
                                          S::Ge(S::Add(centre, half), S::Set1(x_lo))));
}

// Culls the tile splats [begin, end) (begin a multiple of S::kLanes) for the band at pixel-centre
// row py into the band layout; returns how many were kept.
template <class S>
int CullBand(RasterScratch& scratch, int begin, int end, float py, float x_lo, float x_hi) {
  using V = typename S::V;
  constexpr int kRows = S::kRows;
  auto& t = scratch.tile.f;
  auto& r = scratch.row.f;
  const V zero = S::Set1(0.0f), half_neg = S::Set1(-0.5f);
  const V band_lo = S::Set1(py - 0.5f), band_hi = S::Set1(py + kRows - 0.5f);
  int m = 0;
  for (int k = begin; k < end; k += S::kLanes) {
    const typename S::M rows = S::And(S::Le(S::Load(&t[kYLo][k]), band_hi), S::Ge(S::Load(&t[kYHi][k]), band_lo));
    if (!S::Any(rows)) continue;
    const V a = S::Load(&t[kA][k]), b = S::Load(&t[kB][k]), u = S::Load(&t[kU][k]);
    const V level = S::Load(&t[kLevel][k]), det = S::Load(&t[kDet][k]), inv_a = S::Load(&t[kInvA][k]);
    const V v = S::Load(&t[kV][k]);
    V dy[kRows];
    typename S::M keep = S::False();
    for (int row = 0; row < kRows; ++row) {
      dy[row] = S::Sub(v, S::Set1(py + row));
      keep = S::Or(keep, RowTest<S>(a, b, u, level, det, inv_a, dy[row], x_lo, x_hi));
    }
    if (!S::Any(keep)) continue;
    // Row constants: power + ln o = dx·(−A/2·dx − B·dy) + (−C/2·dy² + ln o).
    const V c_half = S::Mul(half_neg, S::Load(&t[kC][k])), log_o = S::Load(&t[kLogO][k]);
    const V neg_b = S::Sub(zero, b);
    for (int row = 0; row < kRows; ++row) {
      S::CompressStore(&r[BandQ1(row)][m], keep, S::Mul(neg_b, dy[row]));
      S::CompressStore(&r[BandQ0(row)][m], keep, S::Fma(c_half, S::Mul(dy[row], dy[row]), log_o));
    }
    S::CompressStore(&r[kBandU][m], keep, u);
    S::CompressStore(&r[kBandA2][m], keep, S::Mul(half_neg, a));
    S::CompressStore(&r[kBandR][m], keep, S::Load(&t[kR][k]));
    S::CompressStore(&r[kBandG][m], keep, S::Load(&t[kG][k]));
    S::CompressStore(&r[kBandB][m], keep, S::Load(&t[kBl][k]));
    m += S::CompressStore(&r[kBandZ][m], keep, S::Load(&t[kZ][k]));
  }
  return m;
}

// The blend state of a band of S::kRows tile rows from y, 16 pixels from x0: kRows × kGroups
// vectors of S::kLanes pixels, each with its own T, colour and depth accumulators. The band's
// splats arrive in front-to-back chunks (Blend), so culling stops when the band is saturated.
template <class S, bool kDepth>
struct BandBlender {
  using V = typename S::V;
  using M = typename S::M;
  static constexpr int kGroups = kTileSize / S::kLanes;
  static constexpr int kRows = S::kRows;
  static constexpr int kChains = kRows * kGroups;  // chain c: row c / kGroups, group c % kGroups

  V px[kGroups], t[kChains], cr[kChains], cg[kChains], cb[kChains], cz[kChains];
  M active[kChains];

  BandBlender(const RasterJob& job, int x0, int y) {
    for (int g = 0; g < kGroups; ++g) {
      px[g] = S::Add(S::Lane(), S::Set1(static_cast<float>(x0 + g * S::kLanes) + 0.5f));
    }
    for (int c = 0; c < kChains; ++c) {
      t[c] = S::Set1(1.0f);
      cr[c] = cg[c] = cb[c] = cz[c] = S::Set1(0.0f);
      active[c] = (y + c / kGroups < job.height) ? S::True() : S::False();
    }
  }

  // Blends the band's next m culled splats; false once every pixel of the band is done.
  bool Blend(const RasterScratch& scratch, int m) {
    const auto& r = scratch.row.f;
    const V min_alpha = S::Set1(kMinAlpha), max_alpha = S::Set1(kMaxAlpha);
    const V cutoff = S::Set1(kLogMinAlpha - 1e-4f), t_min = S::Set1(kMinTransmittance), one = S::Set1(1.0f);
    for (int k = 0; k < m; ++k) {
      const V u = S::Set1(r[kBandU][k]), a2 = S::Set1(r[kBandA2][k]);
      V q1[kRows], q0[kRows];
      for (int row = 0; row < kRows; ++row) {
        q1[row] = S::Set1(r[BandQ1(row)][k]);
        q0[row] = S::Set1(r[BandQ0(row)][k]);
      }
      // Quick reject first: one branch for all chains when no lane comes near α = 1/255.
      V p[kChains];
      M near[kChains];
      bool any_near = false;
      for (int c = 0; c < kChains; ++c) {
        const int row = c / kGroups, g = c % kGroups;
        const V dx = S::Sub(u, px[g]);
        p[c] = S::Fma(dx, S::Fma(a2, dx, q1[row]), q0[row]);  // power + ln o
        near[c] = S::And(active[c], S::Ge(p[c], cutoff));
        any_near = any_near || S::Any(near[c]);
      }
      if (!any_near) continue;
      bool any_active = false;
      for (int c = 0; c < kChains; ++c) {
        const V alpha = S::Min(max_alpha, S::Exp(S::Max(p[c], S::Set1(-20.0f))));
        const M valid = S::And(near[c], S::Ge(alpha, min_alpha));
        const V t_next = S::Mul(t[c], S::Sub(one, alpha));
        const M saturate = S::And(valid, S::Lt(t_next, t_min));  // not blended; lane is done
        const M blend = S::AndNot(saturate, valid);
        const V w = S::Mul(alpha, t[c]);
        cr[c] = S::MaskFma(blend, w, S::Set1(r[kBandR][k]), cr[c]);
        cg[c] = S::MaskFma(blend, w, S::Set1(r[kBandG][k]), cg[c]);
        cb[c] = S::MaskFma(blend, w, S::Set1(r[kBandB][k]), cb[c]);
        if constexpr (kDepth) cz[c] = S::MaskFma(blend, w, S::Set1(r[kBandZ][k]), cz[c]);
        t[c] = S::Select(blend, t_next, t[c]);
        active[c] = S::AndNot(saturate, active[c]);
        any_active = any_active || S::Any(active[c]);
      }
      if (!any_active) return false;
    }
    return true;
  }

  void Store(const RasterJob& job, int x0, int y) const {
    RenderOutput& out = *job.out;
    for (int c = 0; c < kChains; ++c) {
      const int yy = y + c / kGroups, xg = x0 + (c % kGroups) * S::kLanes;
      if (yy >= job.height) continue;
      alignas(64) float tt[S::kLanes], rr[S::kLanes], gg[S::kLanes], bb[S::kLanes], zz[S::kLanes];
      S::Store(tt, t[c]);
      S::Store(rr, cr[c]);
      S::Store(gg, cg[c]);
      S::Store(bb, cb[c]);
      S::Store(zz, cz[c]);
      for (int l = 0; l < S::kLanes && xg + l < job.width; ++l) {
        const size_t pix = static_cast<size_t>(yy) * job.width + xg + l;
        out.rgb[3 * pix] = rr[l] + tt[l] * job.background.x();
        out.rgb[3 * pix + 1] = gg[l] + tt[l] * job.background.y();
        out.rgb[3 * pix + 2] = bb[l] + tt[l] * job.background.z();
        out.alpha[pix] = 1.0f - tt[l];
        if constexpr (kDepth) out.depth[pix] = zz[l];
      }
    }
  }
};

// Splats per cull → blend step of a band (a multiple of every kernel's lane count).
inline constexpr int kBandChunk = 64;

// One band: its splats culled and blended chunk by chunk, front to back, until it saturates;
// the tile list is gathered only as far as some band has needed (`gathered`).
template <class S, bool kDepth>
void RasterBand(const RasterJob& job, int tile, RasterScratch& scratch, int n, int& gathered, int x0, int y) {
  BandBlender<S, kDepth> band(job, x0, y);
  // Pixel centres of the tile row span [x0 + 0.5, x0 + 15.5]; 0.5 px of margin on each side.
  const float x_lo = x0, x_hi = x0 + kTileSize;
  for (int begin = 0; begin < n; begin += kBandChunk) {
    const int end = std::min(n, begin + kBandChunk);
    if (end > gathered) {
      const int upto = std::min(n, std::max(end, 2 * gathered));
      GatherRange<S>(job, tile, scratch, gathered, upto, n);
      gathered = upto;
    }
    const int m = CullBand<S>(scratch, begin, end, y + 0.5f, x_lo, x_hi);
    if (!band.Blend(scratch, m)) break;
  }
  band.Store(job, x0, y);
}

template <class S>
void RasterTileImpl(const RasterJob& job, int tile, RasterScratch& scratch) {
  const int tx = tile % job.lists->tiles_x, ty = tile / job.lists->tiles_x;
  const int x0 = tx * kTileSize, y0 = ty * kTileSize;
  const int n = static_cast<int>(job.lists->offsets[tile + 1] - job.lists->offsets[tile]);
  const bool depth = !job.out->depth.empty();
  int gathered = 0;
  for (int row = 0; row < kTileSize; row += S::kRows) {
    const int y = y0 + row;
    if (y >= job.height) break;
    if (depth) {
      RasterBand<S, true>(job, tile, scratch, n, gathered, x0, y);
    } else {
      RasterBand<S, false>(job, tile, scratch, n, gathered, x0, y);
    }
  }
}

}  // namespace gaia::render_internal
