// TensorView: a typed, non-owning look at one tensor of a loaded (verified) model: its dtype,
// shape, int8 scales and data, all pointers into the model's bytes (no copies). Valid as long
// as the Model it came from.
#pragma once

#include <cstddef>
#include <cstdint>

#include "schemas/t2mx_model_generated.h"

namespace t2mx::model {

// Bytes per element: INT8 1, INT32 4, FP16 2, FP32 4; 0 for a value this reader does not know.
std::size_t dtype_size(fb::DType dtype);
// "int8", "int32", "fp16", "fp32", or "unknown".
const char* dtype_name(fb::DType dtype);
// "body", "hand", "face", or "unknown" (a verified model holds only the first three).
const char* modality_name(fb::ModalityKind kind);

struct TensorView {
  fb::DType dtype = fb::DType::FP32;
  const std::uint32_t* shape = nullptr;  // `rank` entries
  std::uint32_t rank = 0;
  const float* scales = nullptr;  // INT8: shape[quant_axis] entries; else null
  std::uint32_t quant_axis = 0;
  const std::uint8_t* data = nullptr;  // 64-byte aligned in a verified model
  std::size_t bytes = 0;
  // ROW_MAJOR, or INT8_GEMM_16X4 for the int8 weights of linear and conv layers (the kernels'
  // packed layout, runtime/kernels/int8_weight_packing.h).
  fb::TensorLayout layout = fb::TensorLayout::ROW_MAJOR;

  std::size_t elements() const {
    std::size_t n = 1;
    for (std::uint32_t i = 0; i < rank; ++i) n *= shape[i];
    return n;
  }
  // The data as T (int8_t, int32_t, uint16_t for fp16 bits, float); the caller picks T to
  // match dtype. Alignment holds because the loader checked it.
  template <typename T>
  const T* as() const {
    return reinterpret_cast<const T*>(data);
  }
};

// View of a tensor in a verified model (the Verifier and semantic check guarantee the fields
// exist and agree). `tensor` may be null (an absent optional tensor): gives an empty view.
TensorView view_of(const fb::Tensor* tensor);

}  // namespace t2mx::model
