#!/usr/bin/env bash
# Instructions per call of the hot paths (benchmarks/hot_path_driver.cpp) under callgrind: the
# difference of a 20 000-call and a 10 000-call run over 10 000, which cancels start-up and set-up.
# Instruction counts are repeatable whatever else the machine does (docs/performance.md).
#
#   bash tools/hot_path_counts.sh [BUILD_DIR] [ROW ...]
# BUILD_DIR defaults to build; the rows default to every row the driver knows. Prints
# "<row>\t<instructions per call>".
set -euo pipefail
build=${1:-build}
shift || true
rows=("$@")
if [ ${#rows[@]} -eq 0 ]; then
  rows=(kinematics conditioning pinv lee_V3 V1_value V1_hessian V2_value V2_hessian V4_value V4_hessian
        V6_value V6_hessian classify_singular classify_near classify_random)
fi
driver="$build/benchmarks/hot_path_driver"
[ -x "$driver" ] || { echo "hot_path_counts.sh: no $driver (build the benchmarks)" >&2; exit 2; }
refs() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$driver" "$1" "$2" 2>&1 |
    awk '/refs:/ { gsub(",", "", $NF); print $NF }'
}
for r in "${rows[@]}"; do
  a=$(refs "$r" 10000)
  b=$(refs "$r" 20000)
  awk -v r="$r" -v a="$a" -v b="$b" 'BEGIN { printf "%s\t%.1f\n", r, (b - a) / 10000 }'
done
