// The fp32 kernels with ScalarLanes: the specification every SIMD table must match bit for bit
// (float_kernels_impl.h). Also the reference/ entry points of layer norm, softmax, erf GELU and
// the attention step.
#include "runtime/kernels/float_kernels.h"
#include "runtime/kernels/float_kernels_impl.h"
#include "runtime/kernels/float_lanes_scalar.h"
#include "runtime/kernels/reference/activations.h"
#include "runtime/kernels/reference/attention_step.h"
#include "runtime/kernels/reference/layer_norm.h"
#include "runtime/kernels/reference/softmax.h"

namespace t2mx::kernels {

const FloatKernels& reference_float_kernels() {
  static const FloatKernels table = {
      "reference",
      &layer_norm_impl<ScalarLanes>,
      &softmax_rows_impl<ScalarLanes>,
      &gelu_erf_impl<ScalarLanes>,
      &quick_gelu_impl<ScalarLanes>,
      &attention_step_impl<ScalarLanes>,
      &attention_causal_rows_impl<ScalarLanes>,
      &linear_f32_impl<ScalarLanes>,
      &linear_f16_impl<ScalarLanes>,
  };
  return table;
}

namespace reference {

void layer_norm(const float* x, int rows, int cols, const float* gamma, const float* beta,
                float eps, float* y) {
  layer_norm_impl<ScalarLanes>(x, rows, cols, gamma, beta, eps, y);
}

void softmax(const float* x, int rows, int cols, float* y) {
  softmax_rows_impl<ScalarLanes>(x, rows, cols, y);
}

void attention_step(const AttentionStepShape& shape, const float* q, const float* k_cache,
                    const float* v_cache, float* scores, float* out) {
  attention_step_impl<ScalarLanes>(shape, q, k_cache, v_cache, scores, out);
}

void quick_gelu(const float* x, int count, float* y) {
  quick_gelu_impl<ScalarLanes>(x, count, y);
}

void gelu_erf(const float* x, int count, float* y) {
  gelu_erf_impl<ScalarLanes>(x, count, y);
}

}  // namespace reference
}  // namespace t2mx::kernels
