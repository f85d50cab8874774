// Softmax over rows (reference/softmax.h semantics) for AArch64 NEON, with the vector exp
// of exp_neon.h. Agrees with the reference to float rounding.
#include <cstddef>

#include "runtime/kernels/arm/exp_neon.h"

namespace t2mx::kernels::arm {

// In place allowed (x == y).
void softmax_rows_neon(const float* x, int rows, int cols, float* y) {
  for (int r = 0; r < rows; ++r) {
    const float* in = x + static_cast<std::size_t>(r) * cols;
    float* out = y + static_cast<std::size_t>(r) * cols;
    float max = in[0];
    int i = 0;
    if (cols >= 4) {
      float32x4_t vmax = vld1q_f32(in);
      for (i = 4; i + 4 <= cols; i += 4) vmax = vmaxq_f32(vmax, vld1q_f32(in + i));
      max = vmaxvq_f32(vmax);
    }
    for (; i < cols; ++i) max = in[i] > max ? in[i] : max;
    const float32x4_t vmax = vdupq_n_f32(max);
    float32x4_t vsum = vdupq_n_f32(0.0f);
    for (i = 0; i + 4 <= cols; i += 4) {
      const float32x4_t e = exp_neon(vsubq_f32(vld1q_f32(in + i), vmax));
      vst1q_f32(out + i, e);
      vsum = vaddq_f32(vsum, e);
    }
    float sum = vaddvq_f32(vsum);
    for (; i < cols; ++i) {
      out[i] = vgetq_lane_f32(exp_neon(vdupq_n_f32(in[i] - max)), 0);
      sum += out[i];
    }
    const float inv = 1.0f / sum;
    for (i = 0; i + 4 <= cols; i += 4) vst1q_f32(out + i, vmulq_n_f32(vld1q_f32(out + i), inv));
    for (; i < cols; ++i) out[i] *= inv;
  }
}

}  // namespace t2mx::kernels::arm
