# kernels: the runtime's compute. reference/ is the specification (portable C++); x86/ and
# arm/ are t2mx's own SIMD micro-kernels, each file compiled with its own -m flags so the
# library still runs on CPUs without them (cpu_features() decides at run time); xnnpack/
# wraps XNNPACK's operators; dispatch.cc is the one place that chooses.
add_library(t2mx_kernels STATIC
  aligned_buffer.cc
  conv1d_int8.cc
  cpu_features.cc
  dispatch.cc
  int8_layer_core.cc
  int8_layer_spec.cc
  int8_weight_packing.cc
  kernels.cc
  linear_int8.cc
  reference/activations.cc
  reference/float_kernels_reference.cc
  reference/linear_int8.cc
  reference/lookup.cc
  reference/quantize_rows.cc
  reference/upsample.cc
  xnnpack/f32_convolution.cc
  xnnpack/qc8_convolution.cc
  xnnpack/xnnpack_memory.cc)

if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(t2mx_kernels PRIVATE
    x86/float_kernels_avx2.cc
    x86/int8_gemm_avx2.cc
    x86/int8_gemm_avx512vnni.cc
    x86/quantize_rows_avx2.cc)
  set_source_files_properties(x86/int8_gemm_avx2.cc x86/quantize_rows_avx2.cc
    PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties(x86/float_kernels_avx2.cc
    PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-mf16c")
  # GCC 12's own AVX-512 intrinsics trip -Wmaybe-uninitialized (_mm512_undefined_*); clang
  # (the fuzz preset) has no such option and -Werror refuses an unknown one.
  set(_avx512_options -mavx512f -mavx512bw -mavx512vl -mavx512vnni -Wno-uninitialized)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    list(APPEND _avx512_options -Wno-maybe-uninitialized)
  endif()
  set_source_files_properties(x86/int8_gemm_avx512vnni.cc
    PROPERTIES COMPILE_OPTIONS "${_avx512_options}")
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  target_sources(t2mx_kernels PRIVATE
    arm/float_kernels_neon.cc
    arm/int8_gemm_neon.cc
    arm/int8_gemm_neon_dotprod.cc
    arm/quantize_rows_neon.cc)
  set_source_files_properties(arm/int8_gemm_neon_dotprod.cc
    PROPERTIES COMPILE_OPTIONS "-march=armv8.2-a+dotprod")
endif()

target_link_libraries(t2mx_kernels PUBLIC t2mx_core t2mx_platform t2mx::xnnpack)
t2mx_runtime_library(t2mx_kernels)
