// File: head_model_npz_test.cc
//
// Tests of the FLAME-layout npz loader/saver (core/head/head_model_npz.h): a small random model
// round-trips exactly through SaveHeadModelNpz/LoadHeadModelNpz, the [V,3,L] → [L,V*3] layout is
// as documented, and every malformed input (missing key, wrong shape or dtype per array, Fortran
// order, out-of-range indices, bad kintree_table, truncation, a lone eyelid array, n_shape+n_expr
// mismatch) is rejected with the right code and a message naming the key.
//
//   ./build/release/tests/gaia_tests --gtest_filter='HeadModelNpz*'

#include "core/head/head_model_npz.h"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "core/util/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

constexpr int kV = 8;
constexpr int kF = 6;
constexpr int kT = 10;
constexpr int kShape = 3;
constexpr int kExpr = 2;


// A small valid model with random values (weights and J_regressor rows normalized).
HeadModel MakeSmallModel(uint64_t seed, bool eyelids = true) {
  SplitMix64 rng(seed);
  HeadModel m;
  m.name = "small";
  m.n_shape = kShape;
  m.n_expr = kExpr;
  m.v_template.resize(kV, 3);
  for (int i = 0; i < m.v_template.size(); ++i) m.v_template.data()[i] = rng.Normal() * 0.1;
  m.shapedirs.resize(kShape + kExpr, 3 * kV);
  for (int i = 0; i < m.shapedirs.size(); ++i) m.shapedirs.data()[i] = rng.Normal() * 0.01;
  m.posedirs.resize(kNumPoseFeatures, 3 * kV);
  for (int i = 0; i < m.posedirs.size(); ++i) m.posedirs.data()[i] = rng.Normal() * 0.001;
  m.j_regressor.resize(kNumJoints, kV);
  for (int j = 0; j < kNumJoints; ++j) {
    for (int v = 0; v < kV; ++v) m.j_regressor(j, v) = rng.Uniform(0.1, 1.0);
    m.j_regressor.row(j) /= m.j_regressor.row(j).sum();
  }
  m.weights.resize(kV, kNumJoints);
  for (int v = 0; v < kV; ++v) {
    for (int j = 0; j < kNumJoints; ++j) m.weights(v, j) = rng.Uniform(0.1, 1.0);
    m.weights.row(v) /= m.weights.row(v).sum();
  }
  m.faces.resize(kF, 3);
  m.uv_faces.resize(kF, 3);
  for (int f = 0; f < kF; ++f) {
    for (int c = 0; c < 3; ++c) {
      m.faces(f, c) = (f + c) % kV;
      m.uv_faces(f, c) = static_cast<int>(rng.NextU64() % kT);
    }
  }
  m.uv.resize(kT, 2);
  for (int i = 0; i < m.uv.size(); ++i) m.uv.data()[i] = rng.Uniform();
  if (eyelids) {
    m.l_eyelid.resize(kV, 3);
    m.r_eyelid.resize(kV, 3);
    for (int i = 0; i < m.l_eyelid.size(); ++i) {
      m.l_eyelid.data()[i] = rng.Normal() * 0.001;
      m.r_eyelid.data()[i] = rng.Normal() * 0.001;
    }
  }
  m.masks["face"] = {0, 1, 2, 5};
  m.masks["left_eyeball"] = {6, 7};
  return m;
}

void ExpectSameModel(const HeadModel& a, const HeadModel& b) {
  EXPECT_EQ(a.n_shape, b.n_shape);
  EXPECT_EQ(a.n_expr, b.n_expr);
  EXPECT_EQ(a.v_template, b.v_template);
  EXPECT_EQ(a.shapedirs, b.shapedirs);
  EXPECT_EQ(a.posedirs, b.posedirs);
  EXPECT_EQ(a.j_regressor, b.j_regressor);
  EXPECT_EQ(a.weights, b.weights);
  EXPECT_EQ(a.parents, b.parents);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.uv, b.uv);
  EXPECT_EQ(a.uv_faces, b.uv_faces);
  EXPECT_EQ(a.l_eyelid, b.l_eyelid);
  EXPECT_EQ(a.r_eyelid, b.r_eyelid);
  EXPECT_EQ(a.masks, b.masks);
}

