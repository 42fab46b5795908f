// The viewer page in a real browser: headless Debian chromium driven by Playwright
// (tests/server/http/browser/viewer_test.js, playwright-core pinned by its package-lock.json and
// installed with `npm ci` under GAIA_TEST_TMPDIR) against the real gaia-server. A missing
// chromium, npm or node fails the test.
//
// Regenerate the README's screenshot and docs/viewer.md's of a photo identity:
//   GAIA_VIEWER_SCREENSHOT=$PWD/docs/images/viewer.png build/release/tests/gaia_tests --gtest_filter='ViewerBrowser.*'
//   GAIA_VIEWER_PHOTO_SCREENSHOT=$PWD/docs/images/viewer-photo.png build/release/tests/gaia_tests --gtest_filter='ViewerBrowser.*'
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>

#include "gtest/gtest.h"
#include "tests/server/server_process.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

namespace fs = std::filesystem;

const fs::path kScriptDir = fs::path(GAIA_SOURCE_DIR) / "tests/server/http/browser";

std::string FileText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// node_modules of the script's package-lock.json under GAIA_TEST_TMPDIR (kept while the lock is
// unchanged); the `npm ci` result when it had to run.
CommandResult InstallPlaywright(const fs::path& dir) {
  const fs::path lock = kScriptDir / "package-lock.json";
  if (FileText(dir / "package-lock.json") == FileText(lock) && fs::exists(dir / "node_modules/playwright-core/package.json")) {
    return {0, "node_modules up to date\n"};
  }
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(kScriptDir / "package.json", dir / "package.json");
  fs::copy_file(lock, dir / "package-lock.json");
  return RunCommand("cd " + dir.string() + " && npm", "ci --no-audit --no-fund");
}

TEST(ViewerBrowser, SliderChangesTheImageAndTheFpsReadoutIsLive) {
  ASSERT_TRUE(fs::exists("/usr/bin/chromium")) << "needs Debian's chromium (deploy/install-deps.sh)";
  const fs::path node_dir = fs::path(GAIA_TEST_TMPDIR) / "viewer_node";
  const CommandResult npm = InstallPlaywright(node_dir);
  ASSERT_EQ(npm.exit_code, 0) << "npm ci of tests/server/http/browser failed:\n" << npm.output;

  auto server = ServerProcess::StartWithViewer();
  ASSERT_TRUE(server);
  const fs::path scratch = ScratchDir();
  const char* wanted = std::getenv("GAIA_VIEWER_SCREENSHOT");
  const fs::path screenshot = wanted ? fs::path(wanted) : scratch / "viewer.png";
  const char* wanted_photo = std::getenv("GAIA_VIEWER_PHOTO_SCREENSHOT");
  const fs::path photo_screenshot = wanted_photo ? fs::path(wanted_photo) : scratch / "viewer-photo.png";
  const char* wanted_client = std::getenv("GAIA_VIEWER_CLIENT_SCREENSHOT");
  const fs::path client_screenshot = wanted_client ? fs::path(wanted_client) : scratch / "viewer-client.png";
  const CommandResult run = RunCommand(
      "NODE_PATH=" + (node_dir / "node_modules").string() + " node",
      (kScriptDir / "viewer_test.js").string() + " --url " + server->url() + " --screenshot " + screenshot.string() +
          " --profile " + (scratch / "chromium-profile").string() + " --photo-screenshot " +
          photo_screenshot.string() + " --client-screenshot " + client_screenshot.string());
  std::cout << run.output;
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("ok: the displayed image changed after the slider moved"), std::string::npos);
  EXPECT_TRUE(std::regex_search(run.output, std::regex("ok: FPS readout is [1-9][0-9]* > 0")));
  EXPECT_TRUE(std::regex_search(run.output, std::regex("latency_ms median=[0-9.]+ p95=[0-9.]+ samples=40")));
  // Client-side rendering: GAUSSIANS_Q splatted in WebGL2 is the server's PNG of the same frame.
  EXPECT_NE(run.output.find("ok: the WebGL2 render matches the server's PNG of the same frame"), std::string::npos);
  EXPECT_TRUE(std::regex_search(run.output, std::regex("client_side psnr=[0-9.]+ worst=[0-9]+ over3=[0-9.]+%")));
  EXPECT_TRUE(std::regex_search(run.output, std::regex("client_side fps=[1-9][0-9]* kib_per_second=[1-9][0-9]* ")));
  EXPECT_NE(run.output.find("ok: the drag sent no frame to the server"), std::string::npos);
  // Create from photo: the astronaut gives a new identity on the canvas; no face and > 10 MiB are errors.
  EXPECT_NE(run.output.find("ok: the photo identity is displayed (the canvas changed)"), std::string::npos);
  EXPECT_TRUE(std::regex_search(run.output, std::regex("photo_ms create=[0-9]+ first_frame=[0-9]+")));
  EXPECT_NE(run.output.find("ok: no face: the status line shows \"error: spec.photo: no face found\""), std::string::npos);
  EXPECT_NE(run.output.find("ok: the page did not send it"), std::string::npos);
  EXPECT_NE(run.output.rfind("viewer_test: ok"), std::string::npos);
  EXPECT_EQ(FileText(screenshot).substr(0, 8), "\x89PNG\r\n\x1a\n") << "a PNG screenshot at " << screenshot;
  EXPECT_EQ(FileText(photo_screenshot).substr(0, 8), "\x89PNG\r\n\x1a\n") << "a PNG screenshot at " << photo_screenshot;
}

}  // namespace
}  // namespace gaia
