// File: feature_map.h
//
// FeatureMap: the activations of one image between the layers of the face nets, NHWC with a
// batch of 1 as tfjs holds them: values[(y·width + x)·channels + c], float32. A map made with
// the constructor is zeroed (the reference ops accumulate into it); Uninitialized leaves the
// values to be written whole (the fast path's outputs), sparing a memset per layer.
//
//   FeatureMap x(512, 512, 3);
//   x.at(y, px, 0) = 0.5f;
#pragma once

#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

namespace gaia {

// std::allocator whose value-construction default-initialises: resize(n) of floats leaves them
// unset.
template <typename T>
struct DefaultInitAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  template <typename U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

using FloatBuffer = std::vector<float, DefaultInitAllocator<float>>;

struct FeatureMap {
  int height = 0, width = 0, channels = 0;
  FloatBuffer values;

  FeatureMap() = default;
  FeatureMap(int h, int w, int c) : height(h), width(w), channels(c), values(Size(h, w, c), 0.0f) {}
  static FeatureMap Uninitialized(int h, int w, int c) {
    FeatureMap m;
    m.height = h, m.width = w, m.channels = c;
    m.values.resize(Size(h, w, c));
    return m;
  }

  float& at(int y, int x, int c) { return values[(static_cast<size_t>(y) * width + x) * channels + c]; }
  float at(int y, int x, int c) const { return values[(static_cast<size_t>(y) * width + x) * channels + c]; }
  // The channels of pixel (y, x).
  float* pixel(int y, int x) { return values.data() + (static_cast<size_t>(y) * width + x) * channels; }
  const float* pixel(int y, int x) const { return values.data() + (static_cast<size_t>(y) * width + x) * channels; }

 private:
  static size_t Size(int h, int w, int c) { return static_cast<size_t>(h) * w * c; }
};

}  // namespace gaia
