#!/usr/bin/env bash
# README command 2: the whole test suite in Release.
#   1. install what is missing (tests/install-deps.sh);
#   2. configure and build the whole tree in Release in build/ (libraries, the cmglab program,
#      tests, benchmarks, Python module);
#   3. ctest: every test, every label (unit tests, slurm, crash, python, package, docs).
# CMGLAB_WERROR=1 builds with -Werror (.ci/run sets it). Each step prints its wall time on stderr.
# The CI's extra pass (sanitizers, fuzzers) is tests/sanitize.sh; .ci/run runs both.
# Usage: bash tests/run.sh
set -euo pipefail
cd "$(dirname "$0")/.."
step() { echo "tests/run.sh: $1: $((SECONDS - t0)) s (load $(cut -d' ' -f1-3 /proc/loadavg))" >&2; t0=$SECONDS; }
t0=$SECONDS
bash tests/install-deps.sh
step "packages"
werror=OFF
[ "${CMGLAB_WERROR:-0}" = "1" ] && werror=ON
# Ninja for a new build folder (it schedules the units of every target on both cores at once); an
# existing folder keeps its generator.
gen=()
[ -f build/CMakeCache.txt ] || gen=(-G Ninja)
cmake -S . -B build "${gen[@]}" -DCMAKE_BUILD_TYPE=Release -DCMGLAB_WERROR=$werror
cmake --build build -j2
step "Release build"
ctest --test-dir build --output-on-failure -j2
step "Release ctest"
