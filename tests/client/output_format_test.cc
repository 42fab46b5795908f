// The --format names: how each maps to the wire, to the files replay writes and to images.
#include "client/output_format.h"

#include <string>

#include "gtest/gtest.h"

namespace gaia::client {
namespace GAIA_TEST_FILE {

TEST(ClientOutputFormat, NamesMapToTheWireAndTheFiles) {
  for (const std::string& name : OutputFormatNames()) {
    absl::StatusOr<gaia::v1::OutputFormat> format = ParseOutputFormat(name);
    ASSERT_TRUE(format.ok()) << name;
    EXPECT_EQ(OutputFormatName(*format), name);
  }
  EXPECT_EQ(*ParseOutputFormat("gaussians-f32"), gaia::v1::GAUSSIANS_F32);
  EXPECT_EQ(*ParseOutputFormat("gaussians-q"), gaia::v1::GAUSSIANS_Q);
  EXPECT_FALSE(IsImageFormat(gaia::v1::GAUSSIANS_Q));
  EXPECT_EQ(*ParseOutputFormat("rig"), gaia::v1::RIG);
  EXPECT_FALSE(IsImageFormat(gaia::v1::RIG));
  EXPECT_EQ(FrameFileExtension(gaia::v1::RIG), ".bin");
  EXPECT_EQ(FrameFileExtension(gaia::v1::JPEG), ".jpg");
  EXPECT_EQ(FrameFileExtension(gaia::v1::PNG), ".png");
  EXPECT_EQ(FrameFileExtension(gaia::v1::GAUSSIANS_F16), ".bin");
  EXPECT_FALSE(IsImageFormat(gaia::v1::GAUSSIANS_F16));
  EXPECT_TRUE(IsImageFormat(gaia::v1::OUTPUT_FORMAT_UNSPECIFIED));
  EXPECT_EQ(ParseOutputFormat("webp").status().message(),
            "--format: expected one of jpeg, png, gaussians-f16, gaussians-f32, gaussians-q, rig, got 'webp'");
  const gaia::v1::OutputConfig output = MakeOutputConfig(gaia::v1::PNG, 384);
  EXPECT_EQ(output.format(), gaia::v1::PNG);
  EXPECT_EQ(output.width(), 384);
  EXPECT_EQ(output.height(), 384);
  EXPECT_EQ(output.jpeg_quality(), 90);
}

}  // namespace
}  // namespace gaia::client
