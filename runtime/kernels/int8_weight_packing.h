// The packed int8 weight layout of t2mx's own GEMM micro-kernels (int8_gemm_kernel.h), as
// functions both sides call: the runtime packs row-major weights it is handed, and the
// converter writes model files whose int8 layers are already packed (schema TensorLayout
// INT8_GEMM_16X4), which the runtime then uses in place from the mapped file. One
// implementation, so the file and the kernels can never disagree.
//
// Layout: output channels in blocks of 16 (the last block zero-padded), input channels padded
// to a multiple of 4 with zeros; for block b, tap j, group g of 4 inputs, the 64 bytes at
// ((b * taps + j) * groups + g) * 64 hold output channel b*16 + c, inputs 4g..4g+3 at bytes
// 4c..4c+3. Row-major weights are [out][taps][in] (a linear layer has one tap).
#pragma once

#include <cstddef>
#include <cstdint>

namespace t2mx::kernels {

// Layout id recorded in model files (schemas/t2mx_model.fbs TensorLayout::INT8_GEMM_16X4).
inline constexpr std::uint32_t kInt8Gemm16x4LayoutId = 1;

struct PackedWeightShape {
  int out_channels = 0;
  int taps = 1;
  int in_channels = 0;

  int blocks() const { return (out_channels + 15) / 16; }
  int groups() const { return (in_channels + 3) / 4; }
  // Bytes of the packed weights (a multiple of 64).
  std::size_t bytes() const {
    return static_cast<std::size_t>(blocks()) * static_cast<std::size_t>(taps) *
           static_cast<std::size_t>(groups()) * 64;
  }
  // Byte offset of element (o, j, i) in the packed weights.
  std::size_t offset(int o, int j, int i) const {
    return ((static_cast<std::size_t>(o / 16) * static_cast<std::size_t>(taps) +
             static_cast<std::size_t>(j)) *
                static_cast<std::size_t>(groups()) +
            static_cast<std::size_t>(i / 4)) *
               64 +
           static_cast<std::size_t>(o % 16) * 4 + static_cast<std::size_t>(i % 4);
  }
};

// Packs row-major `weights` [out][taps][in] into `packed` (shape.bytes() bytes, every byte
// written: padding is zero). No allocation.
void pack_int8_weights(const std::int8_t* weights, const PackedWeightShape& shape,
                       std::int8_t* packed);

// The inverse: row-major [out][taps][in] from packed weights (for backends that need row-major
// weights, such as XNNPACK, and for tests). No allocation.
void unpack_int8_weights(const std::int8_t* packed, const PackedWeightShape& shape,
                         std::int8_t* weights);

// Sum of the weights of output channel o over all taps and inputs (what the kernels' zero-point
// and VNNI corrections need), read from packed weights.
std::int32_t packed_int8_channel_sum(const std::int8_t* packed, const PackedWeightShape& shape,
                                     int o);

}  // namespace t2mx::kernels
