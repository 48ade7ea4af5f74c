#!/usr/bin/env bash
# Main job: install what is missing, build (Release) the one program it needs (`cmglab`: not the
# tests, benchmarks or Python module), run every experiment into results/.
# Usage: bash experiments/reproduce.sh [extra arguments for `cmglab reproduce`]
set -euo pipefail
cd "$(dirname "$0")/.."
bash tests/install-deps.sh
gen=()
[ -f build/CMakeCache.txt ] || gen=(-G Ninja)  # a new folder: Ninja (tests/run.sh)
cmake -S . -B build "${gen[@]}" -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2 --target cmglab
./build/cmglab reproduce --out results "$@"
