// CPU feature detection (see cpu_features.h).
#include "runtime/kernels/cpu_features.h"

#if defined(__aarch64__)
#include <sys/auxv.h>
#ifndef HWCAP_ASIMDDP
#define HWCAP_ASIMDDP (1 << 20)  // from the kernel's uapi/asm/hwcap.h
#endif
#endif

namespace t2mx::kernels {
namespace {

CpuFeatures measure() {
  CpuFeatures f;
#if defined(__x86_64__)
  // libgcc's detection also checks that the OS saves the AVX / AVX-512 state (XGETBV).
  __builtin_cpu_init();
  f.avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  f.avx512_vnni = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                  __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512vnni");
#elif defined(__aarch64__)
  f.neon_dotprod = (getauxval(AT_HWCAP) & HWCAP_ASIMDDP) != 0;
#endif
  return f;
}

}  // namespace

const CpuFeatures& cpu_features() {
  static const CpuFeatures features = measure();
  return features;
}

}  // namespace t2mx::kernels