Npz SmallNpz() {
  absl::StatusOr<Npz> npz = HeadModelToNpz(MakeSmallModel(7));
  EXPECT_TRUE(npz.ok()) << npz.status();
  return *npz;
}

Npz Without(const Npz& npz, const std::string& key) {
  Npz out;
  for (const std::string& k : npz.Keys()) {
    if (k != key) out.Set(k, **npz.Get(k));
  }
  return out;
}

// The array under `key`, reshaped to `shape` (data truncated or zero-padded), same dtype.
NpyArray Reshaped(const Npz& npz, const std::string& key, std::vector<int64_t> shape) {
  NpyArray a = **npz.Get(key);
  a.shape = std::move(shape);
  a.data.resize(static_cast<size_t>(a.num_elements() * a.item_size), 0);
  return a;
}

// Float arrays as float64 / index arrays as float32 (a dtype error).
NpyArray AsFloat64(const NpyArray& a) {
  std::vector<double> values(static_cast<size_t>(a.num_elements()));
  for (size_t i = 0; i < values.size(); ++i) {
    float f;
    std::memcpy(&f, a.data.data() + 4 * i, 4);
    values[i] = f;
  }
  return MakeNpy(a.shape, values.data());
}

NpyArray IntsAs(const std::vector<int64_t>& shape, const std::vector<int64_t>& values,
                NpyDType dtype) {
  NpyArray a;
  if (dtype == NpyDType::kInt64) return MakeNpy(shape, values.data());
  if (dtype == NpyDType::kUInt32) {
    a.dtype = dtype;
    a.item_size = 4;
    a.shape = shape;
    for (int64_t v : values) {
      const uint32_t u = static_cast<uint32_t>(v);
      const auto* p = reinterpret_cast<const uint8_t*>(&u);
      a.data.insert(a.data.end(), p, p + 4);
    }
    return a;
  }
  std::vector<float> f(values.begin(), values.end());
  return MakeNpy(shape, f.data());
}

void ExpectError(const absl::Status& status, absl::StatusCode code,
                 const std::vector<std::string>& substrings) {
  ASSERT_FALSE(status.ok()) << "expected an error containing: " << substrings[0];
  EXPECT_EQ(status.code(), code) << status;
  for (const std::string& s : substrings) {
    EXPECT_THAT(std::string(status.message()), HasSubstr(s));
  }
}

TEST(HeadModelNpzTest, SaveLoadRoundTrip) {
  const std::filesystem::path dir = ScratchDir();
  for (bool eyelids : {true, false}) {
    const HeadModel model = MakeSmallModel(42, eyelids);
    const std::string path = (dir / (eyelids ? "with_eyelids.npz" : "plain.npz")).string();
    ASSERT_TRUE(SaveHeadModelNpz(model, path).ok());
    absl::StatusOr<HeadModel> loaded = LoadHeadModelNpz(path);
    ASSERT_TRUE(loaded.ok()) << loaded.status();
    EXPECT_EQ(loaded->name, path);
    EXPECT_EQ(loaded->has_eyelids(), eyelids);
    ExpectSameModel(model, *loaded);
  }
}

