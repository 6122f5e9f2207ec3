#!/usr/bin/env bash
# Time the README's first command and the quickstart's steps on a clean clone, as a new
# user would run them: clone, install with the fast and plot extras, run the main job
# twice (first with an empty cache of generated code, then with it), plot it twice
# (matplotlib's font cache), and `osmofilm info`.  Prints each step's output, UTC start
# and end and wall seconds; copies the figure to docs/_static/quickstart-run.png when
# --figure is given.
# Usage (from the repository root): bash benchmarks/release/quickstart_timings.sh [--figure]
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
work="${QUICKSTART_DIR:-/tmp/qs}"
rm -rf "$work" && mkdir -p "$work"
export OSMOFILM_CACHE_DIR="$work/cache" MPLCONFIGDIR="$work/mpl"
step() {
  local name="$1"; shift
  local start t0 t1
  start=$(date -u +%T); t0=$(date +%s.%N)
  "$@"
  t1=$(date +%s.%N)
  printf '== %s: %s-%s UTC, %.1f s\n' "$name" "$start" "$(date -u +%T)" "$(echo "$t1 - $t0" | bc)"
}
echo "== clean clone of $(git -C "$root" rev-parse --short HEAD), $(date -u +%F)"
git clone -q "$root" "$work/osmofilm"
cd "$work/osmofilm"
step install bash -c "python3 -m venv .venv && .venv/bin/pip install -q '.[fast,plot]'"
step "run (first)" .venv/bin/osmofilm run
step "run (again)" .venv/bin/osmofilm run
step "plot (first)" .venv/bin/osmofilm plot osmofilm-run.nc -o osmofilm-run.png
step "plot (again)" .venv/bin/osmofilm plot osmofilm-run.nc -o osmofilm-run.png
step info .venv/bin/osmofilm info osmofilm-run.nc
ls -l osmofilm-run.nc
if [ "${1:-}" = "--figure" ]; then
  cp osmofilm-run.png "$root/docs/_static/quickstart-run.png"
  echo "copied the figure to docs/_static/quickstart-run.png"
fi
