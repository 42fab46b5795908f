// File: npz_fuzz_test.cc
//
// A short deterministic fuzz test of the npz → HeadModel path: the bytes of a valid small
// head-model npz (STORED and DEFLATE variants) get seeded mutations (bit flips, byte overwrites
// with 0x00/0xFF/random, truncation, chunk duplication), then go through ParseNpz and
// HeadModelFromNpz, which must return (OK, or an error with a message) and never crash, hang or
// read out of bounds (run the Debug preset, built with ASan/UBSan, to check the last part).
// Because ZIP CRCs catch most damage to member data, a second test mutates the .npy members
// themselves and repacks them with valid CRCs, and a third fuzzes ParseNpy directly.
//
//   ./build/debug/tests/gaia_tests --gtest_filter='NpzFuzz*:NpyFuzz*'

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/head/head_model_npz.h"
#include "core/io/npy.h"
#include "core/io/npz.h"
#include "core/util/rng.h"
#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

HeadModel SmallModel() {
  constexpr int kV = 6;
  SplitMix64 rng(1234);
  HeadModel m;
  m.name = "fuzz";
  m.n_shape = 2;
  m.n_expr = 1;
  m.v_template.resize(kV, 3);
  for (int i = 0; i < m.v_template.size(); ++i) m.v_template.data()[i] = rng.Normal();
  m.shapedirs.resize(3, 3 * kV);
  for (int i = 0; i < m.shapedirs.size(); ++i) m.shapedirs.data()[i] = rng.Normal();
  m.posedirs.resize(kNumPoseFeatures, 3 * kV);
  for (int i = 0; i < m.posedirs.size(); ++i) m.posedirs.data()[i] = rng.Normal();
  m.j_regressor = MatXfR::Constant(kNumJoints, kV, 1.0f / kV);
  m.weights = MatXfR::Constant(kV, kNumJoints, 0.2f);
  m.faces.resize(4, 3);
  m.faces << 0, 1, 2, 2, 3, 4, 4, 5, 0, 1, 3, 5;
  m.uv.resize(5, 2);
  for (int i = 0; i < m.uv.size(); ++i) m.uv.data()[i] = rng.Uniform();
  m.uv_faces.resize(4, 3);
  m.uv_faces << 0, 1, 2, 2, 3, 4, 4, 0, 1, 1, 3, 0;
  m.l_eyelid = Points3f::Constant(kV, 3, 0.01f);
  m.r_eyelid = Points3f::Constant(kV, 3, -0.01f);
  m.masks["face"] = {0, 1, 2};
  m.masks["left_eyeball"] = {5};
  for (int i = 0; i < kNumLandmarks; ++i) {  // the 68 landmarks, every third off the skin (lmk_offsets)
    m.landmarks.face[i] = i % 4;
    m.landmarks.bary[i] = Eigen::Vector3f(0.25f, 0.25f, 0.5f);
    if (i % 3 == 0) m.landmarks.offset[i] = Eigen::Vector3f(0.001f, -0.002f, 0.004f);
  }
  return m;
}

class Mutator {
 public:
  Mutator(uint64_t seed, const std::string& original) : rng_(seed) {
    for (size_t i = 0; i + 1 < original.size(); ++i) {
      if (original[i] == 'P' && original[i + 1] == 'K') signatures_.push_back(i);
    }
  }

  uint64_t Below(uint64_t n) { return n == 0 ? 0 : rng_.NextU64() % n; }

  // A position biased towards structure: ZIP signatures (headers), the archive's tail (central
  // directory), the first 128 bytes (an .npy header), or anywhere.
  size_t Position(const std::string& s) {
    if (s.empty()) return 0;
    switch (Below(4)) {
      case 0:
        if (!signatures_.empty()) {
          const size_t p = signatures_[Below(signatures_.size())] + Below(64);
          if (p < s.size()) return p;
        }
        break;
      case 1:
        return s.size() - 1 - Below(std::min<size_t>(s.size(), 256));
      case 2:
        return Below(std::min<size_t>(s.size(), 128));
      default:
        break;
    }
    return Below(s.size());
  }

  std::string Mutate(std::string s) {
    if (s.empty()) return s;
    switch (Below(4)) {
      case 0: {  // bit flips
        const int flips = 1 + static_cast<int>(Below(8));
        for (int i = 0; i < flips; ++i) s[Position(s)] ^= static_cast<char>(1u << Below(8));
        break;
      }
      case 1: {  // byte overwrites with 0x00 / 0xFF / random
        const int count = 1 + static_cast<int>(Below(4));
        const size_t at = Position(s);
        for (int i = 0; i < count && at + i < s.size(); ++i) {
          const uint64_t choice = Below(3);
          s[at + i] = choice == 0 ? '\x00' : choice == 1 ? '\xFF' : static_cast<char>(Below(256));
        }
        break;
      }
      case 2:  // truncation
        s.resize(Below(s.size()));
        break;
      default: {  // chunk duplication
        const size_t from = Position(s);
        const size_t length = std::min<size_t>(1 + Below(96), s.size() - from);
        const std::string chunk = s.substr(from, length);
        s.insert(Position(s), chunk);
        break;
      }
    }
    return s;
  }

 private:
  SplitMix64 rng_;
  std::vector<size_t> signatures_;
};

struct Tally {
  int ok = 0;
  int rejected_by_zip = 0;    // ParseNpz failed
  int rejected_by_model = 0;  // HeadModelFromNpz failed
};

