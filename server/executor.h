// File: executor.h
//
// Executor: the one thread that runs all heavy work — identity generation, unary renders and
// stream frames — with one thread pool for every parallel part (the avatar's stages and the
// renderer, which runs on it), so every frame uses all --threads cores and concurrent work never
// oversubscribes them. Jobs are scheduled round-robin: a stream re-queues itself at the back
// after each frame, so streams share the executor fairly and a unary request waits at most one
// frame per stream. The queue is a ring that keeps its storage: posting a stream's job (a
// shared_ptr, aliasing the stream) allocates nothing.
#pragma once

#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "core/encode/image_encoder.h"
#include "core/render/renderer.h"
#include "core/util/parallel.h"
#include "server/ring.h"

namespace gaia {

class Executor {
 public:
  // What a job wants after it ran: nothing more, or another turn (at the back of the queue).
  enum class Next { kDone, kRunAgain };

  class Job {
   public:
    virtual ~Job() = default;
    virtual Next Run() = 0;  // on the executor thread
  };

  explicit Executor(int threads);
  ~Executor();  // finishes nothing more: queued jobs are dropped
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  void Post(std::shared_ptr<Job> job);
  // A one-off job (a unary request).
  void Post(std::function<void()> work);
  size_t queued() const;

  // For jobs only (executor thread).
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
  Ring<std::shared_ptr<Job>> queue_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace gaia
