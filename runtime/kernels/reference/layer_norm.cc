// Reference layer norm (see layer_norm.h). Two passes, sums in double, so the result
// does not depend on the order of a long float sum.
#include "runtime/kernels/reference/layer_norm.h"

#include <cmath>
#include <cstddef>

namespace t2mx::kernels::reference {

void layer_norm(const float* x, int rows, int cols, const float* gamma, const float* beta,
                float eps, float* y) {
  for (int r = 0; r < rows; ++r) {
    const float* in = x + static_cast<std::size_t>(r) * cols;
    float* out = y + static_cast<std::size_t>(r) * cols;
    double sum = 0.0;
    for (int i = 0; i < cols; ++i) sum += in[i];
    const double mean = sum / cols;
    double squares = 0.0;
    for (int i = 0; i < cols; ++i) squares += (in[i] - mean) * (in[i] - mean);
    const float inv_std = static_cast<float>(1.0 / std::sqrt(squares / cols + eps));
    const float mean_f = static_cast<float>(mean);
    for (int i = 0; i < cols; ++i) out[i] = (in[i] - mean_f) * inv_std * gamma[i] + beta[i];
  }
}

}  // namespace t2mx::kernels::reference
