// Read-bandwidth probe (see read_bandwidth.h).
#include "tests/kernels/read_bandwidth.h"

#include <atomic>

#include "platform/clock.h"

namespace t2mx::kernels::bench {

double read_pass_seconds(const std::uint8_t* buffer, std::size_t bytes,
                         platform::ThreadPool& pool) {
  constexpr std::size_t kGranule = 4096;
  std::atomic<std::uint64_t> sink{0};
  const std::int64_t start = platform::monotonic_ns();
  pool.parallel_for_per_thread(bytes / kGranule, 1, [&](std::size_t begin, std::size_t end) {
    sink.fetch_add(sum_bytes_avx2(buffer + begin * kGranule, (end - begin) * kGranule));
  });
  const double seconds = static_cast<double>(platform::monotonic_ns() - start) * 1e-9;
  // The sum must be used, or the loads could go; it never equals this in practice.
  return sink.load() == 0x5eed ? seconds + 1e-12 : seconds;
}

double measure_read_bandwidth(const std::uint8_t* buffer, std::size_t bytes,
                              platform::ThreadPool& pool, int passes) {
  double best = 0.0;
  for (int pass = 0; pass < passes; ++pass) {
    const double rate = static_cast<double>(bytes) / read_pass_seconds(buffer, bytes, pool);
    if (rate > best) best = rate;
  }
  return best;
}

}  // namespace t2mx::kernels::bench
