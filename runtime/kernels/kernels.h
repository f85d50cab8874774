// The fp32 and helper kernels of the runtime, as the rest of t2mx calls them: each checks
// its arguments (a Status naming the one at fault, never a crash) and runs the
// implementation the dispatch point picked. Caller buffers only; no heap allocation.
// Exact semantics: the reference headers named per function (the reference IS the spec).
// The int8 layers are operators: linear_int8.h, conv1d_int8.h.
#pragma once

#include <cstdint>

#include "runtime/core/status.h"
#include "runtime/kernels/reference/activations.h"     // GeluApproximation
#include "runtime/kernels/reference/attention_step.h"  // AttentionStepShape

namespace t2mx::kernels {

// Dynamic per-row int8 quantization (reference/quantize_rows.h): x [rows][cols] fp32 ->
// q [rows][cols] in [-127, 127], scales [rows] = absmax / 127.
Status quantize_rows(const float* x, int rows, int cols, std::int8_t* q, float* scales);

// reference/layer_norm.h. eps > 0 (PyTorch default 1e-5). In place allowed. SIMD where the
// CPU has it: same result to float rounding.
Status layer_norm(const float* x, int rows, int cols, const float* gamma, const float* beta,
                  float eps, float* y);

// reference/activations.h. In place allowed (x == y). kErf runs a SIMD rational erf where
// the CPU has one (x86/gelu_avx2.cc, arm/gelu_neon.cc): within 1e-6 (1 + |x|) of the
// reference, which calls libm's erff.
Status gelu(const float* x, int count, GeluApproximation approximation, float* y);
Status relu(const float* x, int count, float* y);
Status relu(const std::int8_t* x, int count, std::int32_t zero_point, std::int8_t* y);

// reference/softmax.h, per row. In place allowed. SIMD (vector exp) where the CPU has it:
// same result to float rounding.
Status softmax(const float* x, int rows, int cols, float* y);

// reference/attention_step.h. scores: scratch of >= shape.length floats. SIMD where the CPU
// has it (x86/attention_step_avx2.cc, arm/attention_step_neon.cc): same result to float
// rounding (sums in another order).
Status attention_step(const AttentionStepShape& shape, const float* q, const float* k_cache,
                      const float* v_cache, float* scores, float* out);

// reference/lookup.h. Every id must be in [0, entries): kOutOfRange names the first that is not.
Status embedding_lookup(const float* table, int entries, int dim, const std::int32_t* ids,
                        int count, float* out);
Status embedding_lookup(const std::int8_t* table, const float* row_scales, int entries, int dim,
                        const std::int32_t* ids, int count, float* out);

// reference/upsample.h: [time][channels] -> [2 time][channels].
Status upsample_nearest2x(const float* x, int time, int channels, float* y);
Status upsample_nearest2x(const std::int8_t* x, int time, int channels, std::int8_t* y);

}  // namespace t2mx::kernels
