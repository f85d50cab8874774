#!/usr/bin/env bash
# What int8 costs at the paper's size (issue "int8 accuracy"), where no GPU is at hand: the
# `paper` architecture (1024-wide GPT, 512-code experts) trained briefly on the CPU, so its
# logits are learned rather than flat, converted to int8 with the accuracy report against the
# float model. The steps are a CPU budget, not the paper's: the experts 500 steps each, the
# text encoder 100, the GPT 300 (about 45 minutes on 2 cores, the report another 22 on one;
# converter/README.md has the measured figures). Every stage is skipped when its checkpoint is
# there at its step count, so the script can be stopped and started again.
#   bash scripts/paper-int8-report.sh [WORK_DIR]   (default: out/paper-int8)
# Environment: COUNT (synthetic sequences, default 2000), VQ_STEPS (500), TEXT_STEPS (100),
# GPT_STEPS (300), PROMPTS (report prompts, default 100), THREADS (training threads, default
# 2), T2MX_TRAIN / T2MX_CONVERT (the binaries; default the host-release build's).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
WORK=${1:-out/paper-int8}
COUNT=${COUNT:-2000}
VQ_STEPS=${VQ_STEPS:-500}
TEXT_STEPS=${TEXT_STEPS:-100}
GPT_STEPS=${GPT_STEPS:-300}
PROMPTS=${PROMPTS:-100}
THREADS=${THREADS:-2}
BIN=build/host-release
TRAIN=${T2MX_TRAIN:-$BIN/training/cli/t2mx-train}
CONVERT=${T2MX_CONVERT:-$BIN/converter/t2mx-convert}
[ -x "$TRAIN" ] && [ -x "$CONVERT" ] || {
  cmake --preset host-release >/dev/null
  cmake --build --preset host-release --target t2mx-train t2mx-convert
}
mkdir -p "$WORK"
log() { echo "[paper-int8 $(date +%H:%M:%S)] $*" >&2; }

DATA="$WORK/synth.t2mxdata"
[ -f "$DATA" ] || "$TRAIN" data synth -o "$DATA" --count "$COUNT" --seed 7

# The paper's architecture with a CPU's schedule: batch 8, short warm-ups (the paper's 1000
# steps would leave 300 steps at a tenth of the rate), a trainable text encoder (no CLIP weights
# here) and 100 steps of consistency pre-training instead of 1000.
CONFIG="$WORK/paper-cpu.txt"
cat >"$CONFIG" <<'EOF'
base=paper
name=paper-cpu
optim.batch_size=8
text.trainable=1
optim.vq.learning_rate=0.0002
optim.vq.warmup_steps=50
optim.text.warmup_steps=20
optim.gpt.learning_rate=0.0002
optim.gpt.warmup_steps=50
consistency.pretrain_steps=100
EOF

RUN="$WORK/run"
# stage NAME STEPS ARGS...: trains NAME to STEPS unless its checkpoint is already there.
stage() {
  local name=$1 steps=$2
  shift 2
  local log_file="$RUN/${name}_log.csv" resume=
  if [ -f "$log_file" ] && tail -n 1 "$log_file" | grep -q "^$steps,"; then return; fi
  [ -f "$RUN/$name.ckpt" ] && resume=--resume
  log "$name to step $steps"
  "$TRAIN" "$@" --data "$DATA" --config "$CONFIG" --out "$RUN" --steps "$steps" \
    --threads "$THREADS" --quiet $resume
}
for part in body hand face; do stage "vq_$part" "$VQ_STEPS" vq --modality "$part"; done
stage text "$TEXT_STEPS" text
stage gpt "$GPT_STEPS" gpt --validate-every 50 --checkpoint-every 50

log "int8 conversion and accuracy report ($PROMPTS prompts, validation motions of $DATA)"
"$CONVERT" model --run "$RUN" -o "$WORK/paper.t2mx" --threads 1 --report "$WORK/report.json" \
  --report-prompts "$PROMPTS" --data "$DATA" | tee "$WORK/report.txt"
