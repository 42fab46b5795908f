// File: executor.h
//
// Executor: the one thread that runs all heavy work — identity generation, unary renders and
// stream frames — with one thread pool for every parallel part (the avatar's stages and the
// renderer, which runs on it), so every frame uses all --threads cores and concurrent work never
// oversubscribes them. Work items are
// scheduled round-robin: a stream re-queues itself at the back after each frame, so streams
// share the executor fairly and a unary request waits at most one frame per stream.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "core/encode/image_encoder.h"
#include "core/render/renderer.h"
#include "core/util/parallel.h"

namespace gaia {

class Executor {
 public:
  // A work item runs on the executor thread; returning true puts it back at the end of the queue.
  using Work = std::function<bool()>;

  explicit Executor(int threads);
  ~Executor();  // finishes nothing more: queued work is dropped
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  void Post(Work work);
  size_t queued() const;

  // For work items only (executor thread).
  ThreadPool* pool() { return &pool_; }
  Renderer& renderer() { return renderer_; }
  ImageEncoder& image_encoder() { return image_encoder_; }

 private:
  void Loop();

  ThreadPool pool_;
  Renderer renderer_;  // on pool_
  ImageEncoder image_encoder_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Work> queue_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace gaia
