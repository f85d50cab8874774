#!/usr/bin/env bash
# Measures two of the parser decisions of issue 16 (docs/untrusted-input.md): nlohmann-json
# against t2mx's own JSON writer for --json outputs, and CLI11 against t2mx-train's own
# argument reader. For each: the compile time of one translation unit (best of 3, -O2, this
# machine's g++), the object size, and what each does with the inputs adversarial testing used
# (a file name that is not UTF-8; --seed past 2^64, --temperature nan, --cutoff 1e39).
# The zip decision has its own program: tests/export/zip_reader_comparison.cc.
# Needs nlohmann-json3-dev and libcli11-dev (scripts/install-deps.sh installs both).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
CXX=${CXX:-g++}
FLAGS=(-std=c++17 -O2 -I"$ROOT")

best_compile() {  # $1 source, $2 object; prints the best of 3 wall times in seconds
  local times=() t
  for _ in 1 2 3; do
    TIMEFORMAT=%R
    t=$({ time "$CXX" "${FLAGS[@]}" -c "$1" -o "$2"; } 2>&1)
    times+=("$t")
  done
  printf '%s\n' "${times[@]}" | sort -n | head -n 1
}

# --- JSON: the inspect-style report of one file name ---
cat >"$WORK/json_ours.cc" <<'CC'
#include <cstdio>
#include <string>
#include "runtime/export/json_text.h"
int main(int argc, char** argv) {
  using t2mx::exporter::json_string;
  const std::string path = argc > 1 ? argv[1] : "model.t2mx";
  std::string j = "{\"path\":" + json_string(path) + ",\"file_bytes\":355648,\"tensors\":[";
  for (int i = 0; i < 3; ++i)
    j += std::string(i ? "," : "") + "{\"name\":" + json_string("gpt.blocks[" + std::to_string(i) + "]") + ",\"bytes\":1536}";
  std::printf("%s]}\n", j.c_str());
}
CC
cat >"$WORK/json_nlohmann.cc" <<'CC'
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "model.t2mx";
  nlohmann::json j = {{"path", path}, {"file_bytes", 355648}, {"tensors", nlohmann::json::array()}};
  for (int i = 0; i < 3; ++i)
    j["tensors"].push_back({{"name", "gpt.blocks[" + std::to_string(i) + "]"}, {"bytes", 1536}});
  try {
    std::printf("%s\n", j.dump().c_str());
  } catch (const nlohmann::json::exception& e) {
    std::printf("exception: %s\n", e.what());
    return 1;
  }
}
CC
echo "== JSON for --json outputs ($("$CXX" --version | head -n 1))"
for v in ours nlohmann; do
  t=$(best_compile "$WORK/json_$v.cc" "$WORK/json_$v.o")
  if [ $v = ours ]; then
    "$CXX" "${FLAGS[@]}" "$WORK/json_ours.o" "$ROOT/runtime/export/json_text.cc" -o "$WORK/json_$v"
  else
    "$CXX" "${FLAGS[@]}" "$WORK/json_nlohmann.o" -o "$WORK/json_$v"
  fi
  printf '%-9s compile %s s, object %s bytes\n' "$v" "$t" "$(stat -c %s "$WORK/json_$v.o")"
  printf '          name caf\\xe9.t2mx -> '
  "$WORK/json_$v" "$(printf 'caf\xe9.t2mx')" | head -c 120 || true
  echo
done

# --- Command lines: data import's options ---
cat >"$WORK/cli_ours.cc" <<'CC'
#include <cstdio>
#include "training/cli/arguments.h"
using namespace t2mx::train_cli;
int main(int argc, char** argv) {
  Arguments a;
  std::string error;
  const std::vector<OptionSpec> specs = {
      {"--output", "-o", true}, {"--format", nullptr, true}, {"--source", nullptr, true},
      {"--quality", nullptr, true}, {"--no-mirror", nullptr, false}, {"--smooth", nullptr, true},
      {"--cutoff", nullptr, true}, {"--seed", nullptr, true}, {"--rig", nullptr, true},
      {"--temperature", nullptr, true}, {"--quiet", nullptr, false}};
  if (!parse_arguments(argc, argv, specs, &a, &error)) { std::printf("usage error: %s\n", error.c_str()); return 2; }
  unsigned long long seed = 1; float cutoff = 8, temperature = 1;
  if (a.has("--seed") && !parse_uint64(a.get("--seed"), &seed)) { std::printf("usage error: --seed\n"); return 2; }
  if (a.has("--cutoff") && !parse_float(a.get("--cutoff"), &cutoff)) { std::printf("usage error: --cutoff\n"); return 2; }
  if (a.has("--temperature") && !parse_float(a.get("--temperature"), &temperature)) { std::printf("usage error: --temperature\n"); return 2; }
  std::printf("accepted: seed %llu cutoff %g temperature %g\n", seed, cutoff, temperature);
}
CC
cat >"$WORK/cli_cli11.cc" <<'CC'
#include <CLI/CLI.hpp>
#include <cstdint>
#include <cstdio>
int main(int argc, char** argv) {
  CLI::App app{"data import"};
  std::string output, format, source, quality, smooth, rig, src;
  bool no_mirror = false, quiet = false;
  std::uint64_t seed = 1;
  float cutoff = 8, temperature = 1;
  app.add_option("src", src);
  app.add_option("-o,--output", output);
  app.add_option("--format", format);
  app.add_option("--source", source);
  app.add_option("--quality", quality);
  app.add_flag("--no-mirror", no_mirror);
  app.add_option("--smooth", smooth);
  app.add_option("--cutoff", cutoff);
  app.add_option("--seed", seed);
  app.add_option("--rig", rig);
  app.add_option("--temperature", temperature);
  app.add_flag("--quiet", quiet);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    std::printf("usage error (CLI11 exit code %d): %s\n", e.get_exit_code(), e.what());
    return 2;
  }
  std::printf("accepted: seed %llu cutoff %g temperature %g\n", static_cast<unsigned long long>(seed), cutoff, temperature);
}
CC
echo "== command lines (data import's 11 options)"
for v in ours cli11; do
  t=$(best_compile "$WORK/cli_$v.cc" "$WORK/cli_$v.o")
  if [ $v = ours ]; then
    "$CXX" "${FLAGS[@]}" "$WORK/cli_ours.o" "$ROOT/training/cli/arguments.cc" -o "$WORK/cli_$v"
  else
    "$CXX" "${FLAGS[@]}" "$WORK/cli_cli11.o" -o "$WORK/cli_$v"
  fi
  printf '%-9s compile %s s, object %s bytes\n' "$v" "$t" "$(stat -c %s "$WORK/cli_$v.o")"
  for args in "--seed 99999999999999999999" "--temperature nan" "--cutoff 1e39" "--seed -1"; do
    # shellcheck disable=SC2086
    printf '          %-28s -> %s\n' "$args" "$("$WORK/cli_$v" src -o out $args || true)"
  done
done
