// File: console.h
//
// gaia-client's stderr: notices (warnings, errors) and a progress bar that share the terminal
// line. On a terminal the bar redraws in place about five times a second and a notice clears it
// first; otherwise (logs, pipes) only the final state of the bar is printed.
//
//   ProgressBar bar([&] { return Progress{sent / total, "120/150 frames"}; });
//   PrintNotice("gaia-client: WARNING: frames dropped");
//   bar.Finish();   // final line, then a newline
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <thread>

namespace gaia::client {

// One line on stderr (a newline is added), clearing a progress bar drawn on a terminal.
void PrintNotice(const std::string& line);

struct Progress {
  double fraction = 0;  // of the work done, in [0, 1]
  std::string label;    // after the bar: "120/150 frames 24.9 fps"
};

class ProgressBar {
 public:
  // `poll` is called from the bar's own thread; it must be safe to call concurrently with the
  // work it reports on.
  explicit ProgressBar(std::function<Progress()> poll);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Stops redrawing and prints the final state (once).
  void Finish();

 private:
  void Draw(bool final);

  std::function<Progress()> poll_;
  std::atomic<bool> done_{false};
  std::thread redraw_;
};

}  // namespace gaia::client
