// Dynamic per-row quantization for AArch64 NEON (baseline ARMv8, no extra flags). Same
// float operations as reference/quantize_rows.h, so the result is identical.
#include <arm_neon.h>

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace t2mx::kernels::arm {

void quantize_rows_neon(const float* x, int rows, int cols, std::int8_t* q, float* scales) {
  for (int r = 0; r < rows; ++r) {
    const float* row = x + static_cast<std::size_t>(r) * cols;
    std::int8_t* out = q + static_cast<std::size_t>(r) * cols;
    float32x4_t vmax = vdupq_n_f32(0.0f);
    int i = 0;
    for (; i + 4 <= cols; i += 4) vmax = vmaxq_f32(vmax, vabsq_f32(vld1q_f32(row + i)));
    float absmax = vmaxvq_f32(vmax);
    for (; i < cols; ++i) absmax = std::fabs(row[i]) > absmax ? std::fabs(row[i]) : absmax;
    if (absmax == 0.0f) {
      scales[r] = 0.0f;
      for (int c = 0; c < cols; ++c) out[c] = 0;
      continue;
    }
    scales[r] = absmax / 127.0f;
    const float inverse = 127.0f / absmax;
    i = 0;
    for (; i + 8 <= cols; i += 8) {
      float32x4_t a = vmulq_n_f32(vld1q_f32(row + i), inverse);
      float32x4_t b = vmulq_n_f32(vld1q_f32(row + i + 4), inverse);
      a = vminq_f32(vmaxq_f32(a, vdupq_n_f32(-127.0f)), vdupq_n_f32(127.0f));
      b = vminq_f32(vmaxq_f32(b, vdupq_n_f32(-127.0f)), vdupq_n_f32(127.0f));
      const int16x8_t n = vcombine_s16(vmovn_s32(vcvtnq_s32_f32(a)), vmovn_s32(vcvtnq_s32_f32(b)));
      vst1_s8(out + i, vmovn_s16(n));
    }
    for (; i < cols; ++i) {
      float v = std::nearbyint(row[i] * inverse);
      v = v > 127.0f ? 127.0f : (v < -127.0f ? -127.0f : v);
      out[i] = static_cast<std::int8_t>(v);
    }
  }
}

}  // namespace t2mx::kernels::arm
