#!/usr/bin/env bash
# The whole test suite: install what is missing, build (Release), run ctest; with
# CMGLAB_SANITIZE=1 also the same suite under AddressSanitizer + UndefinedBehaviorSanitizer
# (in build-asan/).
# Usage: bash tests/run.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash tests/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
ctest --test-dir build --output-on-failure -j2
if [ "${CMGLAB_SANITIZE:-0}" = "1" ]; then
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMGLAB_SANITIZE=ON \
    -DCMGLAB_BUILD_BENCHMARKS=OFF
  cmake --build build-asan -j2
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan --output-on-failure -j2
fi
