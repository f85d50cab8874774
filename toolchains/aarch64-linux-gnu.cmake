# Cross build for 64-bit ARM Linux (the headset) from an x86-64 Debian host.
# Libraries come from Debian's multiarch arm64 packages and from the project's own
# sysroot (.sysroot/aarch64, made by scripts/install-deps.sh) for the packages that are
# not multiarch-safe (XNNPACK, pthreadpool). Tests run through qemu-aarch64.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

get_filename_component(_t2mx_root "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
if(DEFINED ENV{T2MX_SYSROOT})
  set(T2MX_SYSROOT "$ENV{T2MX_SYSROOT}")
else()
  set(T2MX_SYSROOT "${_t2mx_root}/.sysroot/aarch64")
endif()
if(NOT EXISTS "${T2MX_SYSROOT}/usr/include/xnnpack.h")
  message(FATAL_ERROR "aarch64 sysroot missing at ${T2MX_SYSROOT}: run scripts/install-deps.sh")
endif()

set(CMAKE_FIND_ROOT_PATH "${T2MX_SYSROOT}" /usr/aarch64-linux-gnu /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

set(_t2mx_libdir "${T2MX_SYSROOT}/usr/lib/aarch64-linux-gnu")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,-rpath-link,${_t2mx_libdir}")
set(CMAKE_SHARED_LINKER_FLAGS_INIT "-Wl,-rpath-link,${_t2mx_libdir}")
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig")

# No "-L /usr/aarch64-linux-gnu": with it threaded programs hang in pthread_create
# (the cross toolchain's libc would be mixed with the multiarch loader). The wrapper runs
# qemu-aarch64 -E LD_LIBRARY_PATH=<libdir>, with -cpu $T2MX_QEMU_CPU when that is set (the
# ISA_VARIANTS runs of tests/CMakeLists.txt use cortex-a72).
set(CMAKE_CROSSCOMPILING_EMULATOR "/bin/sh;${_t2mx_root}/toolchains/qemu-aarch64-run.sh;${_t2mx_libdir}")
