// GELU (exact erf form, as nn.GELU()) for AVX2 + FMA (compiled with -mavx2 -mfma). erf is
// the 13/8-degree rational approximation whose coefficients Eigen's generic_fast_erf_float
// publishes (accurate to a few ulp on [-4, 4]; erf is +-1 in float outside), written here
// with intrinsics. libm's erff per element would cost more than the int8 layers around it.
#include <immintrin.h>

#include <cstring>

namespace t2mx::kernels::x86 {
namespace {

__m256 gelu8(__m256 v) {
  const __m256 z = _mm256_mul_ps(v, _mm256_set1_ps(0.70710678118654752f));
  const __m256 x = _mm256_max_ps(_mm256_min_ps(z, _mm256_set1_ps(4.0f)), _mm256_set1_ps(-4.0f));
  const __m256 x2 = _mm256_mul_ps(x, x);
  __m256 p = _mm256_fmadd_ps(x2, _mm256_set1_ps(-2.72614225801306e-10f),
                             _mm256_set1_ps(2.77068142495902e-08f));
  p = _mm256_fmadd_ps(x2, p, _mm256_set1_ps(-2.10102402082508e-06f));
  p = _mm256_fmadd_ps(x2, p, _mm256_set1_ps(-5.69250639462346e-05f));
  p = _mm256_fmadd_ps(x2, p, _mm256_set1_ps(-7.34990630326855e-04f));
  p = _mm256_fmadd_ps(x2, p, _mm256_set1_ps(-2.95459980854025e-03f));
  p = _mm256_fmadd_ps(x2, p, _mm256_set1_ps(-1.60960333262415e-02f));
  p = _mm256_mul_ps(x, p);
  __m256 q = _mm256_fmadd_ps(x2, _mm256_set1_ps(-1.45660718464996e-05f),
                             _mm256_set1_ps(-2.13374055278905e-04f));
  q = _mm256_fmadd_ps(x2, q, _mm256_set1_ps(-1.68282697438203e-03f));
  q = _mm256_fmadd_ps(x2, q, _mm256_set1_ps(-7.37332916720468e-03f));
  q = _mm256_fmadd_ps(x2, q, _mm256_set1_ps(-1.42647390514189e-02f));
  const __m256 erf = _mm256_div_ps(p, q);
  const __m256 half_v = _mm256_mul_ps(v, _mm256_set1_ps(0.5f));
  return _mm256_fmadd_ps(half_v, erf, half_v);  // 0.5 v (1 + erf)
}

}  // namespace

void gelu_erf_avx2(const float* x, int count, float* y) {
  int i = 0;
  for (; i + 8 <= count; i += 8) _mm256_storeu_ps(y + i, gelu8(_mm256_loadu_ps(x + i)));
  if (i < count) {  // the tail through a zero-padded vector: the same math
    float tail[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    const int left = count - i;
    std::memcpy(tail, x + i, sizeof(float) * left);
    _mm256_storeu_ps(tail, gelu8(_mm256_loadu_ps(tail)));
    std::memcpy(y + i, tail, sizeof(float) * left);
  }
}

}  // namespace t2mx::kernels::x86
