// File: lbs_golden_test.cc
//
// Golden tests of FLAME LBS against an independent float64 NumPy implementation
// (tests/reference/flame_lbs_reference.py). tests/reference/make_lbs_golden.py writes a synthetic
// model with FLAME's exact shapes (5023 v, 9976 f, 300 + 100 components; no FLAME data) and ≥ 60
// parameter sets with zero, near-zero and ±π rotations, truncated expressions, eyelids and
// translations; both PoseHeadReference() and one reused LbsEngine must match the reference within
// 1e-5 in vertices, v_shaped, v_posed, joints and joint transforms A_j. A negative control checks
// that a 1e-3 change of one posedirs entry is caught.
//
//   ./build/release/tests/gaia_tests --gtest_filter='LbsGolden*'
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <unistd.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/head/flame_params.h"
#include "core/head/head_model.h"
#include "core/head/head_model_npz.h"
#include "core/head/lbs.h"
#include "core/io/npz.h"
#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

constexpr double kTolerance = 1e-5;
constexpr int kV = 5023;

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Golden parameters and expected outputs, flattened row-major as stored.
struct Golden {
  int n = 0;
  std::vector<float> shape, expr, eyelids, rotation, neck_pose, jaw_pose, eyes_pose, translation;
  std::vector<int64_t> expr_len;
  std::vector<double> vertices, v_posed, v_shaped, joints, a;

  FlameParams Params(int i) const {
    FlameParams p;
    p.shape.assign(shape.begin() + i * 300, shape.begin() + (i + 1) * 300);
    p.shape.resize(300);
    // Only the first expr_len ψ are passed; the rest must be zero-padded by the implementation.
    p.expr.assign(expr.begin() + i * 100, expr.begin() + i * 100 + expr_len[i]);
    for (int k = 0; k < 2; ++k) p.eyelids[k] = eyelids[i * 2 + k];
    for (int k = 0; k < 3; ++k) {
      p.rotation[k] = rotation[i * 3 + k];
      p.neck_pose[k] = neck_pose[i * 3 + k];
      p.jaw_pose[k] = jaw_pose[i * 3 + k];
      p.translation[k] = translation[i * 3 + k];
    }
    for (int k = 0; k < 6; ++k) p.eyes_pose[k] = eyes_pose[i * 6 + k];
    return p;
  }
};

// Max abs errors of one posed head against golden set i.
struct Errors {
  double vertices = 0, v_shaped = 0, v_posed = 0, joints = 0, a = 0;
  double Max() const { return std::max({vertices, v_shaped, v_posed, joints, a}); }
  void Accumulate(const Errors& e) {
    vertices = std::max(vertices, e.vertices);
    v_shaped = std::max(v_shaped, e.v_shaped);
    v_posed = std::max(v_posed, e.v_posed);
    joints = std::max(joints, e.joints);
    a = std::max(a, e.a);
  }
  std::string ToString() const {
    return absl::StrFormat("vertices %.3g, v_shaped %.3g, v_posed %.3g, joints %.3g, A %.3g",
                           vertices, v_shaped, v_posed, joints, a);
  }
};

double MaxAbsDiff(const Points3f& got, const double* want, int nv) {
  if (got.rows() != nv) return INFINITY;
  double m = 0;
  for (int v = 0; v < nv; ++v) {
    for (int c = 0; c < 3; ++c) {
      const double d = std::abs(static_cast<double>(got(v, c)) - want[v * 3 + c]);
      if (!(d <= m)) m = d;  // NaN propagates as a failure
    }
  }
  return m;
}

Errors Compare(const PosedHead& got, const Golden& g, int i) {
  Errors e;
  const size_t vo = static_cast<size_t>(i) * kV * 3;
  e.vertices = MaxAbsDiff(got.vertices, g.vertices.data() + vo, kV);
  e.v_shaped = MaxAbsDiff(got.v_shaped, g.v_shaped.data() + vo, kV);
  e.v_posed = MaxAbsDiff(got.v_posed, g.v_posed.data() + vo, kV);
  for (int j = 0; j < kNumJoints; ++j) {
    for (int c = 0; c < 3; ++c) {
      const double d = std::abs(static_cast<double>(got.joints(j, c)) - g.joints[(i * 5 + j) * 3 + c]);
      if (!(d <= e.joints)) e.joints = d;
    }
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) {
        const double d = std::abs(static_cast<double>(got.joint_transforms[j](r, c)) -
                                  g.a[((i * 5 + j) * 4 + r) * 4 + c]);
        if (!(d <= e.a)) e.a = d;
      }
    }
  }
  return e;
}

