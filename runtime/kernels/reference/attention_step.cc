// Reference attention step (see attention_step.h).
#include "runtime/kernels/reference/attention_step.h"

#include <cmath>
#include <cstddef>

#include "runtime/kernels/reference/softmax.h"

namespace t2mx::kernels::reference {

void attention_step(const AttentionStepShape& shape, const float* q, const float* k_cache,
                    const float* v_cache, float* scores, float* out) {
  const float scale = 1.0f / std::sqrt(static_cast<float>(shape.head_dim));
  for (int h = 0; h < shape.heads; ++h) {
    const float* q_h = q + static_cast<std::size_t>(h) * shape.head_dim;
    const std::size_t head_base = static_cast<std::size_t>(h) * shape.max_len * shape.head_dim;
    for (int p = 0; p < shape.length; ++p) {
      const float* k = k_cache + head_base + static_cast<std::size_t>(p) * shape.head_dim;
      float dot = 0.0f;
      for (int d = 0; d < shape.head_dim; ++d) dot += q_h[d] * k[d];
      scores[p] = dot * scale;
    }
    softmax(scores, 1, shape.length, scores);
    float* out_h = out + static_cast<std::size_t>(h) * shape.head_dim;
    for (int d = 0; d < shape.head_dim; ++d) out_h[d] = 0.0f;
    for (int p = 0; p < shape.length; ++p) {
      const float* v = v_cache + head_base + static_cast<std::size_t>(p) * shape.head_dim;
      for (int d = 0; d < shape.head_dim; ++d) out_h[d] += scores[p] * v[d];
    }
  }
}

}  // namespace t2mx::kernels::reference
