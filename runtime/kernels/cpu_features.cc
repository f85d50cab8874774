// CPU feature detection and the T2MX_FORCE_ISA cap (see cpu_features.h).
#include "runtime/kernels/cpu_features.h"

#include <cstdlib>
#include <cstring>

#include "platform/log.h"

#if defined(__x86_64__)
#include <cpuid.h>
#endif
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
#if defined(__clang__) && __clang_major__ < 15
  // clang 14 (the fuzz preset) knows no "f16c" here: CPUID leaf 1, ECX bit 29. With AVX2 the
  // OS already saves the YMM state F16C needs.
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  f.f16c = f.avx2 && __get_cpuid(1, &eax, &ebx, &ecx, &edx) != 0 && (ecx & bit_F16C) != 0;
#else
  f.f16c = f.avx2 && __builtin_cpu_supports("f16c");
#endif
  f.avx512f = __builtin_cpu_supports("avx512f");
  f.avx512_vnni = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                  __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512vnni");
#elif defined(__aarch64__)
  f.neon = true;
  f.neon_dotprod = (getauxval(AT_HWCAP) & HWCAP_ASIMDDP) != 0;
#endif
  return f;
}

CpuFeatures measure_and_cap() {
  CpuFeatures f = measure();
  const char* forced = std::getenv("T2MX_FORCE_ISA");
  if (!apply_isa_cap(forced, &f)) {
    platform::log(platform::LogLevel::kWarning,
                  "T2MX_FORCE_ISA=%s is not a level of this architecture; ignored", forced);
  }
  return f;
}

}  // namespace

bool apply_isa_cap(const char* value, CpuFeatures* f) {
  if (value == nullptr || *value == '\0') return true;
  // Level numbers: each keeps the features at or below it.
  int level = -1;
  if (std::strcmp(value, "reference") == 0) {
    *f = CpuFeatures{};  // no SIMD on any architecture
    return true;
  }
#if defined(__x86_64__)
  if (std::strcmp(value, "avx2") == 0) level = 1;
  if (std::strcmp(value, "avx512vnni") == 0) level = 2;
  if (level < 0) return false;
  f->avx2 = f->avx2 && level >= 1;
  f->f16c = f->f16c && level >= 1;
  f->avx512f = f->avx512f && level >= 2;
  f->avx512_vnni = f->avx512_vnni && level >= 2;
#elif defined(__aarch64__)
  if (std::strcmp(value, "neon") == 0) level = 1;
  if (std::strcmp(value, "neon_dotprod") == 0) level = 2;
  if (level < 0) return false;
  f->neon = f->neon && level >= 1;
  f->neon_dotprod = f->neon_dotprod && level >= 2;
#else
  if (level < 0) return false;
#endif
  return true;
}

const CpuFeatures& cpu_features() {
  static const CpuFeatures features = measure_and_cap();
  return features;
}

const char* cpu_isa_level_name() {
  const CpuFeatures& f = cpu_features();
  if (f.avx512_vnni) return "avx512vnni";
  if (f.avx2) return "avx2";
  if (f.neon_dotprod) return "neon_dotprod";
  if (f.neon) return "neon";
  return "reference";
}

}  // namespace t2mx::kernels
