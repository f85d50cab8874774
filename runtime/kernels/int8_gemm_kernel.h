// The contract between t2mx's own int8 GEMM micro-kernels (x86/, arm/) and the operators
// that call them: the packed weight layout, where input rows come from, and the epilogue.
// Plain structs only (no inline code), because the SIMD files that include this header are
// compiled with extra -m flags and must not emit shared inline functions (the scalar code
// they share is in int8_gemm_tile.h, internal to each of them).
//
// Packed layout, shared by every kernel: output channels in blocks of 16 (the last block
// zero-padded), input channels padded to a multiple of 4 with zero weights; for block b,
// tap j, group g of 4 inputs, the 64 bytes at ((b * taps + j) * groups + g) * 64 hold
// output channel b*16 + c, inputs 4g..4g+3 at bytes 4c..4c+3. One 64-byte load is one
// VNNI vpdpbusd (16 x 4), two AVX2 vectors (8 x 4 each), or four NEON sdot (4 x 4 each).
#pragma once

#include <cstddef>
#include <cstdint>

namespace t2mx::kernels {

constexpr int kGemmBlockOutputs = 16;

struct PackedInt8Gemm {
  const std::int8_t* weights = nullptr;  // the layout above
  int out_channels = 0;
  int blocks = 0;  // ceil(out_channels / 16)
  int taps = 1;    // conv kernel size; 1 for a linear layer
  int groups = 0;  // ceil(in_channels / 4) per tap
  // Per output channel, padded to blocks * 16 entries:
  const std::int32_t* acc_offset = nullptr;   // bias_q[o] - x_zp * sum(w[o])
  const std::int32_t* weight_sums = nullptr;  // sum(w[o]) (VNNI adds 128 to every input)
  const float* out_multiplier = nullptr;      // fp32: w_scale (* input_scale if static); int8: m[o]
  const float* bias = nullptr;                // fp32 bias or null
};

// Input row for output row r and tap j: index r*stride - padding + j*dilation of `base`
// (rows `row_bytes` apart, `input_rows` of them); outside that range, `zero_row`
// (groups*4 bytes of the input zero point).
struct GemmRowSource {
  const std::int8_t* base = nullptr;
  std::size_t row_bytes = 0;
  int input_rows = 0;
  int stride = 1;
  int dilation = 1;
  int padding = 0;
  const std::int8_t* zero_row = nullptr;
};

struct GemmOutput {
  bool int8 = false;
  const float* row_scales = nullptr;  // fp32 output: per-row scale, or null for 1
  std::int32_t zero_point = 0;        // int8 output
  void* data = nullptr;               // float or int8_t [rows][out_channels]
};

// Computes output rows [row_begin, row_end) for output blocks [block_begin, block_end).
using Int8GemmKernel = void (*)(const PackedInt8Gemm& gemm, const GemmRowSource& rows,
                                const GemmOutput& output, int row_begin, int row_end,
                                int block_begin, int block_end);

}  // namespace t2mx::kernels
