// The stats line: percentiles (numpy's linear interpolation), combining streams, the exact text.
#include "client/replay_stats.h"

#include "gtest/gtest.h"

namespace gaia::client {
namespace GAIA_TEST_FILE {

TEST(ClientStats, PercentilesInterpolateBetweenClosestRanksLikeNumpy) {
  // np.percentile([15, 20, 35, 40, 50], [0, 30, 40, 50, 95, 99, 100])
  const std::vector<double> values = {40, 15, 50, 35, 20};
  EXPECT_DOUBLE_EQ(Percentile(values, 0), 15);
  EXPECT_DOUBLE_EQ(Percentile(values, 30), 23);
  EXPECT_DOUBLE_EQ(Percentile(values, 40), 29);
  EXPECT_DOUBLE_EQ(Percentile(values, 50), 35);
  EXPECT_DOUBLE_EQ(Percentile(values, 95), 48);
  EXPECT_DOUBLE_EQ(Percentile(values, 99), 49.6);
  EXPECT_DOUBLE_EQ(Percentile(values, 100), 50);
  EXPECT_DOUBLE_EQ(Percentile({7}, 99), 7);
  EXPECT_DOUBLE_EQ(Percentile({}, 50), 0);
  std::vector<double> ramp;
  for (int i = 1; i <= 100; ++i) ramp.push_back(i);
  EXPECT_DOUBLE_EQ(Percentile(ramp, 50), 50.5);
  EXPECT_DOUBLE_EQ(Percentile(ramp, 95), 95.05);
  EXPECT_DOUBLE_EQ(Percentile(ramp, 99), 99.01);
}

TEST(ClientStats, FormatsTheStatsLineExactly) {
  ReplayStats stats;
  stats.frames_received = 148;
  stats.frames_sent = 150;
  stats.frames_dropped = 2;
  stats.payload_bytes = 4812345;
  stats.elapsed_s = 6.0;
  stats.latencies_ms = {10, 20, 30, 40};
  EXPECT_EQ(FormatStatsLine(stats),
            "stats frames=148 sent=150 dropped=2 fps=24.7 p50_ms=25.00 p95_ms=38.50 "
            "p99_ms=39.70 bytes=4812345");
  EXPECT_EQ(FormatStreamLine(3, stats), "stream 3 frames=148 fps=24.7");
  EXPECT_EQ(FormatStatsLine(ReplayStats{}),
            "stats frames=0 sent=0 dropped=0 fps=0.0 p50_ms=0.00 p95_ms=0.00 p99_ms=0.00 "
            "bytes=0");
}

TEST(ClientStats, CombinesStreamsIntoOneLine) {
  ReplayStats a;
  a.frames_received = 100;
  a.frames_sent = 110;
  a.frames_dropped = 10;
  a.payload_bytes = 1000;
  a.elapsed_s = 10;
  a.latencies_ms = {1, 2};
  ReplayStats b = a;
  b.elapsed_s = 9.5;
  b.latencies_ms = {3};
  const ReplayStats total = CombineReplayStats({a, b});
  EXPECT_EQ(total.frames_received, 200u);
  EXPECT_EQ(total.frames_sent, 220u);
  EXPECT_EQ(total.frames_dropped, 20u);
  EXPECT_EQ(total.payload_bytes, 2000u);
  EXPECT_EQ(total.elapsed_s, 10);
  EXPECT_EQ(total.latencies_ms.size(), 3u);
  EXPECT_DOUBLE_EQ(FramesPerSecond(total), 20);
}

}  // namespace
}  // namespace gaia::client
