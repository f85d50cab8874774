// The scalar parts that every own int8 GEMM micro-kernel (x86/, arm/) wraps around its
// intrinsics, written once: where an input row comes from, the walk over row tiles and
// output blocks, the int8 clamp bounds of the epilogue, and the store of one row of a block.
// Include only from the micro-kernel files. Everything here is internal to each including
// file (an unnamed namespace, as float_lanes_*.h): every SIMD file compiles its own copy with
// its own -m flags, so the linker never shares one built with AVX-512 (say) with a caller
// that runs on a CPU without it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>  // std::integral_constant

#include "runtime/kernels/int8_gemm_kernel.h"

namespace t2mx::kernels {
namespace {

// Input row for output row r and tap j (GemmRowSource's rule).
inline const std::int8_t* gemm_row_pointer(const GemmRowSource& src, int r, int j) {
  const long index =
      static_cast<long>(r) * src.stride - src.padding + static_cast<long>(j) * src.dilation;
  if (index < 0 || index >= src.input_rows) return src.zero_row;
  return src.base + static_cast<std::size_t>(index) * src.row_bytes;
}

// Calls tile(std::integral_constant<int, NR>{}, r, b) for output blocks
// [block_begin, block_end), rows [row_begin, row_end) in tiles of 4 rows, the last tile
// 1 to 3 rows.
template <typename Tile>
inline void for_each_gemm_tile(int row_begin, int row_end, int block_begin, int block_end,
                               Tile&& tile) {
  for (int b = block_begin; b < block_end; ++b) {
    int r = row_begin;
    for (; r + 4 <= row_end; r += 4) tile(std::integral_constant<int, 4>{}, r, b);
    switch (row_end - r) {
      case 3:
        tile(std::integral_constant<int, 3>{}, r, b);
        break;
      case 2:
        tile(std::integral_constant<int, 2>{}, r, b);
        break;
      case 1:
        tile(std::integral_constant<int, 1>{}, r, b);
        break;
      default:
        break;
    }
  }
}

// The packed weights of block b, tap j: g.groups lines of 64 bytes.
inline const std::int8_t* gemm_tap_weights(const PackedInt8Gemm& g, int b, int j) {
  return g.weights +
         (static_cast<std::size_t>(b) * g.taps + j) * static_cast<std::size_t>(g.groups) * 64;
}

// Output channels of block b that exist (16, or fewer in the last block).
inline int gemm_block_outputs(const PackedInt8Gemm& g, int b) {
  const int o0 = b * kGemmBlockOutputs;
  return g.out_channels - o0 < kGemmBlockOutputs ? g.out_channels - o0 : kGemmBlockOutputs;
}

// Index of output row `row`, channel b*16 in the [rows][out_channels] output.
inline std::size_t gemm_output_index(const PackedInt8Gemm& g, int row, int b) {
  return static_cast<std::size_t>(row) * g.out_channels + b * kGemmBlockOutputs;
}

// int8 output: acc * multiplier is clamped to [lo, hi] before rounding, so that adding the
// zero point stays in [-128, 127] (reference::requantize_to_int8).
struct Int8OutputClamp {
  float lo, hi;
};
inline Int8OutputClamp int8_output_clamp(std::int32_t zero_point) {
  return {static_cast<float>(-128 - zero_point), static_cast<float>(127 - zero_point)};
}

// Stores the `valid` leading outputs of one row of block b: fp32 from `values`; int8 from
// `rounded`, values already clamped and rounded to whole numbers (float or int32), plus the
// zero point.
template <typename Rounded>
inline void store_gemm_row(const PackedInt8Gemm& g, const GemmOutput& out, int row, int b,
                           int valid, const float* values, const Rounded* rounded) {
  const std::size_t at = gemm_output_index(g, row, b);
  if (out.int8) {
    std::int8_t* dst = static_cast<std::int8_t*>(out.data) + at;
    for (int c = 0; c < valid; ++c) {
      dst[c] = static_cast<std::int8_t>(static_cast<std::int32_t>(rounded[c]) + out.zero_point);
    }
  } else {
    std::memcpy(static_cast<float*>(out.data) + at, values, sizeof(float) * valid);
  }
}

}  // namespace
}  // namespace t2mx::kernels
