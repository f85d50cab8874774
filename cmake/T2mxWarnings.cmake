# Warnings as errors for the project's own code (not for third-party headers).
function(t2mx_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()

# The on-device library: no exceptions cross (or exist in) the runtime; warnings as errors.
function(t2mx_runtime_library target)
  t2mx_warnings(${target})
  target_compile_options(${target} PRIVATE -fno-exceptions)
endfunction()

# Floating-point results that must not depend on the compiler (the synthetic benchmark's bytes,
# the motion features they are made of): a*b+c is never fused into one rounding. GCC in ISO mode
# (-std=c++17, as here) does not contract; Clang does by default, even when folding constants
# (it made clang-14 build a different benchmark: tests/synth/golden_hash_test.cc).
function(t2mx_exact_float target)
  target_compile_options(${target} PRIVATE -ffp-contract=off)
endfunction()
