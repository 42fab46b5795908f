// File: raster_kernel.h (internal; included by exactly the raster_avx*.cc translation units)
//
// The tile kernel written once over a SIMD traits class S (lanes, arithmetic, masks, exp), and
// instantiated per instruction set.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/render/internal/raster.h"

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

// Tile gather layout (RasterScratch::tile.f[...]).
enum TileField { kU, kV, kA, kB, kC, kLevel, kLogO, kR, kG, kBl, kZ, kInvA, kDet, kYLo, kYHi, kNumTileFields };

template <class S>
int GatherTile(const RasterJob& job, int tile, RasterScratch& scratch) {
  const int64_t begin = job.lists->offsets[tile], end = job.lists->offsets[tile + 1];
  const int n = static_cast<int>(end - begin);
  auto& t = scratch.tile.f;
  const int32_t* entries = job.lists->entries.data() + begin;
  const SplatRecord* records = job.splats->records.data();
  constexpr int kPrefetchAhead = 24;  // records are scattered in memory: hide the misses
  for (int k = 0; k < n; ++k) {
    if (k + kPrefetchAhead < n) __builtin_prefetch(&records[entries[k + kPrefetchAhead]]);
    const SplatRecord& rec = records[entries[k]];
    t[kU][k] = rec.u;
    t[kV][k] = rec.v;
    t[kA][k] = rec.conic_a;
    t[kB][k] = rec.conic_b;
    t[kC][k] = rec.conic_c;
    t[kLevel][k] = rec.level;
    t[kLogO][k] = rec.log_opacity;
    t[kR][k] = rec.r;
    t[kG][k] = rec.g;
    t[kBl][k] = rec.b;
    t[kZ][k] = rec.depth;
    t[kInvA][k] = rec.inv_a;
    t[kDet][k] = rec.det;
    t[kYLo][k] = rec.y_lo;
    t[kYHi][k] = rec.y_hi;
  }
  // Pad to whole vectors with splats that cull themselves (empty extent, level −1).
  for (int k = n; k < n + S::kLanes; ++k) {
    for (auto& v : t) v[k] = 0.0f;
    t[kA][k] = t[kInvA][k] = 1.0f;
    t[kLevel][k] = -1.0f;
    t[kYLo][k] = 1.0f;  // empty vertical extent: y_lo > y_hi
    t[kYHi][k] = -1.0f;
  }
  return n;
}

// Rows are blended in pairs (two independent T chains per broadcast splat). A splat is kept
// for the pair if its α ≥ 1/255 region meets either row's pixel centres within [x_lo, x_hi]:
// A·dx² + 2B·dx·dy + C·dy² ≤ L  ⇔  dx ∈ (−B·dy ± sqrt(A·L − det·dy²)) / A.
inline constexpr int kRowsPerPass = 2;
// Pair layout (RasterScratch::row.f[...]): centre x, −A/2, then per row −B·dy and
// −C/2·dy² + ln o, then colour and depth.
enum PairField { kPairU, kPairA2, kPairQ1a, kPairQ0a, kPairQ1b, kPairQ0b, kPairR, kPairG, kPairB, kPairZ };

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

template <class S>
int CullRowPair(RasterScratch& scratch, int n, float py, float x_lo, float x_hi) {
  using V = typename S::V;
  auto& t = scratch.tile.f;
  auto& r = scratch.row.f;
  const V zero = S::Set1(0.0f), half_neg = S::Set1(-0.5f);
  const V band_lo = S::Set1(py - 0.5f), band_hi = S::Set1(py + 1.5f);
  int m = 0;
  for (int k = 0; k < n; k += S::kLanes) {
    const typename S::M rows = S::And(S::Le(S::Load(&t[kYLo][k]), band_hi), S::Ge(S::Load(&t[kYHi][k]), band_lo));
    if (!S::Any(rows)) continue;
    const V a = S::Load(&t[kA][k]), b = S::Load(&t[kB][k]), u = S::Load(&t[kU][k]);
    const V level = S::Load(&t[kLevel][k]), det = S::Load(&t[kDet][k]), inv_a = S::Load(&t[kInvA][k]);
    const V v = S::Load(&t[kV][k]);
    const V dy0 = S::Sub(v, S::Set1(py)), dy1 = S::Sub(v, S::Set1(py + 1.0f));
    const typename S::M keep = S::Or(RowTest<S>(a, b, u, level, det, inv_a, dy0, x_lo, x_hi),
                                     RowTest<S>(a, b, u, level, det, inv_a, dy1, x_lo, x_hi));
    if (!S::Any(keep)) continue;
    // Row constants: power + ln o = dx·(−A/2·dx − B·dy) + (−C/2·dy² + ln o).
    const V c_half = S::Mul(half_neg, S::Load(&t[kC][k])), log_o = S::Load(&t[kLogO][k]);
    S::CompressStore(&r[kPairU][m], keep, u);
    S::CompressStore(&r[kPairA2][m], keep, S::Mul(half_neg, a));
    S::CompressStore(&r[kPairQ1a][m], keep, S::Mul(S::Sub(zero, b), dy0));
    S::CompressStore(&r[kPairQ0a][m], keep, S::Fma(c_half, S::Mul(dy0, dy0), log_o));
    S::CompressStore(&r[kPairQ1b][m], keep, S::Mul(S::Sub(zero, b), dy1));
    S::CompressStore(&r[kPairQ0b][m], keep, S::Fma(c_half, S::Mul(dy1, dy1), log_o));
    S::CompressStore(&r[kPairR][m], keep, S::Load(&t[kR][k]));
    S::CompressStore(&r[kPairG][m], keep, S::Load(&t[kG][k]));
    S::CompressStore(&r[kPairB][m], keep, S::Load(&t[kBl][k]));
    m += S::CompressStore(&r[kPairZ][m], keep, S::Load(&t[kZ][k]));
  }
  return m;
}

