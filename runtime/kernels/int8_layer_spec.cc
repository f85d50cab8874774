// Validation of int8 layer specs (see int8_layer_spec.h).
#include "runtime/kernels/int8_layer_spec.h"

#include <cmath>
#include <cstddef>

#include "runtime/kernels/int8_weight_packing.h"

namespace t2mx::kernels {
namespace {

bool positive_finite(float v) {
  return std::isfinite(v) && v > 0.0f;
}

// Keeps every int32 accumulator exact, also in the VNNI kernel whose inputs are shifted to
// [0, 255]: 65536 * 127 * 255 < 2^31.
constexpr long kMaxReductionLength = 65536;

bool int8_range(std::int32_t v) {
  return v >= -128 && v <= 127;
}

Status check_weights(const std::int8_t* weights, bool packed, const float* scales, int out,
                     int taps, int in, const char* what) {
  if (weights == nullptr)
    return Status::error(StatusCode::kInvalidArgument, "%s.weights is null", what);
  if (scales == nullptr) {
    return Status::error(StatusCode::kInvalidArgument, "%s.weight_scales is null", what);
  }
  for (int o = 0; o < out; ++o) {
    if (!positive_finite(scales[o])) {
      return Status::error(StatusCode::kInvalidArgument,
                           "%s.weight_scales[%d] = %g is not finite and > 0", what, o, scales[o]);
    }
  }
  if (packed && reinterpret_cast<std::uintptr_t>(weights) % 64 != 0) {
    return Status::error(StatusCode::kInvalidArgument,
                         "%s.weights are packed but not 64-byte aligned (the kernels load whole "
                         "64-byte lines)",
                         what);
  }
  const PackedWeightShape shape{out, taps, in};
  // Packed: every byte, padding included (the writer zero-fills it), in address order.
  const std::size_t count =
      packed ? shape.bytes() : static_cast<std::size_t>(out) * static_cast<std::size_t>(taps) * in;
  for (std::size_t k = 0; k < count; ++k) {
    if (weights[k] != -128) continue;
    if (packed) {
      return Status::error(StatusCode::kInvalidArgument,
                           "%s.weights: packed byte %zu = -128 (weights must be symmetric, in "
                           "[-127, 127])",
                           what, k);
    }
    const std::size_t per_out = static_cast<std::size_t>(taps) * in;
    return Status::error(StatusCode::kInvalidArgument,
                         "%s.weights[%zu][%zu] = -128 (weights must be symmetric, in [-127, 127])",
                         what, k / per_out, k % per_out);
  }
  return Status::success();
}

Status check_output(OutputType output, float scale, std::int32_t zero_point, const char* what) {
  if (output == OutputType::kInt8) {
    if (!positive_finite(scale)) {
      return Status::error(StatusCode::kInvalidArgument,
                           "%s.output_scale = %g is not finite and > 0", what, scale);
    }
    if (!int8_range(zero_point)) {
      return Status::error(StatusCode::kInvalidArgument,
                           "%s.output_zero_point = %d is outside [-128, 127]", what, zero_point);
    }
  }
  return Status::success();
}

}  // namespace

Status validate_linear_spec(const LinearInt8Spec& spec) {
  if (spec.in_features <= 0 || spec.out_features <= 0) {
    return Status::error(StatusCode::kInvalidArgument,
                         "linear in_features = %d, out_features = %d must be > 0", spec.in_features,
                         spec.out_features);
  }
  if (spec.in_features > kMaxReductionLength) {
    return Status::error(StatusCode::kInvalidArgument, "linear in_features = %d exceeds %ld",
                         spec.in_features, kMaxReductionLength);
  }
  if (spec.input == InputQuantization::kDynamicPerRow) {
    if (spec.bias_q != nullptr) {
      return Status::error(
          StatusCode::kInvalidArgument,
          "linear.bias_q is for static input; dynamic per-row input takes fp32 bias");
    }
    if (spec.output != OutputType::kFloat32) {
      return Status::error(StatusCode::kInvalidArgument,
                           "linear.output: int8 output needs static per-tensor input");
    }
  } else {
    if (spec.bias != nullptr) {
      return Status::error(StatusCode::kInvalidArgument,
                           "linear.bias (fp32) is for dynamic input; static input takes bias_q");
    }
    if (!positive_finite(spec.input_scale)) {
      return Status::error(StatusCode::kInvalidArgument,
                           "linear.input_scale = %g is not finite and > 0", spec.input_scale);
    }
    if (!int8_range(spec.input_zero_point)) {
      return Status::error(StatusCode::kInvalidArgument,
                           "linear.input_zero_point = %d is outside [-128, 127]",
                           spec.input_zero_point);
    }
  }
  T2MX_RETURN_IF_ERROR(
      check_output(spec.output, spec.output_scale, spec.output_zero_point, "linear"));
  return check_weights(spec.weights, spec.weights_packed, spec.weight_scales, spec.out_features, 1,
                       spec.in_features, "linear");
}

Status validate_conv1d_spec(const Conv1dInt8Spec& spec) {
  if (spec.in_channels <= 0 || spec.out_channels <= 0) {
    return Status::error(StatusCode::kInvalidArgument,
                         "conv1d in_channels = %d, out_channels = %d must be > 0", spec.in_channels,
                         spec.out_channels);
  }
  if (spec.kernel_size <= 0 || spec.stride <= 0 || spec.dilation <= 0 || spec.padding < 0) {
    return Status::error(StatusCode::kInvalidArgument,
                         "conv1d kernel_size = %d, stride = %d, dilation = %d must be > 0 and "
                         "padding = %d >= 0",
                         spec.kernel_size, spec.stride, spec.dilation, spec.padding);
  }
  if (!positive_finite(spec.input_scale)) {
    return Status::error(StatusCode::kInvalidArgument,
                         "conv1d.input_scale = %g is not finite and > 0", spec.input_scale);
  }
  if (!int8_range(spec.input_zero_point)) {
    return Status::error(StatusCode::kInvalidArgument,
                         "conv1d.input_zero_point = %d is outside [-128, 127]",
                         spec.input_zero_point);
  }
  T2MX_RETURN_IF_ERROR(
      check_output(spec.output, spec.output_scale, spec.output_zero_point, "conv1d"));
  return check_weights(spec.weights, spec.weights_packed, spec.weight_scales, spec.out_channels,
                       spec.kernel_size, spec.in_channels, "conv1d");
}

std::int8_t weight_at(const Conv1dInt8Spec& spec, int o, int j, int i) {
  if (spec.weights_packed) {
    return spec.weights[PackedWeightShape{spec.out_channels, spec.kernel_size, spec.in_channels}
                            .offset(o, j, i)];
  }
  return spec.weights[(static_cast<std::size_t>(o) * spec.kernel_size + j) * spec.in_channels + i];
}

int conv1d_output_length(const Conv1dInt8Spec& spec, int in_time) {
  const long span = static_cast<long>(spec.dilation) * (spec.kernel_size - 1) + 1;
  const long padded = static_cast<long>(in_time) + 2L * spec.padding;
  if (padded < span || spec.stride <= 0) return 0;
  return static_cast<int>((padded - span) / spec.stride + 1);
}

Conv1dInt8Spec conv1d_spec_of_linear(const LinearInt8Spec& spec) {
  Conv1dInt8Spec conv;
  conv.in_channels = spec.in_features;
  conv.out_channels = spec.out_features;
  conv.weights = spec.weights;
  conv.weights_packed = spec.weights_packed;
  conv.weight_scales = spec.weight_scales;
  conv.input_scale = spec.input_scale;
  conv.input_zero_point = spec.input_zero_point;
  conv.bias_q = spec.bias_q;
  conv.output = spec.output;
  conv.output_scale = spec.output_scale;
  conv.output_zero_point = spec.output_zero_point;
  return conv;
}

}  // namespace t2mx::kernels
