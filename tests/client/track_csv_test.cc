// The .csv track reader: header columns in any order, missing fields zero, and errors naming
// the line and the column.
#include "client/track_csv.h"

#include <fstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia::client {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

TEST(TrackCsv, ReadsColumnsInAnyOrder) {
  absl::StatusOr<FlameTrack> track = ParseCsvTrack(
      "\xEF\xBB\xBFtime_code, "
      "expr_1,expr_0,jaw_pose_0,jaw_pose_1,jaw_pose_2,eyelids_0,eyelids_1\r\n"
      "0.0,0.5,0.25,0.2,0,0,1,0\r\n"
      "\n"
      "0.04, 1e-1 ,-1,0.1,0,0,0,0.5\n");
  ASSERT_TRUE(track.ok()) << track.status();
  ASSERT_EQ(track->num_frames(), 2);
  EXPECT_EQ(track->frames[0].expr, (std::vector<float>{0.25f, 0.5f}));
  EXPECT_EQ(track->frames[1].expr, (std::vector<float>{-1.0f, 0.1f}));
  EXPECT_EQ(track->frames[0].jaw_pose, (std::array<float, 3>{0.2f, 0, 0}));
  EXPECT_EQ(track->frames[1].eyelids, (std::array<float, 2>{0, 0.5f}));
  EXPECT_EQ(track->frames[1].eyes_pose, (std::array<float, 6>{}));  // absent: zero
  EXPECT_EQ(track->time_codes, (std::vector<double>{0.0, 0.04}));
  EXPECT_TRUE(track->has_eyelids);
  EXPECT_TRUE(track->shape.empty());
}

TEST(TrackCsv, EveryPoseFieldHasItsColumns) {
  absl::StatusOr<FlameTrack> track = ParseCsvTrack(
      "rotation_0,rotation_1,rotation_2,neck_pose_0,neck_pose_1,neck_pose_2,eyes_pose_0,"
      "eyes_pose_1,eyes_pose_2,eyes_pose_3,eyes_pose_4,eyes_pose_5,translation_0,translation_1,"
      "translation_2\n"
      "1,2,3,4,5,6,7,8,9,10,11,12,13,14,15\n");
  ASSERT_TRUE(track.ok()) << track.status();
  const FlameParams& f = track->frames[0];
  EXPECT_EQ(f.rotation, (std::array<float, 3>{1, 2, 3}));
  EXPECT_EQ(f.neck_pose, (std::array<float, 3>{4, 5, 6}));
  EXPECT_EQ(f.eyes_pose, (std::array<float, 6>{7, 8, 9, 10, 11, 12}));
  EXPECT_EQ(f.translation, (std::array<float, 3>{13, 14, 15}));
  EXPECT_TRUE(f.expr.empty());
  EXPECT_FALSE(track->has_eyelids);
  EXPECT_TRUE(track->time_codes.empty());
}

TEST(TrackCsv, ErrorsNameTheLineAndTheColumn) {
  struct Case {
    const char* text;
    const char* message;
  } cases[] = {
      {"expr_0,jaw_0\n", "line 1: unknown column 'jaw_0'"},
      {"expr_0,eyes_pose_6\n", "line 1: unknown column 'eyes_pose_6'"},
      {"rotation_0,rotation_1\n", "line 1: rotation_2 missing"},
      {"expr_0,expr_2\n", "line 1: expr_1 missing"},
      {"expr_0,expr_0\n", "line 1: column 'expr_0' appears twice"},
      // Found by fuzz_track_csv: expr_80000000 made the header check list 80M missing columns.
      {"expr_80000000\n", "line 1: column 'expr_80000000': expression index 80000000, the limit is 99"},
      {"expr_100\n", "line 1: column 'expr_100': expression index 100, the limit is 99"},
      {"expr_0,expr_1\n1,2\n\n1\n", "line 4 (frame 1): expected 2 fields, got 1"},
      {"expr_0,jaw_pose_0,jaw_pose_1,jaw_pose_2\n1,0,x,0\n",
       "line 2 (frame 0): jaw_pose_1: 'x' is not a number"},
      {"expr_0,jaw_pose_0,jaw_pose_1,jaw_pose_2\n1,0,nan,0\n",
       "line 2 (frame 0): jaw_pose_1 is not finite"},
      {"expr_0\n1e39\n", "line 2 (frame 0): expr_0 is not finite"},
      {"time_code,expr_0\ninf,1\n", "line 2 (frame 0): time_code is not finite"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const absl::Status status = ParseCsvTrack(c.text).status();
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(status.message()), HasSubstr(c.message));
  }
}

TEST(TrackCsv, FileErrorsNameThePath) {
  const std::string path = (ScratchDir() / "take.csv").string();
  std::ofstream(path) << "expr_0,neck\n";
  const absl::Status status = ReadCsvTrack(path).status();
  EXPECT_THAT(std::string(status.message()), HasSubstr("unknown column 'neck'"));
  EXPECT_THAT(std::string(status.message()), HasSubstr(path));
}

}  // namespace
}  // namespace gaia::client
