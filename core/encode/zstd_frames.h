// File: zstd_frames.h
//
// The zstd side of the raw Gaussian formats (docs/gaussian-buffers.md): a body is sent as one
// or more zstd frames, each declaring its content size and carrying a checksum, so a decoder
// knows the body's size before it inflates it and corrupt bytes are caught.
//
//   ZstdCompressor c = NewFastCompressor();
//   AppendCompressed(c.get(), body.data(), body.size(), scratch, out);
//   RETURN_IF_ERROR(DecompressFrames(packed, body_size, body));   // "zstd frames …" errors
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"

struct ZSTD_CCtx_s;

namespace gaia {

struct ZstdCompressorDeleter {
  void operator()(ZSTD_CCtx_s* c) const;
};
using ZstdCompressor = std::unique_ptr<ZSTD_CCtx_s, ZstdCompressorDeleter>;

// Level 1's fast strategy made faster on byte planes of noise-like low bytes, where matches are
// rare: a small hash table (2^10), matches of 7 bytes or more, a search that skips ahead fast
// where it finds none (targetLength), the literals still Huffman-coded; content size and checksum
// in every frame. Measured on a GAUSSIANS_Q T = 256 body: 1.37 → 0.61 ms, 247 → 259 KB.
ZstdCompressor NewFastCompressor();

// Appends one zstd frame of data[0..n) to `out`; `scratch` keeps its size across calls (a
// stream's frames allocate nothing). Nothing is appended if zstd fails (it does not on a bound-
// sized buffer).
void AppendCompressed(ZSTD_CCtx_s* c, const uint8_t* data, size_t n, std::vector<uint8_t>& scratch, std::string& out);

// Appends data[0..n) as one zstd frame at `level` (default parameters, content size and checksum):
// for parts sent once, where size matters more than time.
void AppendCompressedAtLevel(const uint8_t* data, size_t n, int level, std::string& out);

// The summed content sizes of the zstd frames that make up `packed` exactly, or −1 where one is
// not a frame, does not declare its size or the sum exceeds INT32_MAX.
int64_t ContentSizeOfFrames(std::string_view packed);

// Inflates `packed` (frames whose contents sum to `size`) into `body` (resized to `size`).
// INVALID_ARGUMENT "zstd frames missing, corrupt or of the wrong size" or "zstd: <reason>".
absl::Status DecompressFrames(std::string_view packed, size_t size, std::vector<uint8_t>& body);

}  // namespace gaia
