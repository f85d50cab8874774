// Reference activations (see activations.h).
#include "runtime/kernels/reference/activations.h"

#include <cmath>

namespace t2mx::kernels::reference {

void relu_f32(const float* x, int count, float* y) {
  for (int i = 0; i < count; ++i) y[i] = x[i] > 0.0f ? x[i] : 0.0f;
}

void relu_int8(const std::int8_t* x, int count, std::int32_t zero_point, std::int8_t* y) {
  for (int i = 0; i < count; ++i) {
    y[i] = x[i] > zero_point ? x[i] : static_cast<std::int8_t>(zero_point);
  }
}

void gelu(const float* x, int count, GeluApproximation approximation, float* y) {
  if (approximation == GeluApproximation::kErf) {
    gelu_erf(x, count, y);  // float_kernels_impl.h's polynomial, as every ISA computes it
  } else {
    constexpr float kSqrt2OverPi = 0.79788456080286536f;
    for (int i = 0; i < count; ++i) {
      const float v = x[i];
      y[i] = 0.5f * v * (1.0f + std::tanh(kSqrt2OverPi * (v + 0.044715f * v * v * v)));
    }
  }
}

}  // namespace t2mx::kernels::reference
