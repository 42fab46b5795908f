// File: ring.h
//
// Ring<T>: a FIFO whose elements are reused rather than destroyed. Push hands out the element at
// the back as it was last left (so its buffers keep their capacity), PopFront only advances the
// head; when full it doubles. A steady producer and consumer allocate nothing — the per-frame
// queues of the server (executor jobs, a stream's pending frames and outbound responses) are Rings.
//
//   Ring<Pending> pending;
//   Pending& p = pending.Push();   // fill it
//   Consume(pending.Front());
//   pending.PopFront();
#pragma once

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace gaia {

template <typename T>
class Ring {
 public:
  bool empty() const { return size_ == 0; }
  size_t size() const { return size_; }

  T& Push() {
    if (size_ == items_.size()) Grow();
    return At(size_++);
  }
  T& Front() { return At(0); }
  T& Back() { return At(size_ - 1); }
  T& At(size_t i) { return items_[(head_ + i) % items_.size()]; }
  void PopFront() {
    head_ = (head_ + 1) % items_.size();
    --size_;
  }
  void Clear() { size_ = 0; }

  // Keeps the elements for which keep(element) holds, in their order; the others stay for reuse.
  template <typename Keep>
  void Filter(Keep keep) {
    size_t kept = 0;
    for (size_t i = 0; i < size_; ++i) {
      if (!keep(At(i))) continue;
      if (kept != i) std::swap(At(kept), At(i));
      ++kept;
    }
    size_ = kept;
  }

 private:
  void Grow() {
    std::vector<T> bigger(std::max<size_t>(4, 2 * items_.size()));
    for (size_t i = 0; i < size_; ++i) std::swap(bigger[i], At(i));
    items_.swap(bigger);
    head_ = 0;
  }

  std::vector<T> items_;
  size_t head_ = 0, size_ = 0;
};

}  // namespace gaia
