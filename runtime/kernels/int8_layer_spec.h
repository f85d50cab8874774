// The description of an int8 linear or conv1d layer, shared by the reference kernels (the
// specification), the fast kernels and the operators that choose between them. All
// pointers are borrowed: the caller (usually the mapped model file) keeps them alive for as
// long as anything made from the spec exists.
//
// Semantics (the reference kernels implement exactly this; everything else must match):
//   acc[r,o] = sum_j sum_i w[o,j,i] * (x_at(r,j)[i] - x_zp)           int32, exact
//              (+ bias_q[o] for static input)
//     x_at(r,j) = input row  r*stride - padding + j*dilation  (linear: row r, one tap);
//                 a row outside the input reads as x_zp (zero padding in real units).
//   fp32 output:  y[r,o] = float(acc[r,o]) * (w_scale[o] * x_scale_r)  (+ bias[o])
//     x_scale_r = row_scales[r] (dynamic per-row input, x_zp = 0, fp32 bias) or
//                 input_scale   (static per-tensor input, int32 bias_q in units of
//                                input_scale * w_scale[o]).
//   int8 output (static input only):
//     v = float(acc[r,o]) * ((input_scale * w_scale[o]) / output_scale)
//     v = clamp(v, -128 - y_zp, 127 - y_zp);  y[r,o] = round_half_even(v) + y_zp
// Weights are symmetric int8 in [-127, 127] (-128 is rejected: the AVX2 kernel relies on it).
// The reduction length (in_features, or kernel_size * in_channels) is at most 65536, so
// int32 accumulators are exact on every backend.
//
// Dispatches: each run() is one thread-pool dispatch. Layers that read the same input (an
// attention block's query, key and value) cost one dispatch instead of three when the
// converter stores them as one [3E][E] layer (per-channel scales make that exact).
#pragma once

#include <cstdint>

#include "runtime/core/status.h"

namespace t2mx::kernels {

// How the int8 activations entering a layer were quantized.
enum class InputQuantization {
  kDynamicPerRow,    // one scale per row, measured at run time (quantize_rows), zero point 0
  kStaticPerTensor,  // one calibrated scale and zero point, fixed at create
};

enum class OutputType { kFloat32, kInt8 };

// Activation buffers handed to int8 layers must have this many readable bytes after the
// last element (XNNPACK's XNN_EXTRA_BYTES; t2mx's own kernels read up to 3).
constexpr int kInt8InputPaddingBytes = 16;

// y = x W^T with W [out_features][in_features].
struct LinearInt8Spec {
  int in_features = 0;
  int out_features = 0;
  // [out_features][in_features] row-major, or, when weights_packed, the packed layout of
  // int8_weight_packing.h (what converted model files hold, 64-byte aligned): then used in
  // place, never copied.
  const std::int8_t* weights = nullptr;
  bool weights_packed = false;
  const float* weight_scales = nullptr;  // [out_features], finite and > 0
  InputQuantization input = InputQuantization::kDynamicPerRow;
  float input_scale = 0.0f;              // static only, > 0
  std::int32_t input_zero_point = 0;     // static only, in [-128, 127]
  const std::int32_t* bias_q = nullptr;  // static only, optional, [out_features]
  const float* bias = nullptr;           // dynamic only, optional, [out_features]
  OutputType output = OutputType::kFloat32;
  float output_scale = 0.0f;           // int8 output only, > 0
  std::int32_t output_zero_point = 0;  // int8 output only, in [-128, 127]
};

// 1-D convolution over time. Activations are [time][channels] (NWC, what XNNPACK takes),
// weights [out_channels][kernel_size][in_channels]; symmetric zero padding of `padding`
// rows on both ends (PyTorch Conv1d padding=p). Static per-tensor input only (a per-row
// scale cannot be factored out of a sum over several rows).
struct Conv1dInt8Spec {
  int in_channels = 0;
  int out_channels = 0;
  int kernel_size = 1;
  int stride = 1;
  int dilation = 1;
  int padding = 0;
  // [out_channels][kernel_size][in_channels] row-major, or packed (see LinearInt8Spec).
  const std::int8_t* weights = nullptr;
  bool weights_packed = false;
  const float* weight_scales = nullptr;  // [out_channels]
  float input_scale = 0.0f;
  std::int32_t input_zero_point = 0;
  const std::int32_t* bias_q = nullptr;  // optional, [out_channels], units input_scale*w_scale
  OutputType output = OutputType::kInt8;
  float output_scale = 0.0f;
  std::int32_t output_zero_point = 0;
};

// Checks every field; the message names the one at fault. Also rejects weights of -128.
// Weight element (o, j, i) (tap j; 0 for a linear layer), in either layout.
std::int8_t weight_at(const Conv1dInt8Spec& spec, int o, int j, int i);
Status validate_linear_spec(const LinearInt8Spec& spec);
Status validate_conv1d_spec(const Conv1dInt8Spec& spec);

// Output rows of a conv1d over in_time input rows; <= 0 when the input is too short.
int conv1d_output_length(const Conv1dInt8Spec& spec, int in_time);

// The conv spec of a linear layer with static input (one tap, stride 1): lets one code
// path serve both.
Conv1dInt8Spec conv1d_spec_of_linear(const LinearInt8Spec& spec);

}  // namespace t2mx::kernels
