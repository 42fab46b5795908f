#include "core/head/flame_params_json.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

TEST(FlameParamsJson, ParsesEveryKeyAndLeavesMissingOnesZero) {
  auto p = ParseFlameParamsJson(R"({"shape": [1, 2], "expr": [0.5], "eyelids": [1, 0.25],
      "rotation": [0.1, 0.2, 0.3], "jaw_pose": [[0.3, 0, 0]], "eyes_pose": [1,2,3,4,5,6],
      "translation": [0, 0, 1.5]})");
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->shape, (std::vector<float>{1, 2}));
  EXPECT_EQ(p->expr, (std::vector<float>{0.5f}));
  EXPECT_EQ(p->eyelids, (std::array<float, 2>{1, 0.25f}));
  EXPECT_EQ(p->rotation, (std::array<float, 3>{0.1f, 0.2f, 0.3f}));
  EXPECT_EQ(p->jaw_pose, (std::array<float, 3>{0.3f, 0, 0}));  // VHAP (1, 3) row accepted
  EXPECT_EQ(p->eyes_pose[5], 6.0f);
  EXPECT_EQ(p->neck_pose, (std::array<float, 3>{0, 0, 0}));
  EXPECT_EQ(p->translation[2], 1.5f);
}

TEST(FlameParamsJson, RejectsBadInputNamingTheField) {
  struct Case {
    const char* json;
    const char* message;
  } cases[] = {
      {R"({"jaw": [0.3, 0, 0]})", "unknown key 'jaw'"},
      {R"({"eyes_pose": [0, 0, 0]})", "eyes_pose: expected 6 numbers, got 3"},
      {R"({"rotation": [0, "x", 0]})", "rotation[1]: not a number"},
      {R"({"expr": [1e999]})", "number overflow"},
      {R"({"expr": [1e39]})", "expr[0]: not a finite float"},
      {R"({"shape": 3})", "shape: expected an array of numbers"},
      {R"([1, 2])", "expected a JSON object"},
      {R"({"expr": [1,)", "malformed JSON"},
  };
  for (const Case& c : cases) {
    auto p = ParseFlameParamsJson(c.json);
    ASSERT_FALSE(p.ok()) << c.json;
    EXPECT_EQ(p.status().code(), absl::StatusCode::kInvalidArgument) << c.json;
    EXPECT_THAT(p.status().message(), HasSubstr(c.message)) << c.json;
  }
}

TEST(FlameParamsJson, MissingFileIsNotFound) {
  EXPECT_EQ(ReadFlameParamsJson("/nonexistent/params.json").status().code(), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace gaia
