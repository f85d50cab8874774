// Sequential read bandwidth of this machine, measured with vector loads (a scalar loop
// under-reads by ~20 %, which would flatter a kernel compared with it). For the kernel
// benchmark, which reports weight streaming as a fraction of it.
#pragma once

#include <cstddef>
#include <cstdint>

#include "platform/thread_pool.h"

namespace t2mx::kernels::bench {

// Sums `bytes` (a multiple of 256) at `data` with AVX2 loads and several accumulators;
// the sum keeps the loads from being optimised away. The CPU must have AVX2.
std::uint64_t sum_bytes_avx2(const void* data, std::size_t bytes);

// Seconds for one read of the buffer, split into one contiguous range per thread of `pool`.
double read_pass_seconds(const std::uint8_t* buffer, std::size_t bytes, platform::ThreadPool& pool);

// Best-of-`passes` read bandwidth in bytes per second over a buffer of `bytes`, split into
// one contiguous range per thread of `pool`.
double measure_read_bandwidth(const std::uint8_t* buffer, std::size_t bytes,
                              platform::ThreadPool& pool, int passes);

}  // namespace t2mx::kernels::bench