// Blends two tile rows (y, y + 1) of 16 pixels from x0: kRowsPerPass × kGroups vectors of
// S::kLanes pixels, each with its own T, colour and depth accumulators.
template <class S, bool kDepth>
void BlendRowPair(const RasterJob& job, const RasterScratch& scratch, int m, int x0, int y) {
  using V = typename S::V;
  using M = typename S::M;
  constexpr int kGroups = kTileSize / S::kLanes;
  constexpr int kChains = kRowsPerPass * kGroups;  // chain c: row c / kGroups, group c % kGroups
  const auto& r = scratch.row.f;
  V px[kGroups], t[kChains], cr[kChains], cg[kChains], cb[kChains], cz[kChains];
  M active[kChains];
  for (int g = 0; g < kGroups; ++g) {
    px[g] = S::Add(S::Lane(), S::Set1(static_cast<float>(x0 + g * S::kLanes) + 0.5f));
  }
  for (int c = 0; c < kChains; ++c) {
    t[c] = S::Set1(1.0f);
    cr[c] = cg[c] = cb[c] = cz[c] = S::Set1(0.0f);
    active[c] = (y + c / kGroups < job.height) ? S::True() : S::False();
  }
  const V min_alpha = S::Set1(1.0f / 255.0f), max_alpha = S::Set1(0.99f);
  const V cutoff = S::Set1(kLogMinAlpha - 1e-4f), t_min = S::Set1(1e-4f), one = S::Set1(1.0f);
  for (int k = 0; k < m; ++k) {
    const V u = S::Set1(r[kPairU][k]), a2 = S::Set1(r[kPairA2][k]);
    const V q1[kRowsPerPass] = {S::Set1(r[kPairQ1a][k]), S::Set1(r[kPairQ1b][k])};
    const V q0[kRowsPerPass] = {S::Set1(r[kPairQ0a][k]), S::Set1(r[kPairQ0b][k])};
    bool any_active = false;
    for (int c = 0; c < kChains; ++c) {
      const int row = c / kGroups, g = c % kGroups;
      const V dx = S::Sub(u, px[g]);
      const V p = S::Fma(dx, S::Fma(a2, dx, q1[row]), q0[row]);  // power + ln o
      const M near = S::And(active[c], S::Ge(p, cutoff));
      if (S::Any(near)) {
        const V alpha = S::Min(max_alpha, S::Exp(S::Max(p, S::Set1(-20.0f))));
        const M valid = S::And(near, S::Ge(alpha, min_alpha));
        const V t_next = S::Mul(t[c], S::Sub(one, alpha));
        const M saturate = S::And(valid, S::Lt(t_next, t_min));  // not blended; lane is done
        const M blend = S::AndNot(saturate, valid);
        const V w = S::Mul(alpha, t[c]);
        cr[c] = S::MaskFma(blend, w, S::Set1(r[kPairR][k]), cr[c]);
        cg[c] = S::MaskFma(blend, w, S::Set1(r[kPairG][k]), cg[c]);
        cb[c] = S::MaskFma(blend, w, S::Set1(r[kPairB][k]), cb[c]);
        if constexpr (kDepth) cz[c] = S::MaskFma(blend, w, S::Set1(r[kPairZ][k]), cz[c]);
        t[c] = S::Select(blend, t_next, t[c]);
        active[c] = S::AndNot(saturate, active[c]);
      }
      any_active = any_active || S::Any(active[c]);
    }
    if (!any_active) break;
  }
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

template <class S>
void RasterTileImpl(const RasterJob& job, int tile, RasterScratch& scratch) {
  const int tx = tile % job.lists->tiles_x, ty = tile / job.lists->tiles_x;
  const int x0 = tx * kTileSize, y0 = ty * kTileSize;
  const int n = GatherTile<S>(job, tile, scratch);
  const bool depth = !job.out->depth.empty();
  // Pixel centres of the tile row span [x0 + 0.5, x0 + 15.5]; 0.5 px of margin on each side.
  const float x_lo = x0, x_hi = x0 + kTileSize;
  for (int row = 0; row < kTileSize; row += kRowsPerPass) {
    const int y = y0 + row;
    if (y >= job.height) break;
    const int m = CullRowPair<S>(scratch, n, y + 0.5f, x_lo, x_hi);
    if (depth) {
      BlendRowPair<S, true>(job, scratch, m, x0, y);
    } else {
      BlendRowPair<S, false>(job, scratch, m, x0, y);
    }
  }
}

}  // namespace gaia::render_internal
