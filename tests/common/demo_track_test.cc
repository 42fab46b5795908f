// make-demo-track's generated track: its shape and what it animates (talking jaw with mouth
// open, blinks, smile and brow phases, gaze, a head turn).
#include "common/demo_track.h"

#include <algorithm>
#include <cmath>

#include "client/track_npz.h"
#include "core/head/procedural_head.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia::client {
namespace GAIA_TEST_FILE {

// Frames where both eyelids start closing past half way, as (first frame of each closure).
std::vector<int> BlinkStarts(const FlameTrack& track) {
  std::vector<int> starts;
  bool closed = false;
  for (int t = 0; t < track.num_frames(); ++t) {
    const bool now = track.frames[t].eyelids[0] > 0.5f && track.frames[t].eyelids[1] > 0.5f;
    if (now && !closed) starts.push_back(t);
    closed = now;
  }
  return starts;
}

float MaxOf(const FlameTrack& track, float (*value)(const FlameParams&)) {
  float best = -1e9f;
  for (const FlameParams& f : track.frames) best = std::max(best, value(f));
  return best;
}

float MinOf(const FlameTrack& track, float (*value)(const FlameParams&)) {
  float best = 1e9f;
  for (const FlameParams& f : track.frames) best = std::min(best, value(f));
  return best;
}

TEST(ClientDemoTrack, HasTheTrackShape) {
  const FlameTrack track = MakeDemoTrack(6, 25);
  EXPECT_EQ(track.num_frames(), 150);
  EXPECT_EQ(track.expr_dim(), kDemoExprDim);
  EXPECT_TRUE(track.has_eyelids);
  EXPECT_TRUE(track.shape.empty());
  EXPECT_EQ(MakeDemoTrack(2, 30).num_frames(), 60);
  for (const FlameParams& f : track.frames) {
    EXPECT_EQ(f.translation, (std::array<float, 3>{0, 0, 0}));
    for (float v : f.neck_pose) EXPECT_LE(std::abs(v), 0.1f);
  }
}

TEST(ClientDemoTrack, TalksBlinksSmilesRaisesBrowsLooksAroundAndTurns) {
  const FlameTrack track = MakeDemoTrack(6, 25);
  // The jaw opens and closes many times within [0, 0.25], with ψ0 mouth_open.
  EXPECT_GE(MinOf(track, [](const FlameParams& f) { return f.jaw_pose[0]; }), 0.0f);
  EXPECT_NEAR(MaxOf(track, [](const FlameParams& f) { return f.jaw_pose[0]; }), 0.25f, 0.01f);
  int openings = 0;
  for (int t = 1; t < track.num_frames(); ++t) {
    openings += track.frames[t - 1].jaw_pose[0] < 0.1f && track.frames[t].jaw_pose[0] >= 0.1f;
  }
  EXPECT_GE(openings, 10);
  EXPECT_GT(MaxOf(track, [](const FlameParams& f) { return f.expr[kExprMouthOpen]; }), 0.5f);

  // Short closures about every 2 s: one per 2 s window, each lasting at most 0.25 s.
  const std::vector<int> blinks = BlinkStarts(track);
  ASSERT_EQ(blinks.size(), 3u);
  for (size_t i = 1; i < blinks.size(); ++i) {
    EXPECT_NEAR((blinks[i] - blinks[i - 1]) / 25.0, 2.0, 0.6);
  }
  int closed_frames = 0;
  for (const FlameParams& f : track.frames) closed_frames += f.eyelids[0] > 0.5f;
  EXPECT_LE(closed_frames, 3 * 6);
  EXPECT_GT(MaxOf(track, [](const FlameParams& f) { return f.eyelids[0]; }), 0.95f);

  EXPECT_GT(MaxOf(track, [](const FlameParams& f) { return f.expr[kExprSmile]; }), 0.95f);
  EXPECT_GT(MaxOf(track, [](const FlameParams& f) { return f.expr[kExprBrowRaise]; }), 0.95f);
  EXPECT_EQ(track.frames[0].expr[kExprSmile], 0.0f);  // phases, not constants
  EXPECT_EQ(track.frames.back().expr[kExprBrowRaise], 0.0f);

  // Gaze wanders in yaw and pitch, both eyes together.
  EXPECT_GT(MaxOf(track, [](const FlameParams& f) { return f.eyes_pose[1]; }), 0.15f);
  EXPECT_LT(MinOf(track, [](const FlameParams& f) { return f.eyes_pose[1]; }), -0.15f);
  EXPECT_GT(MaxOf(track, [](const FlameParams& f) { return std::abs(f.eyes_pose[0]); }), 0.03f);
  for (const FlameParams& f : track.frames) EXPECT_EQ(f.eyes_pose[1], f.eyes_pose[4]);

  // The head turns to about +0.4 and −0.4 rad about y.
  EXPECT_NEAR(MaxOf(track, [](const FlameParams& f) { return f.rotation[1]; }), 0.4f, 0.01f);
  EXPECT_NEAR(MinOf(track, [](const FlameParams& f) { return f.rotation[1]; }), -0.4f, 0.01f);
}

TEST(ClientDemoTrack, WritesAFloat32NpzThatReadsBack) {
  const std::string path = (ScratchDir() / "demo.npz").string();
  const FlameTrack track = MakeDemoTrack(1, 25);
  ASSERT_TRUE(WriteNpzTrack(path, track).ok());
  absl::StatusOr<Npz> npz = ReadNpz(path);
  ASSERT_TRUE(npz.ok()) << npz.status();
  EXPECT_EQ(npz->Keys(), (std::vector<std::string>{"expr", "eyelids", "eyes_pose", "jaw_pose",
                                                   "neck_pose", "rotation", "translation"}));
  EXPECT_EQ((*npz->Get("expr"))->shape, (std::vector<int64_t>{25, 100}));
  EXPECT_EQ((*npz->Get("eyelids"))->shape, (std::vector<int64_t>{25, 2}));
  EXPECT_EQ((*npz->Get("eyes_pose"))->dtype, NpyDType::kFloat32);
  absl::StatusOr<FlameTrack> back = ReadNpzTrack(path);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->frames[12].jaw_pose, track.frames[12].jaw_pose);
  EXPECT_EQ(back->frames[24].expr, track.frames[24].expr);
}

}  // namespace
}  // namespace gaia::client
