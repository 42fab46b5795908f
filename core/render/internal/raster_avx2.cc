// The tile kernel for AVX2 + FMA (the baseline): 8 pixels per vector, two per tile row.
#include <immintrin.h>

#include "core/render/internal/raster_kernel.h"

namespace gaia::render_internal {
namespace {

// kCompress[mask]: lane indices of the set bits of an 8-bit mask, first to last.
struct CompressTable {
  alignas(32) int32_t lanes[256][8];
  constexpr CompressTable() : lanes() {
    for (int mask = 0; mask < 256; ++mask) {
      int n = 0;
      for (int l = 0; l < 8; ++l) {
        if (mask & (1 << l)) lanes[mask][n++] = l;
      }
    }
  }
};
constexpr CompressTable kCompress;

struct Avx2 {
  static constexpr int kLanes = 8;
  static constexpr int kRows = 2;  // tile rows per band
  using V = __m256;
  using M = __m256;  // all-ones / all-zeros lanes
  static V Set1(float x) { return _mm256_set1_ps(x); }
  static V Lane() { return _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7); }
  static V Load(const float* p) { return _mm256_loadu_ps(p); }
  static void Store(float* p, V v) { _mm256_store_ps(p, v); }
  static V Add(V a, V b) { return _mm256_add_ps(a, b); }
  static V Sub(V a, V b) { return _mm256_sub_ps(a, b); }
  static V Mul(V a, V b) { return _mm256_mul_ps(a, b); }
  static V Fma(V a, V b, V c) { return _mm256_fmadd_ps(a, b, c); }  // a·b + c
  static V Fms(V a, V b, V c) { return _mm256_fmsub_ps(a, b, c); }  // a·b − c
  static V Min(V a, V b) { return _mm256_min_ps(a, b); }
  static V Max(V a, V b) { return _mm256_max_ps(a, b); }
  static V Sqrt(V a) { return _mm256_sqrt_ps(a); }
  static M Ge(V a, V b) { return _mm256_cmp_ps(a, b, _CMP_GE_OQ); }
  static M Le(V a, V b) { return _mm256_cmp_ps(a, b, _CMP_LE_OQ); }
  static M Lt(V a, V b) { return _mm256_cmp_ps(a, b, _CMP_LT_OQ); }
  static M And(M a, M b) { return _mm256_and_ps(a, b); }
  static M AndNot(M a, M b) { return _mm256_andnot_ps(a, b); }  // ~a & b
  static M Or(M a, M b) { return _mm256_or_ps(a, b); }
  static M False() { return _mm256_setzero_ps(); }
  static M True() { return _mm256_castsi256_ps(_mm256_set1_epi32(-1)); }
  static bool Any(M m) { return _mm256_movemask_ps(m) != 0; }
  // Packs the lanes selected by m to dst (writes all 8 lanes: dst needs 8 floats of room).
  static int CompressStore(float* dst, M m, V v) {
    const int bits = _mm256_movemask_ps(m);
    const __m256i idx = _mm256_load_si256(reinterpret_cast<const __m256i*>(kCompress.lanes[bits]));
    _mm256_storeu_ps(dst, _mm256_permutevar8x32_ps(v, idx));
    return __builtin_popcount(bits);
  }
  static V Select(M m, V if_true, V if_false) { return _mm256_blendv_ps(if_false, if_true, m); }
  static V MaskFma(M m, V a, V b, V c) { return Select(m, Fma(a, b, c), c); }
  // e^x for x ∈ [−20, 0]: 2^(x·log2 e) split into 2^n·2^f, 2^f by a degree-5 polynomial on [0, 1).
  static V Exp(V x) {
    const V t = Mul(x, Set1(kLog2E));
    const V n = _mm256_floor_ps(t);
    const V f = Sub(t, n);
    const V p = Exp2Fraction<Avx2>(f);
    const __m256i e = _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvtps_epi32(n), _mm256_set1_epi32(127)), 23);
    return Mul(p, _mm256_castsi256_ps(e));
  }
};

}  // namespace

RasterTileFn RasterTileAvx2() { return &RasterTileImpl<Avx2>; }

}  // namespace gaia::render_internal
