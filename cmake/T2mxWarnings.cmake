# Warnings as errors for the project's own code (not for third-party headers).
function(t2mx_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()
