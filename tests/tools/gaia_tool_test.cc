// Runs the real gaia-tool binary: `mesh` writes the posed head as OBJ (checked against LBS
// and re-parsed), `contact-sheet` writes a PNG, and bad input fails with a clear message.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/head/lbs.h"
#include "core/head/procedural_head.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"
#include "tools/image_io.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;


std::string TmpDir() {
  const std::string dir = std::string(GAIA_TEST_TMPDIR) + "/gaia_tool";
  std::filesystem::create_directories(dir);
  return dir;
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = TmpDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

struct Obj {
  Points3f v;
  int vt = 0, f = 0;
};

Obj ReadObj(const std::string& path) {
  std::ifstream in(path);
  std::vector<Vec3f> v;
  Obj obj;
  std::string line, tag;
  bool seen_vt = false, seen_f = false;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    s >> tag;
    if (tag == "v") {
      EXPECT_FALSE(seen_vt || seen_f) << "v lines must come first";
      Vec3f p;
      s >> p.x() >> p.y() >> p.z();
      v.push_back(p);
    } else if (tag == "vt") {
      EXPECT_FALSE(seen_f);
      seen_vt = true;
      ++obj.vt;
    } else if (tag == "f") {
      seen_f = true;
      ++obj.f;
    }
  }
  obj.v.resize(static_cast<int>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) obj.v.row(static_cast<int>(i)) = v[i].transpose();
  return obj;
}

TEST(GaiaTool, MeshWritesThePosedHeadInModelOrder) {
  const std::string params = WriteFile("open.json", R"({"jaw_pose": [0.25, 0, 0], "expr": [0, 1.2],
      "eyelids": [0.5, 0.5], "neck_pose": [0, 0.3, 0], "translation": [0.01, 0, 0.02]})");
  const std::string out = TmpDir() + "/open.obj";
  const CommandResult r = RunTool("mesh --head-model procedural --params " + params + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Obj obj = ReadObj(out);
  const HeadModel& head = ProceduralHead();
  ASSERT_EQ(obj.v.rows(), head.num_vertices());
  EXPECT_EQ(obj.vt, head.uv.rows());
  EXPECT_EQ(obj.f, head.num_faces());
  FlameParams p;
  p.jaw_pose = {0.25f, 0, 0};
  p.expr = {0, 1.2f};
  p.eyelids = {0.5f, 0.5f};
  p.neck_pose = {0, 0.3f, 0};
  p.translation = {0.01f, 0, 0.02f};
  LbsEngine lbs(head);
  PosedHead posed;
  lbs.Pose(p, posed);
  // Full float precision: the text parses back to the same floats.
  EXPECT_EQ((obj.v - posed.vertices).cwiseAbs().maxCoeff(), 0.0f);
}

TEST(GaiaTool, MeshRejectsBadParams) {
  const std::string out = TmpDir() + "/bad.obj";
  struct Case {
    const char* json;
    const char* message;
  } cases[] = {
      {R"({"jaw": [0.3, 0, 0]})", "unknown key 'jaw'"},
      {R"({"eyes_pose": [0.1]})", "eyes_pose: expected 6 numbers, got 1"},
      {R"({"expr": [1e39]})", "expr[0]: not a finite float"},
  };
  std::string too_long = R"({"expr": [0)";
  for (int i = 0; i < 100; ++i) too_long += ",0";
  too_long += "]}";
  for (const Case& c : cases) {
    const CommandResult r = RunTool("mesh --params " + WriteFile("bad.json", c.json) + " --out " + out);
    EXPECT_EQ(r.exit_code, 2) << c.json;
    EXPECT_THAT(r.output, HasSubstr(c.message)) << c.json;
  }
  const CommandResult long_expr = RunTool("mesh --params " + WriteFile("long.json", too_long) + " --out " + out);
  EXPECT_EQ(long_expr.exit_code, 2);
  EXPECT_THAT(long_expr.output, HasSubstr("expr: 101 values, the model has at most 100"));
  EXPECT_FALSE(std::filesystem::exists(out));
  const CommandResult missing = RunTool("mesh --head-model /nonexistent/head.npz --params " +
                                 WriteFile("ok.json", "{}") + " --out " + out);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.output, HasSubstr("/nonexistent/head.npz"));
  EXPECT_THAT(RunTool("frobnicate").output, HasSubstr("unknown command 'frobnicate'"));
}

TEST(GaiaTool, ContactSheetWritesAThreeByThreeGrid) {
  const std::string out = TmpDir() + "/sheet.png";
  const CommandResult r = RunTool("contact-sheet --size 64 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto image = ReadImage(out);
  ASSERT_TRUE(image.ok()) << image.status();
  EXPECT_EQ(image->width, 3 * 64 + 4 * 4);
  EXPECT_EQ(image->height, 3 * 64 + 4 * 4);
}

}  // namespace
}  // namespace gaia