TEST(HeadModelNpzTest, SavedKeysDTypesAndShapes) {
  const Npz npz = SmallNpz();
  EXPECT_EQ(npz.Keys(), (std::vector<std::string>{
                            "J_regressor", "f", "ft", "kintree_table", "l_eyelid", "mask_face",
                            "mask_left_eyeball", "n_expr", "n_shape", "posedirs", "r_eyelid",
                            "shapedirs", "v_template", "vt", "weights"}));
  auto expect = [&](const std::string& key, NpyDType dtype, std::vector<int64_t> shape) {
    const NpyArray* a = *npz.Get(key);
    EXPECT_EQ(a->dtype, dtype) << key;
    EXPECT_EQ(a->shape, shape) << key;
  };
  expect("v_template", NpyDType::kFloat32, {kV, 3});
  expect("f", NpyDType::kInt32, {kF, 3});
  expect("shapedirs", NpyDType::kFloat32, {kV, 3, kShape + kExpr});
  expect("posedirs", NpyDType::kFloat32, {kV, 3, 36});
  expect("J_regressor", NpyDType::kFloat32, {5, kV});
  expect("weights", NpyDType::kFloat32, {kV, 5});
  expect("kintree_table", NpyDType::kInt32, {2, 5});
  expect("vt", NpyDType::kFloat32, {kT, 2});
  expect("ft", NpyDType::kInt32, {kF, 3});
  expect("mask_face", NpyDType::kInt32, {4});
  expect("n_shape", NpyDType::kInt64, {});
  expect("n_expr", NpyDType::kInt64, {});
  EXPECT_EQ(*npz.ReadInts("kintree_table", {2, 5}),
            (std::vector<int64_t>{-1, 0, 1, 1, 1, 0, 1, 2, 3, 4}));
}

// shapedirs[v, c, l] lands at model.shapedirs(l, 3 * v + c); same for posedirs.
TEST(HeadModelNpzTest, ComponentMajorLayout) {
  Npz npz = SmallNpz();
  const int l = kShape + kExpr;
  std::vector<float> shapedirs(kV * 3 * l), posedirs(kV * 3 * 36);
  for (int v = 0; v < kV; ++v) {
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < l; ++k) shapedirs[(v * 3 + c) * l + k] = v * 100 + c * 10 + k;
      for (int k = 0; k < 36; ++k) posedirs[(v * 3 + c) * 36 + k] = v * 1000 + c * 100 + k;
    }
  }
  npz.Set("shapedirs", MakeNpy({kV, 3, l}, shapedirs.data()));
  npz.Set("posedirs", MakeNpy({kV, 3, 36}, posedirs.data()));
  absl::StatusOr<HeadModel> model = HeadModelFromNpz(npz, "layout");
  ASSERT_TRUE(model.ok()) << model.status();
  ASSERT_EQ(model->shapedirs.rows(), l);
  ASSERT_EQ(model->shapedirs.cols(), 3 * kV);
  ASSERT_EQ(model->posedirs.rows(), 36);
  for (int v = 0; v < kV; ++v) {
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < l; ++k) EXPECT_EQ(model->shapedirs(k, 3 * v + c), v * 100 + c * 10 + k);
      for (int k = 0; k < 36; ++k) EXPECT_EQ(model->posedirs(k, 3 * v + c), v * 1000 + c * 100 + k);
    }
  }
  EXPECT_EQ(model->name, "layout");
}

TEST(HeadModelNpzTest, AcceptsFloat64AndOtherIntegerDTypes) {
  Npz npz = SmallNpz();
  for (const char* key : {"v_template", "shapedirs", "posedirs", "J_regressor", "weights", "vt",
                          "l_eyelid", "r_eyelid"}) {
    npz.Set(key, AsFloat64(**npz.Get(key)));
  }
  npz.Set("f", IntsAs({kF, 3}, *npz.ReadInts("f", {kF, 3}), NpyDType::kInt64));
  npz.Set("ft", IntsAs({kF, 3}, *npz.ReadInts("ft", {kF, 3}), NpyDType::kUInt32));
  const double n_shape = kShape;
  npz.Set("n_shape", MakeNpy({1}, &n_shape));
  absl::StatusOr<HeadModel> model = HeadModelFromNpz(npz, "f64");
  ASSERT_TRUE(model.ok()) << model.status();
  ExpectSameModel(MakeSmallModel(7), *model);
}

TEST(HeadModelNpzTest, AcceptsKintreeRootAsUInt32Max) {
  const std::vector<int64_t> table = {4294967295, 0, 1, 1, 1, 0, 1, 2, 3, 4};
  for (NpyDType dtype : {NpyDType::kUInt32, NpyDType::kInt64}) {
    Npz npz = SmallNpz();
    npz.Set("kintree_table", IntsAs({2, 5}, table, dtype));
    absl::StatusOr<HeadModel> model = HeadModelFromNpz(npz, "kintree");
    ASSERT_TRUE(model.ok()) << model.status();
    EXPECT_EQ(model->parents, kFlameParents);
  }
}

