// Shared state and layer-level checks of the semantic verifier (verify_*.cc): the field path
// being checked, the file's base address (for offsets and alignment) and version, and one
// check per schema building block (Tensor, ActivationQuant, Linear, Conv1d, LayerNorm,
// TransformerBlock). Internal to runtime/model.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>

#include "runtime/core/status.h"
#include "runtime/model/field_path.h"
#include "schemas/t2mx_model_generated.h"

namespace t2mx::model {

struct VerifyContext {
  const std::uint8_t* base = nullptr;
  std::size_t size = 0;
  std::uint16_t file_minor = 0;
  FieldPath path;

  // kInvalidFile "<path>: <message>".
  Status fail(const char* format, ...) __attribute__((format(printf, 2, 3)));
  // An enum value this reader does not know: kUnsupportedVersion when the file's minor version
  // is newer than this reader's (a legitimately newer file), kInvalidFile otherwise.
  Status unknown_enum(const char* enum_name, int value);
};

// Which dtypes a tensor may have (bit per fb::DType value).
using DTypeSet = std::uint32_t;
constexpr DTypeSet dtypes(std::initializer_list<fb::DType> list) {
  DTypeSet s = 0;
  for (fb::DType d : list) s |= 1u << static_cast<int>(d);
  return s;
}
constexpr DTypeSet kWeightDTypes = dtypes({fb::DType::INT8, fb::DType::FP16, fb::DType::FP32});
constexpr DTypeSet kFloatDTypes = dtypes({fb::DType::FP16, fb::DType::FP32});
constexpr DTypeSet kFp32Only = dtypes({fb::DType::FP32});

// How an INT8 tensor must be laid out: the weight of a Linear or Conv1d is packed for the
// kernels (INT8_GEMM_16X4); everything else (lookup tables) is ROW_MAJOR.
enum class Int8Layout { kRowMajor, kGemmPacked };

// `tensor` present, dtype in `allowed`, shape == `expected`, layout known and allowed, data size
// matching the shape and layout, data 64-byte aligned, INT8 scales (axis `int8_axis`) finite and
// > 0, INT8 values in [-127, 127] and packed padding zero, no scales for other dtypes. The
// current path must already name the tensor.
Status check_tensor(VerifyContext& ctx, const fb::Tensor* tensor, DTypeSet allowed,
                    std::initializer_list<std::uint32_t> expected, std::uint32_t int8_axis = 0,
                    Int8Layout int8_layout = Int8Layout::kRowMajor);
// Every element of an FP32 tensor finite (and > 0 when `positive`).
Status check_fp32_values(VerifyContext& ctx, const fb::Tensor* tensor, bool positive);

enum class BiasRule { kOptional, kNone };

// Linear [out, in] / Conv1d [out, in, kernel] with the dtype/quantization rules of the schema.
Status check_linear(VerifyContext& ctx, const fb::Linear* layer, std::uint32_t out,
                    std::uint32_t in, BiasRule bias);
Status check_conv1d(VerifyContext& ctx, const fb::Conv1d* layer, std::uint32_t out,
                    std::uint32_t in, std::uint32_t kernel, std::uint32_t dilation);
Status check_layer_norm(VerifyContext& ctx, const fb::LayerNorm* ln, std::uint32_t dim);
// Pre-LN transformer block of `width` with MLP hidden `ff_dim`.
Status check_transformer_block(VerifyContext& ctx, const fb::TransformerBlock* block,
                               std::uint32_t width, std::uint32_t ff_dim);
// A vector of blocks: at least one, each checked.
Status check_blocks(VerifyContext& ctx, const char* field,
                    const flatbuffers::Vector<flatbuffers::Offset<fb::TransformerBlock>>* blocks,
                    std::uint32_t width, std::uint32_t ff_dim);
// Activation enum known.
Status check_activation(VerifyContext& ctx, fb::Activation activation);

// Per module (verify_text_encoder.cc, verify_gpt.cc, verify_modality.cc).
Status verify_modality(VerifyContext& ctx, const fb::Model& model, const fb::Modality& modality);
Status verify_text_encoder(VerifyContext& ctx, const fb::TextEncoder& text);
Status verify_gpt(VerifyContext& ctx, const fb::Model& model, const fb::Gpt& gpt);

// The modality of `kind` in a model whose modalities were verified, or null.
const fb::Modality* find_modality(const fb::Model& model, fb::ModalityKind kind);

}  // namespace t2mx::model
