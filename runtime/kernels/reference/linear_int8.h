// Reference (specification) int8 linear and conv1d kernels: plain loops over the formulas of
// runtime/kernels/int8_layer_spec.h. Every fast kernel is tested against these. They take a
// spec that validate_*_spec accepted and caller buffers; they do not allocate.
#pragma once

#include <cstdint>

#include "runtime/kernels/int8_layer_spec.h"

namespace t2mx::kernels::reference {

// x [rows][in_features]; row_scales [rows] for dynamic input (ignored, may be null, for
// static input); y [rows][out_features].
void linear_int8_f32(const LinearInt8Spec& spec, const std::int8_t* x, const float* row_scales,
                     int rows, float* y);
// As linear_int8_f32 for output channels [o_begin, o_end) only (the rest of y is untouched).
void linear_int8_f32_outputs(const LinearInt8Spec& spec, const std::int8_t* x,
                             const float* row_scales, int rows, int o_begin, int o_end, float* y);
// Static input with int8 output; y [rows][out_features].
void linear_int8_i8(const LinearInt8Spec& spec, const std::int8_t* x, int rows, std::int8_t* y);

// x [in_time][in_channels]; y [conv1d_output_length(spec, in_time)][out_channels].
void conv1d_int8_f32(const Conv1dInt8Spec& spec, const std::int8_t* x, int in_time, float* y);
void conv1d_int8_i8(const Conv1dInt8Spec& spec, const std::int8_t* x, int in_time, std::int8_t* y);

// The exact int32 accumulator of output (t, o) of a conv1d (bias_q included); exposed so
// tests can check hand-computed sums.
std::int32_t conv1d_accumulator(const Conv1dInt8Spec& spec, const std::int8_t* x, int in_time,
                                int t, int o);

}  // namespace t2mx::kernels::reference
