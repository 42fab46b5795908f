// File: parallel.h
//
// ThreadPool: a fixed set of persistent workers; ParallelFor runs fn(i) for i in [0, n) with
// dynamic scheduling (an atomic counter, so uneven items balance), the calling thread taking part,
// and returns when every item is done. Workers set FTZ/DAZ (denormals flushed) once at start.
// Idle workers spin briefly before sleeping: the stages of one frame follow each other within
// microseconds, and a worker woken from sleep is often placed on the waker's CPU by the
// scheduler (measured: a 2-thread preprocess ran at 1-thread speed until it migrated).
//
//   ThreadPool pool(2);
//   pool.ParallelFor(num_tiles, [&](int tile, int worker) { Rasterize(tile, scratch[worker]); });
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace gaia {

// Sets the calling thread's MXCSR flush-to-zero and denormals-are-zero bits.
void FlushDenormals();

// A non-owning reference to a callable `void(int item, int worker)`: unlike std::function it
// never allocates, so a frame's ParallelFor calls allocate nothing.
class ItemFn {
 public:
  template <typename F, typename = std::enable_if_t<!std::is_same_v<std::decay_t<F>, ItemFn>>>
  ItemFn(F& f)  // NOLINT: implicit on purpose, as std::function
      : object_(&f), call_([](void* o, int item, int worker) { (*static_cast<F*>(o))(item, worker); }) {}
  void operator()(int item, int worker) const { call_(object_, item, worker); }

 private:
  void* object_;
  void (*call_)(void*, int, int);
};

class ThreadPool {
 public:
  // num_threads ≥ 1 total, including the caller; 0 = std::thread::hardware_concurrency().
  explicit ThreadPool(int num_threads = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int num_threads() const { return static_cast<int>(workers_.size()) + 1; }

  // fn(item, worker) with worker in [0, num_threads()); worker 0 is the caller. Not reentrant.
  // Pass an lvalue or a lambda expression; it must outlive the call (it does: the call blocks).
  template <typename F>
  void ParallelFor(int n, F&& fn) {
    Run(n, ItemFn(fn));
  }

 private:
  void Run(int n, ItemFn fn);
  void WorkerLoop(int worker);
  void RunItems(int worker);

  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable start_cv_, done_cv_;
  const ItemFn* fn_ = nullptr;
  int n_ = 0;
  std::atomic<int> next_{0};
  std::atomic<int> generation_{0};
  int busy_ = 0;
  bool stop_ = false;
};

// Runs fn(begin, end) over [0, n) in chunks on `pool` (or inline when null).
template <typename F>
void ForChunks(ThreadPool* pool, int n, int chunk, F&& fn) {
  const int chunks = (n + chunk - 1) / chunk;
  auto body = [&](int c, int) { fn(c * chunk, std::min(n, (c + 1) * chunk)); };
  if (pool == nullptr) {
    for (int c = 0; c < chunks; ++c) body(c, 0);
  } else {
    pool->ParallelFor(chunks, body);
  }
}

}  // namespace gaia
