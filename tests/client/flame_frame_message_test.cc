// FlameParams on the wire, and the --format names.
#include "client/flame_frame_message.h"

#include "client/output_format.h"
#include "gtest/gtest.h"

namespace gaia::client {
namespace {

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

TEST(ClientOutputFormat, NamesMapToTheWireAndTheFiles) {
  for (const std::string& name : OutputFormatNames()) {
    absl::StatusOr<gaia::v1::OutputFormat> format = ParseOutputFormat(name);
    ASSERT_TRUE(format.ok()) << name;
    EXPECT_EQ(OutputFormatName(*format), name);
  }
  EXPECT_EQ(*ParseOutputFormat("gaussians-f32"), gaia::v1::GAUSSIANS_F32);
  EXPECT_EQ(FrameFileExtension(gaia::v1::JPEG), ".jpg");
  EXPECT_EQ(FrameFileExtension(gaia::v1::PNG), ".png");
  EXPECT_EQ(FrameFileExtension(gaia::v1::GAUSSIANS_F16), ".bin");
  EXPECT_FALSE(IsImageFormat(gaia::v1::GAUSSIANS_F16));
  EXPECT_TRUE(IsImageFormat(gaia::v1::OUTPUT_FORMAT_UNSPECIFIED));
  EXPECT_EQ(ParseOutputFormat("webp").status().message(),
            "--format: expected one of jpeg, png, gaussians-f16, gaussians-f32, got 'webp'");
  const gaia::v1::OutputConfig output = MakeOutputConfig(gaia::v1::PNG, 384);
  EXPECT_EQ(output.format(), gaia::v1::PNG);
  EXPECT_EQ(output.width(), 384);
  EXPECT_EQ(output.height(), 384);
  EXPECT_EQ(output.jpeg_quality(), 90);
}

}  // namespace
}  // namespace gaia::client
