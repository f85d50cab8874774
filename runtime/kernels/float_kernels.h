// The fp32 kernels of the GPT and the text encoder as one table per instruction set, all
// computing the same bits (float_kernels_impl.h states the rules; the reference table is the
// specification). Raw entry points for hot paths that checked their shapes once at set-up (a
// GPT step calls several hundred of them per token); kernels.h wraps the common ones with
// argument checks. No allocation anywhere.
#pragma once

#include <cstdint>

#include "runtime/kernels/reference/attention_step.h"

namespace t2mx::kernels {

struct FloatKernels {
  const char* isa;  // "reference", "avx2", "neon"
  // x, y [rows][cols] (may alias); gamma, beta [cols]; eps > 0.
  void (*layer_norm)(const float* x, int rows, int cols, const float* gamma, const float* beta,
                     float eps, float* y);
  // Per row, in place allowed.
  void (*softmax)(const float* x, int rows, int cols, float* y);
  // Element-wise, in place allowed: exact-erf GELU (nn.GELU) and CLIP's QuickGELU.
  void (*gelu_erf)(const float* x, int count, float* y);
  void (*quick_gelu)(const float* x, int count, float* y);
  // One new position against a KV cache (reference/attention_step.h).
  void (*attention_step)(const AttentionStepShape& shape, const float* q, const float* k_cache,
                         const float* v_cache, float* scores, float* out);
  // Causal self-attention of rows [row_begin, row_end) of a whole sequence: q, k, v, out
  // [rows][heads * head_dim]; row r sees rows 0..r; scores: >= row_end floats of scratch.
  void (*attention_causal_rows)(const float* q, const float* k, const float* v, int heads,
                                int head_dim, int row_begin, int row_end, float* scores,
                                float* out);
  // y[r][o] = x_r . w_o + bias[o] (bias may be null) for outputs [o_begin, o_end) of `out`;
  // w [out][in], fp32 or IEEE binary16.
  void (*linear_f32)(const float* x, int rows, int in, const float* w, const float* bias, int out,
                     int o_begin, int o_end, float* y);
  void (*linear_f16)(const float* x, int rows, int in, const std::uint16_t* w, const float* bias,
                     int out, int o_begin, int o_end, float* y);
};

// The table this CPU runs (T2MX_FORCE_ISA applies), and the specification.
const FloatKernels& float_kernels();
const FloatKernels& reference_float_kernels();

}  // namespace t2mx::kernels