TEST(HeadModelNpzTest, MasksAreSortedAndDeduplicated) {
  Npz npz = SmallNpz();
  npz.Set("mask_lips", IntsAs({5}, {7, 3, 3, 0, 5}, NpyDType::kInt64));
  absl::StatusOr<HeadModel> model = HeadModelFromNpz(npz, "masks");
  ASSERT_TRUE(model.ok()) << model.status();
  EXPECT_EQ(model->masks.at("lips"), (std::vector<int>{0, 3, 5, 7}));
  EXPECT_EQ(model->masks.at("face"), (std::vector<int>{0, 1, 2, 5}));
  EXPECT_EQ(model->masks.size(), 3u);
}

TEST(HeadModelNpzTest, MissingKeys) {
  const Npz npz = SmallNpz();
  for (const char* key : {"v_template", "f", "shapedirs", "posedirs", "J_regressor", "weights",
                          "kintree_table", "vt", "ft", "n_shape", "n_expr"}) {
    SCOPED_TRACE(key);
    ExpectError(HeadModelFromNpz(Without(npz, key), "x").status(), absl::StatusCode::kNotFound,
                {std::string("npz: missing key '") + key + "'"});
  }
  // Optional keys may be absent (both eyelids, any mask).
  EXPECT_TRUE(HeadModelFromNpz(Without(Without(npz, "l_eyelid"), "r_eyelid"), "x").ok());
  EXPECT_TRUE(HeadModelFromNpz(Without(npz, "mask_face"), "x").ok());
  ExpectError(LoadHeadModelNpz((ScratchDir() / "missing.npz").string()).status(),
              absl::StatusCode::kNotFound, {"missing.npz"});
}

TEST(HeadModelNpzTest, WrongShapes) {
  const Npz npz = SmallNpz();
  struct Case {
    std::string key;
    std::vector<int64_t> shape;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"v_template", {kV, 4},
       "v_template: expected shape (*, 3) float32/float64, got (8, 4) float32"},
      {"v_template", {0, 3}, "v_template: expected shape (V, 3) with 1 <= V"},
      {"shapedirs", {kV, 2, 5}, "shapedirs: expected shape (8, 3, *) float32/float64, got (8, 2, 5)"},
      {"shapedirs", {kV - 1, 3, 5}, "shapedirs: expected shape (8, 3, *)"},
      {"shapedirs", {kV, 3, 6}, "shapedirs: expected shape (8, 3, 5)"},
      {"posedirs", {kV, 3, 35},
       "posedirs: expected shape (8, 3, 36) float32/float64, got (8, 3, 35) float32"},
      {"posedirs", {kV * 3, 36}, "posedirs: expected shape (8, 3, 36)"},
      {"J_regressor", {5, kV + 1},
       "J_regressor: expected shape (5, 8) float32/float64, got (5, 9) float32"},
      {"J_regressor", {4, kV}, "J_regressor: expected shape (5, 8)"},
      {"weights", {kV, 4}, "weights: expected shape (8, 5) float32/float64, got (8, 4) float32"},
      {"kintree_table", {2, 4}, "kintree_table: expected shape (2, 5) integer, got (2, 4) int32"},
      {"f", {kF, 4}, "f: expected shape (*, 3) integer, got (6, 4) int32"},
      {"f", {0, 3}, "f: expected shape (F, 3) with 1 <= F"},
      {"vt", {kT, 3}, "vt: expected shape (*, 2) float32/float64, got (10, 3) float32"},
      {"ft", {kF - 1, 3}, "ft: expected shape (6, 3) integer, got (5, 3) int32"},
      {"l_eyelid", {kV - 1, 3}, "l_eyelid: expected shape (8, 3) float32/float64, got (7, 3)"},
      {"r_eyelid", {kV, 3, 1}, "r_eyelid: expected shape (8, 3) float32/float64, got (8, 3, 1)"},
      {"mask_face", {2, 2}, "mask_face: expected shape (*,) integer, got (2, 2) int32"},
      {"n_shape", {2}, "n_shape: expected a numeric scalar (shape () or one element), got (2,)"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.key + " " + ShapeToString(c.shape));
    Npz bad = npz;
    bad.Set(c.key, Reshaped(npz, c.key, c.shape));
    ExpectError(HeadModelFromNpz(bad, "x").status(), absl::StatusCode::kInvalidArgument,
                {c.message});
  }
}

