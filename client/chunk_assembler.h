// File: chunk_assembler.h
//
// Reassembles payloads the server split into chunks (Frame / GaussianStatic: chunk_index of
// chunk_count, consecutive on the stream). chunk_count 0 means an unsplit payload.
//
//   ChunkAssembler frames("frame");
//   ASSIGN_OR_RETURN(std::optional<std::string> whole,
//                    frames.Add(f.sequence(), f.chunk_index(), f.chunk_count(), f.payload()));
//   if (whole.has_value()) ... the complete payload of frame f.sequence() ...
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"

namespace gaia::client {

class ChunkAssembler {
 public:
  // `what` names the payloads in errors ("frame", "gaussian_static").
  explicit ChunkAssembler(std::string what) : what_(std::move(what)) {}

  // Adds chunk `index` of `count` of the payload `key` (a frame's sequence); returns the whole
  // payload once its last chunk arrived, nullopt before. INVALID_ARGUMENT for chunks out of
  // order, a count that changes, or a new key before the previous payload is complete, e.g.
  // "frame 12: chunk_index 2, expected 1 (of 3)".
  absl::StatusOr<std::optional<std::string>> Add(uint64_t key, int index, int count,
                                                 std::string_view bytes);

  // True while a payload is partly received.
  bool pending() const { return next_index_ > 0; }

 private:
  std::string what_;
  uint64_t key_ = 0;
  int count_ = 0;
  int next_index_ = 0;
  std::string payload_;
};

}  // namespace gaia::client
