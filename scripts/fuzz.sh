#!/usr/bin/env bash
# Builds the libFuzzer targets (CMake preset `fuzz`, Clang + ASan + UBSan) and runs them.
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]   (`make fuzz` runs every target 60 s)
# Each target starts from its committed seeds (tests/fuzz/corpus/<name>/) and grows a working
# corpus in build/fuzz/corpus/<name>/ (kept between runs, not committed). A finding is written to
# build/fuzz/findings/<name>/ and stops the script with exit 1: reproduce it with
#   build/fuzz/tests/fuzz/<name>_fuzz FILE
# and, once fixed, copy FILE into tests/fuzz/corpus/<name>/ so that `make test` replays it.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
SECONDS_PER_TARGET=${1:-60}
shift || true
if ! [[ "$SECONDS_PER_TARGET" =~ ^[0-9]+$ ]] || [[ "$SECONDS_PER_TARGET" -eq 0 ]]; then
  echo "fuzz.sh: SECONDS_PER_TARGET must be a positive integer, got '$SECONDS_PER_TARGET'" >&2
  exit 2
fi

cd "$ROOT"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"

# The targets are what tests/fuzz/CMakeLists.txt declares: every <name>_fuzz it built.
ALL=()
for exe in build/fuzz/tests/fuzz/*_fuzz; do
  [[ -x "$exe" ]] && ALL+=("$(basename "$exe" _fuzz)")
done
if [[ $# -gt 0 ]]; then TARGETS=("$@"); else TARGETS=("${ALL[@]}"); fi

status=0
for name in "${TARGETS[@]}"; do
  exe="build/fuzz/tests/fuzz/${name}_fuzz"
  if [[ ! -x "$exe" ]]; then
    echo "fuzz.sh: no target '$name' (targets: ${ALL[*]})" >&2
    exit 2
  fi
  work="build/fuzz/corpus/$name"
  findings="build/fuzz/findings/$name"
  mkdir -p "$work" "$findings"
  echo "== $name: ${SECONDS_PER_TARGET} s"
  # -timeout: an input taking over 10 s is a hang; -rss_limit_mb: over 2 GB is a finding too.
  # libFuzzer's log goes to build/fuzz/<name>.log; its last lines are shown on a finding.
  log="build/fuzz/$name.log"
  if "$exe" -max_total_time="$SECONDS_PER_TARGET" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$findings/" "$work" "tests/fuzz/corpus/$name" \
      2>"$log"; then
    grep -E '^stat::(number_of_executed_units|peak_rss_mb)' "$log" | tr '\n' ' '
    echo "corpus: $(find "$work" -type f | wc -l) inputs"
  else
    tail -n 40 "$log" >&2
    echo "fuzz.sh: $name found a problem: input in $findings/, log $log" >&2
    status=1
  fi
done
exit $status
