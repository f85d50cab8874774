# Warnings as errors for the project's own code (not for third-party headers).
function(t2mx_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()

# The on-device library: no exceptions cross (or exist in) the runtime; warnings as errors.
function(t2mx_runtime_library target)
  t2mx_warnings(${target})
  target_compile_options(${target} PRIVATE -fno-exceptions)
endfunction()

