#!/usr/bin/env bash
# The paper's ablation on the synthetic benchmark (issue "Motion quality you can trust"):
# one set of experts and one text encoder trained once on the combination-held-out split, then
# GPT runs that differ in the GPT alone (t2mx-train gpt --experts-from), each scored by
# `t2mx-train eval` with the same extractors. Resumable: every step leaves its output (a run
# folder with `finished`, an eval.json / eval.md) and is skipped when that is there, so the
# script can be stopped and started again across sessions.
#   bash scripts/ablation.sh [WORK_DIR] [SEEDS]   (default: out/ablation, "1 2 3")
# Environment: COUNT (sequences, default 12000), REPEATS (eval repetitions, default 20),
# GPT_STEPS (default: the config's), ROWS (default "with_cl no_cl body_only").
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
WORK=${1:-out/ablation}
SEEDS=${2:-1 2 3}
COUNT=${COUNT:-12000}
REPEATS=${REPEATS:-20}
ROWS=${ROWS:-with_cl no_cl body_only}
BIN=build/host-release
TRAIN="$BIN/training/cli/t2mx-train"
mkdir -p "$WORK"
log() { echo "[ablation $(date +%H:%M:%S)] $*" >&2; }
[ -x "$TRAIN" ] || cmake --build --preset host-release --target t2mx-train

DATA="$WORK/synth.t2mxdata"
if [ ! -f "$DATA" ]; then
  log "benchmark: $COUNT sequences, label combinations held out of training"
  "$TRAIN" data synth -o "$DATA" --count "$COUNT" --seed 0 --split-by combination
fi

BASE="$WORK/base"
if [ ! -f "$BASE/finished" ]; then
  log "experts and text encoder (trained once, shared by every row)"
  for part in body hand face; do
    [ -f "$BASE/vq_$part.ckpt" ] && resume=--resume || resume=
    "$TRAIN" vq --modality "$part" --data "$DATA" --out "$BASE" --config small --seed 1 $resume
  done
  [ -f "$BASE/text.ckpt" ] && resume=--resume || resume=
  "$TRAIN" text --data "$DATA" --out "$BASE" --config small --seed 1 $resume
  touch "$BASE/finished"
fi

# The rows' configs: small as it is (with the consistency loss), without it, body only.
printf 'base=small\nname=small-with-cl\n' >"$WORK/with_cl.txt"
printf 'base=small\nname=small-no-cl\nconsistency.enabled=0\n' >"$WORK/no_cl.txt"
printf 'base=small\nname=small-body-only\ngpt.hand_branch=0\ngpt.face_branch=0\n' \
  >"$WORK/body_only.txt"
STEPS=()
[ -n "${GPT_STEPS:-}" ] && STEPS=(--steps "$GPT_STEPS")

for seed in $SEEDS; do
  for row in $ROWS; do
    run="$WORK/$row-s$seed"
    if [ ! -f "$run/finished" ]; then
      log "gpt $row, seed $seed"
      [ -f "$run/gpt.ckpt" ] && resume=--resume || resume=
      "$TRAIN" gpt --data "$DATA" --out "$run" --config "$WORK/$row.txt" --seed "$seed" \
        --experts-from "$BASE" "${STEPS[@]}" $resume
      touch "$run/finished"
    fi
    if [ ! -f "$run/eval.json" ]; then
      log "eval $row, seed $seed"
      "$TRAIN" eval --run "$run" --data "$DATA" --extractors "$WORK" --rows generated \
        --repeats "$REPEATS" --pairs --seed "$seed" --json >"$run/eval.json.tmp"
      mv "$run/eval.json.tmp" "$run/eval.json"
    fi
  done
done

# The data rows (real, VQ ceiling, retrieval) once, through the first run's copy of the experts.
first="$WORK/$(echo $ROWS | cut -d' ' -f1)-s$(echo $SEEDS | cut -d' ' -f1)"
if [ ! -f "$WORK/data_rows.md" ]; then
  log "eval real, vq, retrieval"
  "$TRAIN" eval --run "$first" --data "$DATA" --extractors "$WORK" --rows real,vq,retrieval \
    --repeats "$REPEATS" --pairs >"$WORK/data_rows.md.tmp"
  mv "$WORK/data_rows.md.tmp" "$WORK/data_rows.md"
fi
log "done: $WORK/data_rows.md and $WORK/<row>-s<seed>/eval.json"
