#!/usr/bin/env bash
# Compiles the data-parallel code's NCCL path (training/train/process_group.cc and stage_runs.cc
# with USE_C10D_NCCL, as a LibTorch built with NCCL defines it) against this machine's LibTorch
# headers and a CUDA toolkit's (nccl.h, cuda_runtime.h), without linking: the check that the
# code matches LibTorch's ProcessGroupNCCL API where no CUDA LibTorch is at hand (Debian's is
# CPU-only, so the NCCL path is never built in CI). It does not run anything on a GPU.
#   scripts/check-nccl-compiles.sh   (env: CUDA_HOME, default /usr/local/cuda, else the newest
#                                     /usr/local/cuda-*)
# Needs the host-release build's compile_commands.json (`cmake --preset host-release`).
# Exit 0: both files compile; 1: a compile error (printed); 2: no CUDA toolkit or no build.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
COMMANDS=$ROOT/build/host-release/compile_commands.json
if [ ! -f "$COMMANDS" ]; then
  echo "check-nccl-compiles: no $COMMANDS (run: cmake --preset host-release)" >&2
  exit 2
fi
CUDA=${CUDA_HOME:-}
if [ -z "$CUDA" ]; then
  CUDA=/usr/local/cuda
  [ -d "$CUDA" ] || CUDA=$(ls -d /usr/local/cuda-* 2>/dev/null | sort -V | tail -n 1)
fi
if [ -z "$CUDA" ] || [ ! -f "$CUDA/include/nccl.h" ] || [ ! -f "$CUDA/include/cuda_runtime.h" ]; then
  echo "check-nccl-compiles: no CUDA toolkit with nccl.h (set CUDA_HOME)" >&2
  exit 2
fi
EXTRA=$(mktemp -d /tmp/t2mx-nccl-check.XXXXXX)
trap 'rm -rf "$EXTRA"' EXIT
# A CPU-only LibTorch ships c10/cuda's headers but not the one its CUDA build generates.
if ! find /usr/include /usr/local/include -path '*c10/cuda/impl/cuda_cmake_macros.h' 2>/dev/null |
    grep -q .; then
  mkdir -p "$EXTRA/c10/cuda/impl"
  echo '#define C10_CUDA_BUILD_SHARED_LIBS' >"$EXTRA/c10/cuda/impl/cuda_cmake_macros.h"
fi
status=0
for source in training/train/process_group.cc training/train/stage_runs.cc; do
  # The project's own compile command for the file, without its output and precompiled header
  # (the defines differ), with the NCCL define and the CUDA headers.
  command=$(/usr/bin/python3 - "$COMMANDS" "$ROOT/$source" <<'EOF'
import json, shlex, sys
for entry in json.load(open(sys.argv[1])):
    if entry["file"] == sys.argv[2]:
        args = shlex.split(entry["command"])
        kept, skip = [], False
        for a in args:
            if skip:
                skip = False
                continue
            if a in ("-o", "-MT", "-MF", "-include"):
                skip = True
                continue
            if a in ("-MD", "-c") or a == sys.argv[2]:
                continue
            kept.append(a)
        print("cd %s && %s" % (shlex.quote(entry["directory"]), shlex.join(kept)))
        break
EOF
)
  if [ -z "$command" ]; then
    echo "check-nccl-compiles: $source is not in $COMMANDS" >&2
    exit 2
  fi
  if bash -c "$command -fsyntax-only -DUSE_C10D_NCCL -I$EXTRA -isystem $CUDA/include $ROOT/$source"; then
    echo "check-nccl-compiles: $source compiles with USE_C10D_NCCL ($CUDA)"
  else
    echo "check-nccl-compiles: $source FAILED with USE_C10D_NCCL" >&2
    status=1
  fi
done
exit $status
