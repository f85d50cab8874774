// What the CPU we run on can do, measured once at run time (cpuid on x86-64, getauxval on
// AArch64). The SIMD files are compiled with their own flags, so the library itself runs
// on any CPU of its architecture; this decides which of them may be called.
//
// T2MX_FORCE_ISA (environment, read once) caps the level used below what the CPU has, so a
// machine with the newest SIMD still runs the fallbacks (CI does: tests/CMakeLists.txt's
// ISA_VARIANTS). Levels, lowest first: "reference" (no SIMD: the reference kernels
// everywhere), then on x86-64 "avx2", "avx512vnni"; on AArch64 "neon", "neon_dotprod". A level
// above the CPU's changes nothing (nothing the CPU lacks is ever enabled); an unknown value is
// reported once through the log sink and ignored. (The rig's auto-vectorised skinning loops
// are also GCC target_clones, resolved by the loader per CPU; only their explicit AVX2 / AVX-512
// paths follow the cap.)
#pragma once

namespace t2mx::kernels {

struct CpuFeatures {
  bool avx2 = false;          // with FMA
  bool f16c = false;          // half <-> float conversion (only counted with avx2)
  bool avx512f = false;       // AVX-512 foundation (the rig's skinning needs only this)
  bool avx512_vnni = false;   // AVX-512 F + BW + VL + VNNI, all four
  bool neon = false;          // baseline AArch64 Advanced SIMD (every AArch64 CPU)
  bool neon_dotprod = false;  // ARMv8.2 SDOT/UDOT (HWCAP_ASIMDDP)
};

// Measured on first use, T2MX_FORCE_ISA applied; thread-safe.
const CpuFeatures& cpu_features();

// The highest level cpu_features() allows, by T2MX_FORCE_ISA's names ("reference" at least).
const char* cpu_isa_level_name();

// T2MX_FORCE_ISA applied to `measured` (value null or empty: unchanged). Returns false for an
// unknown value, leaving `measured` as it was. Exposed for tests.
bool apply_isa_cap(const char* value, CpuFeatures* measured);

}  // namespace t2mx::kernels
