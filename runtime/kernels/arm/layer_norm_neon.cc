// Layer norm (reference/layer_norm.h semantics) for AArch64 NEON: two passes with 4 float
// lanes, as x86/layer_norm_avx2.cc; agrees with the reference to float rounding.
#include <arm_neon.h>

#include <cstddef>

namespace t2mx::kernels::arm {

void layer_norm_neon(const float* x, int rows, int cols, const float* gamma, const float* beta,
                     float eps, float* y) {
  for (int r = 0; r < rows; ++r) {
    const float* in = x + static_cast<std::size_t>(r) * cols;
    float* out = y + static_cast<std::size_t>(r) * cols;
    float32x4_t acc = vdupq_n_f32(0.0f);
    int i = 0;
    for (; i + 4 <= cols; i += 4) acc = vaddq_f32(acc, vld1q_f32(in + i));
    float sum = vaddvq_f32(acc);
    for (; i < cols; ++i) sum += in[i];
    const float mean = sum / static_cast<float>(cols);
    const float32x4_t vmean = vdupq_n_f32(mean);
    acc = vdupq_n_f32(0.0f);
    for (i = 0; i + 4 <= cols; i += 4) {
      const float32x4_t d = vsubq_f32(vld1q_f32(in + i), vmean);
      acc = vfmaq_f32(acc, d, d);
    }
    float squares = vaddvq_f32(acc);
    for (; i < cols; ++i) squares += (in[i] - mean) * (in[i] - mean);
    const float inv_std = 1.0f / __builtin_sqrtf(squares / static_cast<float>(cols) + eps);
    for (i = 0; i + 4 <= cols; i += 4) {
      const float32x4_t n = vmulq_n_f32(vsubq_f32(vld1q_f32(in + i), vmean), inv_std);
      vst1q_f32(out + i, vfmaq_f32(vld1q_f32(beta + i), n, vld1q_f32(gamma + i)));
    }
    for (; i < cols; ++i) out[i] = (in[i] - mean) * inv_std * gamma[i] + beta[i];
  }
}

}  // namespace t2mx::kernels::arm
