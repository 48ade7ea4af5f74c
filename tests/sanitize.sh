#!/usr/bin/env bash
# The CI's extra pass (.ci/run runs it after README command 2, tests/run.sh):
#   1. install what is missing (tests/install-deps.sh);
#   2. Clang 14 with AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/, building only
#      what the tests and the fuzzers need: the libraries and the cmglab program (the CLI tests
#      run it) at -O1 -g1, the test programs at -O0 -g0 (CMGLAB_TEST_COMPILE_OPTIONS) except those
#      marked HOT in tests/CMakeLists.txt, at -O1 (CMGLAB_HOT_TEST_COMPILE_OPTIONS: they spend
#      their time in header templates, and the linker keeps the test object's -O0 copies;
#      NoNan.Pyramid4EveryIndexAndLaw took 702 s at -O0, 94 s at -O1); the three fuzzers; no
#      benchmarks, no Python module. The libraries are built once, with libFuzzer's coverage
#      instrumentation (-fsanitize=fuzzer-no-link), and serve both the tests and the fuzzers;
#   3. ctest without the labels slurm, crash, python, package, docs (tests/run.sh ran them:
#      slurm and crash start clusters / kill dozens of runs and would only test the same code
#      more slowly, python and package need the Python module and the whole install tree, docs
#      is a Python script with no C++ in it) and without the suites in SANITIZER_SKIP below: each
#      re-runs whole experiments (Monte Carlo sweeps and merges, the paper-claims runs, the
#      closed-loop servo runs), 0.3-5 s per test in Release but 50-260 s under the sanitizers
#      (measured: MonteCarloSweep.IdenticalFilesForOneTwoAndThreeThreads 3.1 s -> 262 s,
#      TorqueGenerationClaims.* 1.6 s -> 80-113 s); together they would add ~70 min of CPU. The
#      library code they drive is run under the sanitizers by the unit tests of the same modules
#      (monte_carlo_draws_test, spacecraft_*_test, gimbal_servo_test, torque_*_test, cli_test, …),
#      and the suites themselves run in tests/run.sh;
#   4. the libFuzzer harnesses, built in the same tree, each CMGLAB_FUZZ_SECONDS (default 60) s
#      on its seed corpus (tests/fuzz/run.sh); a crash or a broken contract fails the run.
# CMGLAB_WERROR=1 builds with -Werror (.ci/run sets it); CMGLAB_FUZZ_SECONDS=0 skips step 4.
# Each step prints its wall time on stderr.
# Usage: bash tests/sanitize.sh
set -euo pipefail
cd "$(dirname "$0")/.."
step() { echo "tests/sanitize.sh: $1: $((SECONDS - t0)) s (load $(cut -d' ' -f1-3 /proc/loadavg))" >&2; t0=$SECONDS; }
t0=$SECONDS
bash tests/install-deps.sh
werror=OFF
[ "${CMGLAB_WERROR:-0}" = "1" ] && werror=ON
SANITIZER_SKIP='^(TorqueGenerationClaims|Reproducibility|MonteCarloSweep|MonteCarloMergeErrors|MonteCarloRepositoryFile|ReproduceProcesses|SpacecraftClaims|SpacecraftClaimsFixedPoint|SpacecraftConservation|ServoLoop|SampledServo|EnvelopeTable)\.'
gen=()
[ -f build-asan/CMakeCache.txt ] || gen=(-G Ninja)  # a new folder: Ninja (tests/run.sh)
cmake -S . -B build-asan "${gen[@]}" -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMGLAB_SANITIZE=ON -DCMGLAB_BUILD_FUZZERS=ON \
  "-DCMGLAB_TEST_COMPILE_OPTIONS=-O0;-g0" -DCMGLAB_HOT_TEST_COMPILE_OPTIONS=-O1 \
  -DCMGLAB_BUILD_BENCHMARKS=OFF -DCMGLAB_BUILD_PYTHON=OFF -DCMGLAB_WERROR=$werror
cmake --build build-asan -j2
step "sanitizer build"
if [ -x /usr/lib/llvm-14/bin/llvm-symbolizer ]; then
  export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer
fi
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j2 -LE 'slurm|crash|python|package|docs' \
    -E "$SANITIZER_SKIP"
step "sanitizer ctest"
if [ "${CMGLAB_FUZZ_SECONDS:-60}" != "0" ]; then
  bash tests/fuzz/run.sh build-asan
  step "fuzzers"
fi
