#!/usr/bin/env bash
# Installs everything, then builds and runs every test suite: host release, host debug
# with ASan+UBSan (everything but LibTorch: T2MX_WITH_TORCH=OFF), the synthetic benchmark suite
# built with clang-14 (its golden hashes prove GCC and Clang write the same bytes), and aarch64
# under qemu-aarch64; plus the format check and the fuzz targets (scripts/fuzz.sh ci).
# Ends with one line "t2mx tests: N passed, N failed".
set -uo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"

bash scripts/install-deps.sh || exit 1

passed=0
failed=0
status=0
timings=()
# Adds one ctest summary line ("N% tests passed, F tests failed out of T") to the totals.
count_ctest_summary() {
  local what=$1 log=$2 line total nfail
  line=$(grep -E 'tests passed, [0-9]+ tests failed out of [0-9]+' "$log" | tail -n 1)
  if [ -z "$line" ]; then
    echo "== $what: ctest gave no summary" >&2; status=1; return
  fi
  total=$(sed -E 's/.*out of ([0-9]+).*/\1/' <<<"$line")
  nfail=$(sed -E 's/.*, ([0-9]+) tests failed.*/\1/' <<<"$line")
  passed=$((passed + total - nfail))
  failed=$((failed + nfail))
  [ "$nfail" -eq 0 ] || status=1
}
# ctest of a preset, two test processes at a time (as CI runs), plus any extra ctest arguments.
run_ctest() {
  local what=$1 preset=$2 log; shift 2
  log=$(mktemp)
  echo "== $what: ctest $*" >&2
  ctest --preset "$preset" -j2 "$@" 2>&1 | tee "$log" | grep -vE '^ +[0-9]+/[0-9]+ Test +#[0-9]+: .* Passed' >&2
  count_ctest_summary "$what" "$log"
  rm -f "$log"
}
run_preset() {
  local preset=$1 log start=$SECONDS
  log=$(mktemp)
  echo "== $preset: configure + build" >&2
  if ! cmake --preset "$preset" >"$log" 2>&1; then
    cat "$log" >&2; echo "== $preset: configure FAILED" >&2; status=1; rm -f "$log"; return
  fi
  if ! cmake --build --preset "$preset" >"$log" 2>&1; then
    grep -E 'error|FAILED' "$log" | head -n 40 >&2; echo "== $preset: build FAILED" >&2
    status=1; rm -f "$log"; return
  fi
  rm -f "$log"
  run_ctest "$preset" "$preset"
  if [ "$preset" = host-debug-asan ]; then
    # Suites that write files, three times over in parallel processes: two tests sharing a path
    # (a file one truncates while the other has it mapped) fail here, not by luck on CI.
    run_ctest "$preset (writes_files x3)" "$preset" -L writes_files --repeat until-fail:3
  fi
  timings+=("$preset $((SECONDS - start)) s")
  echo "== $preset: $((SECONDS - start)) s" >&2
}

echo "== format check (clang-format)" >&2
unformatted=$(git ls-files '*.h' '*.cc' '*.cpp' | xargs -r clang-format --dry-run 2>&1 | grep -c 'warning:' || true)
if [ "$unformatted" -ne 0 ]; then
  git ls-files '*.h' '*.cc' '*.cpp' | xargs -r clang-format --dry-run 2>&1 | grep 'warning:' | head -n 20 >&2
  echo "== format check FAILED: $unformatted places differ from .clang-format" >&2
  failed=$((failed + 1)); status=1
else
  passed=$((passed + 1))
fi

for preset in ${T2MX_PRESETS:-host-release host-debug-asan host-clang-synth aarch64-release}; do
  run_preset "$preset"
done

# The libFuzzer targets (tests/fuzz): build the `fuzz` preset, replay the seed corpus and the
# committed crash inputs, then fuzz each target 5 s, two at a time. T2MX_FUZZ=0 skips it.
if [ "${T2MX_FUZZ:-1}" != 0 ]; then
  fuzz_start=$SECONDS
  echo "== fuzz: scripts/fuzz.sh ci" >&2
  if bash scripts/fuzz.sh ci >&2; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1)); status=1
  fi
  timings+=("fuzz $((SECONDS - fuzz_start)) s")
  echo "== fuzz: $((SECONDS - fuzz_start)) s" >&2
fi

echo "== wall time: $(IFS=','; echo "${timings[*]:-no presets}"); whole run $SECONDS s" >&2
echo "t2mx tests: $passed passed, $failed failed"
exit $status
