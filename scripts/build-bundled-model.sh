#!/usr/bin/env bash
# Rebuilds the bundled model (assets/models/t2mx-small.t2mx and its accuracy report) from
# scratch: the synthetic benchmark, the `small` configuration trained on it, converted to
# int8 with the accuracy report. Run it whenever the model schema's major version changes.
# Measured on the project's 2-core machine: see the README ("The bundled model").
#   bash scripts/build-bundled-model.sh [WORK_DIR]   (default: out/bundled-model)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
WORK=${1:-out/bundled-model}
mkdir -p "$WORK"
cmake --preset host-release >/dev/null
cmake --build --preset host-release --target t2mx-train t2mx-convert t2mx
BIN=build/host-release
"$BIN/training/cli/t2mx-train" data synth -o "$WORK/synth.t2mxdata" --count 8000 --seed 0
"$BIN/training/cli/t2mx-train" all --data "$WORK/synth.t2mxdata" --out "$WORK/run" \
  --config small --seed 1
"$BIN/training/cli/t2mx-train" eval --run "$WORK/run" --data "$WORK/synth.t2mxdata" \
  --max-captions 300 --repeats 3 | tee "$WORK/eval.txt"
mkdir -p assets/models
"$BIN/converter/t2mx-convert" model --run "$WORK/run" -o assets/models/t2mx-small.t2mx \
  --report assets/models/t2mx-small.report.json | tee "$WORK/report.txt"
"$BIN/tools/t2mx/t2mx" inspect assets/models/t2mx-small.t2mx | head -20
