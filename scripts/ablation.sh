#!/usr/bin/env bash
# The paper's ablation on the synthetic benchmark (issue "Motion quality you can trust"):
# one set of experts and one text encoder trained once on the combination-held-out split, then
# GPT runs that differ in the GPT alone (t2mx-train gpt --experts-from), each scored by
# `t2mx-train eval` with the same extractors. Resumable: every step leaves its output (a run
# folder with `finished`, an eval.json) and is skipped when that is there, so the script can be
# stopped and started again across sessions. It ends with the whole ablation as one markdown
# report and figure (t2mx-train eval-report): WORK/ablation.md and WORK/ablation.png.
#   bash scripts/ablation.sh [WORK_DIR] [SEEDS]   (default: out/ablation, "1 2 3")
# Environment: COUNT (sequences, default 12000), REPEATS (eval repetitions, default 20),
# GPT_STEPS (default: the config's), EXTRACTOR_STEPS (default 1500), ROWS (default "with_cl
# no_cl body_only", every seed), ORDER (the groups the paper ranks, worst first, for
# eval-report --order; default "body_only,no_cl,with_cl"; empty: no ordering check),
# CL_ROWS (the consistency extractors' other variants, first seed only; default "cl_joint
# cl_frozen": trained with the GPT from the start, and pre-trained on ground-truth token triples
# then frozen; with_cl is small's default, pre-trained then fine-tuned; also cl_light: with_cl
# with every pair's weight 0.1 instead of 1, which asks whether the loss costs what it costs by
# its weight). Two more rows, for what the budget does (run with ROWS): no_cl_half and
# no_cl_long, no_cl at half and twice the GPT's steps with the learning-rate step at the same
# share of them. T2MX_TRAIN (the t2mx-train to run, default the host-release
# build's; point it at a copy to keep rebuilding while the ablation runs), T2MX_CONVERT (the
# t2mx-convert that makes each run's int8 .t2mx for its runtime row, eval_runtime.json).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
WORK=${1:-out/ablation}
SEEDS=${2:-1 2 3}
COUNT=${COUNT:-12000}
REPEATS=${REPEATS:-20}
EXTRACTOR_STEPS=${EXTRACTOR_STEPS:-1500}
ROWS=${ROWS:-with_cl no_cl body_only}
CL_ROWS=${CL_ROWS-cl_joint cl_frozen}
BIN=build/host-release
TRAIN=${T2MX_TRAIN:-$BIN/training/cli/t2mx-train}
CONVERT=${T2MX_CONVERT:-$BIN/converter/t2mx-convert}
mkdir -p "$WORK"
log() { echo "[ablation $(date +%H:%M:%S)] $*" >&2; }
[ -x "$TRAIN" ] && [ -x "$CONVERT" ] ||
  cmake --build --preset host-release --target t2mx-train t2mx-convert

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
# The consistency extractors' other variants (small's default pre-trains them for 1000 steps,
# then fine-tunes them with the GPT): trained jointly from the start (the paper's), and
# pre-trained then frozen.
printf 'base=small\nname=small-cl-joint\nconsistency.pretrain_steps=0\n' >"$WORK/cl_joint.txt"
printf 'base=small\nname=small-cl-frozen\nconsistency.finetune=0\n' >"$WORK/cl_frozen.txt"
# with_cl at a tenth of the consistency loss's weight.
printf 'base=small\nname=small-cl-light\nconsistency.lambda_body_hand=0.1\nconsistency.lambda_body_face=0.1\nconsistency.lambda_hand_face=0.1\n' \
  >"$WORK/cl_light.txt"
# no_cl at half and twice small's 3,500 GPT steps (its lr step after 3,000: the same 6/7).
printf 'base=small\nname=small-no-cl-half\nconsistency.enabled=0\noptim.gpt.steps=1750\noptim.gpt.lr_step_every=1500\n' \
  >"$WORK/no_cl_half.txt"
printf 'base=small\nname=small-no-cl-long\nconsistency.enabled=0\noptim.gpt.steps=7000\noptim.gpt.lr_step_every=6000\n' \
  >"$WORK/no_cl_long.txt"
STEPS=()
[ -n "${GPT_STEPS:-}" ] && STEPS=(--steps "$GPT_STEPS")

# One GPT run and its scores: train_and_score ROW SEED.
train_and_score() {
  local row=$1 seed=$2 run="$WORK/$1-s$2" resume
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
      --extractor-steps "$EXTRACTOR_STEPS" \
      --repeats "$REPEATS" --pairs --seed "$seed" --json >"$run/eval.json.tmp"
    mv "$run/eval.json.tmp" "$run/eval.json"
  fi
  # The same run on the device runtime: converted to int8, scored with the same classifier.
  if [ ! -f "$run/eval_runtime.json" ]; then
    log "runtime $row, seed $seed"
    [ -f "$run/model.t2mx" ] || "$CONVERT" model --run "$run" -o "$run/model.t2mx"
    "$TRAIN" eval --run "$run" --data "$DATA" --extractors "$WORK" --rows runtime \
      --runtime-model "$run/model.t2mx" --classifier "$run/label_classifier.ckpt" \
      --extractor-steps "$EXTRACTOR_STEPS" \
      --repeats "$REPEATS" --pairs --seed "$seed" --json >"$run/eval_runtime.json.tmp"
    mv "$run/eval_runtime.json.tmp" "$run/eval_runtime.json"
  fi
}

first_seed=$(echo $SEEDS | cut -d' ' -f1)
for seed in $SEEDS; do
  for row in $ROWS; do train_and_score "$row" "$seed"; done
  if [ "$seed" = "$first_seed" ]; then
    for row in $CL_ROWS; do train_and_score "$row" "$seed"; done
  fi
done

# The data rows (real, VQ ceiling, retrieval) once, through the first run's copy of the experts.
first="$WORK/$(echo $ROWS | cut -d' ' -f1)-s$first_seed"
if [ ! -f "$WORK/data_rows.json" ]; then
  log "eval real, vq, retrieval"
  "$TRAIN" eval --run "$first" --data "$DATA" --extractors "$WORK" --rows real,vq,retrieval \
    --extractor-steps "$EXTRACTOR_STEPS" \
    --repeats "$REPEATS" --pairs --json >"$WORK/data_rows.json.tmp"
  mv "$WORK/data_rows.json.tmp" "$WORK/data_rows.json"
fi
# Every row as one report, over seeds, with the paper's ordering checked, and the figure.
ORDER=${ORDER-body_only,no_cl,with_cl}
"$TRAIN" eval-report "$WORK/data_rows.json" "$WORK"/*-s*/eval.json "$WORK"/*-s*/eval_runtime.json \
  ${ORDER:+--order "$ORDER"} \
  --plot "$WORK/ablation.png" --title "ablation: $COUNT sequences, unseen label combinations" \
  >"$WORK/ablation.md.tmp"
mv "$WORK/ablation.md.tmp" "$WORK/ablation.md"
log "done: $WORK/ablation.md and $WORK/ablation.png (each run: $WORK/<row>-s<seed>/eval.json)"
