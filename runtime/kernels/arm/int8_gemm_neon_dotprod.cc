// int8 GEMM micro-kernel for AArch64 NEON with the dot-product extension (compiled with
// -march=armv8.2-a+dotprod; called only when getauxval(AT_HWCAP) has HWCAP_ASIMDDP).
// sdot multiplies signed by signed bytes: the sums are exact without any correction.
#include <arm_neon.h>

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "runtime/kernels/int8_gemm_kernel.h"

namespace t2mx::kernels::arm {
namespace {

const std::int8_t* row_pointer(const GemmRowSource& src, int r, int j) {
  const long index =
      static_cast<long>(r) * src.stride - src.padding + static_cast<long>(j) * src.dilation;
  if (index < 0 || index >= src.input_rows) return src.zero_row;
  return src.base + static_cast<std::size_t>(index) * src.row_bytes;
}

int8x16_t broadcast4(const std::int8_t* p) {
  std::int32_t v;
  std::memcpy(&v, p, sizeof v);
  return vreinterpretq_s8_s32(vdupq_n_s32(v));
}

template <int NR>
void compute_tile(const PackedInt8Gemm& g, const GemmRowSource& src, const GemmOutput& out, int r0,
                  int b) {
  constexpr int kSplit = NR == 1 ? 4 : (NR == 2 ? 2 : 1);
  int32x4_t acc[NR][kSplit][4];
  for (int r = 0; r < NR; ++r)
    for (int s = 0; s < kSplit; ++s)
      for (int q = 0; q < 4; ++q) acc[r][s][q] = vdupq_n_s32(0);

  for (int j = 0; j < g.taps; ++j) {
    const std::int8_t* x[NR];
    for (int r = 0; r < NR; ++r) x[r] = row_pointer(src, r0 + r, j);
    const std::int8_t* w = g.weights + (static_cast<std::size_t>(b) * g.taps + j) *
                                           static_cast<std::size_t>(g.groups) * 64;
    int k = 0;
    for (; k + kSplit <= g.groups; k += kSplit) {
      for (int s = 0; s < kSplit; ++s) {
        const std::int8_t* line = w + static_cast<std::size_t>(k + s) * 64;
        int8x16_t wq[4];
        for (int q = 0; q < 4; ++q) wq[q] = vld1q_s8(line + 16 * q);
        for (int r = 0; r < NR; ++r) {
          const int8x16_t xb = broadcast4(x[r] + 4 * (k + s));
          for (int q = 0; q < 4; ++q) acc[r][s][q] = vdotq_s32(acc[r][s][q], wq[q], xb);
        }
      }
    }
    for (; k < g.groups; ++k) {
      const std::int8_t* line = w + static_cast<std::size_t>(k) * 64;
      int8x16_t wq[4];
      for (int q = 0; q < 4; ++q) wq[q] = vld1q_s8(line + 16 * q);
      for (int r = 0; r < NR; ++r) {
        const int8x16_t xb = broadcast4(x[r] + 4 * k);
        for (int q = 0; q < 4; ++q) acc[r][0][q] = vdotq_s32(acc[r][0][q], wq[q], xb);
      }
    }
  }

  const int o0 = b * kGemmBlockOutputs;
  const int valid =
      g.out_channels - o0 < kGemmBlockOutputs ? g.out_channels - o0 : kGemmBlockOutputs;
  for (int r = 0; r < NR; ++r) {
    float values[kGemmBlockOutputs];
    std::int32_t rounded[kGemmBlockOutputs];
    for (int q = 0; q < 4; ++q) {
      int32x4_t sum = acc[r][0][q];
      for (int s = 1; s < kSplit; ++s) sum = vaddq_s32(sum, acc[r][s][q]);
      const float32x4_t v = vcvtq_f32_s32(vaddq_s32(sum, vld1q_s32(g.acc_offset + o0 + 4 * q)));
      float32x4_t scale = vld1q_f32(g.out_multiplier + o0 + 4 * q);
      if (!out.int8 && out.row_scales != nullptr)
        scale = vmulq_n_f32(scale, out.row_scales[r0 + r]);
      float32x4_t y = vmulq_f32(v, scale);
      if (out.int8) {
        y = vmaxq_f32(y, vdupq_n_f32(static_cast<float>(-128 - out.zero_point)));
        y = vminq_f32(y, vdupq_n_f32(static_cast<float>(127 - out.zero_point)));
        vst1q_s32(rounded + 4 * q, vcvtnq_s32_f32(y));  // round half to even
      } else {
        if (g.bias != nullptr) y = vaddq_f32(y, vld1q_f32(g.bias + o0 + 4 * q));
        vst1q_f32(values + 4 * q, y);
      }
    }
    const std::size_t at = static_cast<std::size_t>(r0 + r) * g.out_channels + o0;
    if (out.int8) {
      std::int8_t* dst = static_cast<std::int8_t*>(out.data) + at;
      for (int c = 0; c < valid; ++c)
        dst[c] = static_cast<std::int8_t>(rounded[c] + out.zero_point);
    } else {
      std::memcpy(static_cast<float*>(out.data) + at, values, sizeof(float) * valid);
    }
  }
}

}  // namespace

void int8_gemm_neon_dotprod(const PackedInt8Gemm& gemm, const GemmRowSource& rows,
                            const GemmOutput& output, int row_begin, int row_end, int block_begin,
                            int block_end) {
  for (int b = block_begin; b < block_end; ++b) {
    int r = row_begin;
    for (; r + 4 <= row_end; r += 4) compute_tile<4>(gemm, rows, output, r, b);
    switch (row_end - r) {
      case 3:
        compute_tile<3>(gemm, rows, output, r, b);
        break;
      case 2:
        compute_tile<2>(gemm, rows, output, r, b);
        break;
      case 1:
        compute_tile<1>(gemm, rows, output, r, b);
        break;
      default:
        break;
    }
  }
}

}  // namespace t2mx::kernels::arm
