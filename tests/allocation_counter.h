// File: allocation_counter.h — how many times the test binary has called operator new
// (allocation_counter.cc replaces the global one with a counting version), for tests that a
// steady state allocates nothing: the renderer's frames, the server's stream frames.
#pragma once

namespace gaia {

long AllocationCount();

}  // namespace gaia
