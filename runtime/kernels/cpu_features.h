// What the CPU we run on can do, measured once at run time (cpuid on x86-64, getauxval on
// AArch64). The SIMD files are compiled with their own flags, so the library itself runs
// on any CPU of its architecture; this decides which of them may be called.
#pragma once

namespace t2mx::kernels {

struct CpuFeatures {
  bool avx2 = false;          // with FMA
  bool avx512_vnni = false;   // AVX-512 F + BW + VL + VNNI, all four
  bool neon_dotprod = false;  // ARMv8.2 SDOT/UDOT (HWCAP_ASIMDDP)
};

// Measured on first use; thread-safe.
const CpuFeatures& cpu_features();

}  // namespace t2mx::kernels
