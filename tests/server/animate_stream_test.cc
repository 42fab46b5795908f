// StreamCore (server/animate_stream.h) in process, through a fake transport instead of gRPC:
// the stream's states in order (config, frames, stats, OK), and its steady frames allocating
// nothing on the server's side — operator new is counted (tests/allocation_counter.h) over
// frames 13–20 of a LOSSLESS stream, the same technique as RendererAllocations. Image frames may
// allocate only what the JPEG/PNG encoder (OpenImageIO) does on its own for the same frame.
#include "server/animate_stream.h"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/encode/image_encoder.h"
#include "gtest/gtest.h"
#include "server/avatar_runtime.h"
#include "server/identity_id.h"
#include "tests/allocation_counter.h"

namespace gaia {
namespace GAIA_TEST_FILE {

constexpr auto kPatience = std::chrono::seconds(120);  // liveness only, not a speed bound

// Records what the stream asks of its call; the test completes each operation itself.
class FakeTransport : public StreamTransport {
 public:
  void ReadNext() override { Note([&] { ++reads_; }); }
  void Write() override {
    Note([&] {
      ++writes_;
      last_case_ = response.message_case();
      if (last_case_ == v1::AnimateResponse::kFrame) last_payload_bytes_ = response.frame().payload().size();
    });
  }
  void End(const grpc::Status& status) override {
    Note([&] {
      ended_ = true;
      end_code_ = status.error_code();
    });
  }

  // Waits until `writes` writes were asked for (false after kPatience).
  bool AwaitWrites(int writes) {
    std::unique_lock<std::mutex> lock(mu_);
    return cv_.wait_for(lock, kPatience, [&] { return writes_ >= writes; });
  }
  bool AwaitEnd() {
    std::unique_lock<std::mutex> lock(mu_);
    return cv_.wait_for(lock, kPatience, [&] { return ended_; });
  }
  int writes() {
    std::lock_guard<std::mutex> lock(mu_);
    return writes_;
  }
  v1::AnimateResponse::MessageCase last_case() {
    std::lock_guard<std::mutex> lock(mu_);
    return last_case_;
  }
  size_t last_payload_bytes() {
    std::lock_guard<std::mutex> lock(mu_);
    return last_payload_bytes_;
  }
  grpc::StatusCode end_code() {
    std::lock_guard<std::mutex> lock(mu_);
    return end_code_;
  }

 private:
  template <typename F>
  void Note(F&& change) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      change();
    }
    cv_.notify_all();
  }

  std::mutex mu_;
  std::condition_variable cv_;
  int reads_ = 0, writes_ = 0;
  v1::AnimateResponse::MessageCase last_case_ = v1::AnimateResponse::MESSAGE_NOT_SET;
  size_t last_payload_bytes_ = 0;
  bool ended_ = false;
  grpc::StatusCode end_code_ = grpc::StatusCode::UNKNOWN;
};

// A runtime on the embedded default at T = 64 with one registered identity, and one stream of it.
struct Stream {
  explicit Stream(v1::OutputFormat format) {
    ServerOptions options;
    options.uv_resolution = 64;
    options.threads = 2;
    runtime = *AvatarRuntime::Create(options);
    ServerIdentitySpec spec;
    spec.spec.seed = 3;
    id = IdentityId(runtime->fingerprint(), spec);
    EXPECT_TRUE(runtime->registry().Put(id, spec).ok());
    core = std::make_shared<StreamCore>(*runtime, [] {});
    core->Start(&transport);
    v1::StreamConfig& config = *transport.request.mutable_config();
    config.set_identity_id(id);
    config.mutable_output()->set_format(format);
    config.mutable_output()->set_width(64);
    config.set_policy(v1::LOSSLESS);
    core->ReadDone(true);
  }
  ~Stream() { core->Done(); }

  // The writes of the stream's start (the config, and the static part for Gaussian outputs).
  void CompleteStart(int writes) {
    for (int w = 1; w <= writes; ++w) {
      ASSERT_TRUE(transport.AwaitWrites(w));
      core->WriteDone(true);
    }
  }

