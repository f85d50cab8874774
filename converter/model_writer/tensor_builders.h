// Builders that turn float weights (plain std::vectors, PyTorch layouts) into the schema's
// object-API structs (t2mx::fb::TensorT, LinearT, ...): symmetric per-channel int8
// quantization, fp16 conversion, int32 biases. Host side only (converter and tests); no
// LibTorch, so it builds in the runtime-only and aarch64 configurations too.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "schemas/t2mx_model_generated.h"

namespace t2mx::converter {

// IEEE binary16 <-> binary32, round to nearest even (no dependence on F16C/NEON).
std::uint16_t float_to_half(float value);
float half_to_float(std::uint16_t bits);

// FP32 / FP16 tensor with `shape` (product must equal values.size()).
fb::TensorT float_tensor(const std::vector<float>& values, std::vector<std::uint32_t> shape);
fb::TensorT fp16_tensor(const std::vector<float>& values, std::vector<std::uint32_t> shape);

// Symmetric int8 per slice along `axis`: scale = max|x| / 127 over the slice (1/127 for an
// all-zero slice, so every scale stays > 0), q = round(x / scale) clamped to [-127, 127].
fb::TensorT quantize_per_channel(const std::vector<float>& values, std::vector<std::uint32_t> shape,
                                 std::uint32_t axis);
// The weight of a Linear [out, in] or Conv1d [out, in, kernel] (PyTorch's layouts) as int8
// symmetric per output channel (as quantize_per_channel, axis 0), stored in the kernels' packed
// layout (TensorLayout INT8_GEMM_16X4, runtime/kernels/int8_weight_packing.h) so the runtime
// uses it in place.
fb::TensorT quantize_gemm_weight(const std::vector<float>& values,
                                 std::vector<std::uint32_t> shape);
// Real value of element `index` (row-major in `shape` order, whatever the layout) of a tensor
// made by the builders above (INT8 uses the scale of the slice along quant_axis). For tests and
// the converter's accuracy report.
float dequantized_value(const fb::TensorT& tensor, std::size_t index);

// How one layer is stored: its weight dtype (INT8, FP16 or FP32) and, for INT8, the
// quantization of the activation entering and leaving it.
struct LayerQuantization {
  fb::DType weight_dtype = fb::DType::INT8;
  fb::ActivationQuantT input;   // INT8: STATIC_PER_TENSOR or DYNAMIC_PER_ROW
  fb::ActivationQuantT output;  // INT8: FLOAT or STATIC_PER_TENSOR
};
LayerQuantization float_layer(fb::DType dtype = fb::DType::FP32);
LayerQuantization int8_static_layer(float input_scale, std::int32_t input_zero_point,
                                    float output_scale, std::int32_t output_zero_point);
LayerQuantization int8_dynamic_layer();

// Linear(in -> out): weight [out, in] row-major; `bias` empty for none. The bias becomes INT32
// (scale input_scale * weight_scale[o]) for a static int8 input, FP32 otherwise.
std::unique_ptr<fb::LinearT> make_linear(const std::vector<float>& weight, std::uint32_t out,
                                         std::uint32_t in, const std::vector<float>& bias,
                                         const LayerQuantization& quantization);
// Conv1d(in -> out, kernel): weight [out, in, kernel]; bias as for make_linear.
std::unique_ptr<fb::Conv1dT> make_conv1d(const std::vector<float>& weight, std::uint32_t out,
                                         std::uint32_t in, std::uint32_t kernel,
                                         const std::vector<float>& bias, std::uint32_t dilation,
                                         std::uint32_t padding,
                                         const LayerQuantization& quantization);
std::unique_ptr<fb::LayerNormT> make_layer_norm(const std::vector<float>& weight,
                                                const std::vector<float>& bias,
                                                float epsilon = 1e-5f);

}  // namespace t2mx::converter
