#include "core/head/flame_params.h"

#include <cmath>
#include <limits>

#include "core/head/head_model.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

HeadModel DimsOnly() {
  HeadModel m;
  m.n_shape = 300;
  m.n_expr = 100;
  return m;
}

TEST(ValidateFlameParams, AcceptsZeroAndPaddedParams) {
  FlameParams p;
  EXPECT_TRUE(ValidateFlameParams(p, DimsOnly()).ok());
  p.expr.assign(50, 0.5f);
  p.shape.assign(300, -1.0f);
  EXPECT_TRUE(ValidateFlameParams(p, DimsOnly()).ok());
}

TEST(ValidateFlameParams, RejectsTooManyComponentsNamingTheLimit) {
  FlameParams p;
  p.expr.assign(101, 0.0f);
  const absl::Status s = ValidateFlameParams(p, DimsOnly());
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("expr: 101 values, the model has at most 100"));
  p.expr.clear();
  p.shape.assign(301, 0.0f);
  EXPECT_THAT(ValidateFlameParams(p, DimsOnly()).message(), HasSubstr("shape: 301"));
}

TEST(ValidateFlameParams, RejectsNonFiniteNamingFieldAndIndex) {
  FlameParams p;
  p.jaw_pose[1] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THAT(ValidateFlameParams(p, DimsOnly()).message(), HasSubstr("jaw_pose[1]: not finite"));
  p = FlameParams();
  p.eyes_pose[5] = std::numeric_limits<float>::infinity();
  EXPECT_THAT(ValidateFlameParams(p, DimsOnly()).message(), HasSubstr("eyes_pose[5]"));
}

TEST(ValidateFlameParams, RejectsOutOfRangeNamingTheLimit) {
  FlameParams p;
  p.translation[2] = 5000.0f;
  EXPECT_THAT(ValidateFlameParams(p, DimsOnly()).message(),
              HasSubstr("translation[2]: 5000 is outside [-1000, 1000]"));
  p = FlameParams();
  p.rotation[0] = -101.0f;
  EXPECT_THAT(ValidateFlameParams(p, DimsOnly()).message(), HasSubstr("rotation[0]"));
}

}  // namespace
}  // namespace gaia
