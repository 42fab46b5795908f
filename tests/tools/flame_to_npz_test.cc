// File: flame_to_npz_test.cc
//
// Runs the Python unit tests of tools/flame_to_npz.py (tests/reference/test_flame_to_npz.py: fake
// FLAME-format pickles with chumpy/scipy.sparse stand-ins, OBJ/npz UVs, eyelids, masks, and bad
// inputs), then converts a fake FLAME pickle and loads the result with LoadHeadModelNpz, so the
// converter's output format and the C++ loader agree.
//
//   ./build/release/tests/gaia_tests --gtest_filter='FlameToNpz*'
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>

#include "absl/strings/str_format.h"
#include "core/head/head_model.h"
#include "core/head/head_model_npz.h"
#include "core/io/npz.h"
#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::filesystem::path TestDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(GAIA_TEST_TMPDIR) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Runs `args` with GAIA_PYTHON, output to a log; returns the exit status and fills `log`.
int RunPython(const std::string& args, const std::filesystem::path& log_path, std::string* log) {
  const std::string cmd =
      absl::StrFormat("\"%s\" %s > \"%s\" 2>&1", GAIA_PYTHON, args, log_path.string());
  const int rc = std::system(cmd.c_str());
  *log = cmd + "\n" + ReadTextFile(log_path.string());
  return rc;
}

TEST(FlameToNpz, PythonUnitTestsPass) {
  const std::filesystem::path dir = TestDir("flame_to_npz_unittest");
  std::string log;
  const int rc = RunPython(
      absl::StrFormat("\"%s/tests/reference/test_flame_to_npz.py\"", GAIA_SOURCE_DIR),
      dir / "unittest.log", &log);
  EXPECT_EQ(rc, 0) << log;
}

TEST(FlameToNpz, ConvertedFakeFlameLoadsInCpp) {
  const std::filesystem::path dir = TestDir("flame_to_npz_sample");
  std::string log;
  const int rc = RunPython(absl::StrFormat("\"%s/tests/reference/test_flame_to_npz.py\" --write-sample \"%s\"",
                                           GAIA_SOURCE_DIR, dir.string()),
                           dir / "sample.log", &log);
  ASSERT_EQ(rc, 0) << log;

  const std::string path = (dir / "head.npz").string();
  auto npz = ReadNpz(path);
  ASSERT_TRUE(npz.ok()) << npz.status();
  for (const char* key : {"v_template", "f", "shapedirs", "posedirs", "J_regressor", "weights",
                          "kintree_table", "vt", "ft", "l_eyelid", "r_eyelid", "n_shape", "n_expr",
                          "mask_face", "mask_left_eyeball", "mask_right_eyeball", "lmk_faces_idx", "lmk_bary_coords"}) {
    EXPECT_TRUE(npz->Has(key)) << key;
  }
  auto kintree = npz->ReadInts("kintree_table", {2, 5});
  ASSERT_TRUE(kintree.ok()) << kintree.status();
  EXPECT_EQ((*kintree)[0], -1);

  auto model = LoadHeadModelNpz(path);
  ASSERT_TRUE(model.ok()) << model.status();
  const HeadModel& m = *model;
  EXPECT_EQ(m.num_vertices(), 20);
  EXPECT_EQ(m.num_faces(), 24);
  EXPECT_EQ(m.n_shape, 300);
  EXPECT_EQ(m.n_expr, 100);
  EXPECT_EQ(m.shapedirs.rows(), 400);
  EXPECT_EQ(m.shapedirs.cols(), 60);
  EXPECT_EQ(m.posedirs.rows(), 36);
  EXPECT_EQ(m.uv.rows(), 23);
  EXPECT_EQ(m.uv_faces.rows(), 24);
  EXPECT_TRUE(m.has_eyelids());
  EXPECT_EQ(m.parents, kFlameParents);
  ASSERT_TRUE(m.masks.count("face"));
  EXPECT_EQ(m.masks.at("face"), (std::vector<int>{2, 4, 9}));
  EXPECT_EQ(m.masks.at("left_eyeball").size(), 4u);
  EXPECT_TRUE(ValidateHeadModel(m).ok()) << ValidateHeadModel(m);
  // FLAME's static landmark embedding: iBUG points 17–67.
  EXPECT_TRUE(m.landmarks.inner_only());
  EXPECT_EQ(m.landmarks.face[kFirstInnerLandmark + 30], 30 % 24);
  EXPECT_EQ(m.landmarks.bary[kFirstInnerLandmark + 1], Eigen::Vector3f(0.25f, 0.5f, 0.25f));

  // Values survive the round trip: shapedirs component l is FLAME's shapedirs[:, :, l] flattened.
  auto shapedirs = npz->ReadDoubles("shapedirs", {20, 3, 400});
  ASSERT_TRUE(shapedirs.ok()) << shapedirs.status();
  for (int l : {0, 299, 300, 399}) {
    for (int v : {0, 19}) {
      for (int c = 0; c < 3; ++c) {
        EXPECT_FLOAT_EQ(m.shapedirs(l, v * 3 + c), static_cast<float>((*shapedirs)[(v * 3 + c) * 400 + l]))
            << "l " << l << " v " << v << " c " << c;
      }
    }
  }
}

TEST(FlameToNpz, BadInputExitsWithStatus2NamingTheKey) {
  // A shapedirs array with too few components, straight from the converter's command line.
  const std::filesystem::path dir = TestDir("flame_to_npz_bad");
  const std::string script = absl::StrFormat(
      "import pickle, numpy as np\n"
      "V = 6\n"
      "d = dict(v_template=np.zeros((V, 3)), f=np.array([[0, 1, 2]], np.uint32),\n"
      "         shapedirs=np.zeros((V, 3, 10)), posedirs=np.zeros((V, 3, 36)),\n"
      "         J_regressor=np.full((5, V), 1.0 / V), weights=np.tile(np.eye(5)[:1], (V, 1)),\n"
      "         kintree_table=np.array([[4294967295, 0, 1, 1, 1], [0, 1, 2, 3, 4]]))\n"
      "pickle.dump(d, open('%s', 'wb'), protocol=2)\n"
      "open('%s', 'w').write('vt 0 0\\nvt 1 0\\nvt 0 1\\nf 1/1 2/2 3/3\\n')\n",
      (dir / "bad.pkl").string(), (dir / "t.obj").string());
  {
    std::ofstream(dir / "make_bad.py") << script;
  }
  std::string log;
  ASSERT_EQ(RunPython(absl::StrFormat("\"%s\"", (dir / "make_bad.py").string()), dir / "make.log", &log), 0) << log;
  const int rc = RunPython(
      absl::StrFormat("\"%s/tools/flame_to_npz.py\" \"%s\" --uv \"%s\" --out \"%s\"", GAIA_SOURCE_DIR,
                      (dir / "bad.pkl").string(), (dir / "t.obj").string(), (dir / "out.npz").string()),
      dir / "convert.log", &log);
  ASSERT_TRUE(WIFEXITED(rc)) << log;
  EXPECT_EQ(WEXITSTATUS(rc), 2) << log;
  EXPECT_NE(log.find("shapedirs: shape (6, 3, 10), expected (6, 3, 400)"), std::string::npos) << log;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.npz"));
}

}  // namespace
}  // namespace gaia
