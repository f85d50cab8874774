// T2MX_FORCE_ISA: the cap never enables what the CPU lacks, each level keeps exactly the
// features at or below it, and in a forced run the dispatcher really hands out the fallback.
#include "runtime/kernels/cpu_features.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#include "runtime/kernels/dispatch.h"
#include "runtime/kernels/reference/quantize_rows.h"

namespace t2mx::kernels {
namespace {

CpuFeatures everything() {
  CpuFeatures f;
  f.avx2 = f.f16c = f.avx512f = f.avx512_vnni = f.neon = f.neon_dotprod = true;
  return f;
}

TEST(IsaCap, EmptyOrUnsetChangesNothing) {
  CpuFeatures f = everything();
  EXPECT_TRUE(apply_isa_cap(nullptr, &f));
  EXPECT_TRUE(apply_isa_cap("", &f));
  EXPECT_TRUE(f.avx2 && f.avx512_vnni && f.neon && f.neon_dotprod);
}

TEST(IsaCap, ReferenceTurnsOffEverySimdPath) {
  CpuFeatures f = everything();
  ASSERT_TRUE(apply_isa_cap("reference", &f));
  EXPECT_FALSE(f.avx2 || f.f16c || f.avx512f || f.avx512_vnni || f.neon || f.neon_dotprod);
}

TEST(IsaCap, UnknownLevelIsRefusedAndLeavesTheFeatures) {
  CpuFeatures f = everything();
  EXPECT_FALSE(apply_isa_cap("sse9000", &f));
  EXPECT_TRUE(f.avx2 && f.avx512_vnni && f.neon_dotprod);
}

#if defined(__x86_64__)
TEST(IsaCap, Avx2KeepsAvx2AndDropsAvx512) {
  CpuFeatures f = everything();
  ASSERT_TRUE(apply_isa_cap("avx2", &f));
  EXPECT_TRUE(f.avx2 && f.f16c);
  EXPECT_FALSE(f.avx512f || f.avx512_vnni);
  EXPECT_FALSE(apply_isa_cap("neon", &f)) << "an AArch64 level is unknown on x86-64";
}

TEST(IsaCap, AHigherLevelThanTheCpuEnablesNothing) {
  CpuFeatures f;  // a CPU without any SIMD
  ASSERT_TRUE(apply_isa_cap("avx512vnni", &f));
  EXPECT_FALSE(f.avx2 || f.avx512f || f.avx512_vnni);
}
#elif defined(__aarch64__)
TEST(IsaCap, NeonKeepsBaselineNeonAndDropsDotProduct) {
  CpuFeatures f = everything();
  ASSERT_TRUE(apply_isa_cap("neon", &f));
  EXPECT_TRUE(f.neon);
  EXPECT_FALSE(f.neon_dotprod);
}

TEST(IsaCap, AHigherLevelThanTheCpuEnablesNothing) {
  CpuFeatures f;
  f.neon = true;  // ARMv8.0: no dot product
  ASSERT_TRUE(apply_isa_cap("neon_dotprod", &f));
  EXPECT_FALSE(f.neon_dotprod);
}
#endif

// The ISA_VARIANTS runs of this suite set T2MX_FORCE_ISA (or, on aarch64, run under
// qemu-aarch64 -cpu cortex-a72); this checks that the process then really runs the fallback
// (so those runs test what their names say).
TEST(IsaCap, ForcedRunUsesTheForcedLevel) {
  const char* qemu_cpu = std::getenv("T2MX_QEMU_CPU");
  if (qemu_cpu != nullptr && std::strcmp(qemu_cpu, "cortex-a72") == 0) {
    EXPECT_STREQ(cpu_isa_level_name(), "neon") << "an ARMv8.0 core has no dot product";
    EXPECT_EQ(int8_gemm_kernel(Int8Backend::kNeonDotprod), nullptr);
    EXPECT_NE(int8_gemm_kernel(Int8Backend::kNeon), nullptr) << "the baseline NEON kernel runs";
    return;
  }
  const char* forced = std::getenv("T2MX_FORCE_ISA");
  if (forced == nullptr || *forced == '\0') GTEST_SKIP() << "T2MX_FORCE_ISA is not set";
  const std::string level = cpu_isa_level_name();
  if (std::strcmp(forced, "reference") == 0) {
    EXPECT_EQ(level, "reference");
    EXPECT_EQ(quantize_rows_kernel(), &reference::quantize_rows);
    for (Int8Backend b :
         {Int8Backend::kAvx2, Int8Backend::kAvx512Vnni, Int8Backend::kNeonDotprod,
          Int8Backend::kNeon}) {
      EXPECT_EQ(int8_gemm_kernel(b), nullptr) << int8_backend_name(b);
    }
  } else if (std::strcmp(forced, "avx2") == 0) {
    EXPECT_NE(level, "avx512vnni");
    EXPECT_EQ(int8_gemm_kernel(Int8Backend::kAvx512Vnni), nullptr);
  }
}

}  // namespace
}  // namespace t2mx::kernels