// Loads `bytes` as a head model; the model if it loads. An error must carry a message.
std::optional<HeadModel> RunOne(const std::string& bytes, Tally& tally) {
  absl::StatusOr<Npz> npz = ParseNpz(bytes);
  if (!npz.ok()) {
    EXPECT_FALSE(npz.status().message().empty());
    ++tally.rejected_by_zip;
    return std::nullopt;
  }
  absl::StatusOr<HeadModel> model = HeadModelFromNpz(*npz, "fuzz");
  if (!model.ok()) {
    EXPECT_FALSE(model.status().message().empty());
    ++tally.rejected_by_model;
    return std::nullopt;
  }
  EXPECT_GT(model->num_vertices(), 0);
  ++tally.ok;
  return *std::move(model);
}

// Every array of `model`, as the bytes of its STORED npz.
std::string ModelBytes(const HeadModel& model) {
  absl::StatusOr<Npz> npz = HeadModelToNpz(model);
  EXPECT_TRUE(npz.ok()) << npz.status();
  absl::StatusOr<std::string> bytes = npz.ok() ? SerializeNpz(*npz, false) : npz.status();
  return bytes.ok() ? *bytes : "";
}

// ZIP CRC-32s cover every member's bytes and the central directory sits at the end, so damage to
// an archive is either rejected or harmless: whatever loads is exactly the original model, and
// no truncated archive loads.
TEST(NpzFuzzTest, MutatedArchivesNeverCrashNorLoadAsOtherData) {
  const HeadModel original = SmallModel();
  const std::string original_bytes = ModelBytes(original);
  absl::StatusOr<Npz> npz = HeadModelToNpz(original);
  ASSERT_TRUE(npz.ok()) << npz.status();
  for (bool compress : {false, true}) {
    SCOPED_TRACE(compress ? "deflate" : "stored");
    absl::StatusOr<std::string> bytes = SerializeNpz(*npz, compress);
    ASSERT_TRUE(bytes.ok()) << bytes.status();
    Tally clean;
    ASSERT_TRUE(RunOne(*bytes, clean).has_value()) << "the unmutated archive must load";
    Mutator mutator(compress ? 2 : 1, *bytes);
    Tally tally;
    int truncated = 0;
    constexpr int kIterations = 1500;
    for (int i = 0; i < kIterations; ++i) {
      const std::string mutated = mutator.Mutate(*bytes);
      const std::optional<HeadModel> model = RunOne(mutated, tally);
      if (mutated.size() < bytes->size() && bytes->compare(0, mutated.size(), mutated) == 0) {
        ++truncated;
        EXPECT_FALSE(model.has_value()) << "a " << mutated.size() << "-byte prefix of the archive loaded";
      }
      if (model) {
        EXPECT_TRUE(ModelBytes(*model) == original_bytes) << "mutation " << i << " loaded as other data";
      }
    }
    EXPECT_GT(truncated, kIterations / 8);
    EXPECT_GT(tally.rejected_by_zip + tally.rejected_by_model, kIterations / 2);
    std::printf("[ fuzz ] %s: %d ok (all the original model), %d rejected by ParseNpz, %d by HeadModelFromNpz, "
                "%d truncations\n",
                compress ? "deflate" : "stored", tally.ok, tally.rejected_by_zip, tally.rejected_by_model, truncated);
  }
}

// Mutates one .npy member and repacks the archive with valid CRCs, so the damage reaches the
// .npy parser and the model checks instead of stopping at libzip.
TEST(NpzFuzzTest, MutatedMembersRepacked) {
  absl::StatusOr<Npz> npz = HeadModelToNpz(SmallModel());
  ASSERT_TRUE(npz.ok()) << npz.status();
  std::vector<std::pair<std::string, std::string>> members;
  for (const std::string& key : npz->Keys()) {
    members.emplace_back(key + ".npy", SerializeNpy(**npz->Get(key)));
  }
  Mutator mutator(3, members[0].second);
  Tally tally;
  constexpr int kIterations = 1000;
  for (int i = 0; i < kIterations; ++i) {
    std::vector<std::pair<std::string, std::string>> mutated = members;
    auto& victim = mutated[mutator.Below(mutated.size())].second;
    victim = mutator.Mutate(victim);
    absl::StatusOr<std::string> zip = SerializeZip(mutated, /*compress=*/i % 20 == 19);
    ASSERT_TRUE(zip.ok()) << zip.status();
    RunOne(*zip, tally);
  }
  EXPECT_GT(tally.rejected_by_zip, 0);
  EXPECT_GT(tally.rejected_by_model, 0);
  std::printf("[ fuzz ] repacked: %d ok, %d rejected by ParseNpz, %d by HeadModelFromNpz\n",
              tally.ok, tally.rejected_by_zip, tally.rejected_by_model);
}

TEST(NpyFuzzTest, MutatedNpyNeverCrashes) {
  const float values[6] = {1, 2, 3, 4, 5, 6};
  const std::string original = SerializeNpy(MakeNpy({2, 3}, values));
  ASSERT_TRUE(ParseNpy(original).ok());
  Mutator mutator(4, original);
  int rejected = 0;
  for (int i = 0; i < 3000; ++i) {
    const std::string bytes = mutator.Mutate(original);
    absl::StatusOr<NpyArray> a = ParseNpy(bytes);
    if (!a.ok()) {
      EXPECT_FALSE(a.status().message().empty());
      ++rejected;
      continue;
    }
    // Whatever parses is self-consistent.
    EXPECT_EQ(a->data.size(), static_cast<size_t>(a->num_elements() * a->item_size));
  }
  EXPECT_GT(rejected, 0);
}

}  // namespace
}  // namespace gaia
