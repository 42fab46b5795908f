// File: timing.h — wall-clock milliseconds since a steady_clock time point (stage timings).
#pragma once

#include <chrono>

namespace gaia {

inline double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace gaia
