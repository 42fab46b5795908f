// FlameTrack: reading by extension, padding expr to the model's dimension (and rejecting longer
// ones), and the time codes of a looped replay.
#include "client/track_file.h"

#include <filesystem>
#include <fstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia::client {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

FlameTrack TrackWithExpr(int frames, int expr_dim) {
  FlameTrack track;
  for (int t = 0; t < frames; ++t) {
    FlameParams p;
    p.expr.assign(expr_dim, 0.5f);
    track.frames.push_back(p);
  }
  return track;
}

TEST(TrackFormat, IsChosenByTheExtension) {
  const std::filesystem::path dir = ScratchDir();
  std::ofstream(dir / "a.JSONL") << "{\"expr\": [1]}\n{\"expr\": [2]}\n";
  std::ofstream(dir / "b.csv") << "expr_0\n1\n2\n3\n";
  std::ofstream(dir / "c.txt") << "expr_0\n1\n";
  std::ofstream(dir / "empty.csv") << "expr_0\n";

  absl::StatusOr<FlameTrack> jsonl = ReadFlameTrack((dir / "a.JSONL").string());
  ASSERT_TRUE(jsonl.ok()) << jsonl.status();
  EXPECT_EQ(jsonl->num_frames(), 2);
  absl::StatusOr<FlameTrack> csv = ReadFlameTrack((dir / "b.csv").string());
  ASSERT_TRUE(csv.ok()) << csv.status();
  EXPECT_EQ(csv->num_frames(), 3);

  EXPECT_THAT(std::string(ReadFlameTrack((dir / "c.txt").string()).status().message()),
              HasSubstr("unknown track format '.txt' (expected .npz, .jsonl or .csv)"));
  EXPECT_THAT(std::string(ReadFlameTrack((dir / "empty.csv").string()).status().message()),
              HasSubstr("the track has no frames"));
  EXPECT_EQ(ReadFlameTrack((dir / "none.jsonl").string()).status().code(),
            absl::StatusCode::kNotFound);
}

TEST(TrackExpr, IsPaddedWithZerosToTheModelDimension) {
  FlameTrack track = TrackWithExpr(3, 50);  // an EMOCA/SMIRK-sized ψ
  ASSERT_TRUE(PadTrackExpr(track, 100).ok());
  EXPECT_EQ(track.expr_dim(), 100);
  for (const FlameParams& frame : track.frames) {
    ASSERT_EQ(frame.expr.size(), 100u);
    EXPECT_EQ(frame.expr[49], 0.5f);
    EXPECT_EQ(frame.expr[50], 0.0f);
    EXPECT_EQ(frame.expr[99], 0.0f);
  }
}

TEST(TrackExpr, LongerThanTheModelIsRejectedNamingBothNumbers) {
  FlameTrack track = TrackWithExpr(2, 120);
  const absl::Status status = PadTrackExpr(track, 100);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(status.message(), "expr: the track has 120 components, the model at most 100");
}

TEST(TrackTime, CountsFramesAtTheRateWithoutTimeCodes) {
  const FlameTrack track = TrackWithExpr(10, 1);
  EXPECT_DOUBLE_EQ(TrackFrameRate(track, 30), 30);
  EXPECT_DOUBLE_EQ(TrackFrameRate(track, 0), 25);  // unpaced
  EXPECT_DOUBLE_EQ(TrackTimeCode(track, 40, 0), 1.6);
  EXPECT_DOUBLE_EQ(TrackTimeCode(track, 15, 30), 0.5);
}

TEST(TrackTime, FollowsTheTrackAndShiftsWholeLengthsWhenLooping) {
  FlameTrack track = TrackWithExpr(4, 1);
  track.time_codes = {10.0, 10.5, 11.0, 11.5};
  EXPECT_DOUBLE_EQ(TrackFrameRate(track, 25), 2);  // the track's own rate wins
  EXPECT_DOUBLE_EQ(TrackTimeCode(track, 2, 25), 11.0);
  EXPECT_DOUBLE_EQ(TrackTimeCode(track, 4, 25), 12.0);  // second pass: + 4 frames at 2 fps
  EXPECT_DOUBLE_EQ(TrackTimeCode(track, 11, 25), 15.5);
}

}  // namespace
}  // namespace gaia::client
