// int8 GEMM micro-kernel for baseline AArch64 NEON (ARMv8.0: Cortex-A53/A72/A73 and other
// cores without the dot-product extension). SDOT is emulated exactly: widening byte products
// (smull, |w x| <= 127 * 128 fits int16), pairwise widening adds to int32 (sadalp-style
// vpaddl), one pairwise add per four outputs. The same int32 sums as the dotprod kernel.
#include "runtime/kernels/arm/int8_gemm_neon_tile.h"

namespace t2mx::kernels::arm {
namespace {

// acc[c] += sum_k w[4c + k] * x[4c + k] for c in 0..3 (x holds the 4 input bytes 4 times).
inline int32x4_t dot4x4(int32x4_t acc, int8x16_t w, int8x16_t x) {
  const int16x8_t lo = vmull_s8(vget_low_s8(w), vget_low_s8(x));    // outputs 0, 1
  const int16x8_t hi = vmull_s8(vget_high_s8(w), vget_high_s8(x));  // outputs 2, 3
  return vaddq_s32(acc, vpaddq_s32(vpaddlq_s16(lo), vpaddlq_s16(hi)));
}

}  // namespace

void int8_gemm_neon(const PackedInt8Gemm& gemm, const GemmRowSource& rows,
                    const GemmOutput& output, int row_begin, int row_end, int block_begin,
                    int block_end) {
  int8_gemm_neon_tiles(&dot4x4, gemm, rows, output, row_begin, row_end, block_begin, block_end);
}

}  // namespace t2mx::kernels::arm
