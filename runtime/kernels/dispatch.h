// THE dispatch point of the kernel layer: the one place that knows which implementations
// exist in this build (x86/, arm/, xnnpack/, reference/), asks cpu_features() what this CPU
// runs, and says which one a layer gets. Operators call it at create time, so a running
// session never branches on CPU features per element.
//
// Policy for Int8Backend::kAuto, from kernels_benchmark on the 2-core AMD EPYC (AVX-512
// VNNI) of this project: t2mx's own micro-kernel first (VNNI, else AVX2, else NEON dotprod).
// It serves every mode (dynamic per-row, fp32 output, fp32 bias); at one row over a 128 MiB
// layer sequence it streams at the measured read bandwidth as XNNPACK's qc8 path does (three
// interleaved runs: own 0.97-1.04, XNNPACK 0.78-1.08 of it; the shared machine's noise is
// larger than the difference); at 64 rows it ran 1.5-1.9x XNNPACK's int8 GOPS. XNNPACK's
// qc8 convolution serves where no own kernel runs and the layer is static-input with int8
// output (all it supports); the reference loops otherwise.
#pragma once

#include <cstdint>

#include "runtime/kernels/int8_gemm_kernel.h"
#include "runtime/kernels/int8_layer_spec.h"
#include "runtime/kernels/reference/attention_step.h"

namespace t2mx::kernels {

enum class Int8Backend {
  kAuto,         // let choose_*_backend decide
  kReference,    // reference/ loops: the specification, slow
  kAvx2,         // x86/int8_gemm_avx2.cc
  kAvx512Vnni,   // x86/int8_gemm_avx512vnni.cc
  kNeonDotprod,  // arm/int8_gemm_neon_dotprod.cc
  kNeon,         // arm/int8_gemm_neon.cc (baseline ARMv8.0, SDOT emulated exactly)
  kXnnpack,      // XNNPACK qc8 convolution (static per-tensor input, int8 output only)
};

// "reference", "avx2", "avx512vnni", "neon_dotprod", "neon", "xnnpack", "auto".
const char* int8_backend_name(Int8Backend backend);

// Whether this build on this CPU can run `backend` at all (kAuto, kReference: always).
bool int8_backend_available(Int8Backend backend);

// t2mx's own micro-kernel behind `backend`; null for kAuto, kReference, kXnnpack and for a
// backend this build or CPU lacks.
Int8GemmKernel int8_gemm_kernel(Int8Backend backend);

// What kAuto means for this layer here (never kAuto).
Int8Backend choose_linear_backend(const LinearInt8Spec& spec);
Int8Backend choose_conv1d_backend(const Conv1dInt8Spec& spec);

// Per-row quantization (reference/quantize_rows.h semantics), the fastest available.
using QuantizeRowsKernel = void (*)(const float* x, int rows, int cols, std::int8_t* q,
                                    float* scales);
QuantizeRowsKernel quantize_rows_kernel();

// The fp32 kernels (GELU, QuickGELU, softmax, layer norm, attention, float linear) are one
// table per ISA with the same bits everywhere: float_kernels.h, float_kernels().

}  // namespace t2mx::kernels
