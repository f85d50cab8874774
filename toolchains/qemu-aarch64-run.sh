#!/bin/sh
# The aarch64 build's crosscompiling emulator (toolchains/aarch64-linux-gnu.cmake): runs an
# aarch64 program under qemu-aarch64 with the sysroot's arm64 libraries.
# Usage: qemu-aarch64-run.sh LIBDIR PROGRAM [ARGS...]
# T2MX_QEMU_CPU picks the emulated CPU, e.g. cortex-a72 (ARMv8.0, no dot product), so the
# kernels' runtime detection takes the fallback path; unset, qemu's default CPU ("max").
libdir=$1
shift
if [ -n "${T2MX_QEMU_CPU:-}" ]; then
  exec qemu-aarch64 -cpu "$T2MX_QEMU_CPU" -E "LD_LIBRARY_PATH=$libdir" "$@"
fi
exec qemu-aarch64 -E "LD_LIBRARY_PATH=$libdir" "$@"
