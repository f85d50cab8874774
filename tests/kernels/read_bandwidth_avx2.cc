// AVX2 sequential read loop for the bandwidth probe (compiled with -mavx2).
#include <immintrin.h>

#include <cstddef>
#include <cstdint>

namespace t2mx::kernels::bench {

std::uint64_t sum_bytes_avx2(const void* data, std::size_t bytes) {
  const auto* p = static_cast<const __m256i*>(data);
  __m256i a0 = _mm256_setzero_si256(), a1 = a0, a2 = a0, a3 = a0;
  __m256i a4 = a0, a5 = a0, a6 = a0, a7 = a0;
  for (std::size_t i = 0; i < bytes / 32; i += 8) {
    a0 = _mm256_add_epi64(a0, _mm256_load_si256(p + i));
    a1 = _mm256_add_epi64(a1, _mm256_load_si256(p + i + 1));
    a2 = _mm256_add_epi64(a2, _mm256_load_si256(p + i + 2));
    a3 = _mm256_add_epi64(a3, _mm256_load_si256(p + i + 3));
    a4 = _mm256_add_epi64(a4, _mm256_load_si256(p + i + 4));
    a5 = _mm256_add_epi64(a5, _mm256_load_si256(p + i + 5));
    a6 = _mm256_add_epi64(a6, _mm256_load_si256(p + i + 6));
    a7 = _mm256_add_epi64(a7, _mm256_load_si256(p + i + 7));
  }
  __m256i s =
      _mm256_add_epi64(_mm256_add_epi64(_mm256_add_epi64(a0, a1), _mm256_add_epi64(a2, a3)),
                       _mm256_add_epi64(_mm256_add_epi64(a4, a5), _mm256_add_epi64(a6, a7)));
  alignas(32) std::uint64_t lanes[4];
  _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), s);
  return lanes[0] + lanes[1] + lanes[2] + lanes[3];
}

}  // namespace t2mx::kernels::bench
