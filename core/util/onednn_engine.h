// File: onednn_engine.h
//
// The process's one oneDNN CPU engine, shared by every oneDNN user (the neural generator's
// convolutions, the face nets). Made on first use and never destroyed (primitives cached
// beside it may outlive static destruction). Include only where dnnl.hpp is on the path.
#pragma once

#include "dnnl.hpp"

namespace gaia {

inline const dnnl::engine& OneDnnCpuEngine() {
  static const dnnl::engine* engine = new dnnl::engine(dnnl::engine::kind::cpu, 0);
  return *engine;
}

}  // namespace gaia
