# Kernel tests: reference kernels against hand-computed values, every fast backend against
# the reference (host and qemu-aarch64), operator errors, the T2MX_FORCE_ISA cap; and the
# kernel benchmark (host only). ISA_VARIANTS: run again at each lower SIMD level
# (tests/CMakeLists.txt).
t2mx_add_test(kernels_test ISA_VARIANTS
  SOURCES reference_kernels_test.cc int8_parity_test.cc int8_operator_errors_test.cc
          cpu_features_test.cc int8_packing_test.cc float_kernels_test.cc
  LIBS t2mx_kernels t2mx_platform)

if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND T2MX_BUILD_BENCHMARKS)
  # The read-bandwidth probe every benchmark compares weight streaming with (AVX2 loads).
  add_library(t2mx_read_bandwidth STATIC read_bandwidth.cc read_bandwidth_avx2.cc)
  target_link_libraries(t2mx_read_bandwidth PUBLIC t2mx_platform)
  set_source_files_properties(read_bandwidth_avx2.cc PROPERTIES COMPILE_OPTIONS "-mavx2")
  t2mx_warnings(t2mx_read_bandwidth)
  t2mx_add_benchmark(kernels_benchmark
    SOURCES kernels_benchmark.cc
    LIBS t2mx_kernels t2mx_platform t2mx_read_bandwidth)
endif()

# Kept apart: it links the allocation counter (which interposes malloc) into its own binary.
t2mx_add_test(kernels_no_allocation_test ISA_VARIANTS
  SOURCES no_heap_allocation_test.cc xnnpack_f32_convolution_test.cc
  LIBS t2mx_kernels t2mx_platform t2mx_test_support)
