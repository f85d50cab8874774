#!/usr/bin/env bash
# Builds the `fuzz` preset (clang-14 libFuzzer targets, tests/fuzz) and runs every target.
#   scripts/fuzz.sh ci              corpus replay + 5 s of fuzzing per target, two at a time
#   scripts/fuzz.sh long SECONDS    SECONDS per target, two at a time; keeps the grown corpus in
#                                   build/fuzz/corpus/<target>/ (start again from it next time)
#   scripts/fuzz.sh goal RUNS [CAP [TARGET...]]   every target (or the TARGETs named) until
#                                   RUNS executions (libFuzzer -runs; at most CAP seconds each,
#                                   default 3600), slowest target first, two at a time, corpus
#                                   kept as in `long`: the run that reaches the documented goal
#                                   (10000000) at the least cost
#   scripts/fuzz.sh run TARGET SECONDS   one target
# Every run starts from the seed corpus (written at build time by the project's writers) and
# the committed inputs (tests/fuzz/seeds, tests/fuzz/crashes); libFuzzer executes that whole
# corpus first, which is the replay. Limits per input: 2 GiB RSS (libFuzzer's
# -rss_limit_mb, also its malloc limit), 10 s. A crash leaves crash-*/oom-*/timeout-* under
# build/fuzz/artifacts/<target>/ and the script exits 1.
# Prints one line per target: executions, exec/s, peak RSS (libFuzzer's final stats), and
# writes them to build/fuzz/fuzz-report.txt.
set -uo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
BUILD=$ROOT/build/fuzz
TARGETS=(model rig tokenizer npy npz bvh packed_dataset torch_save config)
# Inputs larger than the seeds are not needed to reach the code; these keep each run fast.
declare -A MAX_LEN=([model]=262144 [rig]=131072 [tokenizer]=8192 [npy]=16384 [npz]=65536
                    [bvh]=65536 [packed_dataset]=65536 [torch_save]=16384 [config]=8192)

mode=${1:-ci}
case $mode in
  ci) seconds=5; targets=("${TARGETS[@]}") ;;
  long) seconds=${2:?seconds per target}; targets=("${TARGETS[@]}") ;;
  goal)
    runs=${2:?executions per target}; seconds=${3:-3600}
    # Slowest first (exec/s of the long run in docs/untrusted-input.md), so that the two lanes
    # end together.
    targets=(tokenizer config bvh torch_save model packed_dataset npz rig npy)
    if [ $# -gt 3 ]; then
      named=("${@:4}")
      for t in "${named[@]}"; do
        case " ${TARGETS[*]} " in
          *" $t "*) ;;
          *) echo "fuzz: no target '$t' (targets: ${TARGETS[*]})" >&2; exit 2 ;;
        esac
      done
      kept=()
      for t in "${targets[@]}"; do
        case " ${named[*]} " in *" $t "*) kept+=("$t") ;; esac
      done
      targets=("${kept[@]}")
    fi ;;
  run) targets=("${2:?target}"); seconds=${3:?seconds} ;;
  *) echo "usage: scripts/fuzz.sh ci | long SECONDS | goal RUNS [CAP [TARGET...]] | run TARGET SECONDS" >&2
     exit 2 ;;
esac
case ${runs:-0} in
  ''|*[!0-9]*) echo "fuzz: RUNS must be a whole number, not '$runs'" >&2; exit 2 ;;
esac

mkdir -p "$ROOT/build"  # the logs sit beside the build folder, which a fresh clone lacks
if ! cmake --preset fuzz >"$BUILD.configure.log" 2>&1; then
  cat "$BUILD.configure.log" >&2; echo "fuzz: configure FAILED" >&2; exit 1
fi
if ! cmake --build --preset fuzz >"$BUILD.build.log" 2>&1; then
  grep -E 'error|FAILED' "$BUILD.build.log" | head -n 40 >&2; echo "fuzz: build FAILED" >&2; exit 1
fi
# The seed corpus (the project's writers, tests/fuzz/make_fuzz_seeds.cc): the ASan build's when
# it has made one, else made here.
SEEDS=$ROOT/build/host-debug-asan/tests/fuzz/seeds
if [ ! -f "$SEEDS/.made" ]; then
  SEEDS=$BUILD/tests/fuzz/seeds
  if ! cmake --build "$BUILD" --target t2mx_fuzz_seed_corpus >>"$BUILD.build.log" 2>&1; then
    grep -E 'error|FAILED' "$BUILD.build.log" | head -n 40 >&2; echo "fuzz: seeds FAILED" >&2
    exit 1
  fi
fi

run_target() {  # $1 target, $2 seconds; prints the report line
  local t=$1 s=$2 corpus log artifacts
  corpus=$BUILD/corpus/$t
  # CI starts from the seeds alone each time (same work on every machine); long runs grow on.
  [ "$MODE" = long ] || [ "$MODE" = goal ] || { corpus=$BUILD/corpus-$MODE/$t; rm -rf "$corpus"; }
  artifacts=$BUILD/artifacts/$t
  log=$BUILD/logs/$t.log
  rm -rf "$artifacts"  # count only what this run finds
  mkdir -p "$corpus" "$artifacts" "$(dirname "$log")"
  local extra=()
  for d in "$ROOT/tests/fuzz/seeds/$t" "$ROOT/tests/fuzz/crashes/$t"; do
    [ -d "$d" ] && extra+=("$d")
  done
  "$BUILD/tests/fuzz/fuzz_$t" "$corpus" "$SEEDS/$t" "${extra[@]}" \
    -max_total_time="$s" -runs="${RUNS:--1}" -max_len="${MAX_LEN[$t]}" -rss_limit_mb=2048 -timeout=10 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" >"$log" 2>&1
  local rc=$?
  local runs speed rss
  runs=$(grep -E '^stat::number_of_executed_units:' "$log" | awk '{print $2}')
  speed=$(grep -E '^stat::average_exec_per_sec:' "$log" | awk '{print $2}')
  rss=$(grep -E '^stat::peak_rss_mb:' "$log" | awk '{print $2}')
  printf '%-15s rc=%d executions=%s exec/s=%s peak_rss_mb=%s crashes=%s\n' "$t" "$rc" \
    "${runs:-?}" "${speed:-?}" "${rss:-?}" "$(find "$artifacts" -type f | wc -l)"
  return $rc
}
export -f run_target
MODE=$mode
RUNS=${runs:-}
export BUILD ROOT MODE SEEDS RUNS
export MAX_LEN_SERIALIZED="$(declare -p MAX_LEN)"

report=$BUILD/fuzz-report.txt
start=$SECONDS
# Two at a time, as CI runs everything (2 cores).
printf '%s\n' "${targets[@]}" |
  xargs -P 2 -I{} bash -c 'eval "$MAX_LEN_SERIALIZED"; run_target {} '"$seconds" | tee "$report"
status=0
grep -q 'rc=[^0]' "$report" && status=1
grep -q 'crashes=[^0]' "$report" && status=1
echo "fuzz: ${#targets[@]} targets, ${RUNS:+up to $RUNS executions and }${seconds} s each," \
  "$((SECONDS - start)) s in all" >&2
[ $status -eq 0 ] || echo "fuzz: FAILED (see $BUILD/logs, $BUILD/artifacts)" >&2
exit $status
