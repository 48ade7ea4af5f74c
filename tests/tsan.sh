#!/usr/bin/env bash
# The CI's concurrency pass (.ci/run runs it after tests/sanitize.sh): Clang 14 ThreadSanitizer.
#   1. install what is missing (tests/install-deps.sh);
#   2. build-tsan/: the libraries, the cmglab program and the test programs that hold the
#      concurrency tests, with -fsanitize=thread at -O1 -g1 (tests -O1 -g0);
#   3. ctest on the concurrency tests (CONCURRENCY_TESTS below): the thread pool of the
#      experiments (CasePool), the Monte Carlo sweep on 1, 2 and 3 threads and with an Ipopt case
#      on 2 threads, scenarios run concurrently with the fixed- and dynamic-size laws and one
#      shared law;
# Not here: the Python threading tests (python/tests/test_threads.py). The Python module would have
# to be loaded into an uninstrumented interpreter with the TSan runtime preloaded, and Clang 14's
# shared runtime (libclang_rt.tsan-x86_64.so) preloaded into Debian's python3.11 dies before main
# (a null call in its __cxa_atexit interceptor, reached from libstdc++'s initialiser before the
# runtime is initialised), even for `python3 -c 'print(1)'`. They run in the Release suite under
# their timeout; the C++ code they drive concurrently is what the tests above run under TSan.
# A report fails the run (TSAN_OPTIONS halt_on_error=1, exitcode=66). Suppressions:
# tests/tsan.supp, each with the reason. CMGLAB_WERROR=1 builds with -Werror.
# Usage: bash tests/tsan.sh
set -euo pipefail
cd "$(dirname "$0")/.."
step() { echo "tests/tsan.sh: $1: $((SECONDS - t0)) s (load $(cut -d' ' -f1-3 /proc/loadavg))" >&2; t0=$SECONDS; }
t0=$SECONDS
bash tests/install-deps.sh
werror=OFF
[ "${CMGLAB_WERROR:-0}" = "1" ] && werror=ON
CONCURRENCY_TESTS='^(CasePool\..*|MonteCarloSweep\.(IdenticalFilesForOneTwoAndThreeThreads|IpoptCaseGivesTheSameFilesOnOneAndTwoThreads)|Scenario\.ConcurrentRunsGiveTheSerialRunsBits)$'
gen=()
[ -f build-tsan/CMakeCache.txt ] || gen=(-G Ninja)  # a new folder: Ninja (tests/run.sh)
cmake -S . -B build-tsan "${gen[@]}" -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMGLAB_TSAN=ON \
  "-DCMGLAB_TEST_COMPILE_OPTIONS=-O1;-g0" -DCMGLAB_BUILD_BENCHMARKS=OFF -DCMGLAB_WERROR=$werror \
  -DCMGLAB_BUILD_PYTHON=OFF
cmake --build build-tsan -j2 --target cmglab experiment_tests sim_tests
step "tsan build"
if [ -x /usr/lib/llvm-14/bin/llvm-symbolizer ]; then
  export TSAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer
fi
export TSAN_OPTIONS="halt_on_error=1 exitcode=66 second_deadlock_stack=1 suppressions=$PWD/tests/tsan.supp"
n=$(ctest --test-dir build-tsan -N -R "$CONCURRENCY_TESTS" | sed -n 's/^Total Tests: //p')
# Every named test must exist (a renamed test would otherwise drop out of the pass silently).
[ "$n" = "7" ] || { echo "tests/tsan.sh: expected 7 concurrency tests, found $n" >&2; exit 1; }
ctest --test-dir build-tsan --output-on-failure -j2 -R "$CONCURRENCY_TESTS"
step "tsan ctest"
