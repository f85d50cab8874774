// Float weights -> schema tensors: per-channel int8 quantization, fp16, int32 biases.
#include "converter/model_writer/tensor_builders.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "runtime/kernels/int8_weight_packing.h"

namespace t2mx::converter {
namespace {

std::size_t element_count(const std::vector<std::uint32_t>& shape) {
  std::size_t n = 1;
  for (std::uint32_t d : shape) n *= d;
  return n;
}

void check_count(const std::vector<float>& values, const std::vector<std::uint32_t>& shape) {
  if (element_count(shape) != values.size())
    throw std::invalid_argument("tensor builder: shape does not match the number of values");
}

template <typename T>
void append_bytes(std::vector<std::uint8_t>& out, T value) {
  std::uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.insert(out.end(), bytes, bytes + sizeof(T));
}

std::unique_ptr<fb::ActivationQuantT> copy_quant(const fb::ActivationQuantT& q) {
  return std::make_unique<fb::ActivationQuantT>(q);
}

kernels::PackedWeightShape packed_shape(const std::vector<std::uint32_t>& shape) {
  kernels::PackedWeightShape p;
  p.out_channels = static_cast<int>(shape.at(0));
  p.in_channels = static_cast<int>(shape.at(1));
  p.taps = shape.size() == 3 ? static_cast<int>(shape[2]) : 1;
  return p;
}

// Weight and bias tensors for Linear and Conv1d alike; `rows` = out channels.
fb::TensorT layer_weight(const std::vector<float>& weight, std::vector<std::uint32_t> shape,
                         const LayerQuantization& q) {
  switch (q.weight_dtype) {
    case fb::DType::INT8:
      return quantize_gemm_weight(weight, std::move(shape));
    case fb::DType::FP16:
      return fp16_tensor(weight, std::move(shape));
    case fb::DType::FP32:
      return float_tensor(weight, std::move(shape));
    default:
      throw std::invalid_argument("layer weight dtype must be INT8, FP16 or FP32");
  }
}

std::unique_ptr<fb::TensorT> layer_bias(const std::vector<float>& bias, const fb::TensorT& weight,
                                        const LayerQuantization& q) {
  if (bias.empty()) return nullptr;
  if (bias.size() != weight.shape[0])
    throw std::invalid_argument("layer bias length must equal the output channels");
  auto out = std::make_unique<fb::TensorT>();
  if (weight.dtype == fb::DType::INT8 &&
      q.input.kind == fb::ActivationQuantKind::STATIC_PER_TENSOR) {
    out->dtype = fb::DType::INT32;
    out->shape = {static_cast<std::uint32_t>(bias.size())};
    for (std::size_t o = 0; o < bias.size(); ++o) {
      double scale = static_cast<double>(q.input.scale) * weight.scales[o];
      double v = std::nearbyint(bias[o] / scale);
      v = std::clamp(v, static_cast<double>(std::numeric_limits<std::int32_t>::min()),
                     static_cast<double>(std::numeric_limits<std::int32_t>::max()));
      append_bytes(out->data, static_cast<std::int32_t>(v));
    }
    return out;
  }
  *out = float_tensor(bias, {static_cast<std::uint32_t>(bias.size())});
  return out;
}

}  // namespace

std::uint16_t float_to_half(float value) {
  std::uint32_t x;
  std::memcpy(&x, &value, 4);
  const std::uint32_t sign = (x >> 16) & 0x8000u;
  const std::uint32_t abs = x & 0x7fffffffu;
  if (abs >= 0x7f800000u) {  // inf or NaN
    return static_cast<std::uint16_t>(sign | 0x7c00u | (abs > 0x7f800000u ? 0x200u : 0u));
  }
  if (abs >= 0x477ff000u) return static_cast<std::uint16_t>(sign | 0x7c00u);  // overflow -> inf
  if (abs < 0x38800000u) {  // subnormal half (or zero): value = m * 2^-24
    float f;
    std::memcpy(&f, &abs, 4);
    float scaled = std::nearbyint(f * 16777216.0f);  // ties to even in the default mode
    return static_cast<std::uint16_t>(sign | static_cast<std::uint32_t>(scaled));
  }
  // Normal: rebias the exponent, round the 13 dropped mantissa bits to nearest even.
  std::uint32_t mant = abs + 0xc8000000u;  // exponent - 112 (127 - 15) in place
  std::uint32_t round = 0xfffu + ((mant >> 13) & 1u);
  mant += round;
  return static_cast<std::uint16_t>(sign | (mant >> 13));
}

float half_to_float(std::uint16_t bits) {
  const std::uint32_t sign = static_cast<std::uint32_t>(bits & 0x8000u) << 16;
  const std::uint32_t exp = (bits >> 10) & 0x1fu;
  const std::uint32_t mant = bits & 0x3ffu;
  float magnitude;
  if (exp == 0) {
    magnitude = std::ldexp(static_cast<float>(mant), -24);
  } else if (exp == 31) {
    magnitude =
        mant ? std::numeric_limits<float>::quiet_NaN() : std::numeric_limits<float>::infinity();
  } else {
    magnitude = std::ldexp(static_cast<float>(mant | 0x400u), static_cast<int>(exp) - 25);
  }
  std::uint32_t out;
  std::memcpy(&out, &magnitude, 4);
  out |= sign;
  float f;
  std::memcpy(&f, &out, 4);
  return f;
}

fb::TensorT float_tensor(const std::vector<float>& values, std::vector<std::uint32_t> shape) {
  check_count(values, shape);
  fb::TensorT t;
  t.dtype = fb::DType::FP32;
  t.shape = std::move(shape);
  t.data.reserve(values.size() * 4);
  for (float v : values) append_bytes(t.data, v);
  return t;
}

fb::TensorT fp16_tensor(const std::vector<float>& values, std::vector<std::uint32_t> shape) {
  check_count(values, shape);
  fb::TensorT t;
  t.dtype = fb::DType::FP16;
  t.shape = std::move(shape);
  t.data.reserve(values.size() * 2);
  for (float v : values) append_bytes(t.data, float_to_half(v));
  return t;
}

fb::TensorT quantize_per_channel(const std::vector<float>& values, std::vector<std::uint32_t> shape,
                                 std::uint32_t axis) {
  check_count(values, shape);
  if (axis >= shape.size()) throw std::invalid_argument("quantize_per_channel: axis out of range");
  std::size_t outer = 1, inner = 1;
  for (std::size_t i = 0; i < axis; ++i) outer *= shape[i];
  for (std::size_t i = axis + 1; i < shape.size(); ++i) inner *= shape[i];
  const std::size_t channels = shape[axis];
  std::vector<float> max_abs(channels, 0.0f);
  for (std::size_t o = 0; o < outer; ++o)
    for (std::size_t c = 0; c < channels; ++c)
      for (std::size_t i = 0; i < inner; ++i)
        max_abs[c] = std::max(max_abs[c], std::fabs(values[(o * channels + c) * inner + i]));
  fb::TensorT t;
  t.dtype = fb::DType::INT8;
  t.quant_axis = axis;
  t.scales.resize(channels);
  for (std::size_t c = 0; c < channels; ++c)
    t.scales[c] = (max_abs[c] > 0.0f ? max_abs[c] : 1.0f) / 127.0f;
  t.data.resize(values.size());
  for (std::size_t o = 0; o < outer; ++o)
    for (std::size_t c = 0; c < channels; ++c)
      for (std::size_t i = 0; i < inner; ++i) {
        std::size_t k = (o * channels + c) * inner + i;
        float q = std::nearbyint(values[k] / t.scales[c]);
        q = std::clamp(q, -127.0f, 127.0f);
        t.data[k] = static_cast<std::uint8_t>(static_cast<std::int8_t>(q));
      }
  t.shape = std::move(shape);
  return t;
}

fb::TensorT quantize_gemm_weight(const std::vector<float>& values,
                                 std::vector<std::uint32_t> shape) {
  if (shape.size() != 2 && shape.size() != 3)
    throw std::invalid_argument("quantize_gemm_weight: shape must be [out, in] or [out, in, k]");
  fb::TensorT row_major = quantize_per_channel(values, shape, 0);
  const kernels::PackedWeightShape p = packed_shape(shape);
  // PyTorch's [out, in, k] -> the kernels' [out][k][in], then the packed layout.
  std::vector<std::int8_t> reordered(row_major.data.size());
  for (int o = 0; o < p.out_channels; ++o)
    for (int i = 0; i < p.in_channels; ++i)
      for (int j = 0; j < p.taps; ++j)
        reordered[(static_cast<std::size_t>(o) * p.taps + j) * p.in_channels + i] =
            static_cast<std::int8_t>(
                row_major.data[(static_cast<std::size_t>(o) * p.in_channels + i) * p.taps + j]);
  row_major.data.assign(p.bytes(), 0);
  kernels::pack_int8_weights(reordered.data(), p,
                             reinterpret_cast<std::int8_t*>(row_major.data.data()));
  row_major.layout = fb::TensorLayout::INT8_GEMM_16X4;
  return row_major;
}

float dequantized_value(const fb::TensorT& t, std::size_t index) {
  switch (t.dtype) {
    case fb::DType::INT8: {
      std::size_t inner = 1;
      for (std::size_t i = t.quant_axis + 1; i < t.shape.size(); ++i) inner *= t.shape[i];
      std::size_t channel = (index / inner) % t.shape[t.quant_axis];
      std::size_t at = index;
      if (t.layout == fb::TensorLayout::INT8_GEMM_16X4) {
        const kernels::PackedWeightShape p = packed_shape(t.shape);
        const std::size_t per_out = static_cast<std::size_t>(p.in_channels) * p.taps;
        const int o = static_cast<int>(index / per_out);
        const int i = static_cast<int>(index % per_out / p.taps);
        const int j = static_cast<int>(index % p.taps);
        at = p.offset(o, j, i);
      }
      return static_cast<float>(static_cast<std::int8_t>(t.data.at(at))) * t.scales[channel];
    }
    case fb::DType::INT32: {
      std::int32_t v;
      std::memcpy(&v, &t.data.at(index * 4), 4);
      return static_cast<float>(v);
    }
    case fb::DType::FP16: {
      std::uint16_t v;
      std::memcpy(&v, &t.data.at(index * 2), 2);
      return half_to_float(v);
    }
    case fb::DType::FP32: {
      float v;
      std::memcpy(&v, &t.data.at(index * 4), 4);
      return v;
    }
  }
  throw std::invalid_argument("dequantized_value: unknown dtype");
}

LayerQuantization float_layer(fb::DType dtype) {
  LayerQuantization q;
  q.weight_dtype = dtype;
  return q;
}

LayerQuantization int8_static_layer(float input_scale, std::int32_t input_zero_point,
                                    float output_scale, std::int32_t output_zero_point) {
  LayerQuantization q;
  q.input.kind = fb::ActivationQuantKind::STATIC_PER_TENSOR;
  q.input.scale = input_scale;
  q.input.zero_point = input_zero_point;
  if (output_scale > 0.0f) {
    q.output.kind = fb::ActivationQuantKind::STATIC_PER_TENSOR;
    q.output.scale = output_scale;
    q.output.zero_point = output_zero_point;
  }
  return q;
}

LayerQuantization int8_dynamic_layer() {
  LayerQuantization q;
  q.input.kind = fb::ActivationQuantKind::DYNAMIC_PER_ROW;
  return q;
}

std::unique_ptr<fb::LinearT> make_linear(const std::vector<float>& weight, std::uint32_t out,
                                         std::uint32_t in, const std::vector<float>& bias,
                                         const LayerQuantization& q) {
  auto layer = std::make_unique<fb::LinearT>();
  layer->weight = std::make_unique<fb::TensorT>(layer_weight(weight, {out, in}, q));
  layer->bias = layer_bias(bias, *layer->weight, q);
  layer->input_quant = copy_quant(q.input);
  layer->output_quant = copy_quant(q.output);
  return layer;
}

std::unique_ptr<fb::Conv1dT> make_conv1d(const std::vector<float>& weight, std::uint32_t out,
                                         std::uint32_t in, std::uint32_t kernel,
                                         const std::vector<float>& bias, std::uint32_t dilation,
                                         std::uint32_t padding, const LayerQuantization& q) {
  auto layer = std::make_unique<fb::Conv1dT>();
  layer->weight = std::make_unique<fb::TensorT>(layer_weight(weight, {out, in, kernel}, q));
  layer->bias = layer_bias(bias, *layer->weight, q);
  layer->input_quant = copy_quant(q.input);
  layer->output_quant = copy_quant(q.output);
  layer->stride = 1;
  layer->dilation = dilation;
  layer->padding = padding;
  return layer;
}

std::unique_ptr<fb::LayerNormT> make_layer_norm(const std::vector<float>& weight,
                                                const std::vector<float>& bias, float epsilon) {
  auto ln = std::make_unique<fb::LayerNormT>();
  const auto n = static_cast<std::uint32_t>(weight.size());
  ln->weight = std::make_unique<fb::TensorT>(float_tensor(weight, {n}));
  ln->bias = std::make_unique<fb::TensorT>(float_tensor(bias, {n}));
  ln->epsilon = epsilon;
  return ln;
}

}  // namespace t2mx::converter