TEST(HeadModelNpzTest, WrongDTypes) {
  const Npz npz = SmallNpz();
  Npz bad = npz;
  bad.Set("f", AsFloat64(IntsAs({kF, 3}, *npz.ReadInts("f", {kF, 3}), NpyDType::kFloat32)));
  ExpectError(HeadModelFromNpz(bad, "x").status(), absl::StatusCode::kInvalidArgument,
              {"f: expected shape (*, 3) integer, got (6, 3) float64"});
  bad = npz;
  bad.Set("weights", IntsAs({kV, 5}, std::vector<int64_t>(kV * 5, 0), NpyDType::kInt64));
  ExpectError(HeadModelFromNpz(bad, "x").status(), absl::StatusCode::kInvalidArgument,
              {"weights: expected shape (8, 5) float32/float64, got (8, 5) int64"});
  bad = npz;
  bad.Set("mask_face", IntsAs({4}, {0, 1, 2, 5}, NpyDType::kFloat32));
  ExpectError(HeadModelFromNpz(bad, "x").status(), absl::StatusCode::kInvalidArgument,
              {"mask_face: expected shape (*,) integer, got (4,) float32"});
  bad = npz;
  const double half = 2.5;
  bad.Set("n_expr", MakeNpy({}, &half));
  ExpectError(HeadModelFromNpz(bad, "x").status(), absl::StatusCode::kInvalidArgument,
              {"n_expr: expected a non-negative integer scalar", "got 2.5"});
}

TEST(HeadModelNpzTest, FortranOrderMember) {
  const std::filesystem::path dir = ScratchDir();
  const Npz npz = SmallNpz();
  std::vector<std::pair<std::string, std::string>> members;
  for (const std::string& key : npz.Keys()) {
    std::string npy = SerializeNpy(**npz.Get(key));
    if (key == "posedirs") {
      const size_t at = npy.find("False");
      ASSERT_NE(at, std::string::npos);
      npy.replace(at, 5, "True ");
    }
    members.emplace_back(key + ".npy", npy);
  }
  absl::StatusOr<std::string> zip = SerializeZip(members, true);
  ASSERT_TRUE(zip.ok());
  const std::string path = (dir / "fortran.npz").string();
  std::ofstream(path, std::ios::binary) << *zip;
  ExpectError(LoadHeadModelNpz(path).status(), absl::StatusCode::kInvalidArgument,
              {"posedirs.npy", "fortran order is not supported"});
}

TEST(HeadModelNpzTest, IndicesOutOfRange) {
  const Npz npz = SmallNpz();
  struct Case {
    std::string key;
    std::vector<int64_t> shape;
    int64_t flat_index;
    int64_t value;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"f", {kF, 3}, 4, kV, "f: index 8 at flat index 4 is out of range [0, 8)"},
      {"f", {kF, 3}, 0, -1, "f: index -1 at flat index 0 is out of range [0, 8)"},
      {"ft", {kF, 3}, 17, kT, "ft: index 10 at flat index 17 is out of range [0, 10)"},
      {"mask_face", {4}, 3, kV, "mask_face: index 8 at flat index 3 is out of range [0, 8)"},
      {"mask_left_eyeball", {2}, 1, -3,
       "mask_left_eyeball: index -3 at flat index 1 is out of range [0, 8)"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.message);
    std::vector<int64_t> values = *npz.ReadInts(c.key, c.shape);
    values[c.flat_index] = c.value;
    Npz bad = npz;
    bad.Set(c.key, IntsAs(c.shape, values, NpyDType::kInt64));
    ExpectError(HeadModelFromNpz(bad, "x").status(), absl::StatusCode::kInvalidArgument,
                {c.message});
  }
}

