// Fuzz target: bytes as a track .npz (VHAP/GaussianAvatars layout) → ParseNpz → TrackFromNpz,
// the path of `gaia-client replay TRACK.npz`.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "client/track_npz.h"
#include "fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto npz = gaia::ParseNpz(std::string_view(reinterpret_cast<const char*>(data), size));
  gaia::fuzz::ExpectOkOrExplained(npz);
  if (npz.ok()) gaia::fuzz::ExpectOkOrExplained(gaia::client::TrackFromNpz(*npz));
  return 0;
}
