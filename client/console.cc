#include "client/console.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>

#include "absl/strings/str_format.h"

namespace gaia::client {
namespace {

constexpr int kBarWidth = 30;
constexpr auto kRedrawInterval = std::chrono::milliseconds(200);

std::mutex& StderrMutex() {
  static std::mutex mutex;
  return mutex;
}

bool StderrIsTerminal() {
  static const bool terminal = isatty(STDERR_FILENO) != 0;
  return terminal;
}

// Carriage return and erase-line on a terminal, nothing elsewhere.
const char* LineReset() { return StderrIsTerminal() ? "\r\033[K" : ""; }

std::string BarText(const Progress& progress) {
  const double fraction = std::clamp(progress.fraction, 0.0, 1.0);
  const int filled = static_cast<int>(std::lround(fraction * kBarWidth));
  return absl::StrFormat("[%s%s] %3d%% %s", std::string(filled, '#'),
                         std::string(kBarWidth - filled, '.'),
                         static_cast<int>(std::lround(fraction * 100)), progress.label);
}

}  // namespace

void PrintNotice(const std::string& line) {
  std::lock_guard<std::mutex> lock(StderrMutex());
  std::fprintf(stderr, "%s%s\n", LineReset(), line.c_str());
}

ProgressBar::ProgressBar(std::function<Progress()> poll) : poll_(std::move(poll)) {
  if (!StderrIsTerminal()) return;
  redraw_ = std::thread([this] {
    while (!done_.load()) {
      Draw(/*final=*/false);
      std::this_thread::sleep_for(kRedrawInterval);
    }
  });
}

ProgressBar::~ProgressBar() { Finish(); }

void ProgressBar::Finish() {
  if (done_.exchange(true)) return;
  if (redraw_.joinable()) redraw_.join();
  Draw(/*final=*/true);
}

void ProgressBar::Draw(bool final) {
  const std::string text = BarText(poll_());
  std::lock_guard<std::mutex> lock(StderrMutex());
  std::fprintf(stderr, "%s%s%s", LineReset(), text.c_str(), final ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace gaia::client
