// Reference quantization of activations (see quantize_rows.h).
#include "runtime/kernels/reference/quantize_rows.h"

#include <cmath>
#include <cstddef>

namespace t2mx::kernels::reference {

void quantize_rows(const float* x, int rows, int cols, std::int8_t* q, float* scales) {
  for (int r = 0; r < rows; ++r) {
    const float* row = x + static_cast<std::size_t>(r) * cols;
    std::int8_t* out = q + static_cast<std::size_t>(r) * cols;
    float absmax = 0.0f;
    for (int i = 0; i < cols; ++i) absmax = std::fmax(absmax, std::fabs(row[i]));
    if (absmax == 0.0f) {
      scales[r] = 0.0f;
      for (int i = 0; i < cols; ++i) out[i] = 0;
      continue;
    }
    scales[r] = absmax / 127.0f;
    const float inverse = 127.0f / absmax;
    for (int i = 0; i < cols; ++i) {
      float v = std::nearbyint(row[i] * inverse);
      v = v > 127.0f ? 127.0f : (v < -127.0f ? -127.0f : v);
      out[i] = static_cast<std::int8_t>(v);
    }
  }
}

void quantize_static(const float* x, std::size_t n, float scale, std::int32_t zero_point,
                     std::int8_t* q) {
  for (std::size_t i = 0; i < n; ++i) {
    float v = std::nearbyint(x[i] / scale) + static_cast<float>(zero_point);
    v = v < -128.0f ? -128.0f : (v > 127.0f ? 127.0f : v);
    q[i] = static_cast<std::int8_t>(v);
  }
}

}  // namespace t2mx::kernels::reference
