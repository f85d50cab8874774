// Reference int8 linear and conv1d (see linear_int8.h).
#include "runtime/kernels/reference/linear_int8.h"

#include <cstddef>

#include "runtime/kernels/reference/requantize.h"

namespace t2mx::kernels::reference {
namespace {

std::int32_t linear_accumulator(const LinearInt8Spec& spec, const Conv1dInt8Spec& as_conv,
                                const std::int8_t* x_row, int o) {
  const std::int32_t zp =
      spec.input == InputQuantization::kStaticPerTensor ? spec.input_zero_point : 0;
  std::int32_t acc = 0;
  for (int i = 0; i < spec.in_features; ++i)
    acc += static_cast<std::int32_t>(weight_at(as_conv, o, 0, i)) * (x_row[i] - zp);
  if (spec.bias_q != nullptr) acc += spec.bias_q[o];
  return acc;
}

}  // namespace

void linear_int8_f32(const LinearInt8Spec& spec, const std::int8_t* x, const float* row_scales,
                     int rows, float* y) {
  const Conv1dInt8Spec as_conv = conv1d_spec_of_linear(spec);
  for (int r = 0; r < rows; ++r) {
    const std::int8_t* x_row = x + static_cast<std::size_t>(r) * spec.in_features;
    const float x_scale =
        spec.input == InputQuantization::kDynamicPerRow ? row_scales[r] : spec.input_scale;
    for (int o = 0; o < spec.out_features; ++o) {
      float v = static_cast<float>(linear_accumulator(spec, as_conv, x_row, o)) *
                (spec.weight_scales[o] * x_scale);
      if (spec.bias != nullptr) v += spec.bias[o];
      y[static_cast<std::size_t>(r) * spec.out_features + o] = v;
    }
  }
}

void linear_int8_i8(const LinearInt8Spec& spec, const std::int8_t* x, int rows, std::int8_t* y) {
  const Conv1dInt8Spec as_conv = conv1d_spec_of_linear(spec);
  for (int r = 0; r < rows; ++r) {
    const std::int8_t* x_row = x + static_cast<std::size_t>(r) * spec.in_features;
    for (int o = 0; o < spec.out_features; ++o) {
      const float m =
          int8_output_multiplier(spec.input_scale, spec.weight_scales[o], spec.output_scale);
      y[static_cast<std::size_t>(r) * spec.out_features + o] =
          requantize_to_int8(linear_accumulator(spec, as_conv, x_row, o), m, spec.output_zero_point);
    }
  }
}

std::int32_t conv1d_accumulator(const Conv1dInt8Spec& spec, const std::int8_t* x, int in_time,
                                int t, int o) {
  std::int32_t acc = 0;
  for (int j = 0; j < spec.kernel_size; ++j) {
    const int row = t * spec.stride - spec.padding + j * spec.dilation;
    if (row < 0 || row >= in_time) continue;  // padding reads as the zero point: adds 0
    const std::int8_t* x_row = x + static_cast<std::size_t>(row) * spec.in_channels;
    for (int i = 0; i < spec.in_channels; ++i) {
      acc += static_cast<std::int32_t>(weight_at(spec, o, j, i)) *
             (x_row[i] - spec.input_zero_point);
    }
  }
  if (spec.bias_q != nullptr) acc += spec.bias_q[o];
  return acc;
}

void conv1d_int8_f32(const Conv1dInt8Spec& spec, const std::int8_t* x, int in_time, float* y) {
  const int out_time = conv1d_output_length(spec, in_time);
  for (int t = 0; t < out_time; ++t) {
    for (int o = 0; o < spec.out_channels; ++o) {
      y[static_cast<std::size_t>(t) * spec.out_channels + o] =
          static_cast<float>(conv1d_accumulator(spec, x, in_time, t, o)) *
          (spec.weight_scales[o] * spec.input_scale);
    }
  }
}

void conv1d_int8_i8(const Conv1dInt8Spec& spec, const std::int8_t* x, int in_time, std::int8_t* y) {
  const int out_time = conv1d_output_length(spec, in_time);
  for (int t = 0; t < out_time; ++t) {
    for (int o = 0; o < spec.out_channels; ++o) {
      const float m =
          int8_output_multiplier(spec.input_scale, spec.weight_scales[o], spec.output_scale);
      y[static_cast<std::size_t>(t) * spec.out_channels + o] =
          requantize_to_int8(conv1d_accumulator(spec, x, in_time, t, o), m, spec.output_zero_point);
    }
  }
}

}  // namespace t2mx::kernels::reference
