// The decoders of raw Gaussian buffers (core/encode): every input as a static part of
// GAUSSIANS_F32/F16 and of GAUSSIANS_Q, and as a frame of each applied to a fixed static part
// of N = 8 Gaussians with D = 3 dynamic (fuzz/make_corpus.py writes frames of that shape),
// GAUSSIANS_Q's on a 4 × 4 grid.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/encode/gaussian_buffer.h"
#include "core/encode/gaussian_quantized.h"
#include "fuzz/fuzz_check.h"

namespace {

constexpr int kN = 8;
const std::vector<int> kDynamic = {1, 4, 6};
// GAUSSIANS_Q's layout: the 8 Gaussians on a 4 × 4 grid, some with a Gaussian above.
const std::vector<int> kTexel = {0, 1, 2, 4, 5, 6, 8, 9};

gaia::GaussianCloud FixedCanonical() {
  gaia::GaussianCloud c(kN, 1);
  for (int g = 0; g < kN; ++g) {
    c.SetRotation(g, Eigen::Vector4f(1, 0.1f * g, 0, 0));
    for (int i = 0; i < 3; ++i) c.scales[3 * g + i] = 0.01f;
    c.opacities[g] = 0.5f;
  }
  return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace gaia;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  fuzz::ExpectOkOrExplained(DecodeGaussianStatic(bytes));
  fuzz::ExpectOkOrExplained(DecodeGaussianQuantizedStatic(bytes));
  GaussianCloud cloud = FixedCanonical();
  fuzz::ExpectOkOrExplained(ApplyGaussianDynamic(bytes, kDynamic, cloud));
  static const std::string static_part = EncodeGaussianQuantizedStatic(FixedCanonical(), {4, kTexel, kDynamic});
  absl::StatusOr<GaussianQuantizedStatic> part = DecodeGaussianQuantizedStatic(static_part);
  if (!part.ok()) std::abort();
  GaussianCloud decoded;
  fuzz::ExpectOkOrExplained(ApplyGaussianQuantized(bytes, *part, decoded));
  return 0;
}
