// GaussianCloud: SetRotation's normalization and ValidateGaussianCloud's checks, each error
// naming the field and the index.
#include "core/render/gaussian_cloud.h"

#include <cmath>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

GaussianCloud ValidCloud(int n, int degree) {
  GaussianCloud cloud(n, degree);
  for (int i = 0; i < n; ++i) {
    cloud.SetPosition(i, Vec3f(0.1f * i, 0, 3));
    cloud.SetScale(i, Vec3f(0.1f, 0.2f, 0.3f));
    cloud.SetRotation(i, Eigen::Vector4f(1, 0.1f * i, 0, 0));
    cloud.opacities[i] = 0.5f;
  }
  return cloud;
}

TEST(GaussianCloud, ResizeGivesConsistentArrays) {
  const GaussianCloud cloud(5, 2);
  EXPECT_EQ(cloud.size(), 5);
  EXPECT_EQ(cloud.sh_coefficients(), 9);
  EXPECT_EQ(cloud.positions.size(), 15u);
  EXPECT_EQ(cloud.rotations.size(), 20u);
  EXPECT_EQ(cloud.sh.size(), 5u * 9 * 3);
  EXPECT_EQ(cloud.sh_of(2) - cloud.sh_of(0), 2 * 27);
}

TEST(GaussianCloud, SetRotationNormalizes) {
  GaussianCloud cloud(3, 0);
  cloud.SetRotation(0, Eigen::Vector4f(2, 0, 0, 0));
  cloud.SetRotation(1, Eigen::Vector4f(1, 1, 1, 1));
  cloud.SetRotation(2, Eigen::Vector4f(0, 0, 0, -3));
  const float expected[12] = {1, 0, 0, 0, 0.5f, 0.5f, 0.5f, 0.5f, 0, 0, 0, -1};
  for (int j = 0; j < 12; ++j) EXPECT_FLOAT_EQ(cloud.rotations[j], expected[j]) << j;
}

TEST(GaussianCloud, SetRotationOfZeroOrNanIsTheIdentity) {
  GaussianCloud cloud(2, 0);
  cloud.SetRotation(0, Eigen::Vector4f::Zero());
  cloud.SetRotation(1, Eigen::Vector4f(NAN, 1, 0, 0));
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(cloud.rotations[4 * i], 1.0f);
    EXPECT_EQ(cloud.rotations[4 * i + 1], 0.0f);
    EXPECT_EQ(cloud.rotations[4 * i + 2], 0.0f);
    EXPECT_EQ(cloud.rotations[4 * i + 3], 0.0f);
  }
}

TEST(GaussianCloud, ValidAndEmptyCloudsPass) {
  for (int degree = 0; degree <= kMaxShDegree; ++degree) {
    EXPECT_TRUE(ValidateGaussianCloud(ValidCloud(4, degree)).ok());
  }
  EXPECT_TRUE(ValidateGaussianCloud(GaussianCloud()).ok());
  GaussianCloud edge = ValidCloud(2, 0);
  edge.opacities = {0.0f, 1.0f};
  edge.SetScale(0, Vec3f::Zero());
  EXPECT_TRUE(ValidateGaussianCloud(edge).ok());
}

TEST(GaussianCloud, ValidateNamesTheFieldAndIndex) {
  struct Case {
    void (*mutate)(GaussianCloud&);
    const char* message;
  } cases[] = {
      {[](GaussianCloud& c) { c.sh_degree = 4; }, "sh_degree 4 is outside [0, 3]"},
      {[](GaussianCloud& c) { c.sh_degree = -1; }, "sh_degree -1 is outside [0, 3]"},
      {[](GaussianCloud& c) { c.positions.pop_back(); }, "positions has 8 floats, expected 9"},
      {[](GaussianCloud& c) { c.scales.push_back(1); }, "scales has 10 floats, expected 9"},
      {[](GaussianCloud& c) { c.rotations.resize(4); }, "rotations has 4 floats, expected 12"},
      {[](GaussianCloud& c) { c.sh.resize(3); }, "sh has 3 floats, expected 36"},
      {[](GaussianCloud& c) { c.positions[4] = NAN; },
       "positions[4] (Gaussian 1, component 1) = nan is not finite"},
      {[](GaussianCloud& c) { c.scales[8] = INFINITY; }, "scales[8] (Gaussian 2, component 2)"},
      {[](GaussianCloud& c) { c.sh[13] = NAN; }, "sh[13] (Gaussian 1, component 1)"},
      {[](GaussianCloud& c) { c.opacities[2] = NAN; }, "opacities[2] (Gaussian 2"},
      {[](GaussianCloud& c) { c.scales[5] = -0.5f; },
       "scales[5] (Gaussian 1, axis 2) = -0.5 is negative"},
      {[](GaussianCloud& c) { c.opacities[1] = 1.5f; }, "opacities[1] = 1.5 is outside [0, 1]"},
      {[](GaussianCloud& c) { c.opacities[0] = -0.01f; }, "opacities[0] = -0.01 is outside"},
      {[](GaussianCloud& c) { c.rotations[8] = 1.01f; }, "rotations[2]"},
      {[](GaussianCloud& c) { c.rotations.assign(12, 0.0f); }, "has length 0"},
  };
  for (const Case& c : cases) {
    GaussianCloud cloud = ValidCloud(3, 1);
    c.mutate(cloud);
    const absl::Status status = ValidateGaussianCloud(cloud);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.message;
    EXPECT_THAT(std::string(status.message()), HasSubstr(c.message));
  }
}

TEST(GaussianCloud, RotationToleranceIsOneInAThousand) {
  GaussianCloud cloud = ValidCloud(1, 0);
  cloud.rotations = {1.0009f, 0, 0, 0};
  EXPECT_TRUE(ValidateGaussianCloud(cloud).ok());
  cloud.rotations = {0.9985f, 0, 0, 0};
  EXPECT_FALSE(ValidateGaussianCloud(cloud).ok());
}

}  // namespace
}  // namespace gaia
