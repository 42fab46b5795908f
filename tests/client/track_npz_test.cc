// The .npz track reader and writer: round trip, a ZIP64 archive written by numpy's np.savez in
// the VHAP layout (with non-float members to skip), and errors naming the key and frame.
#include "client/track_npz.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia::client {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

FlameTrack SampleTrack() {
  FlameTrack track;
  track.has_eyelids = true;
  track.shape = {0.5f, -1.0f, 2.0f};
  for (int t = 0; t < 4; ++t) {
    FlameParams p;
    p.expr = {0.1f * t, -0.2f, 0.3f, 0.0f, 1.5f};
    p.eyelids = {0.25f * t, 0.5f};
    p.rotation = {0.01f * t, 0.02f, 0.03f};
    p.neck_pose = {0.0f, -0.1f * t, 0.0f};
    p.jaw_pose = {0.2f, 0.0f, 0.05f * t};
    p.eyes_pose = {1, 2, 3, 4, 5, static_cast<float>(t)};
    p.translation = {0.0f, 0.01f, -0.02f * t};
    track.frames.push_back(p);
  }
  return track;
}

void ExpectSameFrames(const FlameTrack& a, const FlameTrack& b) {
  ASSERT_EQ(a.num_frames(), b.num_frames());
  for (int t = 0; t < a.num_frames(); ++t) {
    SCOPED_TRACE(t);
    EXPECT_EQ(a.frames[t].expr, b.frames[t].expr);
    EXPECT_EQ(a.frames[t].eyelids, b.frames[t].eyelids);
    EXPECT_EQ(a.frames[t].rotation, b.frames[t].rotation);
    EXPECT_EQ(a.frames[t].neck_pose, b.frames[t].neck_pose);
    EXPECT_EQ(a.frames[t].jaw_pose, b.frames[t].jaw_pose);
    EXPECT_EQ(a.frames[t].eyes_pose, b.frames[t].eyes_pose);
    EXPECT_EQ(a.frames[t].translation, b.frames[t].translation);
  }
}

TEST(TrackNpz, RoundTripsThroughAFile) {
  const std::string path = (ScratchDir() / "track.npz").string();
  const FlameTrack track = SampleTrack();
  ASSERT_TRUE(WriteNpzTrack(path, track).ok());
  absl::StatusOr<FlameTrack> back = ReadNpzTrack(path);
  ASSERT_TRUE(back.ok()) << back.status();
  ExpectSameFrames(track, *back);
  EXPECT_EQ(back->shape, track.shape);
  EXPECT_TRUE(back->has_eyelids);
  EXPECT_TRUE(back->time_codes.empty());
}

TEST(TrackNpz, WithoutEyelidsTheyStayUndriven) {
  FlameTrack track = SampleTrack();
  track.has_eyelids = false;
  const Npz npz = TrackToNpz(track);
  EXPECT_FALSE(npz.Has("eyelids"));
  absl::StatusOr<FlameTrack> back = TrackFromNpz(npz);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_FALSE(back->has_eyelids);
  EXPECT_EQ(back->frames[3].eyelids, (std::array<float, 2>{0, 0}));
}

// np.savez (ZIP64 local headers) of a VHAP tracked_flame_params.npz: float32 and float64
// arrays, `timestep_id` strings and extra members that the reader skips, no eyelids.
TEST(TrackNpz, ReadsTheVhapLayoutWrittenByNumpy) {
  const std::string python = GAIA_PYTHON;
  ASSERT_EQ(std::system((python + " -c 'import numpy' >/dev/null 2>&1").c_str()), 0)
      << python << " cannot import numpy (deploy/install-deps.sh installs python3-numpy)";
  const std::filesystem::path dir = ScratchDir();
  {
    std::ofstream script(dir / "make.py");
    script << R"PY(
import sys
import numpy as np
T = 5
t = np.arange(T, dtype=np.float32)[:, None]
np.savez(sys.argv[1],
    expr=(np.arange(T * 100, dtype=np.float32).reshape(T, 100) * np.float32(0.001)),
    rotation=np.hstack([t * 0.1, t * 0, t * 0]).astype(np.float32),
    neck_pose=np.zeros((T, 3), np.float32),
    jaw_pose=np.hstack([t * 0.05, t * 0, t * 0]).astype(np.float64),
    eyes_pose=np.tile(np.float32([0.1, 0.2, 0, 0.1, 0.2, 0]), (T, 1)),
    translation=np.zeros((T, 3), np.float32),
    shape=np.linspace(-1, 1, 300).astype(np.float32),
    timestep_id=np.array(['%05d' % i for i in range(T)]),
    n_processed_frames=np.int64(T),
    image_size=np.array([512, 512]),
    dynamic_offset=np.zeros((T, 7, 3), np.float32))
)PY";
  }
  const std::string npz = (dir / "tracked_flame_params.npz").string();
  const std::string command = python + " '" + (dir / "make.py").string() + "' '" + npz + "'";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;

  absl::StatusOr<FlameTrack> track = ReadNpzTrack(npz);
  ASSERT_TRUE(track.ok()) << track.status();
  ASSERT_EQ(track->num_frames(), 5);
  EXPECT_EQ(track->expr_dim(), 100);
  EXPECT_FLOAT_EQ(track->frames[2].expr[7], 0.207f);
  EXPECT_FLOAT_EQ(track->frames[3].rotation[0], 0.3f);
  EXPECT_FLOAT_EQ(track->frames[4].jaw_pose[0], 0.2f);  // float64 in the file
  EXPECT_FLOAT_EQ(track->frames[1].eyes_pose[1], 0.2f);
  EXPECT_EQ(track->frames[1].translation, (std::array<float, 3>{0, 0, 0}));
  ASSERT_EQ(track->shape.size(), 300u);
  EXPECT_FLOAT_EQ(track->shape.front(), -1.0f);
  EXPECT_FALSE(track->has_eyelids);
}

