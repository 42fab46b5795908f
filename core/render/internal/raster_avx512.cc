// The tile kernel for AVX-512 (F, DQ, BW, VL): a whole 16-pixel tile row per vector, called
// only when the CPU reports it. AVX-512 code generation is enabled by a target pragma after
// every library header, so only the kernel's own functions use it: out-of-line copies of inline
// library functions (which the linker may share with other files) stay baseline.
#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/render/internal/raster.h"

#pragma GCC push_options
#pragma GCC target("avx2,fma,avx512f,avx512dq,avx512bw,avx512vl")
#include "core/render/internal/raster_kernel.h"

namespace gaia::render_internal {
namespace {

struct Avx512 {
  static constexpr int kLanes = 16;
  static constexpr int kRows = 4;  // tile rows per band
  using V = __m512;
  using M = __mmask16;
  // Masked forms with an explicit source: GCC 12's unmasked min/max/sqrt/roundscale/scalef expand to
  // _mm512_undefined_ps() and warn -Wmaybe-uninitialized at -O3 (GCC PR 105593).
  static constexpr M kAll = 0xFFFF;
  static V Set1(float x) { return _mm512_set1_ps(x); }
  static V Lane() { return _mm512_setr_ps(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15); }
  static V Load(const float* p) { return _mm512_loadu_ps(p); }
  static void Store(float* p, V v) { _mm512_store_ps(p, v); }
  static V Add(V a, V b) { return _mm512_add_ps(a, b); }
  static V Sub(V a, V b) { return _mm512_sub_ps(a, b); }
  static V Mul(V a, V b) { return _mm512_mul_ps(a, b); }
  static V Fma(V a, V b, V c) { return _mm512_fmadd_ps(a, b, c); }
  static V Fms(V a, V b, V c) { return _mm512_fmsub_ps(a, b, c); }
  static V Min(V a, V b) { return _mm512_mask_min_ps(a, kAll, a, b); }
  static V Max(V a, V b) { return _mm512_mask_max_ps(a, kAll, a, b); }
  static V Sqrt(V a) { return _mm512_mask_sqrt_ps(a, kAll, a); }
  static M Ge(V a, V b) { return _mm512_cmp_ps_mask(a, b, _CMP_GE_OQ); }
  static M Le(V a, V b) { return _mm512_cmp_ps_mask(a, b, _CMP_LE_OQ); }
  static M Lt(V a, V b) { return _mm512_cmp_ps_mask(a, b, _CMP_LT_OQ); }
  static M And(M a, M b) { return static_cast<M>(a & b); }
  static M AndNot(M a, M b) { return static_cast<M>(~a & b); }
  static M Or(M a, M b) { return static_cast<M>(a | b); }
  static M False() { return static_cast<M>(0); }
  static M True() { return static_cast<M>(0xFFFF); }
  static bool Any(M m) { return m != 0; }
  // Packs the lanes selected by m to dst (contiguous); returns how many.
  static int CompressStore(float* dst, M m, V v) {
    _mm512_mask_compressstoreu_ps(dst, m, v);
    return __builtin_popcount(m);
  }
  static V Select(M m, V if_true, V if_false) { return _mm512_mask_blend_ps(m, if_false, if_true); }
  static V MaskFma(M m, V a, V b, V c) { return _mm512_mask3_fmadd_ps(a, b, c, m); }
  // e^x for x ∈ [−20, 0] as in the AVX2 kernel, with scalef for the 2^n.
  static V Exp(V x) {
    const V t = Mul(x, Set1(kLog2E));
    const V n = _mm512_mask_roundscale_ps(t, kAll, t, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    const V f = Sub(t, n);
    const V p = Exp2Fraction<Avx512>(f);
    return _mm512_mask_scalef_ps(p, kAll, p, n);
  }
};

}  // namespace

RasterTileFn RasterTileAvx512() { return &RasterTileImpl<Avx512>; }

#pragma GCC pop_options

bool CpuHasAvx512() {
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl");
}

}  // namespace gaia::render_internal
