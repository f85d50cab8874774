# Kernel tests: reference kernels against hand-computed values, every fast backend against
# the reference (host and qemu-aarch64), operator errors, the thread pool; and the kernel
# benchmark (host only).
t2mx_add_test(kernels_test
  SOURCES reference_kernels_test.cc int8_parity_test.cc int8_operator_errors_test.cc
          thread_pool_test.cc
  LIBS t2mx_kernels t2mx_platform)
