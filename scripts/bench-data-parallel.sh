#!/usr/bin/env bash
# Measures data-parallel training of one stage on this machine (STAGE=vq: the body expert;
# STAGE=gpt: the GPT, on experts trained first for 20 steps): the same global batch trained by
# one process and by N ranks (FileStore rendezvous), each for STEPS optimizer steps, and prints
#   ranks  threads/rank  steps/s  ratio  collectives ms/step  share of the step
# The ranks share this machine's cores (on the 2-core host, 2 ranks of 1 thread against one
# process of 2 threads), so the ratio measures the overhead of splitting a step, not a speed-up
# across machines. steps/s comes from the run's CSV (seconds column, after the first WARMUP
# steps); the collectives from what rank 0 prints.
#   scripts/bench-data-parallel.sh [WORK_DIR]   (env: STAGE=vq CONFIG=small STEPS=40 WARMUP=5
#                                                RANKS=2 COUNT=400 T2MX_TRAIN=...)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
WORK=${1:-$(mktemp -d /tmp/t2mx-bench-dp.XXXXXX)}
TRAIN=${T2MX_TRAIN:-$ROOT/build/host-release/training/cli/t2mx-train}
STAGE=${STAGE:-vq}
CONFIG=${CONFIG:-small}
STEPS=${STEPS:-40}
WARMUP=${WARMUP:-5}
RANKS=${RANKS:-2}
COUNT=${COUNT:-400}
CORES=$(nproc)
[ -x "$TRAIN" ] || { echo "bench-data-parallel: no $TRAIN (build the host-release preset)" >&2; exit 1; }
mkdir -p "$WORK"
DATA=$WORK/synth.t2mxdata
[ -f "$DATA" ] || "$TRAIN" data synth -o "$DATA" --count "$COUNT" --seed 3 --threads "$CORES" >/dev/null

# steps/s over the train rows after WARMUP of a run's CSV.
rate() {
  awk -F, -v w="$WARMUP" '$2 == "train" { n++; if (n == w) t0 = $NF; if (n > w) { t1 = $NF; k++ } }
       END { if (k > 0 && t1 > t0) printf "%.3f", k / (t1 - t0); else print "nan" }' "$1"
}

case $STAGE in
  vq) command=(vq --modality body); log=vq_body_log.csv ;;
  gpt) command=(gpt); log=gpt_log.csv ;;
  *) echo "bench-data-parallel: STAGE=$STAGE is not vq or gpt" >&2; exit 2 ;;
esac
rm -rf "$WORK/one" "$WORK/ranks" "$WORK/store"
mkdir -p "$WORK/one" "$WORK/ranks"
if [ "$STAGE" = gpt ]; then
  # The GPT needs experts (and, for `small`, trains its text encoder from its initialisation).
  for m in body hand face; do
    [ -f "$WORK/experts/vq_$m.ckpt" ] ||
      "$TRAIN" vq --modality "$m" --data "$DATA" --config "$CONFIG" --out "$WORK/experts" \
        --steps 20 --quiet --threads "$CORES" 2>>"$WORK/experts.log"
    cp "$WORK/experts/vq_$m.ckpt" "$WORK/one/"
    cp "$WORK/experts/vq_$m.ckpt" "$WORK/ranks/"
  done
fi
common=("${command[@]}" --data "$DATA" --config "$CONFIG" --steps "$STEPS" --quiet
        --validate-every 100000 --checkpoint-every 100000)
"$TRAIN" "${common[@]}" --out "$WORK/one" --threads "$CORES" 2>"$WORK/one.log"
one=$(rate "$WORK/one/$log")

per_rank=$(( CORES / RANKS > 0 ? CORES / RANKS : 1 ))
pids=()
for ((r = RANKS - 1; r >= 0; r--)); do
  "$TRAIN" "${common[@]}" --out "$WORK/ranks" --threads "$per_rank" --world-size "$RANKS" \
    --rank "$r" --store-file "$WORK/store" 2>"$WORK/rank$r.log" &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p" || { cat "$WORK"/rank*.log >&2; exit 1; }; done
many=$(rate "$WORK/ranks/$log")
collective_ms=$(sed -n 's/.*rank 0 of [0-9]*, .* (\([0-9.]*\) ms per step).*/\1/p' "$WORK/rank0.log")

echo "data-parallel $STAGE, config $CONFIG, $STEPS steps, $CORES cores shared by all ranks"
printf '%-6s %-13s %-9s %-7s %-21s %s\n' ranks threads/rank steps/s ratio "collectives ms/step" \
  "share of the step"
printf '%-6s %-13s %-9s %-7s %-21s %s\n' 1 "$CORES" "$one" 1.00 - -
awk -v r="$RANKS" -v t="$per_rank" -v m="$many" -v o="$one" -v c="$collective_ms" 'BEGIN {
  printf "%-6s %-13s %-9s %-7.2f %-21s %.1f %%\n", r, t, m, m / o, c, 100 * c * m / 1000 }'
echo "(runs and logs in $WORK)"