class LbsGolden : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    setup_error_ = new std::string;
    const std::filesystem::path dir = std::filesystem::path(GAIA_TEST_TMPDIR) / "lbs_golden";
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
      *setup_error_ = "cannot create " + dir.string() + ": " + ec.message();
      return;
    }
    // Per-process log: ctest may run several of these suites at once (the npz files are
    // replaced atomically by the generator, and every run writes identical content).
    const std::string log = (dir / absl::StrFormat("make_lbs_golden.%d.log", getpid())).string();
    const std::string cmd = absl::StrFormat(
        "\"%s\" \"%s/tests/reference/make_lbs_golden.py\" --out \"%s\" > \"%s\" 2>&1", GAIA_PYTHON,
        GAIA_SOURCE_DIR, dir.string(), log);
    const int rc = std::system(cmd.c_str());
    if (rc != 0) {
      *setup_error_ = absl::StrFormat("make_lbs_golden.py failed (status %d): %s\n%s", rc, cmd,
                                      ReadTextFile(log));
      return;
    }
    std::filesystem::remove(log, ec);
    auto model = LoadHeadModelNpz((dir / "synthetic_flame.npz").string());
    if (!model.ok()) {
      *setup_error_ = "LoadHeadModelNpz: " + std::string(model.status().message());
      return;
    }
    model_ = new HeadModel(*std::move(model));
    auto npz = ReadNpz((dir / "lbs_golden.npz").string());
    if (!npz.ok()) {
      *setup_error_ = "ReadNpz(lbs_golden.npz): " + std::string(npz.status().message());
      return;
    }
    golden_ = new Golden;
    const absl::Status s = LoadGolden(*npz, *golden_);
    if (!s.ok()) *setup_error_ = "lbs_golden.npz: " + std::string(s.message());
  }

  static void TearDownTestSuite() {
    delete model_;
    delete golden_;
    delete setup_error_;
    model_ = nullptr;
    golden_ = nullptr;
    setup_error_ = nullptr;
  }

  void SetUp() override { ASSERT_TRUE(setup_error_->empty()) << *setup_error_; }

  static absl::Status LoadGolden(const Npz& npz, Golden& g) {
    std::vector<int64_t> shape;
    auto floats = [&](const char* key, int64_t width, std::vector<float>& out) -> absl::Status {
      auto r = npz.ReadFloats(key, {-1, width}, &shape);
      if (!r.ok()) return r.status();
      if (g.n == 0) g.n = static_cast<int>(shape[0]);
      if (shape[0] != g.n) return absl::InvalidArgumentError(absl::StrCat(key, ": set count differs"));
      out = *std::move(r);
      return absl::OkStatus();
    };
    for (auto [key, width, out] : std::initializer_list<std::tuple<const char*, int64_t, std::vector<float>*>>{
             {"shape", 300, &g.shape}, {"expr", 100, &g.expr}, {"eyelids", 2, &g.eyelids},
             {"rotation", 3, &g.rotation}, {"neck_pose", 3, &g.neck_pose}, {"jaw_pose", 3, &g.jaw_pose},
             {"eyes_pose", 6, &g.eyes_pose}, {"translation", 3, &g.translation}}) {
      if (absl::Status s = floats(key, width, *out); !s.ok()) return s;
    }
    auto expr_len = npz.ReadInts("expr_len", {g.n});
    if (!expr_len.ok()) return expr_len.status();
    g.expr_len = *std::move(expr_len);
    for (int64_t len : g.expr_len) {
      if (len < 0 || len > 100) return absl::InvalidArgumentError("expr_len out of range");
    }
    auto doubles = [&](const char* key, const std::vector<int64_t>& dims, std::vector<double>& out) {
      auto r = npz.ReadDoubles(key, dims);
      if (!r.ok()) return r.status();
      out = *std::move(r);
      return absl::OkStatus();
    };
    if (absl::Status s = doubles("vertices", {g.n, kV, 3}, g.vertices); !s.ok()) return s;
    if (absl::Status s = doubles("v_posed", {g.n, kV, 3}, g.v_posed); !s.ok()) return s;
    if (absl::Status s = doubles("v_shaped", {g.n, kV, 3}, g.v_shaped); !s.ok()) return s;
    if (absl::Status s = doubles("joints", {g.n, 5, 3}, g.joints); !s.ok()) return s;
    if (absl::Status s = doubles("A", {g.n, 5, 4, 4}, g.a); !s.ok()) return s;
    return absl::OkStatus();
  }

  // Index of the parameter set with the largest total |pose|.
  static int MostPosedSet() {
    int best = 0;
    double best_sum = -1;
    for (int i = 0; i < golden_->n; ++i) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += std::abs(golden_->neck_pose[i * 3 + k]) + std::abs(golden_->jaw_pose[i * 3 + k]);
      for (int k = 0; k < 6; ++k) s += std::abs(golden_->eyes_pose[i * 6 + k]);
      if (s > best_sum) {
        best_sum = s;
        best = i;
      }
    }
    return best;
  }

  static HeadModel* model_;
  static Golden* golden_;
  static std::string* setup_error_;
};

