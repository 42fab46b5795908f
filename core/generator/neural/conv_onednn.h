// File: conv_onednn.h
//
// The fast backend of conv_kernels.h: oneDNN (libdnnl 2.6) primitives, one per layer shape,
// created once with NHWC activations and the weight layout oneDNN prefers ("any"). Each Run
// reorders this call's OIHW W'' into that layout (stylegan2.md §4: cheap next to the conv),
// then executes conv (stride 1, pad 1) or deconv (stride 2, pad 0). Scratchpads are user-mode
// and owned by the executor, so executors of different workspaces run concurrently. oneDNN
// threads with OpenMP (OMP_NUM_THREADS, default all cores); the ThreadPool is not used here.
#pragma once

#include <memory>

#include "core/generator/neural/conv_kernels.h"

namespace gaia {

std::unique_ptr<ConvBackend> NewOneDnnConvBackend();

}  // namespace gaia
