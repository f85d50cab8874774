// Semantic checks of the schema's building blocks: tensors (dtype, shape, size, alignment,
// scales), activation quantization, Linear, Conv1d, LayerNorm and transformer blocks.
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "runtime/kernels/int8_weight_packing.h"
#include "runtime/model/model_limits.h"
#include "runtime/model/model_version.h"
#include "runtime/model/tensor_view.h"
#include "runtime/model/verify_context.h"

namespace t2mx::model {
namespace {

constexpr std::size_t kWeightAlignment = 64;
constexpr std::uint32_t kMaxRank = 4;

// "[a,b,c]" into `out` (truncated to `capacity`).
void format_shape(char* out, std::size_t capacity, const std::uint32_t* dims, std::size_t rank) {
  std::size_t used = 0;
  auto put = [&](const char* format, unsigned long value) {
    if (used + 1 >= capacity) return;
    int n = std::snprintf(out + used, capacity - used, format, value);
    if (n > 0) used = std::min(capacity - 1, used + static_cast<std::size_t>(n));
  };
  out[0] = '\0';
  put("[", 0);
  for (std::size_t i = 0; i < rank; ++i) put(i == 0 ? "%lu" : ",%lu", dims[i]);
  put("]", 0);
}

const char* quant_kind_name(fb::ActivationQuantKind kind) {
  switch (kind) {
    case fb::ActivationQuantKind::FLOAT:
      return "FLOAT";
    case fb::ActivationQuantKind::STATIC_PER_TENSOR:
      return "STATIC_PER_TENSOR";
    case fb::ActivationQuantKind::DYNAMIC_PER_ROW:
      return "DYNAMIC_PER_ROW";
  }
  return "unknown";
}

fb::ActivationQuantKind kind_of(const fb::ActivationQuant* q) {
  return q == nullptr ? fb::ActivationQuantKind::FLOAT : q->kind();
}

// One ActivationQuant: known kind, allowed here, STATIC scale/zero point in range.
Status check_activation_quant(VerifyContext& ctx, const char* field, const fb::ActivationQuant* q,
                              bool int8_layer, bool is_input) {
  auto scope = ctx.path.field(field);
  const fb::ActivationQuantKind kind = kind_of(q);
  if (static_cast<int>(kind) > static_cast<int>(fb::ActivationQuantKind::MAX) ||
      static_cast<int>(kind) < 0)
    return ctx.unknown_enum("ActivationQuantKind", static_cast<int>(kind));
  if (!int8_layer && kind != fb::ActivationQuantKind::FLOAT)
    return ctx.fail("%s, but the weight is float (a float layer takes and gives FLOAT)",
                    quant_kind_name(kind));
  if (int8_layer && is_input && kind == fb::ActivationQuantKind::FLOAT)
    return ctx.fail("FLOAT, but an int8 layer needs STATIC_PER_TENSOR or DYNAMIC_PER_ROW input");
  if (!is_input && kind == fb::ActivationQuantKind::DYNAMIC_PER_ROW)
    return ctx.fail("DYNAMIC_PER_ROW is only valid for a layer's input");
  if (kind == fb::ActivationQuantKind::STATIC_PER_TENSOR) {
    if (!std::isfinite(q->scale()) || q->scale() <= 0.0f)
      return ctx.fail("scale %g, expected finite and > 0", static_cast<double>(q->scale()));
    if (q->zero_point() < -128 || q->zero_point() > 127)
      return ctx.fail("zero_point %d, expected -128..127", q->zero_point());
  } else if (q != nullptr && q->zero_point() != 0) {
    return ctx.fail("zero_point %d with %s, expected 0", q->zero_point(), quant_kind_name(kind));
  }
  return Status::success();
}

// Weight, bias and quantizations shared by Linear and Conv1d.
template <typename Layer>
Status check_weighted_layer(VerifyContext& ctx, const Layer* layer,
                            std::initializer_list<std::uint32_t> weight_shape, BiasRule bias) {
  if (layer == nullptr) return ctx.fail("missing");
  // in_features x taps, from the configuration's shape: the int32 accumulators are exact only
  // up to kMaxInt8ReductionLength (Linear and Conv1d alike; a conv reduces in_channels x
  // kernel). Checked before the tensor, whose size follows from the same numbers.
  std::uint64_t reduction = 1;
  for (auto d = weight_shape.begin() + 1; d != weight_shape.end(); ++d) reduction *= *d;
  if (layer->weight() != nullptr && layer->weight()->dtype() == fb::DType::INT8 &&
      reduction > kMaxInt8ReductionLength) {
    auto scope = ctx.path.field("weight");
    return ctx.fail(
        "reduction length %llu (inputs x taps), expected <= %llu so int32 "
        "accumulators stay exact",
        static_cast<unsigned long long>(reduction),
        static_cast<unsigned long long>(kMaxInt8ReductionLength));
  }
  {
    auto scope = ctx.path.field("weight");
    T2MX_RETURN_IF_ERROR(check_tensor(ctx, layer->weight(), kWeightDTypes, weight_shape, 0,
                                      Int8Layout::kGemmPacked));
  }
  const bool int8_layer = layer->weight()->dtype() == fb::DType::INT8;
  T2MX_RETURN_IF_ERROR(
      check_activation_quant(ctx, "input_quant", layer->input_quant(), int8_layer, true));
  T2MX_RETURN_IF_ERROR(
      check_activation_quant(ctx, "output_quant", layer->output_quant(), int8_layer, false));
  auto scope = ctx.path.field("bias");
  if (layer->bias() == nullptr) return Status::success();
  if (bias == BiasRule::kNone) return ctx.fail("present, but this layer has no bias");
  const bool int32_bias =
      int8_layer && kind_of(layer->input_quant()) == fb::ActivationQuantKind::STATIC_PER_TENSOR;
  T2MX_RETURN_IF_ERROR(check_tensor(ctx, layer->bias(),
                                    int32_bias ? dtypes({fb::DType::INT32}) : kFp32Only,
                                    {*weight_shape.begin()}));
  if (!int32_bias) return Status::success();
  // acc + bias must fit int32: |acc| <= reduction * 127 * 255.
  const std::int64_t room = std::int64_t{INT32_MAX} -
                            static_cast<std::int64_t>(reduction) * kInt8AccumulatorBoundPerInput;
  const TensorView b = view_of(layer->bias());
  const std::int32_t* values = b.as<std::int32_t>();
  for (std::size_t o = 0; o < b.elements(); ++o) {
    const std::int64_t v = values[o];
    if (v > room || v < -room) {
      auto index = ctx.path.index(o);
      return ctx.fail(
          "%lld, expected |bias| <= %lld (2^31 - 1 - %llu inputs x 127 x 255: "
          "acc + bias must fit int32)",
          static_cast<long long>(v), static_cast<long long>(room),
          static_cast<unsigned long long>(reduction));
    }
  }
  return Status::success();
}

}  // namespace

Status VerifyContext::fail(const char* format, ...) {
  char detail[Status::kMessageCapacity];
  va_list args;
  va_start(args, format);
  std::vsnprintf(detail, sizeof detail, format, args);
  va_end(args);
  return Status::error(StatusCode::kInvalidFile, "%s: %s", path.c_str(), detail);
}

Status VerifyContext::unknown_enum(const char* enum_name, int value) {
  if (file_minor > kSchemaMinor)
    return Status::error(StatusCode::kUnsupportedVersion,
                         "%s: %s value %d is newer than this reader (file minor %u > %u)",
                         path.c_str(), enum_name, value, file_minor, kSchemaMinor);
  return fail("unknown %s value %d", enum_name, value);
}

namespace {

const char* layout_name(fb::TensorLayout layout) {
  switch (layout) {
    case fb::TensorLayout::ROW_MAJOR:
      return "ROW_MAJOR";
    case fb::TensorLayout::INT8_GEMM_16X4:
      return "INT8_GEMM_16X4";
  }
  return "unknown";
}

// The file layout of an INT8 GEMM weight: Linear [out, in] (one tap), Conv1d [out, in, k].
kernels::FileWeightLayout packed_shape_of(const flatbuffers::Vector<std::uint32_t>& shape) {
  kernels::FileWeightLayout p;
  p.out_channels = static_cast<int>(shape.Get(0));
  p.in_channels = static_cast<int>(shape.Get(1));
  p.taps = shape.size() == 3 ? static_cast<int>(shape.Get(2)) : 1;
  return p;
}

// Every int8 value in [-127, 127] (the kernels rely on symmetric weights), and in a packed
// tensor every padding byte zero (a lane past the last output or input reads as a weight).
Status check_int8_values(VerifyContext& ctx, const fb::Tensor& tensor) {
  const auto* data = reinterpret_cast<const std::int8_t*>(tensor.data()->data());
  const std::size_t bytes = tensor.data()->size();
  for (std::size_t k = 0; k < bytes; ++k) {
    if (data[k] == -128) {
      auto f = ctx.path.field("data");
      return ctx.fail("byte %zu is -128, expected int8 weights in [-127, 127]", k);
    }
  }
  if (tensor.layout() != fb::TensorLayout::INT8_GEMM_16X4) return Status::success();
  const kernels::FileWeightLayout layout = packed_shape_of(*tensor.shape());
  const kernels::PackedWeightShape p = layout.tap();
  // Each tap is a packed [out][in]; only its last block of outputs and last group of inputs can
  // hold padding.
  for (int j = 0; j < layout.taps; ++j) {
    const std::size_t tap = static_cast<std::size_t>(j) * layout.tap_bytes();
    for (int b = 0; b < p.blocks(); ++b) {
      for (int g = 0; g < p.groups(); ++g) {
        if (b + 1 < p.blocks() && g + 1 < p.groups()) continue;
        for (int c = 0; c < 16; ++c) {
          for (int lane = 0; lane < 4; ++lane) {
            const int o = b * 16 + c, i = g * 4 + lane;
            if (o < p.out_channels && i < p.in_channels) continue;
            const std::size_t at =
                tap + (static_cast<std::size_t>(b) * p.groups() + g) * 64 + c * 4 + lane;
            if (data[at] != 0) {
              auto f = ctx.path.field("data");
              return ctx.fail("padding byte %zu (tap %d, output %d, input %d) is %d, expected 0",
                              at, j, o, i, data[at]);
            }
          }
        }
      }
    }
  }
  return Status::success();
}

// Every FP32 / FP16 element finite: a NaN or infinity in a codebook, a norm or a float weight
// would otherwise load and only show as NaN motion (t2mx inspect reported such files valid).
Status check_float_values_finite(VerifyContext& ctx, const fb::Tensor& tensor) {
  const std::uint8_t* data = tensor.data()->data();
  const std::size_t bytes = tensor.data()->size();
  if (tensor.dtype() == fb::DType::FP32) {
    for (std::size_t i = 0; i < bytes / 4; ++i) {
      float v;
      std::memcpy(&v, data + 4 * i, 4);
      if (!std::isfinite(v)) {
        auto f = ctx.path.field("data");
        return ctx.fail("element %zu is %g, expected finite", i, static_cast<double>(v));
      }
    }
  } else if (tensor.dtype() == fb::DType::FP16) {
    for (std::size_t i = 0; i < bytes / 2; ++i) {
      std::uint16_t h;
      std::memcpy(&h, data + 2 * i, 2);
      if ((h & 0x7c00u) == 0x7c00u) {  // exponent all ones: infinity or NaN
        auto f = ctx.path.field("data");
        return ctx.fail("element %zu is %s (fp16 bits 0x%04x), expected finite", i,
                        (h & 0x03ffu) != 0 ? "nan" : "inf", h);
      }
    }
  }
  return Status::success();
}

}  // namespace

Status check_tensor(VerifyContext& ctx, const fb::Tensor* tensor, DTypeSet allowed,
                    std::initializer_list<std::uint32_t> expected, std::uint32_t int8_axis,
                    Int8Layout int8_layout) {
  if (tensor == nullptr) return ctx.fail("missing");
  const fb::DType dtype = tensor->dtype();
  if (dtype_size(dtype) == 0) return ctx.unknown_enum("DType", static_cast<int>(dtype));
  if ((allowed & (1u << static_cast<int>(dtype))) == 0) {
    char names[64] = {};
    std::size_t used = 0;
    for (int d = 0; d <= static_cast<int>(fb::DType::MAX); ++d) {
      if ((allowed & (1u << d)) == 0) continue;
      int n = std::snprintf(names + used, sizeof names - used, "%s%s", used ? "," : "",
                            dtype_name(static_cast<fb::DType>(d)));
      if (n > 0) used += static_cast<std::size_t>(n);
      if (used >= sizeof names) break;
    }
    return ctx.fail("dtype %s, expected %s", dtype_name(dtype), names);
  }
  const auto* shape = tensor->shape();
  const std::size_t rank = shape->size();
  bool same = rank == expected.size();
  for (std::size_t i = 0; same && i < rank; ++i) same = shape->Get(i) == expected.begin()[i];
  if (!same) {
    char got[96], want[96];
    format_shape(got, sizeof got, shape->data(), rank < 8 ? rank : 8);
    format_shape(want, sizeof want, expected.begin(), expected.size());
    return ctx.fail("shape %s, expected %s", got, want);
  }
  if (rank == 0 || rank > kMaxRank) return ctx.fail("rank %zu, expected 1..%u", rank, kMaxRank);
  const fb::TensorLayout layout = tensor->layout();
  if (static_cast<int>(layout) < 0 || layout > fb::TensorLayout::MAX) {
    auto f = ctx.path.field("layout");
    return ctx.unknown_enum("TensorLayout", static_cast<int>(layout));
  }
  const bool packed_weight = dtype == fb::DType::INT8 && int8_layout == Int8Layout::kGemmPacked;
  const fb::TensorLayout wanted =
      packed_weight ? fb::TensorLayout::INT8_GEMM_16X4 : fb::TensorLayout::ROW_MAJOR;
  if (layout != wanted) {
    auto f = ctx.path.field("layout");
    return ctx.fail("%s, expected %s%s", layout_name(layout), layout_name(wanted),
                    packed_weight ? " (int8 layer weights are packed for the kernels)" : "");
  }
  // Sizes from the configuration are uint32; a product of up to 4 can overflow 64 bits.
  std::uint64_t bytes = dtype_size(dtype);
  for (std::size_t i = 0; i < rank; ++i) {
    if (__builtin_mul_overflow(bytes, static_cast<std::uint64_t>(shape->Get(i)), &bytes))
      return ctx.fail("shape overflows 64 bits");
  }
  if (packed_weight) {
    if (bytes > (1ull << 40)) return ctx.fail("shape too large for a packed weight");
    bytes = packed_shape_of(*shape).bytes();
  }
  const std::uint64_t have = tensor->data()->size();
  if (have != bytes)
    return ctx.fail("data has %llu bytes, %s needs %llu", static_cast<unsigned long long>(have),
                    packed_weight ? "the packed shape" : "shape",
                    static_cast<unsigned long long>(bytes));
  const auto address = reinterpret_cast<std::uintptr_t>(tensor->data()->data());
  if (address % kWeightAlignment != 0)
    return ctx.fail("data at file offset %zu is not %zu-byte aligned",
                    static_cast<std::size_t>(tensor->data()->data() - ctx.base), kWeightAlignment);
  const auto* scales = tensor->scales();
  const std::size_t num_scales = scales == nullptr ? 0 : scales->size();
  if (dtype != fb::DType::INT8) {
    if (num_scales != 0) {
      auto scope = ctx.path.field("scales");
      return ctx.fail("%zu entries, but only int8 tensors have scales", num_scales);
    }
    if (tensor->quant_axis() != 0) {
      auto scope = ctx.path.field("quant_axis");
      return ctx.fail("%u on a %s tensor, expected 0 (only int8 tensors are quantized)",
                      tensor->quant_axis(), dtype_name(dtype));
    }
    return check_float_values_finite(ctx, *tensor);
  }
  if (tensor->quant_axis() != int8_axis) {
    auto scope = ctx.path.field("quant_axis");
    return ctx.fail("%u, expected %u", tensor->quant_axis(), int8_axis);
  }
  {
    auto scope = ctx.path.field("scales");
    if (num_scales != shape->Get(int8_axis))
      return ctx.fail("%zu entries, expected %u (shape[%u])", num_scales, shape->Get(int8_axis),
                      int8_axis);
    for (std::size_t i = 0; i < num_scales; ++i) {
      const float s = scales->Get(static_cast<flatbuffers::uoffset_t>(i));
      if (!std::isfinite(s) || s <= 0.0f) {
        auto index = ctx.path.index(i);
        return ctx.fail("%g, expected finite and > 0", static_cast<double>(s));
      }
    }
  }
  return check_int8_values(ctx, *tensor);
}

Status check_fp32_values(VerifyContext& ctx, const fb::Tensor* tensor, bool positive) {
  const TensorView v = view_of(tensor);
  const float* values = v.as<float>();
  for (std::size_t i = 0; i < v.elements(); ++i) {
    if (!std::isfinite(values[i]) || (positive && values[i] <= 0.0f)) {
      auto index = ctx.path.index(i);
      return ctx.fail("%g, expected finite%s", static_cast<double>(values[i]),
                      positive ? " and > 0" : "");
    }
  }
  return Status::success();
}

Status check_linear(VerifyContext& ctx, const fb::Linear* layer, std::uint32_t out,
                    std::uint32_t in, BiasRule bias) {
  return check_weighted_layer(ctx, layer, {out, in}, bias);
}

Status check_conv1d(VerifyContext& ctx, const fb::Conv1d* layer, std::uint32_t out,
                    std::uint32_t in, std::uint32_t kernel, std::uint32_t dilation) {
  T2MX_RETURN_IF_ERROR(check_weighted_layer(ctx, layer, {out, in, kernel}, BiasRule::kOptional));
  if (layer->stride() != 1) {
    auto scope = ctx.path.field("stride");
    return ctx.fail("%u, expected 1", layer->stride());
  }
  if (layer->dilation() != dilation) {
    auto scope = ctx.path.field("dilation");
    return ctx.fail("%u, expected %u", layer->dilation(), dilation);
  }
  const std::uint64_t padding = static_cast<std::uint64_t>(dilation) * (kernel - 1) / 2;
  if (layer->padding() != padding) {
    auto scope = ctx.path.field("padding");
    return ctx.fail("%u, expected %llu (dilation * (kernel - 1) / 2)", layer->padding(),
                    static_cast<unsigned long long>(padding));
  }
  return Status::success();
}

Status check_layer_norm(VerifyContext& ctx, const fb::LayerNorm* ln, std::uint32_t dim) {
  if (ln == nullptr) return ctx.fail("missing");
  {
    auto scope = ctx.path.field("weight");
    T2MX_RETURN_IF_ERROR(check_tensor(ctx, ln->weight(), kFp32Only, {dim}));
  }
  {
    auto scope = ctx.path.field("bias");
    T2MX_RETURN_IF_ERROR(check_tensor(ctx, ln->bias(), kFp32Only, {dim}));
  }
  if (!std::isfinite(ln->epsilon()) || ln->epsilon() <= 0.0f) {
    auto scope = ctx.path.field("epsilon");
    return ctx.fail("%g, expected finite and > 0", static_cast<double>(ln->epsilon()));
  }
  return Status::success();
}

// One tensor, one quantization: the int8 layers among `layers` read the same tensor (an
// attention block's query, key and value read ln1's output), so they must quantize it the same
// way (kind, scale, zero point); the runtime then quantizes it once for all of them
// (gpt/dense_layer.h). Float layers read the fp32 tensor itself.
static Status check_one_input_quantization(VerifyContext& ctx,
                                           const std::pair<const char*, const fb::Linear*>* layers,
                                           int count) {
  const char* first_name = nullptr;
  const fb::ActivationQuant* first = nullptr;
  for (int i = 0; i < count; ++i) {
    const auto& [name, layer] = layers[i];
    if (layer->weight()->dtype() != fb::DType::INT8) continue;
    const fb::ActivationQuant* q = layer->input_quant();
    if (first_name == nullptr) {
      first_name = name;
      first = q;
      continue;
    }
    const bool same = kind_of(q) == kind_of(first) &&
                      (kind_of(q) != fb::ActivationQuantKind::STATIC_PER_TENSOR ||
                       (q->scale() == first->scale() && q->zero_point() == first->zero_point()));
    if (!same) {
      auto scope = ctx.path.field(name);
      auto inner = ctx.path.field("input_quant");
      return ctx.fail(
          "%s (scale %g, zero point %d), but %s reads the same input as %s (scale %g, zero "
          "point %d): a tensor has one quantization",
          quant_kind_name(kind_of(q)), q ? static_cast<double>(q->scale()) : 0.0,
          q ? q->zero_point() : 0, first_name, quant_kind_name(kind_of(first)),
          first ? static_cast<double>(first->scale()) : 0.0, first ? first->zero_point() : 0);
    }
  }
  return Status::success();
}

Status check_transformer_block(VerifyContext& ctx, const fb::TransformerBlock* block,
                               std::uint32_t width, std::uint32_t ff_dim) {
  {
    auto scope = ctx.path.field("ln1");
    T2MX_RETURN_IF_ERROR(check_layer_norm(ctx, block->ln1(), width));
  }
  {
    auto scope = ctx.path.field("attn");
    const fb::Attention* attn = block->attn();
    const std::pair<const char*, const fb::Linear*> projections[] = {{"query", attn->query()},
                                                                     {"key", attn->key()},
                                                                     {"value", attn->value()},
                                                                     {"out", attn->out()}};
    for (const auto& [name, layer] : projections) {
      auto inner = ctx.path.field(name);
      T2MX_RETURN_IF_ERROR(check_linear(ctx, layer, width, width, BiasRule::kOptional));
    }
    T2MX_RETURN_IF_ERROR(check_one_input_quantization(ctx, projections, 3));
  }
  {
    auto scope = ctx.path.field("ln2");
    T2MX_RETURN_IF_ERROR(check_layer_norm(ctx, block->ln2(), width));
  }
  auto scope = ctx.path.field("mlp");
  {
    auto inner = ctx.path.field("fc");
    T2MX_RETURN_IF_ERROR(check_linear(ctx, block->mlp()->fc(), ff_dim, width, BiasRule::kOptional));
  }
  auto inner = ctx.path.field("proj");
  return check_linear(ctx, block->mlp()->proj(), width, ff_dim, BiasRule::kOptional);
}

Status check_blocks(VerifyContext& ctx, const char* field,
                    const flatbuffers::Vector<flatbuffers::Offset<fb::TransformerBlock>>* blocks,
                    std::uint32_t width, std::uint32_t ff_dim) {
  auto scope = ctx.path.field(field);
  if (blocks->size() == 0) return ctx.fail("empty, expected at least one block");
  for (flatbuffers::uoffset_t i = 0; i < blocks->size(); ++i) {
    auto index = ctx.path.index(i);
    T2MX_RETURN_IF_ERROR(check_transformer_block(ctx, blocks->Get(i), width, ff_dim));
  }
  return Status::success();
}

Status check_activation(VerifyContext& ctx, fb::Activation activation) {
  auto scope = ctx.path.field("activation");
  if (static_cast<int>(activation) < 0 ||
      static_cast<int>(activation) > static_cast<int>(fb::Activation::MAX))
    return ctx.unknown_enum("Activation", static_cast<int>(activation));
  return Status::success();
}

const fb::Modality* find_modality(const fb::Model& model, fb::ModalityKind kind) {
  for (const fb::Modality* m : *model.modalities())
    if (m->kind() == kind) return m;
  return nullptr;
}

}  // namespace t2mx::model