TEST(HeadModelNpzTest, WrongKintreeTable) {
  const Npz npz = SmallNpz();
  for (const std::vector<int64_t>& table :
       {std::vector<int64_t>{-1, 0, 1, 1, 2, 0, 1, 2, 3, 4},
        std::vector<int64_t>{0, 0, 1, 1, 1, 0, 1, 2, 3, 4},
        std::vector<int64_t>{4294967294, 0, 1, 1, 1, 0, 1, 2, 3, 4},
        std::vector<int64_t>{-1, 0, 1, 1, 1, 0, 1, 2, 4, 3}}) {
    Npz bad = npz;
    bad.Set("kintree_table", IntsAs({2, 5}, table, NpyDType::kInt64));
    ExpectError(HeadModelFromNpz(bad, "x").status(), absl::StatusCode::kInvalidArgument,
                {"kintree_table: expected [[-1, 0, 1, 1, 1], [0, 1, 2, 3, 4]]"});
  }
}

TEST(HeadModelNpzTest, TruncatedFile) {
  const std::filesystem::path dir = ScratchDir();
  const std::string good = (dir / "good.npz").string();
  ASSERT_TRUE(SaveHeadModelNpz(MakeSmallModel(3), good).ok());
  std::ifstream in(good, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string bytes = ss.str();
  for (size_t length : {size_t{0}, size_t{10}, bytes.size() / 3, bytes.size() - 10}) {
    SCOPED_TRACE(length);
    const std::string path = (dir / "truncated.npz").string();
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes.substr(0, length);
    ExpectError(LoadHeadModelNpz(path).status(), absl::StatusCode::kInvalidArgument,
                {"truncated.npz: npz: "});
  }
}

TEST(HeadModelNpzTest, OnlyOneEyelid) {
  const Npz npz = SmallNpz();
  ExpectError(HeadModelFromNpz(Without(npz, "r_eyelid"), "x").status(),
              absl::StatusCode::kInvalidArgument, {"l_eyelid: present without r_eyelid"});
  ExpectError(HeadModelFromNpz(Without(npz, "l_eyelid"), "x").status(),
              absl::StatusCode::kInvalidArgument, {"r_eyelid: present without l_eyelid"});
}

TEST(HeadModelNpzTest, ShapeExprCountMismatch) {
  Npz npz = SmallNpz();
  const int64_t n_expr = kExpr + 1;
  npz.Set("n_expr", MakeNpy({}, &n_expr));
  ExpectError(HeadModelFromNpz(npz, "x").status(), absl::StatusCode::kInvalidArgument,
              {"shapedirs: expected shape (8, 3, 6)", "n_shape = 3, n_expr = 3",
               "got (8, 3, 5)"});
  const int64_t negative = -1;
  npz.Set("n_expr", MakeNpy({}, &negative));
  ExpectError(HeadModelFromNpz(npz, "x").status(), absl::StatusCode::kInvalidArgument,
              {"n_expr: expected a non-negative integer scalar"});
}

TEST(HeadModelNpzTest, ValuesValidated) {
  const Npz npz = SmallNpz();
  Npz bad = npz;
  std::vector<float> weights = *npz.ReadFloats("weights", {kV, 5});
  weights[7] += 0.5f;
  bad.Set("weights", MakeNpy({kV, 5}, weights.data()));
  ExpectError(HeadModelFromNpz(bad, "x").status(), absl::StatusCode::kInvalidArgument,
              {"weights: row 1"});
  bad = npz;
  std::vector<float> v = *npz.ReadFloats("v_template", {kV, 3});
  v[5] = std::numeric_limits<float>::infinity();
  bad.Set("v_template", MakeNpy({kV, 3}, v.data()));
  ExpectError(HeadModelFromNpz(bad, "x").status(), absl::StatusCode::kInvalidArgument,
              {"v_template: non-finite value inf at flat index 5"});
}

}  // namespace
}  // namespace gaia
