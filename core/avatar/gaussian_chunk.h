// File: gaussian_chunk.h
// The work one thread-pool task of the per-frame units takes: compose (Eq. 6), lift (Eq. 7–9)
// and skin (Eq. 10) split their Gaussians (texels for compose) into runs of this many, large
// enough that a task outweighs its hand-off and small enough that two cores balance.
#pragma once

namespace gaia {

inline constexpr int kGaussianChunk = 2048;

}  // namespace gaia
