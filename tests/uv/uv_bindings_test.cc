// UV rasterization (core/uv) against an independent brute-force float64 reference
// (tests/reference/uv_reference.py), bilinear sampling against torch's grid_sample, masks.
#include <cstdlib>
#include <filesystem>
#include <set>

#include "absl/strings/str_format.h"
#include "core/uv/avatar_rig.h"
#include "core/io/npy.h"
#include "core/io/npz.h"
#include "core/uv/bilinear.h"
#include "core/uv/uv_bindings.h"
#include "core/uv/uv_masks.h"
#include "core/util/rng.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"
#include "tests/uv/uv_test_support.h"

namespace gaia {
namespace GAIA_TEST_FILE {

int RunReference(const std::string& args) {
  const std::string cmd = absl::StrFormat("\"%s\" \"%s/tests/reference/uv_reference.py\" %s", GAIA_PYTHON,
                                          GAIA_SOURCE_DIR, args);
  return std::system(cmd.c_str());
}

// Compares RasterizeUvBindings with the brute-force reference at resolution t.
void ExpectBindingsMatchReference(const HeadModel& head, int t) {
  const std::filesystem::path dir = ScratchDir();
  ASSERT_TRUE(SaveHeadModelNpz(head, (dir / "model.npz").string()).ok());
  ASSERT_EQ(RunReference(absl::StrFormat("bindings \"%s\" %d \"%s\"", (dir / "model.npz").string(), t,
                                         (dir / "ref.npz").string())),
            0);
  auto ref = ReadNpz((dir / "ref.npz").string());
  ASSERT_TRUE(ref.ok()) << ref.status();
  auto face = ref->ReadInts("face", {t * t});
  auto bary = ref->ReadDoubles("bary", {t * t, 3});
  ASSERT_TRUE(face.ok() && bary.ok());
  auto bindings = RasterizeUvBindings(head, t);
  ASSERT_TRUE(bindings.ok()) << bindings.status();
  int bound = 0;
  double worst = 0;
  for (int texel = 0; texel < t * t; ++texel) {
    const int g = bindings->gaussian_of_texel[texel];
    ASSERT_EQ(g >= 0, (*face)[texel] >= 0) << "texel " << texel;
    if (g < 0) continue;
    ++bound;
    ASSERT_EQ(bindings->face[g], (*face)[texel]) << "texel " << texel;
    ASSERT_EQ(bindings->texel[g], texel);
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(bindings->vertices[g][k], head.faces(bindings->face[g], k));
      worst = std::max(worst, std::abs(bindings->bary[g][k] - (*bary)[3 * texel + k]));
    }
  }
  EXPECT_EQ(bindings->size(), bound);
  EXPECT_GT(bound, 0);
  EXPECT_LT(worst, 2e-6) << "barycentric weights (float) against float64";
  std::printf("T=%d: %d bound texels, worst barycentric difference %.2e\n", t, bound, worst);
}

TEST(UvBindings, MatchesBruteForceReferenceOnProceduralHead) {
  ExpectBindingsMatchReference(*ProceduralHeadShared(), 64);
  ExpectBindingsMatchReference(*ProceduralHeadShared(), 101);
}

TEST(UvBindings, MatchesBruteForceReferenceOnSyntheticFlameWithOverlappingUvs) {
  auto head = SyntheticFlameHead();
  ASSERT_NE(head, nullptr);
  ExpectBindingsMatchReference(*head, 40);
}

TEST(UvBindings, GaussianCountScalesWithTexelArea) {
  auto b256 = RasterizeUvBindings(*ProceduralHeadShared(), 256);
  auto b512 = RasterizeUvBindings(*ProceduralHeadShared(), 512);
  ASSERT_TRUE(b256.ok() && b512.ok());
  std::printf("procedural head: T=256 → %d Gaussians, T=512 → %d\n", b256->size(), b512->size());
  EXPECT_GT(b256->size(), 50000);
  EXPECT_LE(b256->size(), 65536);
  EXPECT_NEAR(b512->size() / 4.0, b256->size(), 0.01 * b256->size());
}

TEST(UvBindings, RejectsResolutionsOutOfRange) {
  for (int t : {0, 3, kMaxUvResolution + 1}) {
    auto b = RasterizeUvBindings(*ProceduralHeadShared(), t);
    ASSERT_FALSE(b.ok());
    EXPECT_EQ(b.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(b.status().message().find("uv resolution"), std::string::npos);
  }
}

TEST(UvMasks, RegionsLieOnBoundTexelsAndMouthInsideFace) {
  auto b = RasterizeUvBindings(*ProceduralHeadShared(), 128);
  ASSERT_TRUE(b.ok());
  const UvMasks masks = BuildUvMasks(*ProceduralHeadShared(), *b);
  int face = 0, mouth = 0, eyes = 0;
  for (int texel = 0; texel < 128 * 128; ++texel) {
    const bool bound = b->gaussian_of_texel[texel] >= 0;
    if (masks.face[texel]) { EXPECT_TRUE(bound); }
    if (masks.eyeballs[texel]) { EXPECT_TRUE(bound); }
    if (masks.mouth[texel]) { EXPECT_TRUE(masks.face[texel]) << texel; }
    face += masks.face[texel];
    mouth += masks.mouth[texel];
    eyes += masks.eyeballs[texel];
    EXPECT_FALSE(masks.face[texel] && masks.eyeballs[texel]) << "M excludes the eyeballs";
  }
  EXPECT_GT(face, mouth);
  EXPECT_GT(mouth, 0);
  EXPECT_GT(eyes, 0);
}

TEST(UvMasks, ModelWithoutFaceRegionHasEmptyExpressionMask) {
  HeadModel head = *ProceduralHeadShared();
  head.masks.erase("face");
  auto b = RasterizeUvBindings(head, 64);
  ASSERT_TRUE(b.ok());
  const UvMasks masks = BuildUvMasks(head, *b);
  for (uint8_t m : masks.face) ASSERT_EQ(m, 0);
  for (uint8_t m : masks.mouth) ASSERT_EQ(m, 0);
}

TEST(Bilinear, MatchesTorchGridSample) {
  const std::filesystem::path dir = ScratchDir();
  constexpr int kR = 37, kC = 5, kN = 400;
  SplitMix64 rng(11);
  std::vector<float> map(kR * kR * kC);
  for (float& v : map) v = static_cast<float>(rng.Uniform(-2, 2));
  std::vector<double> uv(2 * kN);
  for (int n = 0; n < kN; ++n) {
    uv[2 * n] = rng.Uniform(-0.04, 1.04);
    uv[2 * n + 1] = n < 40 ? (n + 0.5) / 40.0 * 1.0 : rng.Uniform(-0.04, 1.04);
  }
  WriteBytes(dir / "map.npy", SerializeNpy(MakeNpy({kR, kR, kC}, map.data())));
  WriteBytes(dir / "uv.npy", SerializeNpy(MakeNpy({kN, 2}, uv.data())));
  ASSERT_EQ(RunReference(absl::StrFormat("sample \"%s\" \"%s\" \"%s\"", (dir / "map.npy").string(),
                                         (dir / "uv.npy").string(), (dir / "out.npy").string())),
            0);
  auto out = ParseNpy(ReadBytes(dir / "out.npy"));
  ASSERT_TRUE(out.ok()) << out.status();
  ASSERT_EQ(out->dtype, NpyDType::kFloat64);
  const double* ref = reinterpret_cast<const double*>(out->data.data());
  double worst_reference = 0, worst_taps = 0;
  for (int n = 0; n < kN; ++n) {
    const Vec2d p(uv[2 * n], uv[2 * n + 1]);
    const BilinearTaps taps = BilinearTapsAt(p * kR, kR);
    for (int c = 0; c < kC; ++c) {
      const double expected = ref[n * kC + c];
      worst_reference = std::max(worst_reference,
                                 std::abs(SampleBilinearReference(map, kR, kC, c, p) - expected));
      double sum = 0;
      for (int k = 0; k < 4; ++k) sum += taps.weight[k] * map[taps.texel[k] * kC + c];
      worst_taps = std::max(worst_taps, std::abs(sum - expected));
    }
  }
  EXPECT_LT(worst_reference, 1e-6);
  EXPECT_LT(worst_taps, 1e-5);
}

TEST(Bilinear, SameResolutionBindingReadsExactlyItsTexel) {
  auto b = RasterizeUvBindings(*ProceduralHeadShared(), 64);
  ASSERT_TRUE(b.ok());
  const std::vector<BilinearTaps> taps = BindingTaps(*b, 64);
  for (int g = 0; g < b->size(); ++g) {
    float total = 0;
    for (int k = 0; k < 4; ++k) {
      if (taps[g].weight[k] == 0.0f) continue;
      ASSERT_EQ(taps[g].weight[k], 1.0f) << g;
      ASSERT_EQ(taps[g].texel[k], b->texel[g]) << g;
      total += taps[g].weight[k];
    }
    ASSERT_EQ(total, 1.0f);
  }
}

TEST(AvatarRigCache, BuildsOncePerModelAndResolution) {
  AvatarRigCache cache;
  auto a = cache.Get(ProceduralHeadShared(), 64, 64);
  auto b = cache.Get(ProceduralHeadShared(), 64, 64);
  auto c = cache.Get(ProceduralHeadShared(), 64, 32);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->get(), b->get());
  EXPECT_NE(a->get(), c->get());
  EXPECT_EQ((*c)->map_resolution(), 32);
  EXPECT_EQ((*c)->size(), (*a)->size());
  EXPECT_FALSE(cache.Get(ProceduralHeadShared(), 1, 1).ok());
}

}  // namespace
}  // namespace gaia
