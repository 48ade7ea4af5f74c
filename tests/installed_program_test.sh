#!/usr/bin/env bash
# The installed program stands without the source tree (issue: an installed cmglab read its plot
# scripts and experiment files from the build's source folder).
#   1. cmake --install the program component into a prefix, copy the prefix elsewhere, remove the
#      original: what a user who moved an installation has.
#   2. In a private mount namespace, hide the source tree (and the build tree) under an empty tmpfs,
#      then run the copied program: `run` draws its figure from share/cmglab/experiments/plots,
#      `reproduce --quick` finds every experiment file and the index sources of EVALUATION.md.
#   3. CMGLAB_DATA_DIR pointing at a folder without experiments/ is one error naming it; a prefix
#      whose share/cmglab was removed (and no source tree) is one error naming where it looked.
# Usage: installed_program_test.sh BUILD_DIR SOURCE_DIR. Needs root (mount namespaces); exit 77
# (ctest: skipped) where unshare is unavailable.
set -euo pipefail
build=$(realpath "$1")
src=$(realpath "$2")
if ! unshare --mount --propagation private true 2>/dev/null; then
  echo "unshare --mount is not available here (needs root): skipped"
  exit 77
fi
work=$(mktemp -d /tmp/cmglab-installed.XXXXXX)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" --component cmglab_program >/dev/null
cp -a "$work/prefix" "$work/copy"
rm -rf "$work/prefix"
bin=$work/copy/bin/cmglab
data=$work/copy/share/cmglab
fail() { echo "FAIL: $*"; exit 1; }
[ -f "$data/experiments/plots/plot_common.py" ] || fail "no plot scripts under $data"
[ -f "$data/experiments/slurm/monte_carlo.sbatch" ] || fail "no slurm scripts under $data"

# Runs "$@" with the source and build trees hidden; stdout+stderr to $work/log, returns its status.
hidden() {
  unshare --mount --propagation private bash -c '
    mount -t tmpfs none "$1"; [ -d "$2" ] && mount -t tmpfs none "$2"; shift 2; exec "$@"' \
    _ "$src" "$build" "$@" >"$work/log" 2>&1
}

hidden ls "$src/experiments" && fail "the source tree is not hidden"
hidden "$bin" run "$data/experiments/index_comparison.toml" --quick --out "$work/run" ||
  { cat "$work/log"; fail "cmglab run from the copied prefix"; }
if /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
  grep -q "note:" "$work/log" && { cat "$work/log"; fail "run printed a note (figure not drawn?)"; }
  ls "$work/run/index_comparison/"*.png >/dev/null 2>&1 || fail "no figure drawn by the copy"
fi

hidden "$bin" reproduce --quick --no-plots --out "$work/rep" ||
  { cat "$work/log"; fail "cmglab reproduce from the copied prefix"; }
n=$(ls "$data/experiments/"*.toml | wc -l)
for f in "$data/experiments/"*.toml; do
  kind=$(sed -n 's/^output *= *"\(.*\)"/\1/p;s/^experiment *= *"\(.*\)"/\1/p' "$f" | tail -1)
  [ -d "$work/rep/$kind" ] || fail "reproduce wrote no $kind/ (from $(basename "$f"))"
done
[ -f "$work/rep/EVALUATION.md" ] || fail "reproduce wrote no EVALUATION.md"
echo "reproduce from the copy: $n experiments and EVALUATION.md"

CMGLAB_DATA_DIR=$work/nowhere hidden "$bin" reproduce --quick --no-plots --out "$work/rep2" &&
  fail "CMGLAB_DATA_DIR without experiments/ was accepted"
grep -q "CMGLAB_DATA_DIR=$work/nowhere" "$work/log" || { cat "$work/log"; fail "error does not name it"; }
[ -e "$work/rep2" ] && fail "a failed reproduce left $work/rep2"

mv "$data" "$work/moved"
hidden "$bin" reproduce --quick --no-plots --out "$work/rep3" && fail "ran without any data folder"
grep -q "share/cmglab" "$work/log" || { cat "$work/log"; fail "error does not say where it looked"; }
CMGLAB_DATA_DIR=$work/moved hidden "$bin" run "$work/moved/experiments/index_comparison.toml" \
  --quick --out "$work/run4" || { cat "$work/log"; fail "CMGLAB_DATA_DIR to a moved data folder"; }
echo "installed program: OK"
