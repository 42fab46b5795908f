// OutboundQueue (server/outbound_queue.h): frames split into chunks that cover the payload in
// order, messages reused from one write to the next, LATEST's drop of frames not yet started.
#include "server/outbound_queue.h"

#include <string>

#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

v1::Frame FrameWith(const std::string& payload, uint64_t sequence) {
  v1::Frame frame;
  frame.set_sequence(sequence);
  frame.set_format(v1::GAUSSIANS_F16);
  frame.set_payload(payload);
  frame.mutable_timings()->set_render_ms(1.5);
  return frame;
}

TEST(OutboundQueue, ChunksCoverThePayloadInOrder) {
  OutboundQueue queue;
  const std::string payload(10001, 'a');
  v1::Frame frame = FrameWith(payload, 9);
  queue.PushFrame(frame, 1, 4000);
  std::string joined;
  v1::AnimateResponse out;
  int chunks = 0;
  while (!queue.empty()) {
    const OutboundQueue::Tag tag = queue.PopInto(out);
    ASSERT_TRUE(out.has_frame());
    EXPECT_EQ(tag.frame_start, chunks == 0);
    EXPECT_EQ(out.frame().chunk_index(), chunks);
    EXPECT_EQ(out.frame().chunk_count(), 3);
    EXPECT_EQ(out.frame().sequence(), 9u);
    EXPECT_EQ(out.frame().timings().render_ms(), 1.5);
    joined += out.frame().payload();
    ++chunks;
  }
  EXPECT_EQ(chunks, 3);
  EXPECT_EQ(out.frame().payload().size(), 2001u);
  EXPECT_EQ(joined, payload);

  v1::Frame empty = FrameWith("", 1);
  queue.PushFrame(empty, 2, 10);
  queue.PopInto(out);
  EXPECT_TRUE(queue.empty());
  EXPECT_EQ(out.frame().chunk_count(), 1);
  queue.PushStatic(std::string(25, 's'), 10);
  int statics = 0;
  for (; !queue.empty(); ++statics) queue.PopInto(out);
  EXPECT_EQ(statics, 3);
  EXPECT_EQ(out.gaussian_static().chunk_index(), 2);
  EXPECT_EQ(out.gaussian_static().payload(), "sssss");
}

TEST(OutboundQueue, AWholeFrameIsSwappedInAndItsBuffersComeBack) {
  OutboundQueue queue;
  v1::AnimateResponse writer;
  v1::Frame frame = FrameWith(std::string(5000, 'x'), 1);
  for (int i = 0; i < 6; ++i) {  // the frame's and the writer's buffers circulate through the ring
    frame.set_sequence(static_cast<uint64_t>(i));
    frame.mutable_payload()->assign(5000, static_cast<char>('a' + i));
    queue.PushFrame(frame, static_cast<uint64_t>(i + 1), 1 << 20);
    queue.PopInto(writer);
    EXPECT_EQ(writer.frame().sequence(), static_cast<uint64_t>(i));
    EXPECT_EQ(writer.frame().payload(), std::string(5000, static_cast<char>('a' + i)));
  }
  // After one turn of the ring every message the frame gets back has a payload buffer already.
  EXPECT_GE(frame.payload().capacity(), 5000u);
}

TEST(OutboundQueue, DropFramesKeepsTheOtherMessagesInOrder) {
  OutboundQueue queue;
  queue.Push({}).mutable_config()->set_identity_id("c");
  v1::Frame a = FrameWith(std::string(30, 'a'), 1), b = FrameWith("b", 2);
  queue.PushFrame(a, 1, 10);  // three chunks
  queue.Push({}).mutable_keepalive();
  queue.PushFrame(b, 2, 10);
  v1::AnimateResponse out;
  EXPECT_TRUE(queue.PopInto(out).frame_id == 0);  // the config
  const OutboundQueue::Tag first = queue.PopInto(out);  // frame 1 starts writing
  EXPECT_TRUE(first.frame_start);
  queue.MarkStarted(first.frame_id);
  EXPECT_EQ(queue.DropFrames(), 1);  // frame 2 goes; frame 1's other chunks stay
  int chunks = 0, keepalives = 0;
  while (!queue.empty()) {
    queue.PopInto(out);
    chunks += out.has_frame();
    keepalives += out.has_keepalive();
    if (out.has_frame()) {
      EXPECT_EQ(out.frame().sequence(), 1u);
    }
  }
  EXPECT_EQ(chunks, 2);
  EXPECT_EQ(keepalives, 1);
}

}  // namespace
}  // namespace gaia
