// Monotonic time for profiling and streaming deadlines.
#pragma once

#include <cstdint>

namespace t2mx::platform {

// Nanoseconds on a monotonic clock with an arbitrary epoch (CLOCK_MONOTONIC).
std::int64_t monotonic_ns();

}  // namespace t2mx::platform
