#!/usr/bin/env bash
# The libFuzzer harnesses (tests/fuzz/*_fuzzer.cpp): builds them with Clang under
# -fsanitize=fuzzer,address,undefined and runs each for a bounded time on its committed seed corpus
# (tests/fuzz/corpus/<harness>/). Fails if any harness reports a crash, a sanitizer error, a broken
# contract, a leak, a timeout (one input > 10 s) or running out of memory.
#
# Usage: bash tests/fuzz/run.sh [BUILD_DIR]
#   BUILD_DIR            build tree (default build-fuzz); configured here unless it already has
#                        CMGLAB_BUILD_FUZZERS=ON (tests/sanitize.sh passes its tree build-asan)
#   CMGLAB_FUZZ_SECONDS  seconds per harness (default 60)
#   CMGLAB_FUZZ_HARNESSES  which (default "toml cli merge_csv")
# New inputs go to a temporary corpus (the committed seeds are not changed); a crashing input is
# kept as BUILD_DIR/fuzz-artifacts/<harness>-crash-<sha1>: fix the bug and commit the input under
# tests/fuzz/regressions/<harness>/ (tests/fuzz_regression_test.cpp replays it). -max_len 8192:
# the largest seed (real_steering_benchmarks.toml) is 6 KB.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build-fuzz}
seconds=${CMGLAB_FUZZ_SECONDS:-60}
harnesses=${CMGLAB_FUZZ_HARNESSES:-toml cli merge_csv}
cxx=${CMGLAB_FUZZ_CXX:-clang++-14}

if ! grep -qs '^CMGLAB_BUILD_FUZZERS:BOOL=ON' "$build/CMakeCache.txt"; then
  gen=()
  [ -f "$build/CMakeCache.txt" ] || gen=(-G Ninja)  # a new folder: Ninja (tests/run.sh)
  cmake -S . -B "$build" "${gen[@]}" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMGLAB_BUILD_FUZZERS=ON -DCMGLAB_SANITIZE=ON \
    -DCMGLAB_BUILD_TESTS=OFF -DCMGLAB_BUILD_BENCHMARKS=OFF -DCMGLAB_BUILD_PYTHON=OFF
fi
targets=()
for h in $harnesses; do targets+=("${h}_fuzzer"); done
cmake --build "$build" -j2 --target "${targets[@]}"

if [ -x /usr/lib/llvm-14/bin/llvm-symbolizer ]; then
  export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer
fi
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
artifacts="$build/fuzz-artifacts"
mkdir -p "$artifacts"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
for h in $harnesses; do
  mkdir -p "$work/$h"
  log="$artifacts/$h.log"
  echo "fuzz: $h for ${seconds} s" >&2
  rc=0
  "$build/tests/fuzz/${h}_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=8192 -print_final_stats=1 -artifact_prefix="$artifacts/$h-" \
    "$work/$h" "tests/fuzz/corpus/$h" >"$log" 2>&1 || rc=$?
  # The last status line (#N DONE/pulse cov: … ft: … corp: … exec/s …) and the final stats.
  grep -E '^#[0-9]+' "$log" | tail -1 >&2 || true
  grep -E '^stat::(number_of_executed_units|peak_rss_mb)' "$log" >&2 || true
  if [ "$rc" != 0 ]; then
    echo "fuzz: $h FAILED (exit $rc); log $log:" >&2
    grep -E -A40 'ERROR|contract broken|Test unit written' "$log" | head -80 >&2 || tail -40 "$log" >&2
    status=1
  fi
done
exit $status
