// FlameParams ⇄ gaia.v1.FlameFrame (common/flame_frame.h): what a client sends, what the server
// takes back from it (every field, bit for bit), reuse of a stream's FlameParams, and the errors.
#include "common/flame_frame.h"

#include <array>
#include <vector>

#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

TEST(ClientFrameMessage, CarriesEveryFieldAndEyelidsOnlyWhenDriven) {
  FlameParams p;
  p.expr = {0.5f, 0.0f, 1.0f};
  p.eyelids = {1.0f, 0.5f};
  p.rotation = {0.1f, 0.2f, 0.3f};
  p.neck_pose = {0.0f, 0.1f, 0.0f};
  p.jaw_pose = {0.25f, 0.0f, 0.0f};
  p.eyes_pose = {1, 2, 3, 4, 5, 6};
  p.translation = {0.0f, 0.0f, 0.01f};
  const gaia::v1::FlameFrame frame = ToFlameFrame(p, 42, 1.68, /*with_eyelids=*/true);
  EXPECT_EQ(frame.sequence(), 42u);
  EXPECT_DOUBLE_EQ(frame.time_code(), 1.68);
  EXPECT_EQ(std::vector<float>(frame.expr().begin(), frame.expr().end()), p.expr);
  ASSERT_EQ(frame.eyelids_size(), 2);
  EXPECT_EQ(frame.eyelids(1), 0.5f);
  EXPECT_EQ(frame.rotation(2), 0.3f);
  EXPECT_EQ(frame.neck_pose(1), 0.1f);
  EXPECT_EQ(frame.jaw_pose(0), 0.25f);
  ASSERT_EQ(frame.eyes_pose_size(), 6);
  EXPECT_EQ(frame.eyes_pose(5), 6.0f);
  EXPECT_EQ(frame.translation(2), 0.01f);
  EXPECT_FALSE(frame.has_camera());
  EXPECT_EQ(ToFlameFrame(p, 0, 0, /*with_eyelids=*/false).eyelids_size(), 0);
}

TEST(FlameFrame, ParamsComeBackBitForBit) {
  FlameParams p;
  p.expr = {0.5f, -0.25f, 1.0f / 3.0f};
  p.eyelids = {1.0f, 0.5f};
  p.rotation = {0.1f, -0.2f, 0.3f};
  p.neck_pose = {0.0f, 0.1f, -0.05f};
  p.jaw_pose = {0.25f, 0.01f, 0.0f};
  p.eyes_pose = {0.1f, 0.2f, 0.0f, -0.1f, 0.2f, 0.0f};
  p.translation = {0.01f, -0.02f, 0.03f};
  const absl::StatusOr<FlameParams> back = ParamsFromFrame(ToFlameFrame(p, 7, 0.28, true), 3, "frame");
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->expr, p.expr);
  EXPECT_EQ(back->eyelids, p.eyelids);
  EXPECT_EQ(back->rotation, p.rotation);
  EXPECT_EQ(back->neck_pose, p.neck_pose);
  EXPECT_EQ(back->jaw_pose, p.jaw_pose);
  EXPECT_EQ(back->eyes_pose, p.eyes_pose);
  EXPECT_EQ(back->translation, p.translation);
  EXPECT_TRUE(back->shape.empty());
}

TEST(FlameFrame, AReusedParamsTakesOnlyTheNewFramesValues) {
  FlameParams p;
  p.expr = {1, 2, 3, 4};
  p.jaw_pose = {0.3f, 0, 0};
  FlameParams reused;
  ASSERT_TRUE(ParamsFromFrame(ToFlameFrame(p, 0, 0, true), 4, "frame", reused).ok());
  EXPECT_EQ(reused.jaw_pose[0], 0.3f);
  v1::FlameFrame next;
  next.add_expr(0.5f);
  ASSERT_TRUE(ParamsFromFrame(next, 4, "frame", reused).ok());
  EXPECT_EQ(reused.expr, std::vector<float>{0.5f});
  EXPECT_EQ(reused.jaw_pose, (std::array<float, 3>{}));  // an unset field is zero, not the last frame's
  EXPECT_EQ(reused.eyelids, (std::array<float, 2>{}));
}

TEST(FlameFrame, ErrorsNameTheFieldAndTheLimit) {
  v1::FlameFrame f;
  f.add_expr(1.0f);
  f.add_expr(2.0f);
  EXPECT_EQ(ParamsFromFrame(f, 1, "frame").status().message(), "frame.expr: 2 values, the stream declared expr_dim = 1");
  f.clear_expr();
  f.add_jaw_pose(0.1f);
  EXPECT_EQ(ParamsFromFrame(f, 1, "frame").status().message(), "frame.jaw_pose: 1 values, expected 0 or 3");
  f.clear_jaw_pose();
  for (int i = 0; i < 3; ++i) f.add_translation(i == 1 ? 2000.0f : 0.0f);
  const absl::Status s = ParamsFromFrame(f, 1, "config").status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message(), "config.translation[1]: must be finite with |value| ≤ 1000");
}

}  // namespace
}  // namespace gaia
