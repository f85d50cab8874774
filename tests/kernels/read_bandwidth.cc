// Read-bandwidth probe (see read_bandwidth.h).
#include "tests/kernels/read_bandwidth.h"

#include <atomic>

#include "platform/clock.h"

namespace t2mx::kernels::bench {

double measure_read_bandwidth(const std::uint8_t* buffer, std::size_t bytes,
                              platform::ThreadPool& pool, int passes) {
  constexpr std::size_t kGranule = 4096;
  std::atomic<std::uint64_t> sink{0};
  double best = 0.0;
  for (int pass = 0; pass < passes; ++pass) {
    const std::int64_t start = platform::monotonic_ns();
    pool.parallel_for_per_thread(bytes / kGranule, 1, [&](std::size_t begin, std::size_t end) {
      sink.fetch_add(sum_bytes_avx2(buffer + begin * kGranule, (end - begin) * kGranule));
    });
    const double seconds = static_cast<double>(platform::monotonic_ns() - start) * 1e-9;
    const double rate = static_cast<double>(bytes) / seconds;
    if (rate > best) best = rate;
  }
  if (sink.load() == 42) best += 0.0;  // keeps the sums alive
  return best;
}

}  // namespace t2mx::kernels::bench
