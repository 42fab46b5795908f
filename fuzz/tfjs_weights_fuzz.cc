// Fuzz target: face-model weight files (tfjs). The input up to its first NUL byte is the
// manifest JSON; the bytes after it are what every shard path of the manifest reads (so a
// group's shards concatenate copies of them) → ParseTfjsWeights, the path of LoadFaceModels.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/face/tfjs_weights.h"
#include "fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const size_t nul = input.find('\0');
  const std::string_view manifest = input.substr(0, nul);
  const std::string shard(nul == std::string_view::npos ? std::string_view() : input.substr(nul + 1));
  gaia::fuzz::ExpectOkOrExplained(gaia::ParseTfjsWeights(
      "fuzz-weights_manifest.json", manifest, [&](const std::string&) -> absl::StatusOr<std::string> { return shard; }));
  return 0;
}
