#!/usr/bin/env bash
# CMake compiler launcher for tools/compile_times.sh: runs the compiler command "$@" and appends
# one line "<wall s>\t<cpu s>\t<max RSS MiB>\t<object>" to $CMGLAB_TU_LOG. The object is the
# argument after -o. Exit status is the compiler's.
set -u
out=unknown
prev=
for a in "$@"; do
  [ "$prev" = "-o" ] && out=$a
  prev=$a
done
start=$(date +%s.%N)
tf=$(mktemp)
/usr/bin/time -f '%U %S %M' -o "$tf" "$@"
rc=$?
end=$(date +%s.%N)
read -r user sys rss < "$tf" || true
rm -f "$tf"
if [ -n "${CMGLAB_TU_LOG:-}" ]; then
  awk -v s="$start" -v e="$end" -v u="${user:-0}" -v y="${sys:-0}" -v m="${rss:-0}" -v o="$out" \
    'BEGIN { printf "%.2f\t%.2f\t%d\t%s\n", e - s, u + y, m / 1024, o }' >> "$CMGLAB_TU_LOG"
fi
exit $rc
