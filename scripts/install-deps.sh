#!/usr/bin/env bash
# Installs everything t2mx needs on a fresh Debian 12 machine (run as root).
# Idempotent: packages already present are skipped, and the arm64 sysroot is
# unpacked only once. Quiet when nothing is to do; a failing step names itself.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
SYSROOT=${T2MX_SYSROOT:-$ROOT/.sysroot/aarch64}

step() { echo "install-deps: $*" >&2; }
fail() { echo "install-deps: FAILED: $*" >&2; exit 1; }

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || fail "run as root (or install sudo)"
  SUDO=sudo
fi

# libopenblas0-pthread: LibTorch calls the system BLAS (libblas.so.3 alternative); without it
# that is the netlib reference BLAS, several times slower for training.
# libcairo2-dev + fonts-dejavu-core: tools/plot draws every image (loss curves, previews) with
# Cairo, its text in DejaVu Sans. clang-14: the host-clang-synth preset (GCC and Clang must
# build the same synthetic benchmark) and, with libclang-rt-14-dev, the `fuzz` preset
# (libFuzzer, scripts/fuzz.sh).
# libgloo-dev: the headers LibTorch's c10d ProcessGroupGloo.hpp includes (data-parallel
# training; LibTorch already links the library).
# nlohmann-json3-dev: the JSON parser the tests check every --json output with; libzip-dev and
# libcli11-dev: what the parser decisions were measured against (docs/untrusted-input.md).
HOST_PACKAGES=(
  build-essential cmake ninja-build pkg-config git clang-format clang-14
  libtorch-dev libxnnpack-dev libflatbuffers-dev flatbuffers-compiler
  libeigen3-dev libcamera-dev libpthreadpool-dev libcpuinfo-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-numpy python3-torch zlib1g-dev libutf8proc-dev
  libopenblas0-pthread libcairo2-dev fonts-dejavu-core
  g++-aarch64-linux-gnu qemu-user
  libclang-rt-14-dev
  nlohmann-json3-dev libzip-dev libcli11-dev
  libgloo-dev
)
# Multiarch-safe arm64 packages for the cross build (installed after the host
# set: they move the host libc6 to the same Debian revision).
ARM64_PACKAGES=(
  libflatbuffers-dev:arm64 libgtest-dev:arm64 libgmock-dev:arm64
  zlib1g-dev:arm64 libutf8proc-dev:arm64 libcpuinfo0:arm64
)
# Not multiarch-safe (apt would remove LibTorch): unpacked into our sysroot.
SYSROOT_PACKAGES=(libxnnpack0:arm64 libxnnpack-dev:arm64 libpthreadpool0:arm64
                  libpthreadpool-dev:arm64 libcpuinfo0:arm64)

have_arm64=0
dpkg --print-foreign-architectures | grep -qx arm64 && have_arm64=1
updated=0
apt_install() { # $1: what, then the package names; installs those not yet installed
  local what=$1; shift
  local missing=() p name st
  for p in "$@"; do
    name=$p
    [[ $name == *:* ]] || name="$name:$(dpkg --print-architecture)"
    st=$(dpkg-query -W -f='${Status}' "$name" 2>/dev/null || true)
    # Architecture-independent packages (Eigen, ...) answer only to their plain name.
    [[ -n $st || $p == *:* ]] || st=$(dpkg-query -W -f='${Status}' "$p:all" 2>/dev/null || true)
    [[ $st == "install ok installed" ]] || missing+=("$p")
  done
  [ ${#missing[@]} -gt 0 ] || return 0
  if [ $have_arm64 -eq 0 ]; then
    step "adding the arm64 architecture"
    $SUDO dpkg --add-architecture arm64 || fail "dpkg --add-architecture arm64"
    have_arm64=1
  fi
  if [ $updated -eq 0 ]; then
    step "apt-get update"
    $SUDO apt-get update -qq >/dev/null || fail "apt-get update"
    updated=1
  fi
  step "installing ${#missing[@]} $what packages: ${missing[*]}"
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/tmp/t2mx-apt.log 2>&1 ||
    { tail -n 30 /tmp/t2mx-apt.log >&2; fail "apt-get install of the $what packages (log: /tmp/t2mx-apt.log)"; }
}

apt_install host "${HOST_PACKAGES[@]}"
# Node.js may come from elsewhere on this machine (its npm then conflicts with Debian's).
command -v npm >/dev/null || apt_install Node.js nodejs npm
apt_install arm64 "${ARM64_PACKAGES[@]}"

stamp="$SYSROOT/.unpacked"
if [ ! -f "$stamp" ]; then
  step "unpacking arm64 XNNPACK/pthreadpool/cpuinfo into $SYSROOT"
  mkdir -p "$SYSROOT/debs"
  (cd "$SYSROOT/debs" && apt-get download "${SYSROOT_PACKAGES[@]}" >/dev/null 2>&1) ||
    { $SUDO apt-get update -qq >/dev/null; (cd "$SYSROOT/debs" && apt-get download "${SYSROOT_PACKAGES[@]}" >/dev/null) ||
      fail "apt-get download ${SYSROOT_PACKAGES[*]}"; }
  for deb in "$SYSROOT"/debs/*.deb; do dpkg-deb -x "$deb" "$SYSROOT" || fail "dpkg-deb -x $deb"; done
  touch "$stamp"
fi

# The Khronos glTF validator, for the exporter tests (npm package, local to the project).
if [ ! -x "$ROOT/.tools/node_modules/.bin/gltf-validator" ] && [ ! -f "$ROOT/.tools/node_modules/gltf-validator/package.json" ]; then
  step "installing the npm package gltf-validator into .tools/"
  mkdir -p "$ROOT/.tools"
  (cd "$ROOT/.tools" && npm install --silent --no-audit --no-fund gltf-validator@2.0.0-dev.3.10 >/tmp/t2mx-npm.log 2>&1) ||
    { tail -n 20 /tmp/t2mx-npm.log >&2; fail "npm install gltf-validator"; }
fi
exit 0
