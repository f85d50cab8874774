// Reference softmax (see softmax.h). The max is subtracted first so exp never overflows.
#include "runtime/kernels/reference/softmax.h"

#include <cmath>
#include <cstddef>

namespace t2mx::kernels::reference {

void softmax(const float* x, int rows, int cols, float* y) {
  for (int r = 0; r < rows; ++r) {
    const float* in = x + static_cast<std::size_t>(r) * cols;
    float* out = y + static_cast<std::size_t>(r) * cols;
    float max = in[0];
    for (int i = 1; i < cols; ++i) max = in[i] > max ? in[i] : max;
    double sum = 0.0;
    for (int i = 0; i < cols; ++i) {
      out[i] = std::exp(in[i] - max);
      sum += out[i];
    }
    const float inv = static_cast<float>(1.0 / sum);
    for (int i = 0; i < cols; ++i) out[i] *= inv;
  }
}

}  // namespace t2mx::kernels::reference
