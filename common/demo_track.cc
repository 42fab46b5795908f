#include "common/demo_track.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/head/procedural_head.h"

namespace gaia {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kMaxJawOpen = 0.25;  // rad
constexpr double kMaxHeadTurn = 0.4;  // rad
constexpr double kBlinkSeconds = 0.2;
constexpr double kBlinkPeriod = 2.0;  // seconds between blinks, about
constexpr double kFirstBlink = 0.9;   // seconds

double SmoothStep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// 1 on [start, end], easing in and out over `ramp` seconds, 0 outside.
double Phase(double t, double start, double end, double ramp) {
  return SmoothStep((t - start) / ramp) * SmoothStep((end - t) / ramp);
}

// Syllable-rate mouth motion in [0, 1] while talking (two phrases), 0 in the pause.
double Talking(double t, double duration, double ramp) {
  const double phrases =
      Phase(t, 0.0, 0.4 * duration, ramp) + Phase(t, 0.75 * duration, duration, ramp);
  const double syllables =
      0.5 * (1.0 - std::cos(kTwoPi * 4.5 * t + 0.8 * std::sin(kTwoPi * 0.7 * t)));
  return std::clamp(phrases, 0.0, 1.0) * syllables;
}

// Eyelid closure in [0, 1]: a 0.2 s closure centred on each blink time.
double Blink(double t) {
  for (int k = 0;; ++k) {
    const double centre = kFirstBlink + kBlinkPeriod * k + 0.3 * std::sin(1.7 * k);
    const double start = centre - 0.5 * kBlinkSeconds;
    if (t < start) return 0.0;
    if (t <= start + kBlinkSeconds) return std::sin(std::numbers::pi * (t - start) / kBlinkSeconds);
  }
}

FlameParams DemoFrame(double t, double duration) {
  const double ramp = std::min(0.4, 0.1 * duration);
  FlameParams p;
  p.expr.assign(kDemoExprDim, 0.0f);
  const double talking = Talking(t, duration, ramp);
  p.jaw_pose[0] = static_cast<float>(kMaxJawOpen * talking);
  p.expr[kExprMouthOpen] = static_cast<float>(0.8 * talking);
  p.expr[kExprSmile] = static_cast<float>(Phase(t, 0.35 * duration, 0.7 * duration, ramp));
  p.expr[kExprBrowRaise] = static_cast<float>(Phase(t, 0.55 * duration, 0.85 * duration, ramp));
  const float closure = static_cast<float>(Blink(t));
  p.eyelids = {closure, closure};
  const float gaze_pitch = static_cast<float>(0.08 * std::sin(kTwoPi * 0.17 * t + 0.5));
  const float gaze_yaw = static_cast<float>(0.25 * std::sin(kTwoPi * 0.23 * t) +
                                            0.1 * std::sin(kTwoPi * 0.61 * t + 1.0));
  p.eyes_pose = {gaze_pitch, gaze_yaw, 0.0f, gaze_pitch, gaze_yaw, 0.0f};
  p.rotation[0] = static_cast<float>(0.05 * std::sin(kTwoPi * 0.4 * t));
  p.rotation[1] = static_cast<float>(kMaxHeadTurn * std::sin(kTwoPi * t / duration));
  p.neck_pose = {static_cast<float>(0.04 * std::sin(kTwoPi * 0.3 * t)),
                 static_cast<float>(0.06 * std::sin(kTwoPi * t / duration + 0.5)),
                 static_cast<float>(0.02 * std::sin(kTwoPi * 0.2 * t))};
  return p;
}

}  // namespace

FlameTrack MakeDemoTrack(double seconds, double fps) {
  const int frames = std::max(1, static_cast<int>(std::lround(seconds * fps)));
  FlameTrack track;
  track.has_eyelids = true;
  track.frames.reserve(frames);
  for (int i = 0; i < frames; ++i) track.frames.push_back(DemoFrame(i / fps, seconds));
  return track;
}

}  // namespace gaia
