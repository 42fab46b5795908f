// Faults: a gaia-client killed (SIGKILL) mid-stream, SIGTERM while several streams have frames
// queued, and an identity cache far smaller than the identities in use. The server must keep
// serving the others, account the dead stream, finish what it accepted, exit 0, and serve every
// identity bit-identically (regenerated) in bounded memory.

#include <atomic>
#include <fstream>
#include <iterator>
#include <condition_variable>
#include <cstdlib>
#include <map>
#include <mutex>

#include "tests/reliability/reliability_support.h"
#include "tests/server/server_process.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

TEST(Faults, ClientKilledMidStreamLeavesOtherStreamsAndTheServerServing) {
  auto server = ServerProcess::Start({"--uv-resolution", "64", "--threads", "2", "--metrics-port", "0"});
  ASSERT_NE(server, nullptr);
  const auto dir = ScratchDir();
  const std::string long_track = (dir / "long.npz").string(), short_track = (dir / "short.npz").string();
  ASSERT_EQ(RunCommand(GAIA_CLIENT_BINARY, "make-demo-track " + long_track + " --seconds 60").exit_code, 0);
  ASSERT_EQ(RunCommand(GAIA_CLIENT_BINARY, "make-demo-track " + short_track + " --seconds 8").exit_code, 0);
  const auto replay = [&](const std::string& track, const char* seed) {
    return std::vector<std::string>{"--server", server->address(), "replay", track, "--seed", seed, "--fps", "25",
                                    "--policy", "lossless", "--resolution", "64"};
  };
  ClientProcess victim(replay(long_track, "21"), (dir / "victim.log").string());
  ClientProcess survivor(replay(short_track, "22"), (dir / "survivor.log").string());
  ASSERT_TRUE(AwaitMetric(server->metrics_port(), "gaia_streams_active", [](double v) { return v == 2; }))
      << "the victim and the survivor should both be streaming";
  ASSERT_TRUE(victim.Running()) << "the victim ended before it was killed";
  victim.Kill();
  EXPECT_EQ(ExitStatus(survivor.Release()), 0) << "the survivor's replay should complete";
  std::ifstream log(dir / "survivor.log");
  const std::string survivor_output((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(survivor_output.find("stats frames=200 sent=200 dropped=0"), std::string::npos) << survivor_output;
  EXPECT_TRUE(AwaitMetric(server->metrics_port(), "gaia_streams_active", [](double v) { return v == 0; }))
      << "the killed client's stream is still counted";

  auto stub = server->Stub();
  const StreamOutcome after = StreamWhile(*stub, CreateIdentity(*stub, 23), 64,
                                          [](int64_t written) { return written < 3; });
  EXPECT_TRUE(after.status.ok()) << after.status.error_message();
  EXPECT_EQ(after.frames, 3);
  EXPECT_EQ(server->SignalAndWait(SIGTERM), 0) << "the server should still shut down cleanly";
}

TEST(Faults, SigtermWithFramesQueuedOnSeveralStreamsFinishesThemAndExitsZero) {
  constexpr int kStreams = 4, kFrames = 8;
  auto server = ServerProcess::Start({"--uv-resolution", "64", "--threads", "1"});
  ASSERT_NE(server, nullptr);
  auto stub = server->Stub();
  const std::string id = CreateIdentity(*stub, 23);
  std::mutex mu;
  std::condition_variable cv;
  int streaming = 0;
  std::vector<StreamOutcome> outcomes(kStreams);
  std::vector<std::thread> streams;
  for (int s = 0; s < kStreams; ++s) {
    streams.emplace_back([&, s] {
      outcomes[s] = StreamWhile(*stub, id, 128, [](int64_t written) { return written < kFrames; }, false,
                                [&](int64_t frames) {
                                  if (frames != 1) return;
                                  std::lock_guard lock(mu);
                                  ++streaming;
                                  cv.notify_all();
                                });
    });
  }
  {
    std::unique_lock lock(mu);
    EXPECT_TRUE(cv.wait_for(lock, std::chrono::seconds(120), [&] { return streaming == kStreams; }))
        << streaming << " of " << kStreams << " streams got a frame";
  }
  EXPECT_EQ(server->SignalAndWait(SIGTERM), 0) << "drain should end with exit status 0";
  for (auto& t : streams) t.join();
  for (int s = 0; s < kStreams; ++s) {
    const StreamOutcome& o = outcomes[s];
    EXPECT_TRUE(o.status.ok()) << "stream " << s << ": " << o.status.error_message();
    ASSERT_EQ(o.statuses.size(), 1u) << "stream " << s << ": one in-band status";
    EXPECT_EQ(o.statuses[0].code(), grpc::UNAVAILABLE);
    EXPECT_EQ(o.frames, static_cast<int64_t>(o.stats.frames_received())) << "stream " << s
                                                                          << ": accepted frames are finished";
    EXPECT_EQ(o.stats.frames_sent(), static_cast<uint64_t>(o.frames));
  }
}

// The Gaussian buffers of one frame of identity `id` (static part, then the frame).
std::string RenderGaussians(v1::AvatarService::Stub& stub, const std::string& id) {
  grpc::ClientContext ctx;
  v1::RenderRequest request;
  request.set_identity_id(id);
  request.mutable_frame()->add_expr(0);
  request.mutable_frame()->add_expr(0.7f);
  request.mutable_output()->set_format(v1::GAUSSIANS_F32);
  v1::RenderResponse response;
  const grpc::Status status = stub.Render(&ctx, request, &response);
  EXPECT_TRUE(status.ok()) << status.error_message();
  return response.gaussian_static().payload() + response.frame().payload();
}

TEST(Faults, CachePressureServesEveryIdentityBitIdenticallyInBoundedMemory) {
  constexpr int kIdentities = 8, kRounds = 3;
  // One 128² identity (~2.7 MB) fits in 4 MiB: every other request is a regeneration. glibc's
  // dynamic mmap threshold would keep freed identity-sized blocks in its arenas (RSS then swings
  // by an identity or more between rounds, −6.5 to +6.6 MiB measured); a fixed 1 MiB threshold
  // maps each block of a map's size and unmaps it when freed, so RSS follows what the server
  // keeps (±8 KiB measured).
  setenv("GLIBC_TUNABLES", "glibc.malloc.mmap_threshold=1048576", 1);
  auto server = ServerProcess::Start({"--uv-resolution", "128", "--threads", "2", "--cache-mb", "4",
                                      "--metrics-port", "0"});
  unsetenv("GLIBC_TUNABLES");
  ASSERT_NE(server, nullptr);
  auto stub = server->Stub();
  std::vector<std::string> ids;
  std::map<std::string, std::string> first;
  for (int i = 0; i < kIdentities; ++i) {
    ids.push_back(CreateIdentity(*stub, 30 + i));
    first[ids.back()] = RenderGaussians(*stub, ids.back());
    ASSERT_FALSE(first[ids.back()].empty());
  }
  const int64_t rss_after_first_round = SettledRssKib(server->pid());
  std::string last;
  for (int round = 1; round < kRounds; ++round) {
    for (int i = 0; i < kIdentities; ++i) {
      last = ids[round % 2 ? kIdentities - 1 - i : i];
      EXPECT_EQ(RenderGaussians(*stub, last), first[last]) << "identity " << last << ", round " << round;
    }
  }
  const int64_t rss_end = SettledRssKib(server->pid());
  const std::string metrics = HttpGet(server->metrics_port(), "/metrics");
  const double evictions = MetricValue(metrics, "gaia_identity_cache_evictions_total");
  // The one identity the budget holds now (the last one rendered) tells the size of each.
  grpc::ClientContext ctx;
  v1::GetIdentityRequest get;
  get.set_id(last);
  v1::Identity cached;
  ASSERT_TRUE(stub->GetIdentity(&ctx, get, &cached).ok());
  ASSERT_TRUE(cached.cached());
  const int64_t identity_kib = cached.cached_bytes() / 1024;
  std::printf("cache pressure: %d identities of %lld KiB, %g evictions, RSS KiB after round 1: %lld, after %d: %lld "
              "(%+lld)\n",
              kIdentities, static_cast<long long>(identity_kib), evictions,
              static_cast<long long>(rss_after_first_round), kRounds, static_cast<long long>(rss_end),
              static_cast<long long>(rss_end - rss_after_first_round));
  // Each round but the first starts on the identity the last one ended on (a hit); every other
  // request regenerates and evicts the one identity the budget holds.
  EXPECT_EQ(evictions, kRounds * (kIdentities - 1)) << "the cache should hold exactly one identity";
  if (RunsUnderSanitizer(server->pid())) {
    std::printf("sanitizer runtime in the server: its RSS is not bounded here\n");
    return;
  }
  // Less than one identity in all: a leak of any part of what a regeneration allocates (one
  // attribute map is ~1.4 MB here) adds up over the regenerations.
  EXPECT_LT(rss_end - rss_after_first_round, identity_kib)
      << "regenerations kept memory (" << (kIdentities - 1) * (kRounds - 1) << " of them after round 1)";
}

}  // namespace
}  // namespace gaia
