// The reading side of a stream without a network: chunk reassembly, the sink's payloads, in-band
// statuses, the server's drop count, bytes and latencies.
#include "client/stream_receiver.h"

#include <utility>
#include <vector>

#include "client/chunk_assembler.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace gaia::client {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

class RecordingSink : public StreamSink {
 public:
  absl::Status OnGaussianStatic(const std::string& payload) override {
    statics.push_back(payload);
    return absl::OkStatus();
  }
  absl::Status OnFrame(uint64_t sequence, const std::string& payload) override {
    frames.emplace_back(sequence, payload);
    return fail_frames ? absl::InternalError("disk full") : absl::OkStatus();
  }
  std::vector<std::string> statics;
  std::vector<std::pair<uint64_t, std::string>> frames;
  bool fail_frames = false;
};

gaia::v1::AnimateResponse FrameChunk(uint64_t sequence, int index, int count,
                                     const std::string& bytes) {
  gaia::v1::AnimateResponse r;
  gaia::v1::Frame& f = *r.mutable_frame();
  f.set_sequence(sequence);
  f.set_chunk_index(index);
  f.set_chunk_count(count);
  f.set_payload(bytes);
  return r;
}

gaia::v1::AnimateResponse StaticChunk(int index, int count, const std::string& bytes) {
  gaia::v1::AnimateResponse r;
  r.mutable_gaussian_static()->set_chunk_index(index);
  r.mutable_gaussian_static()->set_chunk_count(count);
  r.mutable_gaussian_static()->set_payload(bytes);
  return r;
}

gaia::v1::AnimateResponse Status(gaia::v1::InBandStatus::Level level, int code,
                                 const std::string& message) {
  gaia::v1::AnimateResponse r;
  r.mutable_status()->set_level(level);
  r.mutable_status()->set_code(code);
  r.mutable_status()->set_message(message);
  return r;
}

TEST(ClientChunks, ReassembleInOrderAndRejectDisorder) {
  ChunkAssembler chunks("frame");
  absl::StatusOr<std::optional<std::string>> part = chunks.Add(7, 0, 3, "ab");
  ASSERT_TRUE(part.ok());
  EXPECT_FALSE(part->has_value());
  EXPECT_TRUE(chunks.pending());
  ASSERT_TRUE(chunks.Add(7, 1, 3, "cd").ok());
  part = chunks.Add(7, 2, 3, "e");
  ASSERT_TRUE(part.ok() && part->has_value());
  EXPECT_EQ(**part, "abcde");
  EXPECT_FALSE(chunks.pending());
  part = chunks.Add(8, 0, 0, "whole");  // unsplit
  ASSERT_TRUE(part.ok() && part->has_value());
  EXPECT_EQ(**part, "whole");

  ASSERT_TRUE(chunks.Add(9, 0, 2, "x").ok());
  EXPECT_THAT(std::string(chunks.Add(10, 0, 2, "y").status().message()),
              HasSubstr("frame 10: chunk arrived before frame 9 was complete"));
  ChunkAssembler skipping("frame");
  EXPECT_THAT(std::string(skipping.Add(3, 1, 2, "x").status().message()),
              HasSubstr("frame 3: chunk_index 1 of 2, expected 0 of 2"));
  EXPECT_THAT(std::string(skipping.Add(3, 2, 2, "x").status().message()),
              HasSubstr("chunk_index 2 of chunk_count 2 is out of range"));
}

TEST(ClientStreamReceiver, HandsWholePayloadsToTheSinkAndCounts) {
  RecordingSink sink;
  SendTimes send_times;
  const Clock::time_point start = Clock::now();
  send_times.Record(0, start);
  send_times.Record(1, start);
  StreamReceiver receiver(&sink, &send_times);

  gaia::v1::AnimateResponse config;
  config.mutable_config()->set_identity_id("abc");
  gaia::v1::AnimateResponse keepalive;
  keepalive.mutable_keepalive();
  gaia::v1::AnimateResponse stats;
  stats.mutable_stats()->set_frames_dropped_stale(4);
  for (const gaia::v1::AnimateResponse& r :
       {config, StaticChunk(0, 2, "ST"), StaticChunk(1, 2, "AT"), FrameChunk(0, 0, 2, "fr"),
        keepalive, FrameChunk(0, 1, 2, "ame0"), FrameChunk(1, 0, 1, "frame1"),
        FrameChunk(5, 0, 1, "never sent"), stats}) {
    ASSERT_TRUE(receiver.Receive(r).ok());
  }
  EXPECT_EQ(sink.statics, std::vector<std::string>{"STAT"});
  ASSERT_EQ(sink.frames.size(), 3u);
  EXPECT_EQ(sink.frames[0], (std::pair<uint64_t, std::string>{0, "frame0"}));
  EXPECT_EQ(sink.frames[1], (std::pair<uint64_t, std::string>{1, "frame1"}));
  EXPECT_EQ(receiver.stats().frames_received, 3u);
  EXPECT_EQ(receiver.stats().frames_dropped, 4u);
  EXPECT_EQ(receiver.stats().payload_bytes, 4u + 6 + 6 + 10);
  ASSERT_EQ(receiver.stats().latencies_ms.size(), 2u);  // frame 5 was never written
  EXPECT_GE(receiver.stats().latencies_ms[0], 0.0);
  EXPECT_TRUE(receiver.in_band_error().ok());
}

TEST(ClientStreamReceiver, KeepsTheFirstInBandErrorAndPassesSinkErrors) {
  RecordingSink sink;
  SendTimes send_times;
  StreamReceiver receiver(&sink, &send_times);
  ASSERT_TRUE(receiver.Receive(Status(gaia::v1::InBandStatus::WARNING, 0, "slow")).ok());
  EXPECT_TRUE(receiver.in_band_error().ok());
  ASSERT_TRUE(receiver.Receive(Status(gaia::v1::InBandStatus::ERROR, 3, "expr: 120 values")).ok());
  ASSERT_TRUE(receiver.Receive(Status(gaia::v1::InBandStatus::ERROR, 13, "later")).ok());
  EXPECT_EQ(receiver.in_band_error().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(receiver.in_band_error().message()), HasSubstr("expr: 120 values"));

  sink.fail_frames = true;
  EXPECT_EQ(receiver.Receive(FrameChunk(0, 0, 1, "x")).message(), "disk full");
  EXPECT_THAT(std::string(receiver.Receive(FrameChunk(1, 1, 1, "x")).message()),
              HasSubstr("out of range"));
}

TEST(ClientStreamReceiver, CountsWithoutASink) {
  SendTimes send_times;
  StreamReceiver receiver(nullptr, &send_times);
  ASSERT_TRUE(receiver.Receive(StaticChunk(0, 1, "S")).ok());
  ASSERT_TRUE(receiver.Receive(FrameChunk(0, 0, 1, "F")).ok());
  EXPECT_EQ(receiver.stats().frames_received, 1u);
  EXPECT_EQ(receiver.stats().payload_bytes, 2u);
}

}  // namespace
}  // namespace gaia::client
