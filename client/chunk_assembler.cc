#include "client/chunk_assembler.h"

#include "absl/strings/str_format.h"

namespace gaia::client {

absl::StatusOr<std::optional<std::string>> ChunkAssembler::Add(uint64_t key, int index, int count,
                                                               std::string_view bytes) {
  if (count == 0 && index == 0) count = 1;
  if (count < 1 || index < 0 || index >= count) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s %d: chunk_index %d of chunk_count %d is out of range", what_, key, index, count));
  }
  if (pending() && key != key_) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s %d: chunk arrived before %s %d was complete (%d of %d chunks)", what_,
                        key, what_, key_, next_index_, count_));
  }
  if (index != next_index_ || (pending() && count != count_)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s %d: chunk_index %d of %d, expected %d of %d", what_, key, index, count,
                        next_index_, pending() ? count_ : count));
  }
  if (index == 0) {
    key_ = key;
    count_ = count;
    payload_.clear();
  }
  payload_.append(bytes);
  next_index_ = index + 1;
  if (next_index_ < count_) return std::nullopt;
  next_index_ = 0;
  return std::move(payload_);
}

}  // namespace gaia::client
