#include "server/outbound_queue.h"

#include <algorithm>

namespace gaia {
namespace {

size_t Chunks(size_t payload_bytes, size_t max_payload) {
  return std::max<size_t>(1, (payload_bytes + max_payload - 1) / max_payload);
}

}  // namespace

v1::AnimateResponse& OutboundQueue::Push(Tag tag) {
  Slot& slot = slots_.Push();
  slot.tag = tag;
  return slot.message;
}

void OutboundQueue::PushFrame(v1::Frame& frame, uint64_t frame_id, size_t max_payload) {
  const std::string& payload = frame.payload();
  const size_t chunks = Chunks(payload.size(), max_payload);
  if (chunks == 1) {
    frame.set_chunk_index(0);
    frame.set_chunk_count(1);
    Push({frame_id, true}).mutable_frame()->Swap(&frame);
    return;
  }
  for (size_t i = 0; i < chunks; ++i) {
    v1::Frame* f = Push({frame_id, i == 0}).mutable_frame();
    f->set_sequence(frame.sequence());
    f->set_time_code(frame.time_code());
    f->set_format(frame.format());
    f->mutable_payload()->assign(payload, i * max_payload, max_payload);
    f->set_chunk_index(static_cast<int>(i));
    f->set_chunk_count(static_cast<int>(chunks));
    *f->mutable_timings() = frame.timings();
    f->set_width(frame.width());
    f->set_height(frame.height());
  }
}

void OutboundQueue::PushStatic(std::string_view payload, size_t max_payload) {
  const size_t chunks = Chunks(payload.size(), max_payload);
  for (size_t i = 0; i < chunks; ++i) {
    v1::GaussianStatic* g = Push({}).mutable_gaussian_static();
    g->mutable_payload()->assign(payload.substr(i * max_payload, max_payload));
    g->set_chunk_index(static_cast<int>(i));
    g->set_chunk_count(static_cast<int>(chunks));
  }
}

OutboundQueue::Tag OutboundQueue::PopInto(v1::AnimateResponse& out) {
  Slot& front = slots_.Front();
  out.Swap(&front.message);
  const Tag tag = front.tag;
  slots_.PopFront();
  return tag;
}

void OutboundQueue::MarkStarted(uint64_t frame_id) {
  for (size_t i = 0; i < slots_.size(); ++i) {
    if (slots_.At(i).tag.frame_id == frame_id) slots_.At(i).tag.frame_id = 0;
  }
}

int OutboundQueue::DropFrames() {
  int dropped = 0;
  slots_.Filter([&](const Slot& slot) {
    if (slot.tag.frame_id == 0) return true;
    dropped += slot.tag.frame_start ? 1 : 0;
    return false;
  });
  return dropped;
}

}  // namespace gaia
