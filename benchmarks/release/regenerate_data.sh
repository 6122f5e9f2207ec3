#!/usr/bin/env bash
# Regenerate every scenario dataset and figure in data/ with the installed osmofilm,
# from an empty store, one scenario at a time on 2 workers (quick, then full).
# Later scenarios reuse the sweep points earlier ones stored in data/store/<res>
# (figS3, fig4-boundary, fig4-regions and fig4-radial take fig4's diagram).
# Writes one line per scenario to data/REGENERATED.tsv: name, resolution, start and
# end (UTC), wall seconds, exit status, osmofilm version, commit.
# Usage (from the repository root): bash benchmarks/release/regenerate_data.sh [quick|full|all]
set -u
cd "$(dirname "$0")/../.."
which="${1:-all}"
osmofilm="${OSMOFILM:-.venv/bin/osmofilm}"
version="$("${osmofilm%osmofilm}python" -c 'import osmofilm; print(osmofilm.__version__)')"
commit="$(git rev-parse --short HEAD)$(git diff --quiet -- src || echo -dirty)"
log=data/REGENERATED.tsv
[ -f "$log" ] || printf 'scenario\tresolution\tstart_utc\tend_utc\twall_s\tstatus\tversion\tcommit\n' > "$log"
names="fig2 fig3 fig5 fig6 fig4 fig4-cases figS3 fig4-boundary fig4-regions fig4-radial"
case "$which" in all) resolutions="quick full";; *) resolutions="$which";; esac
for res in $resolutions; do
  for name in $names; do
    start=$(date -u +%FT%TZ); t0=$(date +%s.%N)
    "$osmofilm" scenario "$name" "--$res" --out data --workers 2 --quiet
    status=$?
    t1=$(date +%s.%N); end=$(date -u +%FT%TZ)
    printf '%s\t%s\t%s\t%s\t%.0f\t%s\t%s\t%s\n' "$name" "$res" "$start" "$end" \
      "$(echo "$t1 - $t0" | bc)" "$status" "$version" "$commit" >> "$log"
  done
done
