// File: outbound_queue.h
//
// OutboundQueue: the responses of one Animate stream waiting to be written, in order. It is a
// ring of messages that keep their buffers from one use to the next (the reactor's message is
// swapped with the front one on each write), so a steady stream queues and writes without
// allocating. Each entry remembers whether it belongs to a produced frame, so that LATEST can
// drop a frame that has not started writing.
//
//   FillFrame(queue.Push(id, /*frame_start=*/true).mutable_frame());   // under the stream's lock
//   queue.PopInto(reactor->response);                                  // then StartWrite
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "gaia/v1/avatar.pb.h"
#include "server/ring.h"

namespace gaia {

class OutboundQueue {
 public:
  // `frame_id`: 0 for a message that is not part of a frame; `frame_start`: the first chunk.
  struct Tag {
    uint64_t frame_id = 0;
    bool frame_start = false;
  };

  // A message to fill at the back (it holds whatever it held when last used).
  v1::AnimateResponse& Push(Tag tag);
  // A whole frame as chunks of at most `max_payload` payload bytes (one message when it fits: the
  // frame is swapped in, so `frame` comes back holding reusable buffers).
  void PushFrame(v1::Frame& frame, uint64_t frame_id, size_t max_payload);
  // `payload` (the identity-constant Gaussian part) as chunks of at most `max_payload` bytes.
  void PushStatic(std::string_view payload, size_t max_payload);

  bool empty() const { return slots_.empty(); }
  // Swaps the front message into `out`, removes it and returns its tag. Not empty.
  Tag PopInto(v1::AnimateResponse& out);
  // Frames the writer has begun are no longer droppable: clears the frame id of its queued chunks.
  void MarkStarted(uint64_t frame_id);
  // Removes the chunks of every frame still droppable (frame id ≠ 0), keeping the order of the
  // rest; returns how many frames went (their first chunks).
  int DropFrames();
  void Clear() { slots_.Clear(); }

 private:
  struct Slot {
    v1::AnimateResponse message;
    Tag tag;
  };

  Ring<Slot> slots_;
};

}  // namespace gaia