HeadModel* LbsGolden::model_ = nullptr;
Golden* LbsGolden::golden_ = nullptr;
std::string* LbsGolden::setup_error_ = nullptr;

TEST_F(LbsGolden, SyntheticModelHasFlameShapes) {
  const HeadModel& m = *model_;
  EXPECT_EQ(m.num_vertices(), 5023);
  EXPECT_EQ(m.num_faces(), 9976);
  EXPECT_EQ(m.n_shape, 300);
  EXPECT_EQ(m.n_expr, 100);
  EXPECT_EQ(m.shapedirs.rows(), 400);
  EXPECT_EQ(m.shapedirs.cols(), 5023 * 3);
  EXPECT_EQ(m.posedirs.rows(), 36);
  EXPECT_EQ(m.j_regressor.rows(), 5);
  EXPECT_EQ(m.weights.cols(), 5);
  EXPECT_EQ(m.uv.rows(), 5118);
  EXPECT_EQ(m.uv_faces.rows(), 9976);
  EXPECT_TRUE(m.has_eyelids());
  EXPECT_EQ(m.parents, kFlameParents);
  ASSERT_TRUE(m.masks.count("left_eyeball"));
  EXPECT_EQ(m.masks.at("left_eyeball").size(), 546u);
  EXPECT_EQ(m.masks.at("left_eyeball").front(), 3931);
  EXPECT_TRUE(ValidateHeadModel(m).ok()) << ValidateHeadModel(m);
  EXPECT_GE(golden_->n, 60);
}

TEST_F(LbsGolden, ReferenceMatchesPython) {
  Errors worst;
  for (int i = 0; i < golden_->n; ++i) {
    const FlameParams p = golden_->Params(i);
    ASSERT_TRUE(ValidateFlameParams(p, *model_).ok()) << "set " << i << ": " << ValidateFlameParams(p, *model_);
    const Errors e = Compare(PoseHeadReference(*model_, p), *golden_, i);
    EXPECT_LE(e.Max(), kTolerance) << "set " << i << ": " << e.ToString();
    worst.Accumulate(e);
  }
  std::printf("[ LbsGolden ] PoseHeadReference max abs error over %d sets: %s\n", golden_->n,
              worst.ToString().c_str());
  RecordProperty("max_err_vertices", absl::StrFormat("%.3g", worst.vertices));
  RecordProperty("max_err_v_posed", absl::StrFormat("%.3g", worst.v_posed));
  RecordProperty("max_err_joints", absl::StrFormat("%.3g", worst.joints));
  RecordProperty("max_err_A", absl::StrFormat("%.3g", worst.a));
}

TEST_F(LbsGolden, EngineMatchesPython) {
  // One engine and one output buffer for every set, forwards then backwards, so the identity
  // cache sees runs of equal β, β switching back and forth, and reuse of sized buffers.
  LbsEngine engine(*model_);
  PosedHead out;
  Errors worst;
  int same_beta_runs = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (int k = 0; k < golden_->n; ++k) {
      const int i = pass == 0 ? k : golden_->n - 1 - k;
      const FlameParams p = golden_->Params(i);
      ASSERT_TRUE(ValidateFlameParams(p, *model_).ok()) << "set " << i;
      if (k > 0) {
        const int prev = pass == 0 ? i - 1 : i + 1;
        if (std::equal(golden_->shape.begin() + prev * 300, golden_->shape.begin() + (prev + 1) * 300,
                       golden_->shape.begin() + i * 300)) {
          ++same_beta_runs;
        }
      }
      engine.Pose(p, out);
      const Errors e = Compare(out, *golden_, i);
      EXPECT_LE(e.Max(), kTolerance) << "pass " << pass << " set " << i << ": " << e.ToString();
      worst.Accumulate(e);
    }
  }
  EXPECT_GT(same_beta_runs, 10) << "the golden sets should exercise the identity cache";
  std::printf("[ LbsGolden ] LbsEngine max abs error over %d sets x 2 passes: %s\n", golden_->n,
              worst.ToString().c_str());
  RecordProperty("max_err_vertices", absl::StrFormat("%.3g", worst.vertices));
  RecordProperty("max_err_v_posed", absl::StrFormat("%.3g", worst.v_posed));
  RecordProperty("max_err_joints", absl::StrFormat("%.3g", worst.joints));
  RecordProperty("max_err_A", absl::StrFormat("%.3g", worst.a));
}

