#!/usr/bin/env bash
# Installs everything, then builds and runs every test suite: host release, host debug
# with ASan+UBSan (everything but LibTorch: T2MX_WITH_TORCH=OFF), and aarch64 under
# qemu-aarch64; plus the format check.
# Ends with one line "t2mx tests: N passed, N failed".
set -uo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"

bash scripts/install-deps.sh || exit 1

passed=0
failed=0
status=0
run_preset() {
  local preset=$1 log
  log=$(mktemp)
  echo "== $preset: configure + build" >&2
  if ! cmake --preset "$preset" >"$log" 2>&1; then
    cat "$log" >&2; echo "== $preset: configure FAILED" >&2; status=1; rm -f "$log"; return
  fi
  if ! cmake --build --preset "$preset" >"$log" 2>&1; then
    grep -E 'error|FAILED' "$log" | head -n 40 >&2; echo "== $preset: build FAILED" >&2
    status=1; rm -f "$log"; return
  fi
  echo "== $preset: ctest" >&2
  ctest --preset "$preset" -j2 2>&1 | tee "$log" | grep -vE '^ +[0-9]+/[0-9]+ Test +#[0-9]+: .* Passed' >&2
  local line total nfail
  line=$(grep -E 'tests passed, [0-9]+ tests failed out of [0-9]+' "$log" | tail -n 1)
  if [ -z "$line" ]; then
    echo "== $preset: ctest gave no summary" >&2; status=1
  else
    total=$(sed -E 's/.*out of ([0-9]+).*/\1/' <<<"$line")
    nfail=$(sed -E 's/.*, ([0-9]+) tests failed.*/\1/' <<<"$line")
    passed=$((passed + total - nfail))
    failed=$((failed + nfail))
    [ "$nfail" -eq 0 ] || status=1
  fi
  rm -f "$log"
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

for preset in ${T2MX_PRESETS:-host-release host-debug-asan aarch64-release}; do
  run_preset "$preset"
done

echo "t2mx tests: $passed passed, $failed failed"
exit $status
