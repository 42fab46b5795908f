#include "core/encode/zstd_frames.h"

// For ZSTD_c_literalCompressionMode (experimental in zstd 1.5; Debian 12 ships 1.5.4).
#define ZSTD_STATIC_LINKING_ONLY
#include <zstd.h>

#include <algorithm>
#include <climits>

#include "absl/strings/str_format.h"

namespace gaia {

void ZstdCompressorDeleter::operator()(ZSTD_CCtx_s* c) const { ZSTD_freeCCtx(c); }

ZstdCompressor NewFastCompressor() {
  ZSTD_CCtx* c = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(c, ZSTD_c_compressionLevel, 1);
  ZSTD_CCtx_setParameter(c, ZSTD_c_hashLog, 10);
  ZSTD_CCtx_setParameter(c, ZSTD_c_minMatch, 7);
  ZSTD_CCtx_setParameter(c, ZSTD_c_targetLength, 24);
  ZSTD_CCtx_setParameter(c, ZSTD_c_literalCompressionMode, ZSTD_ps_enable);
  ZSTD_CCtx_setParameter(c, ZSTD_c_checksumFlag, 1);
  return ZstdCompressor(c);
}

void AppendCompressed(ZSTD_CCtx_s* c, const uint8_t* data, size_t n, std::vector<uint8_t>& scratch, std::string& out) {
  scratch.resize(std::max(scratch.size(), ZSTD_compressBound(n)));
  const size_t packed = ZSTD_compress2(c, scratch.data(), scratch.size(), data, n);
  if (!ZSTD_isError(packed)) out.append(reinterpret_cast<const char*>(scratch.data()), packed);
}

void AppendCompressedAtLevel(const uint8_t* data, size_t n, int level, std::string& out) {
  ZstdCompressor c(ZSTD_createCCtx());
  ZSTD_CCtx_setParameter(c.get(), ZSTD_c_compressionLevel, level);
  ZSTD_CCtx_setParameter(c.get(), ZSTD_c_checksumFlag, 1);
  const size_t at = out.size();
  out.resize(at + ZSTD_compressBound(n));
  const size_t packed = ZSTD_compress2(c.get(), out.data() + at, out.size() - at, data, n);
  out.resize(ZSTD_isError(packed) ? at : at + packed);
}

int64_t ContentSizeOfFrames(std::string_view packed) {
  int64_t total = 0;
  if (packed.empty()) return -1;
  while (!packed.empty()) {
    const unsigned long long content = ZSTD_getFrameContentSize(packed.data(), packed.size());
    const size_t frame = ZSTD_findFrameCompressedSize(packed.data(), packed.size());
    if (content == ZSTD_CONTENTSIZE_UNKNOWN || content == ZSTD_CONTENTSIZE_ERROR || ZSTD_isError(frame) ||
        frame == 0) {
      return -1;
    }
    if (content > static_cast<unsigned long long>(INT32_MAX) - static_cast<unsigned long long>(total)) return -1;
    total += static_cast<int64_t>(content);
    packed.remove_prefix(frame);
  }
  return total;
}

absl::Status DecompressFrames(std::string_view packed, size_t size, std::vector<uint8_t>& body) {
  if (ContentSizeOfFrames(packed) != static_cast<int64_t>(size)) {
    return absl::InvalidArgumentError("zstd frames missing, corrupt or of the wrong size");
  }
  body.resize(size);
  const size_t got = ZSTD_decompress(body.data(), body.size(), packed.data(), packed.size());
  if (ZSTD_isError(got) || got != size) {
    return absl::InvalidArgumentError(
        absl::StrFormat("zstd: %s", ZSTD_isError(got) ? ZSTD_getErrorName(got) : "short body"));
  }
  return absl::OkStatus();
}

}  // namespace gaia