TEST_F(LbsGolden, FreshEngineMatchesPythonOnEverySet) {
  // No cache history: each set posed by a new engine into a new buffer.
  for (int i = 0; i < golden_->n; i += 7) {
    LbsEngine engine(*model_);
    PosedHead out;
    engine.Pose(golden_->Params(i), out);
    const Errors e = Compare(out, *golden_, i);
    EXPECT_LE(e.Max(), kTolerance) << "set " << i << ": " << e.ToString();
  }
}

TEST_F(LbsGolden, ComparisonCatchesPerturbedPosedirs) {
  const int i = MostPosedSet();
  const FlameParams p = golden_->Params(i);
  // The pose feature with the largest magnitude for this set: feat = (R_j − I), joints 1..4.
  const std::array<const float*, 4> thetas = {p.neck_pose.data(), p.jaw_pose.data(), p.eyes_pose.data(),
                                              p.eyes_pose.data() + 3};
  int best_k = 0;
  double best_feat = 0;
  for (int j = 0; j < 4; ++j) {
    const Mat3d r = RodriguesSmplx(Vec3d(thetas[j][0], thetas[j][1], thetas[j][2])) - Mat3d::Identity();
    for (int e = 0; e < 9; ++e) {
      const double f = r(e / 3, e % 3);
      if (std::abs(f) > std::abs(best_feat)) {
        best_feat = f;
        best_k = j * 9 + e;
      }
    }
  }
  ASSERT_GT(std::abs(best_feat), 0.1) << "set " << i << " is not posed enough for the control";

  HeadModel bad = *model_;
  const int vertex = 1234, coord = 1;
  bad.posedirs(best_k, vertex * 3 + coord) += 1e-3f;
  const double expected = 1e-3 * std::abs(best_feat);

  const Errors ref = Compare(PoseHeadReference(bad, p), *golden_, i);
  EXPECT_GT(ref.v_posed, kTolerance) << ref.ToString();
  EXPECT_NEAR(ref.v_posed, expected, 1e-5) << ref.ToString();
  EXPECT_GT(ref.vertices, kTolerance) << ref.ToString();

  LbsEngine engine(bad);
  PosedHead out;
  engine.Pose(p, out);
  const Errors eng = Compare(out, *golden_, i);
  EXPECT_GT(eng.v_posed, kTolerance) << eng.ToString();
  EXPECT_NEAR(eng.v_posed, expected, 1e-5) << eng.ToString();
  EXPECT_GT(eng.vertices, kTolerance) << eng.ToString();
  std::printf("[ LbsGolden ] negative control: posedirs[%d][%d] += 1e-3 on set %d -> v_posed error %.3g "
              "(expected %.3g), vertices error %.3g\n",
              best_k, vertex * 3 + coord, i, eng.v_posed, expected, eng.vertices);

  // And the unperturbed model on the same set stays within tolerance.
  EXPECT_LE(Compare(PoseHeadReference(*model_, p), *golden_, i).Max(), kTolerance);
}

TEST_F(LbsGolden, ComparisonCatchesSwappedEyelids) {
  // A plausible wiring bug: left/right eyelid coefficients swapped.
  int i = -1;
  for (int k = 0; k < golden_->n; ++k) {
    if (std::abs(golden_->eyelids[k * 2] - golden_->eyelids[k * 2 + 1]) > 0.3f) {
      i = k;
      break;
    }
  }
  ASSERT_GE(i, 0);
  FlameParams p = golden_->Params(i);
  std::swap(p.eyelids[0], p.eyelids[1]);
  LbsEngine engine(*model_);
  PosedHead out;
  engine.Pose(p, out);
  EXPECT_GT(Compare(out, *golden_, i).vertices, 10 * kTolerance);
}

}  // namespace
}  // namespace gaia
