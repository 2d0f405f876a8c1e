#!/usr/bin/env bash
# Runs a list of single points one after another, each into OUT/<name>: the queue's entries
# that are not sweeps (scripts/queue.sh). A list file holds one point per line,
#   name | configuration (relative to the repository) | --set overrides
# with # comments. Resumable: a finished point is skipped, an interrupted one resumes from its
# checkpoint; SIGTERM is passed to the running point, which checkpoints. With KEPT, a point
# committed there (KEPT/<name>/summary.json) is not run again either (runs/ may be lost).
#   bash scripts/run_points.sh examples/regime_search.points runs/regime_search
#   bash scripts/run_points.sh examples/vl_sensitivity.points runs/vl_sensitivity validation/vl_sensitivity
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -eq 2 ] || [ $# -eq 3 ] || { echo "usage: bash scripts/run_points.sh POINTS_FILE OUT [KEPT]" >&2; exit 2; }
list=$1 out=$2 kept=${3:-}
[ -f "$list" ] || { echo "run_points: no file $list" >&2; exit 2; }
bin=${CHUTEFLOW:-build/src/chuteflow}
[ -x "$bin" ] || bash scripts/build.sh
child=
trap '[ -n "$child" ] && kill -TERM "$child" 2>/dev/null; wait; exit 143' TERM INT HUP
mkdir -p "$out"
while IFS='|' read -r name config overrides; do
    name=$(echo "$name" | xargs)
    case "$name" in '' | '#'*) continue ;; esac
    config=$(echo "$config" | xargs)
    [ -f "$out/$name/performance.json" ] && continue
    [ -n "$kept" ] && [ -f "$kept/$name/summary.json" ] && continue
    # shellcheck disable=SC2086 # the overrides are words
    "$bin" run "$config" --out "$out/$name" $overrides &
    child=$!
    wait "$child" || { echo "run_points: $name failed" >&2; exit 1; }
    child=
done < <(grep -v '^[[:space:]]*#' "$list")
echo "run_points: every point of $list finished in $out"
