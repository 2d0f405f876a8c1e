#!/usr/bin/env bash
# Two consecutive averaging windows of a developed flow, for its stress fields with an error
# bar: the grains of DEVELOPED's latest checkpoint run on for HALF sqrt(D/g) into OUT/a, then
# from a's end for HALF more into OUT/b, each averaging its whole duration (same channel,
# materials and angle as DEVELOPED's config.toml). python/rheology.py reads the pair (the
# mean of the halves, and half their difference as the error). Resumable: a half already
# finished is skipped, one interrupted resumes from its checkpoint.
#   bash scripts/stress_window.sh runs/bands/theta24_H4 runs/stress/theta24_H4 100
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -eq 3 ] || { echo "usage: bash scripts/stress_window.sh DEVELOPED OUT HALF" >&2; exit 2; }
developed=$1 out=$2 half=$3
bin=${CHUTEFLOW:-build/src/chuteflow}
[ -x "$bin" ] || bash scripts/build.sh
mkdir -p "$out"
from=$developed
for part in a b; do
    dir=$out/$part
    if [ ! -f "$dir/performance.json" ]; then
        [ -f "$out/$part.state.csv" ] || "$bin" export-state "$from" "$out/$part.state.csv"
        # The developed run's own configuration, continued from the exported grains.
        grep -v '^file = \|^# mass_holdup\|^mass_holdup\|^particles' "$developed/config.toml" |
            sed '/^\[init\]/a file = "'"$(realpath "$out/$part.state.csv")"'"' > "$out/$part.toml"
        "$bin" run "$out/$part.toml" --out "$dir" --set run.duration="$half" \
            --set output.field_window="$half" --set run.stop_when_known=false \
            --set run.stop_when_steady=false --set output.checkpoint_interval=25
    fi
    from=$dir
done
echo "stress windows: $out/a and $out/b"
