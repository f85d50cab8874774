// The dispatch point (see dispatch.h).
#include "runtime/kernels/dispatch.h"

#include <initializer_list>

#include "runtime/kernels/cpu_features.h"
#include "runtime/kernels/float_kernels.h"
#include "runtime/kernels/reference/quantize_rows.h"

namespace t2mx::kernels {

// Defined in the per-architecture SIMD files (compiled with their own -m flags).
#if defined(__x86_64__)
namespace x86 {
void int8_gemm_avx2(const PackedInt8Gemm&, const GemmRowSource&, const GemmOutput&, int, int, int,
                    int);
void int8_gemm_avx512vnni(const PackedInt8Gemm&, const GemmRowSource&, const GemmOutput&, int, int,
                          int, int);
void quantize_rows_avx2(const float* x, int rows, int cols, std::int8_t* q, float* scales);
extern const FloatKernels kFloatKernelsAvx2;
}  // namespace x86
#elif defined(__aarch64__)
namespace arm {
void int8_gemm_neon_dotprod(const PackedInt8Gemm&, const GemmRowSource&, const GemmOutput&, int,
                            int, int, int);
void int8_gemm_neon(const PackedInt8Gemm&, const GemmRowSource&, const GemmOutput&, int, int, int,
                    int);
void quantize_rows_neon(const float* x, int rows, int cols, std::int8_t* q, float* scales);
extern const FloatKernels kFloatKernelsNeon;
}  // namespace arm
#endif

const char* int8_backend_name(Int8Backend backend) {
  switch (backend) {
    case Int8Backend::kAuto:
      return "auto";
    case Int8Backend::kReference:
      return "reference";
    case Int8Backend::kAvx2:
      return "avx2";
    case Int8Backend::kAvx512Vnni:
      return "avx512vnni";
    case Int8Backend::kNeonDotprod:
      return "neon_dotprod";
    case Int8Backend::kNeon:
      return "neon";
    case Int8Backend::kXnnpack:
      return "xnnpack";
  }
  return "unknown";
}

bool int8_backend_available(Int8Backend backend) {
  switch (backend) {
    case Int8Backend::kAuto:
    case Int8Backend::kReference:
    case Int8Backend::kXnnpack:  // linked into every build (t2mx::xnnpack)
      return true;
    default:
      return int8_gemm_kernel(backend) != nullptr;
  }
}

Int8GemmKernel int8_gemm_kernel(Int8Backend backend) {
  const CpuFeatures& cpu = cpu_features();
  (void)cpu;
  switch (backend) {
#if defined(__x86_64__)
    case Int8Backend::kAvx2:
      return cpu.avx2 ? &x86::int8_gemm_avx2 : nullptr;
    case Int8Backend::kAvx512Vnni:
      return cpu.avx512_vnni ? &x86::int8_gemm_avx512vnni : nullptr;
#elif defined(__aarch64__)
    case Int8Backend::kNeonDotprod:
      return cpu.neon_dotprod ? &arm::int8_gemm_neon_dotprod : nullptr;
    case Int8Backend::kNeon:
      return cpu.neon ? &arm::int8_gemm_neon : nullptr;
#endif
    default:
      return nullptr;
  }
}

namespace {

Int8Backend best_own_backend() {
  for (Int8Backend b : {Int8Backend::kAvx512Vnni, Int8Backend::kAvx2, Int8Backend::kNeonDotprod,
                        Int8Backend::kNeon}) {
    if (int8_gemm_kernel(b) != nullptr) return b;
  }
  return Int8Backend::kReference;
}

}  // namespace

Int8Backend choose_linear_backend(const LinearInt8Spec& spec) {
  const Int8Backend own = best_own_backend();
  if (own != Int8Backend::kReference) return own;
  if (spec.input == InputQuantization::kStaticPerTensor && spec.output == OutputType::kInt8) {
    return Int8Backend::kXnnpack;
  }
  return Int8Backend::kReference;
}

Int8Backend choose_conv1d_backend(const Conv1dInt8Spec& spec) {
  const Int8Backend own = best_own_backend();
  if (own != Int8Backend::kReference) return own;
  return spec.output == OutputType::kInt8 ? Int8Backend::kXnnpack : Int8Backend::kReference;
}

QuantizeRowsKernel quantize_rows_kernel() {
#if defined(__x86_64__)
  if (cpu_features().avx2) return &x86::quantize_rows_avx2;
#elif defined(__aarch64__)
  if (cpu_features().neon) return &arm::quantize_rows_neon;   // baseline NEON
#endif
  return &reference::quantize_rows;
}

const FloatKernels& float_kernels() {
#if defined(__x86_64__)
  // The AVX2 table also needs F16C (fp16 weights); every AVX2 CPU has it, but say so.
  if (cpu_features().f16c) return x86::kFloatKernelsAvx2;
#elif defined(__aarch64__)
  if (cpu_features().neon) return arm::kFloatKernelsNeon;
#endif
  return reference_float_kernels();
}

}  // namespace t2mx::kernels
