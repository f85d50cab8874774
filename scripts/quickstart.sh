#!/usr/bin/env bash
# The README's first quick-start command: installs everything, builds the host tools, and
# runs the main job. Until text-to-motion generation exists, the main job writes a small
# model file with the project's own writer (seeded random weights) and shows it with
# `t2mx inspect`.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"

bash scripts/install-deps.sh
echo "== building the host tools (build/host-release)" >&2
cmake --preset host-release >/dev/null
cmake --build --preset host-release --target t2mx t2mx-convert
BIN=build/host-release
mkdir -p out
"$BIN/converter/t2mx-convert" example --config tiny --seed 1 -o out/tiny.t2mx
"$BIN/tools/t2mx/t2mx" inspect out/tiny.t2mx
