#!/usr/bin/env bash
# Per-translation-unit compile times of a cold build (issue 22; docs/performance.md#build-time).
#
#   bash tools/compile_times.sh [-j N] [-t TARGET] [-o OUT_DIR] [-- extra cmake args]
#
# Configures a fresh build folder OUT_DIR/build (Release, the project's own flags) with
# tools/tu_time_launcher.sh as the compiler launcher, builds TARGET (default: all) with -j N
# (default 2), and writes
#   OUT_DIR/tu.tsv      one row per object and per link: wall s, CPU s (user + sys), max RSS
#                       MiB, output file
#   OUT_DIR/table.md    the top 20 by CPU and per-target CPU totals, as Markdown
#   OUT_DIR/total.txt   the build's wall time, the CPU sum and the load average before it
# ccache is switched off (CMGLAB_CCACHE=OFF): the figures are cold by construction.
set -euo pipefail
jobs=2 target=all out=build-times
while [ $# -gt 0 ]; do
  case $1 in
    -j) jobs=$2; shift 2 ;;
    -t) target=$2; shift 2 ;;
    -o) out=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "compile_times.sh: unknown argument '$1' (see the header of $0)" >&2; exit 2 ;;
  esac
done
src=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
out=$(cd "$out" && pwd)
rm -rf "$out/build" "$out/tu.tsv"
cmake -S "$src" -B "$out/build" -DCMAKE_BUILD_TYPE=Release -DCMGLAB_CCACHE=OFF \
  -DCMAKE_CXX_COMPILER_LAUNCHER="$src/tools/tu_time_launcher.sh" \
  -DCMAKE_CXX_LINKER_LAUNCHER="$src/tools/tu_time_launcher.sh" "$@" > "$out/configure.log"
load=$(cut -d' ' -f1-3 /proc/loadavg)
start=$(date +%s.%N)
CMGLAB_TU_LOG="$out/tu.tsv" cmake --build "$out/build" -j "$jobs" --target "$target" > "$out/build.log"
end=$(date +%s.%N)
awk -v s="$start" -v e="$end" -v l="$load" -v j="$jobs" -v t="$target" -F'\t' \
  '{ cpu += $2; n++ } END { printf "target %s, -j%s: %.0f s wall, %.0f CPU-s in %d units, load before: %s\n", t, j, e - s, cpu, n, l }' \
  "$out/tu.tsv" | tee "$out/total.txt"
{
  echo "| # | unit | wall s | CPU s | max RSS MiB |"
  echo "| ---: | --- | ---: | ---: | ---: |"
  sort -t$'\t' -k2,2 -rn "$out/tu.tsv" | head -20 |
    awk -F'\t' '{ o = $4; sub(/.*CMakeFiles\//, "", o); sub(/\.o$/, "", o); printf "| %d | `%s` | %.1f | %.1f | %d |\n", NR, o, $1, $2, $3 }'
  echo
  echo "| target | units | CPU s |"
  echo "| --- | ---: | ---: |"
  awk -F'\t' '{ t = $4; if (t !~ /CMakeFiles\//) t = "(links)"; sub(/.*CMakeFiles\//, "", t); sub(/\.dir\/.*/, "", t); c[t] += $2; n[t]++ }
    END { for (t in c) printf "%s\t%d\t%.1f\n", t, n[t], c[t] }' "$out/tu.tsv" |
    sort -t$'\t' -k3,3 -rn | awk -F'\t' '{ printf "| `%s` | %d | %.1f |\n", $1, $2, $3 }'
} > "$out/table.md"
echo "compile_times.sh: $out/tu.tsv, $out/table.md" >&2
