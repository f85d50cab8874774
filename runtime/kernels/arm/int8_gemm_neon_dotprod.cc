// int8 GEMM micro-kernel for AArch64 NEON with the dot-product extension (compiled with
// -march=armv8.2-a+dotprod; called only when getauxval(AT_HWCAP) has HWCAP_ASIMDDP).
// sdot multiplies signed by signed bytes: the sums are exact without any correction.
#include "runtime/kernels/arm/int8_gemm_neon_tile.h"

namespace t2mx::kernels::arm {

void int8_gemm_neon_dotprod(const PackedInt8Gemm& gemm, const GemmRowSource& rows,
                            const GemmOutput& output, int row_begin, int row_end, int block_begin,
                            int block_end) {
  int8_gemm_neon_tiles(
      [](int32x4_t acc, int8x16_t w, int8x16_t x) { return vdotq_s32(acc, w, x); }, gemm, rows,
      output, row_begin, row_end, block_begin, block_end);
}

}  // namespace t2mx::kernels::arm
