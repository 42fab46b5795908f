// Load: kStreams gaia-client replays (LOSSLESS JPEG, paced at kFps) of a GAIA_LOAD_SECONDS
// (default 120) track held open together on one gaia-server while its resident memory is
// sampled. Every replay must exit 0 with every frame delivered and none dropped; the streams must
// share the renderer fairly (the slowest at least half the fastest: the executor is round-robin);
// and memory must stop growing once warm (the last third of the samples within 10% + 32 MiB of
// the RSS at the end of the first quarter). The figures go to the test's output
// (docs/RELIABILITY.md records them).
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <regex>

#include "tests/reliability/reliability_support.h"
#include "tests/server/server_process.h"
#include "tests/test_util.h"

namespace gaia {
namespace {

constexpr int kStreams = 6;
constexpr int kFps = 10;

int LoadSeconds() {
  const char* seconds = std::getenv("GAIA_LOAD_SECONDS");
  return seconds ? std::atoi(seconds) : 120;
}

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(Load, StreamsHeldForMinutesKeepRssBoundedAndShareFairly) {
  auto server = ServerProcess::Start({"--uv-resolution", "64", "--threads", "2"});
  ASSERT_NE(server, nullptr);
  const auto dir = ScratchDir();
  const std::string track = (dir / "track.npz").string();
  const int frames = LoadSeconds() * kFps;
  ASSERT_EQ(RunCommand(GAIA_CLIENT_BINARY, "make-demo-track " + track + " --seconds " +
                                                std::to_string(LoadSeconds()) + " --fps " + std::to_string(kFps))
                .exit_code,
            0);
  std::vector<std::unique_ptr<ClientProcess>> clients;
  for (int s = 0; s < kStreams; ++s) {
    clients.push_back(std::make_unique<ClientProcess>(
        std::vector<std::string>{"--server", server->address(), "replay", track, "--seed", std::to_string(100 + s % 3),
                                 "--fps", std::to_string(kFps), "--policy", "lossless", "--resolution", "96"},
        (dir / ("client" + std::to_string(s) + ".log")).string()));
  }
  std::atomic<bool> streaming = true;
  std::vector<int64_t> rss;
  std::thread sampler([&] {
    while (streaming) {
      rss.push_back(RssKib(server->pid()));
      std::this_thread::sleep_for(std::chrono::seconds(2));
    }
  });
  std::vector<int> exit_codes;
  for (auto& client : clients) exit_codes.push_back(ExitStatus(client->Release()));
  streaming = false;
  sampler.join();

  double min_fps = 1e9, max_fps = 0;
  const std::regex stats("stats frames=(\\d+) sent=(\\d+) dropped=(\\d+) fps=([0-9.]+)");
  for (int s = 0; s < kStreams; ++s) {
    const std::string output = ReadText(dir / ("client" + std::to_string(s) + ".log"));
    EXPECT_EQ(exit_codes[s], 0) << "stream " << s << ": " << output;
    std::smatch m;
    if (!std::regex_search(output, m, stats)) {
      ADD_FAILURE() << "stream " << s << ": no stats line in " << output;
      continue;
    }
    EXPECT_EQ(std::stoi(m[1]), frames) << "stream " << s << ": LOSSLESS delivers every frame";
    EXPECT_EQ(std::stoi(m[2]), frames) << "stream " << s;
    EXPECT_EQ(std::stoi(m[3]), 0) << "stream " << s;
    const double fps = std::stod(m[4]);
    min_fps = std::min(min_fps, fps);
    max_fps = std::max(max_fps, fps);
    std::printf("stream %d: %s frames at %.1f fps\n", s, m[1].str().c_str(), fps);
  }
  EXPECT_GE(min_fps, 0.5 * max_fps) << "unfair sharing: " << min_fps << " vs " << max_fps << " fps";

  ASSERT_GE(rss.size(), 8u) << "too few RSS samples";
  const int64_t warm = rss[rss.size() / 4];
  const int64_t late = *std::max_element(rss.end() - static_cast<ptrdiff_t>(rss.size() / 3), rss.end());
  std::printf("RSS KiB: warm %lld, late max %lld, samples:", static_cast<long long>(warm),
              static_cast<long long>(late));
  for (int64_t kib : rss) std::printf(" %lld", static_cast<long long>(kib));
  std::printf("\n");
  EXPECT_GT(warm, 0);
  EXPECT_LE(late, warm + warm / 10 + 32 * 1024) << "resident memory kept growing under steady load";
}

}  // namespace
}  // namespace gaia
