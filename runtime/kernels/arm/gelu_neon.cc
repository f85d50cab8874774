// GELU (exact erf form, as nn.GELU()) for AArch64 NEON (baseline ARMv8). erf is the 13/8
// rational approximation whose coefficients Eigen's generic_fast_erf_float publishes (a few
// ulp on [-4, 4]; +-1 outside), as in x86/gelu_avx2.cc.
#include <arm_neon.h>

#include <cstring>

namespace t2mx::kernels::arm {
namespace {

float32x4_t fma(float32x4_t a, float32x4_t b, float c) {
  return vfmaq_f32(vdupq_n_f32(c), a, b);
}

float32x4_t gelu4(float32x4_t v) {
  const float32x4_t z = vmulq_n_f32(v, 0.70710678118654752f);
  const float32x4_t x = vmaxq_f32(vminq_f32(z, vdupq_n_f32(4.0f)), vdupq_n_f32(-4.0f));
  const float32x4_t x2 = vmulq_f32(x, x);
  float32x4_t p = fma(x2, vdupq_n_f32(-2.72614225801306e-10f), 2.77068142495902e-08f);
  p = fma(x2, p, -2.10102402082508e-06f);
  p = fma(x2, p, -5.69250639462346e-05f);
  p = fma(x2, p, -7.34990630326855e-04f);
  p = fma(x2, p, -2.95459980854025e-03f);
  p = fma(x2, p, -1.60960333262415e-02f);
  p = vmulq_f32(x, p);
  float32x4_t q = fma(x2, vdupq_n_f32(-1.45660718464996e-05f), -2.13374055278905e-04f);
  q = fma(x2, q, -1.68282697438203e-03f);
  q = fma(x2, q, -7.37332916720468e-03f);
  q = fma(x2, q, -1.42647390514189e-02f);
  const float32x4_t erf = vdivq_f32(p, q);
  const float32x4_t half_v = vmulq_n_f32(v, 0.5f);
  return vfmaq_f32(half_v, half_v, erf);  // 0.5 v (1 + erf)
}

}  // namespace

void gelu_erf_neon(const float* x, int count, float* y) {
  int i = 0;
  for (; i + 4 <= count; i += 4) vst1q_f32(y + i, gelu4(vld1q_f32(x + i)));
  if (i < count) {
    float tail[4] = {0, 0, 0, 0};
    const int left = count - i;
    std::memcpy(tail, x + i, sizeof(float) * left);
    vst1q_f32(tail, gelu4(vld1q_f32(tail)));
    std::memcpy(y + i, tail, sizeof(float) * left);
  }
}

}  // namespace t2mx::kernels::arm