TEST(TrackNpz, MissingPoseArraysAreZeroAndShapeMayBeARow) {
  Npz npz;
  const float expr[6] = {1, 2, 3, 4, 5, 6};
  npz.Set("expr", MakeNpy({2, 3}, expr));
  const float shape[4] = {1, 2, 3, 4};
  npz.Set("shape", MakeNpy({1, 4}, shape));
  absl::StatusOr<FlameTrack> track = TrackFromNpz(npz);
  ASSERT_TRUE(track.ok()) << track.status();
  EXPECT_EQ(track->frames[1].expr, (std::vector<float>{4, 5, 6}));
  EXPECT_EQ(track->frames[1].jaw_pose, (std::array<float, 3>{0, 0, 0}));
  EXPECT_EQ(track->shape, (std::vector<float>{1, 2, 3, 4}));
}

TEST(TrackNpz, ErrorsNameTheKeyAndFrame) {
  const float expr[6] = {1, 2, 3, 4, 5, 6};
  const float three_rows_of_3[9] = {};
  const float rows_of_4[8] = {};
  const int32_t ints[6] = {};
  float bad[6] = {0, 0, 0, 0, 0, 0};
  bad[4] = std::numeric_limits<float>::quiet_NaN();
  struct Case {
    const char* key;
    NpyArray array;
    const char* message;
  } cases[] = {
      {"neck_pose", MakeNpy({3, 3}, three_rows_of_3), "neck_pose: 3 frames, expr has 2"},
      {"rotation", MakeNpy({2, 4}, rows_of_4),
       "rotation: expected shape (T, 3) float32/float64, got (2, 4)"},
      {"jaw_pose", MakeNpy({2, 3}, ints), "jaw_pose: expected float32/float64, got int32"},
      {"translation", MakeNpy({2, 3}, bad), "frame 1: translation[1] is not finite"},
      {"shape", MakeNpy({2, 3}, expr), "shape: expected shape (S,) or (1, S), got (2, 3)"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.key);
    Npz npz;
    npz.Set("expr", MakeNpy({2, 3}, expr));
    npz.Set(c.key, c.array);
    const absl::Status status = TrackFromNpz(npz).status();
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(status.message()), HasSubstr(c.message));
  }
  Npz no_expr;
  no_expr.Set("rotation", MakeNpy({3, 3}, three_rows_of_3));
  EXPECT_THAT(std::string(TrackFromNpz(no_expr).status().message()),
              HasSubstr("missing key 'expr'"));
}

TEST(TrackNpz, FileErrorsNameThePath) {
  const std::filesystem::path dir = ScratchDir();
  Npz npz;
  const float rows[6] = {};
  npz.Set("expr", MakeNpy({2, 3}, rows));
  npz.Set("eyes_pose", MakeNpy({2, 3}, rows));
  const std::string path = (dir / "bad.npz").string();
  ASSERT_TRUE(WriteNpz(path, npz).ok());
  const absl::Status status = ReadNpzTrack(path).status();
  EXPECT_THAT(std::string(status.message()), HasSubstr("eyes_pose: expected shape (T, 6)"));
  EXPECT_THAT(std::string(status.message()), HasSubstr(path));
  EXPECT_EQ(ReadNpzTrack((dir / "missing.npz").string()).status().code(),
            absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace gaia::client
