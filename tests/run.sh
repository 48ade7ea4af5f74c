#!/usr/bin/env bash
# The whole test suite (README command 2; .ci/run runs exactly this):
#   1. install what is missing (tests/install-deps.sh);
#   2. Release build in build/, ctest (every test, every label);
#   3. the sanitizer pass: Clang 14 with AddressSanitizer + UndefinedBehaviorSanitizer in
#      build-asan/, building only what the tests and the fuzzers need: the libraries and the cmglab
#      program (the CLI tests run it) at -O1 -g1, the test programs at -O0 -g0
#      (CMGLAB_TEST_COMPILE_OPTIONS), the three fuzzers; no benchmarks, no Python module. The
#      libraries are built once, with libFuzzer's coverage instrumentation (-fsanitize=
#      fuzzer-no-link), and serve both the tests and the fuzzers; the test programs get none.
#      Then ctest without the labels slurm, crash, python, package, docs (they ran in step 2:
#      slurm and crash start clusters / kill dozens of runs and would only test the same code
#      more slowly, python and package need the Python module and the whole install tree, docs
#      is a Python script with no C++ in it);
#   4. the libFuzzer harnesses, built in the same tree, each CMGLAB_FUZZ_SECONDS (default 60) s
#      on its seed corpus (tests/fuzz/run.sh); a crash or a broken contract fails the run.
# Steps 3 and 4 are still opt-in (CMGLAB_SANITIZE=1) until the whole pass has been run to the end
# on a quiet 2-core machine. Why these flags (user CPU s per translation unit, cold, clang 14,
# measured on a loaded machine): a test file is mostly gtest and Eigen template instantiation, so
# at -O0 without coverage it compiles ~3x cheaper than at -O1 with coverage (steering_laws_test.cpp
# 149 -> 56 s, 47 s in the full build); GCC 12 with the same sanitizers is slower (134 s at -O0).
# The libraries stay at -O1 because the tests spend their time in them. The cold build of this
# tree: 2264 CPU-s (user + sys; libraries 876, cli 314, runner 182, solvers 25, the 45 test files
# about 650, fuzzers 50), i.e. about 20 min on 2 idle cores, against ~4500 CPU-s before.
# Open (cause not yet confirmed): at -O0 the tests' copies of header templates (Eigen, kinematics) are
# probably the ones the linker keeps, so a few tests run far slower than the rest (NoNan.Pyramid4EveryIndexAndLaw
# 700 s, each TorqueGenerationClaims test ~150 s, each IndexDerivativesTest ~4 s at load 6-8);
# those test programs should be compiled at -O1 before this pass goes on by default.
# For local use: CMGLAB_RELEASE=0 skips step 2,
# CMGLAB_FUZZ_SECONDS=0 skips step 4. Each step prints its wall time on stderr.
# Usage: bash tests/run.sh
set -euo pipefail
cd "$(dirname "$0")/.."
step() { echo "tests/run.sh: $1: $((SECONDS - t0)) s" >&2; t0=$SECONDS; }
t0=$SECONDS
bash tests/install-deps.sh
if [ "${CMGLAB_RELEASE:-1}" != "0" ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
  cmake --build build -j2
  step "Release build"
  ctest --test-dir build --output-on-failure -j2
  step "Release ctest"
fi
if [ "${CMGLAB_SANITIZE:-0}" != "0" ]; then
  cmake -S . -B build-asan -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMGLAB_SANITIZE=ON -DCMGLAB_BUILD_FUZZERS=ON \
    "-DCMGLAB_TEST_COMPILE_OPTIONS=-O0;-g0" -DCMGLAB_HOT_TEST_COMPILE_OPTIONS=-O1 \
    -DCMGLAB_BUILD_BENCHMARKS=OFF -DCMGLAB_BUILD_PYTHON=OFF
  cmake --build build-asan -j2
  step "sanitizer build"
  if [ -x /usr/lib/llvm-14/bin/llvm-symbolizer ]; then
    export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer
  fi
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j2 -LE 'slurm|crash|python|package|docs'
  step "sanitizer ctest"
  if [ "${CMGLAB_FUZZ_SECONDS:-60}" != "0" ]; then
    bash tests/fuzz/run.sh build-asan
    step "fuzzers"
  fi
fi
