// Load: kStreams LOSSLESS JPEG streams (96², 3 identities) held open together on one gaia-server
// for GAIA_LOAD_SECONDS (default 120) once all are up, while its resident memory is sampled every
// 2 s. The streams are unpaced and closed-loop: each keeps kInFlight frames sent but not yet
// received, so it always has a frame waiting and its rate is whatever the server's scheduling
// gives it (not a pace the client sets, and no backlog piles up in the transport). Every frame
// must be delivered, none dropped; the streams must share the executor fairly (frames received
// while all were running: the fewest at least kMinFairShare of the most; the executor is
// round-robin); and memory must stop growing once warm: no sample of the last third more than
// kMaxLateGrowthKib above the sample that starts it. Neither bound is asserted for a
// sanitizer-built server (tests/reliability/run.sh asan and tsan run this test against one). The
// figures go to the test's output (docs/RELIABILITY.md records them).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <vector>

#include "tests/reliability/reliability_support.h"
#include "tests/server/server_process.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using Clock = std::chrono::steady_clock;

constexpr int kStreams = 6;
constexpr int64_t kInFlight = 3;
// Round-robin gives every ready stream one frame per turn: measured 0.997–0.999 here (0.98 on a
// TSan server). A stream served twice per turn would be at 0.5; a stream with more work put back
// at the front of the executor's queue gave 0.15.
constexpr double kMinFairShare = 0.9;
// ~230 frames/s here: a leak of 1 KB per frame adds ~9 MiB over the last third of 120 s (+4.7 MiB
// measured in a 60 s run); warm RSS moved by at most 32 KiB.
constexpr int64_t kMaxLateGrowthKib = 2 * 1024;

int LoadSeconds() {
  const char* seconds = std::getenv("GAIA_LOAD_SECONDS");
  return seconds ? std::atoi(seconds) : 120;
}

// When the streams stop writing: GAIA_LOAD_SECONDS after every stream has its first frame (a
// sanitizer-built server takes tens of seconds to set six streams up); until then, a liveness
// bound for a server that never gets there.
class StopTime {
 public:
  StopTime() : at_((Clock::now() + std::chrono::minutes(10)).time_since_epoch().count()) {}
  Clock::time_point get() const { return Clock::time_point(Clock::duration(at_.load())); }
  void StreamUp() {
    if (++up_ == kStreams) at_ = (Clock::now() + std::chrono::seconds(LoadSeconds())).time_since_epoch().count();
  }

 private:
  std::atomic<Clock::rep> at_;
  std::atomic<int> up_ = 0;
};

// One closed-loop stream: the writer waits while kInFlight frames are unanswered.
struct ClosedLoop {
  std::mutex mu;
  std::condition_variable answered;
  int64_t received = 0;
  std::vector<Clock::time_point> arrivals;

  bool MaySend(int64_t written, const StopTime& stop) {
    std::unique_lock lock(mu);
    answered.wait_until(lock, stop.get(), [&] { return written - received < kInFlight; });
    return Clock::now() < stop.get();
  }
  void Received(int64_t frames) {
    std::lock_guard lock(mu);
    received = frames;
    arrivals.push_back(Clock::now());
    answered.notify_all();
  }
};

TEST(Load, StreamsHeldForMinutesKeepRssBoundedAndShareFairly) {
  auto server = ServerProcess::Start({"--uv-resolution", "64", "--threads", "2"});
  ASSERT_NE(server, nullptr);
  std::vector<std::string> ids;
  for (int i = 0; i < 3; ++i) ids.push_back(CreateIdentity(*server->Stub(), 100 + i));
  std::vector<ClosedLoop> loops(kStreams);
  std::vector<StreamOutcome> outcomes(kStreams);
  StopTime stop;
  std::vector<std::thread> streams;
  for (int s = 0; s < kStreams; ++s) {
    streams.emplace_back([&, s] {
      auto stub = server->Stub();  // a channel per stream, as separate clients have
      outcomes[s] = StreamWhile(
          *stub, ids[s % ids.size()], 96, [&](int64_t written) { return loops[s].MaySend(written, stop); }, true,
          [&](int64_t frames) {
            if (frames == 1) stop.StreamUp();
            loops[s].Received(frames);
          });
    });
  }
  std::vector<int64_t> rss;
  while (Clock::now() < stop.get()) {
    rss.push_back(RssKib(server->pid()));
    std::this_thread::sleep_for(std::chrono::seconds(2));
  }
  for (auto& t : streams) t.join();

  // The window in which every stream was running: from the last first frame to the first last one.
  Clock::time_point from = Clock::time_point::min(), to = Clock::time_point::max();
  for (const ClosedLoop& l : loops) {
    if (l.arrivals.empty()) continue;
    from = std::max(from, l.arrivals.front());
    to = std::min(to, l.arrivals.back());
  }
  int64_t fewest = INT64_MAX, most = 0;
  for (int s = 0; s < kStreams; ++s) {
    const StreamOutcome& o = outcomes[s];
    EXPECT_TRUE(o.status.ok()) << "stream " << s << ": " << o.status.error_message();
    EXPECT_GT(o.written, 0) << "stream " << s;
    EXPECT_EQ(o.frames, o.written) << "stream " << s << ": LOSSLESS delivers every frame sent";
    EXPECT_EQ(o.stats.frames_sent(), static_cast<uint64_t>(o.written)) << "stream " << s;
    EXPECT_EQ(o.stats.frames_dropped_stale(), 0u) << "stream " << s;
    const auto& a = loops[s].arrivals;
    const int64_t in_window = std::count_if(a.begin(), a.end(), [&](Clock::time_point t) { return t >= from && t <= to; });
    fewest = std::min(fewest, in_window);
    most = std::max(most, in_window);
    std::printf("stream %d: %lld frames, %.1f fps, %lld while all ran\n", s, static_cast<long long>(o.frames), o.fps(),
                static_cast<long long>(in_window));
  }
  const double share = most > 0 ? static_cast<double>(fewest) / static_cast<double>(most) : 0;
  std::printf("fair share: fewest/most frames while all %d streams ran (%.1f s) = %.3f\n", kStreams,
              std::chrono::duration<double>(to - from).count(), share);
  ASSERT_GE(rss.size(), 6u) << "too few RSS samples";
  const size_t third = rss.size() - rss.size() / 3;
  const int64_t base = rss[third];
  const int64_t late = *std::max_element(rss.begin() + static_cast<ptrdiff_t>(third), rss.end());
  std::printf("RSS KiB: last third from %lld, max %lld (%+lld); samples:", static_cast<long long>(base),
              static_cast<long long>(late), static_cast<long long>(late - base));
  for (int64_t kib : rss) std::printf(" %lld", static_cast<long long>(kib));
  std::printf("\n");
  EXPECT_GT(base, 0);
  if (RunsUnderSanitizer(server->pid())) {
    // Shadow memory, ASan's quarantine and TSan's reports (each costs the server ~0.1 s) make a
    // sanitizer-built server's memory and speed no measure of the release one.
    std::printf("sanitizer runtime in the server: its RSS and sharing are not bounded here\n");
    return;
  }
  EXPECT_GE(share, kMinFairShare) << "unfair sharing: " << fewest << " vs " << most << " frames";
  EXPECT_LE(late - base, kMaxLateGrowthKib) << "resident memory kept growing under steady load";
}

}  // namespace
}  // namespace gaia
