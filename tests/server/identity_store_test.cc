// Identity ids, the registry and the cache (server/), without a network.
#include <filesystem>
#include <fstream>

#include "gtest/gtest.h"
#include "server/avatar_runtime.h"
#include "server/identity_cache.h"
#include "server/identity_id.h"
#include "server/identity_registry.h"
#include "tests/test_util.h"
#include "tests/uv/uv_test_support.h"

namespace gaia {
namespace GAIA_TEST_FILE {

ServerIdentitySpec Spec(uint64_t seed, std::vector<float> beta = {}) {
  ServerIdentitySpec s;
  s.spec.seed = seed;
  s.spec.beta = std::move(beta);
  return s;
}

TEST(IdentityId, IsAStableContentAddress) {
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");  // FIPS 180-2
  const std::string fp = ModelFingerprint(*ProceduralHeadShared(), "procedural", 1, 256);
  EXPECT_EQ(fp, ModelFingerprint(*ProceduralHeadShared(), "procedural", 1, 256));
  EXPECT_NE(fp, ModelFingerprint(*ProceduralHeadShared(), "procedural", 2, 256));
  EXPECT_NE(fp, ModelFingerprint(*ProceduralHeadShared(), "procedural", 1, 512));
  EXPECT_EQ(IdentityId(fp, Spec(3, {0.5f})), IdentityId(fp, Spec(3, {0.5f, 0.0f, -0.0f})));
  EXPECT_NE(IdentityId(fp, Spec(3, {0.5f})), IdentityId(fp, Spec(4, {0.5f})));
  EXPECT_NE(IdentityId(fp, Spec(3, {0.5f})), IdentityId(fp, Spec(3, {0.50001f})));
  ServerIdentitySpec z = Spec(0);
  z.spec.z = {1.0f, 2.0f};
  EXPECT_NE(IdentityId(fp, z), IdentityId(fp, Spec(0)));
}

// Pinned content addresses. Changing any of these literals orphans every saved registry: the
// files under --data-dir/identities/ stop hashing to their names (skipped at start-up) and the
// ids clients kept become NOT_FOUND. Change them only together with a migration of registries.
TEST(IdentityId, IsPinned) {
  const ServerIdentitySpec spec = Spec(3, {0.5f, -0.25f});
  EXPECT_EQ(CanonicalSpec(spec), "generator=procedural\nseed=3\nshape=3f000000,be800000,\ntruncation=3f333333\n");
  // SHA-256 of the fingerprint, "\n" and the canonical spec (the literal is Python's hashlib's).
  EXPECT_EQ(IdentityId(std::string(64, 'a'), spec), "0a5e18b0c57ca8036d38d74ff9a6e9876be3cc697184c13f842e3e22874277a6");
  // What a release gaia-server answers CreateIdentity{seed: 3, shape: [0.5, -0.25]} with, for the
  // embedded procedural head (generator version 7, its landmark embedding included) at the default --uv-resolution 256.
  // The head's floats depend on FMA contraction, which gcc does at the release -O3 and not at
  // the sanitizer builds' -O1: those
  // compute other bits (another fingerprint, as -O3 -ffp-contract=off does), so every id
  // differs there, and the pin holds for release (NDEBUG) builds.
  const std::string fp = ModelFingerprint(*ProceduralHeadShared(), "procedural", kProceduralGeneratorVersion, 256);
#ifdef NDEBUG
  EXPECT_EQ(fp, "d92d5689bf7939592b7db75debed7466e2c6dd7224c473fb56b9219693f257f6");
  EXPECT_EQ(IdentityId(fp, spec), "329a8912471246dcc27c96e0982ef43dc6db3a421c67d4ce58066798869fecbd");
#endif
}

TEST(IdentityRegistry, PersistsAcrossInstancesAndSkipsForeignFiles) {
  const auto dir = ScratchDir();
  const std::string fp = "model";
  const std::string a = IdentityId(fp, Spec(1, {0.25f}));
  {
    IdentityRegistry r(dir.string(), fp);
    ASSERT_TRUE(r.Load(nullptr).ok());
    ASSERT_TRUE(r.Put(a, Spec(1, {0.25f})).ok());
    ASSERT_TRUE(r.Put(IdentityId(fp, Spec(2)), Spec(2)).ok());
  }
  // A torn temporary file and a file of another model are ignored.
  std::ofstream(dir / "identities" / "x.json.tmp") << "{";
  std::ofstream(dir / "identities" / (std::string(64, '0') + ".json")) << R"({"generator":"procedural","seed":5,"z":[],"shape":[],"truncation":0.7})";
  IdentityRegistry r(dir.string(), fp);
  std::vector<std::string> skipped;
  ASSERT_TRUE(r.Load(&skipped).ok());
  EXPECT_EQ(r.size(), 2u);
  EXPECT_EQ(skipped.size(), 1u);
  ASSERT_TRUE(r.Find(a).has_value());
  EXPECT_EQ(r.Find(a)->spec.beta, std::vector<float>({0.25f}));
  EXPECT_EQ(r.Page("", 1).size(), 1u);
  EXPECT_EQ(r.Page(r.Page("", 1)[0].first, 10).size(), 1u);
  EXPECT_TRUE(r.Remove(a));
  EXPECT_FALSE(r.Remove(a));
  IdentityRegistry again(dir.string(), fp);
  ASSERT_TRUE(again.Load(nullptr).ok());
  EXPECT_EQ(again.size(), 1u);
}

TEST(IdentityCache, EvictsLeastRecentlyUsedUnderTheBudget) {
  auto make = [](size_t floats) {
    return [floats]() -> absl::StatusOr<std::shared_ptr<const Identity>> {
      auto id = std::make_shared<Identity>();
      auto g = std::make_shared<GeneratedIdentity>();
      g->maps.values.resize(floats);
      id->generated = g;
      return std::shared_ptr<const Identity>(id);
    };
  };
  const size_t one = Identity{std::make_shared<GeneratedIdentity>(), {}}.bytes() + 1000 * sizeof(float);
  IdentityCache cache(2 * one + 10);
  ASSERT_TRUE(cache.Get("a", make(1000)).ok());
  ASSERT_TRUE(cache.Get("b", make(1000)).ok());
  ASSERT_TRUE(cache.Get("a", make(1000)).ok());  // a is now the most recent
  ASSERT_TRUE(cache.Get("c", make(1000)).ok());  // evicts b
  EXPECT_TRUE(cache.Contains("a"));
  EXPECT_FALSE(cache.Contains("b"));
  EXPECT_TRUE(cache.Contains("c"));
  const IdentityCacheStats s = cache.stats();
  EXPECT_EQ(s.hits, 1u);
  EXPECT_EQ(s.misses, 3u);
  EXPECT_EQ(s.evictions, 1u);
  EXPECT_EQ(s.entries, 2u);
  auto failing = []() -> absl::StatusOr<std::shared_ptr<const Identity>> { return absl::InternalError("boom"); };
  EXPECT_FALSE(cache.Get("d", failing).ok());
  EXPECT_FALSE(cache.Contains("d"));
}

}  // namespace
}  // namespace gaia
