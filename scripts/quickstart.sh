#!/usr/bin/env bash
# The README's first quick-start command: installs everything, builds the host tools, and
# runs the main job: `t2mx generate` turns a sentence (body, hands and face in it) into an
# animated avatar (.glb) and a preview (.png) with the bundled model
# (assets/models/t2mx-small.t2mx).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"

bash scripts/install-deps.sh
echo "== building the host tools (build/host-release)" >&2
cmake --preset host-release >/dev/null
cmake --build --preset host-release --target t2mx t2mx-convert
BIN=build/host-release
mkdir -p out
"$BIN/tools/t2mx/t2mx" generate "a person walks forward, waves the right hand and smiles" \
  -o out/walk_wave_smile.glb --preview out/walk_wave_smile.png --seconds 4 --seed 1
echo "avatar:  $ROOT/out/walk_wave_smile.glb (open in any glTF viewer, e.g. Blender)"
echo "preview: $ROOT/out/walk_wave_smile.png"
