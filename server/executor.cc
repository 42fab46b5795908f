#include "server/executor.h"

#include <utility>

namespace gaia {
namespace {

class OneOffJob : public Executor::Job {
 public:
  explicit OneOffJob(std::function<void()> work) : work_(std::move(work)) {}
  Executor::Next Run() override {
    work_();
    return Executor::Next::kDone;
  }

 private:
  std::function<void()> work_;
};

}  // namespace

Executor::Executor(int threads) : pool_(threads), renderer_(&pool_), thread_([this] { Loop(); }) {}

Executor::~Executor() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void Executor::Post(std::shared_ptr<Job> job) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    queue_.Push() = std::move(job);
  }
  cv_.notify_one();
}

void Executor::Post(std::function<void()> work) { Post(std::make_shared<OneOffJob>(std::move(work))); }

size_t Executor::queued() const {
  std::lock_guard<std::mutex> lock(mu_);
  return queue_.size();
}

void Executor::Loop() {
  FlushDenormals();
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      job = std::move(queue_.Front());
      queue_.PopFront();
    }
    if (job->Run() == Next::kRunAgain) Post(std::move(job));
  }
}

}  // namespace gaia