  // Sends frame i (a changing expression, jaw and head turn; or the same frame when `fixed`) and
  // completes its write.
  void SendFrame(int i, bool fixed = false) {
    const float t = fixed ? 1.0f : static_cast<float>(i);
    v1::FlameFrame& frame = *transport.request.mutable_frame();
    frame.set_sequence(static_cast<uint64_t>(i));
    frame.mutable_expr()->Resize(8, 0.0f);
    for (int k = 0; k < 8; ++k) frame.mutable_expr()->Set(k, 0.3f * std::sin(0.7f * t + k));
    frame.mutable_jaw_pose()->Resize(3, 0.0f);
    frame.mutable_jaw_pose()->Set(0, 0.1f + 0.05f * std::sin(t));
    frame.mutable_rotation()->Resize(3, 0.0f);
    frame.mutable_rotation()->Set(1, 0.2f * std::sin(0.3f * t));
    const int writes = transport.writes();
    core->ReadDone(true);
    ASSERT_TRUE(transport.AwaitWrites(writes + 1));
    ASSERT_EQ(transport.last_case(), v1::AnimateResponse::kFrame);
    core->WriteDone(true);
  }

  std::unique_ptr<AvatarRuntime> runtime;
  std::string id;
  FakeTransport transport;
  std::shared_ptr<StreamCore> core;
};

TEST(AnimateStream, RunsConfigFramesStatsThenOk) {
  Stream s(v1::GAUSSIANS_F16);
  ASSERT_TRUE(s.transport.AwaitWrites(1));
  EXPECT_EQ(s.transport.last_case(), v1::AnimateResponse::kConfig);
  s.core->WriteDone(true);
  ASSERT_TRUE(s.transport.AwaitWrites(2));
  EXPECT_EQ(s.transport.last_case(), v1::AnimateResponse::kGaussianStatic);
  s.core->WriteDone(true);
  for (int i = 0; i < 3; ++i) s.SendFrame(i);
  EXPECT_GT(s.transport.last_payload_bytes(), 0u);
  s.transport.request.mutable_end();
  s.core->ReadDone(true);
  ASSERT_TRUE(s.transport.AwaitWrites(6));
  EXPECT_EQ(s.transport.last_case(), v1::AnimateResponse::kStats);
  s.core->WriteDone(true);
  ASSERT_TRUE(s.transport.AwaitEnd());
  EXPECT_EQ(s.transport.end_code(), grpc::StatusCode::OK);
}

TEST(AnimateStream, SteadyGaussianFramesAllocateNothing) {
  for (v1::OutputFormat format : {v1::GAUSSIANS_F16, v1::GAUSSIANS_F32}) {
    Stream s(format);
    s.CompleteStart(2);
    const long start = AllocationCount();
    for (int i = 0; i < 12; ++i) s.SendFrame(i);  // every reused buffer gets its size
    EXPECT_GT(AllocationCount() - start, 0) << "the counter sees the executor thread's allocations";
    const long before = AllocationCount();
    for (int i = 12; i < 20; ++i) s.SendFrame(i);
    EXPECT_EQ(AllocationCount() - before, 0) << v1::OutputFormat_Name(format);
  }
}

TEST(AnimateStream, ImageFramesAllocateOnlyWhatTheEncoderDoes) {
  for (v1::OutputFormat format : {v1::JPEG, v1::PNG}) {
    Stream s(format);
    s.CompleteStart(1);
    for (int i = 0; i < 12; ++i) s.SendFrame(i, /*fixed=*/true);
    const long before = AllocationCount();
    constexpr int kFrames = 8;
    for (int i = 12; i < 12 + kFrames; ++i) s.SendFrame(i, /*fixed=*/true);
    const long per_frame = AllocationCount() - before;

    // The encoder alone, on a frame of the same size, warm.
    const std::vector<float> rgb(64 * 64 * 3, 0.5f);
    ImageEncoding encoding;
    encoding.format = format == v1::PNG ? ImageFormat::kPng : ImageFormat::kJpeg;
    encoding.identity_id = s.id;
    encoding.model_fingerprint = s.runtime->fingerprint();
    ImageEncoder encoder;
    std::string out;
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(encoder.Encode(rgb.data(), 64, 64, encoding, out).ok());
    const long encoder_before = AllocationCount();
    for (int i = 0; i < kFrames; ++i) ASSERT_TRUE(encoder.Encode(rgb.data(), 64, 64, encoding, out).ok());
    const long encoder_alone = AllocationCount() - encoder_before;
    std::printf("  %s: %ld allocations in %d stream frames, %ld in the encoder alone\n",
                v1::OutputFormat_Name(format).c_str(), per_frame, kFrames, encoder_alone);
    EXPECT_GT(encoder_alone, 0) << "the counter is live";
    EXPECT_EQ(per_frame, encoder_alone) << v1::OutputFormat_Name(format);
  }
}

}  // namespace
}  // namespace gaia
