// The .jsonl track reader: keys, blank lines, time codes, expr lengths, and errors naming the
// line and the key.
#include "client/track_jsonl.h"

#include <filesystem>
#include <fstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia::client {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

TEST(TrackJsonl, ReadsEveryKeySkippingBlankLines) {
  absl::StatusOr<FlameTrack> track = ParseJsonlTrack(
      "{\"expr\": [0.5, 1], \"jaw_pose\": [0.2, 0, 0], \"time_code\": 0.5, \"shape\": [1, 2]}\n"
      "\n"
      "  \r\n"
      "{\"expr\": [0.25], \"eyelids\": [1, 0.5], \"rotation\": [0, 0.3, 0], \"neck_pose\": [0.1, "
      "0, "
      "0], \"eyes_pose\": [1, 2, 3, 4, 5, 6], \"translation\": [0, 0, 0.01], \"time_code\": "
      "0.54}\r\n");
  ASSERT_TRUE(track.ok()) << track.status();
  ASSERT_EQ(track->num_frames(), 2);
  EXPECT_EQ(track->frames[0].expr, (std::vector<float>{0.5f, 1.0f}));
  EXPECT_EQ(track->frames[1].expr, (std::vector<float>{0.25f, 0.0f}));  // padded to the longest
  EXPECT_EQ(track->frames[0].jaw_pose, (std::array<float, 3>{0.2f, 0, 0}));
  EXPECT_EQ(track->frames[0].rotation, (std::array<float, 3>{0, 0, 0}));  // missing: zero
  EXPECT_EQ(track->frames[1].eyelids, (std::array<float, 2>{1.0f, 0.5f}));
  EXPECT_EQ(track->frames[1].rotation[1], 0.3f);
  EXPECT_EQ(track->frames[1].neck_pose[0], 0.1f);
  EXPECT_EQ(track->frames[1].eyes_pose[5], 6.0f);
  EXPECT_EQ(track->frames[1].translation[2], 0.01f);
  EXPECT_EQ(track->shape, (std::vector<float>{1, 2}));
  EXPECT_EQ(track->time_codes, (std::vector<double>{0.5, 0.54}));
  EXPECT_TRUE(track->has_eyelids);
}

TEST(TrackJsonl, ErrorsNameTheLineAndTheKey) {
  struct Case {
    const char* text;
    const char* message;
  } cases[] = {
      {"{}\n{\"jaw_pose\": [0.2, 0]}\n", "line 2 (frame 1): jaw_pose: expected 3 numbers, got 2"},
      {"{\"jaw\": [0.2, 0, 0]}", "line 1 (frame 0): unknown key 'jaw'"},
      {"{}\n\n{\"expr\": [0, 1e39]}", "line 3 (frame 1): expr[1] is not a finite float32"},
      {"{\"expr\": [0, \"x\"]}", "line 1 (frame 0): expr[1] is not a number"},
      {"{\"expr\": 3}", "line 1 (frame 0): expr: expected an array of numbers"},
      {"{\"expr\": [1,", "line 1 (frame 0): malformed JSON"},
      {"[1, 2]", "line 1 (frame 0): expected a JSON object"},
      {"{}\n{\"shape\": [1]}", "line 2 (frame 1): shape: only the first frame may carry"},
      {"{\"time_code\": 0}\n{}", "line 2 (frame 1): time_code: give it on every frame or on none"},
      {"{}\n{\"time_code\": 0}", "line 2 (frame 1): time_code: give it on every frame or on none"},
      {"{\"time_code\": \"now\"}", "line 1 (frame 0): time_code is not a number"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const absl::Status status = ParseJsonlTrack(c.text).status();
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(status.message()), HasSubstr(c.message));
  }
}

TEST(TrackJsonl, FileErrorsNameThePath) {
  const std::string path = (ScratchDir() / "take.jsonl").string();
  std::ofstream(path) << "{\"rotation\": [1]}\n";
  const absl::Status status = ReadJsonlTrack(path).status();
  EXPECT_THAT(std::string(status.message()), HasSubstr("line 1 (frame 0): rotation"));
  EXPECT_THAT(std::string(status.message()), HasSubstr(path));
}

}  // namespace
}  // namespace gaia::client
