#!/usr/bin/env bash
# Points searched for the regimes the bands have not shown (docs/validation.md, "Regimes
# searched"): A at high angle and holdup, S at a holdup above the rolls', B at low angle and
# large holdup, and (18, 5) from a random packing (its lattice start left an ordered patch).
# Each runs examples/regime_search.toml into OUT/<name>; resumable (a finished point is
# skipped, an interrupted one resumes from its checkpoint); SIGTERM is passed to the running
# point, which checkpoints.
#   bash scripts/regime_search.sh runs/regime_search
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -eq 1 ] || { echo "usage: bash scripts/regime_search.sh OUT" >&2; exit 2; }
out=$1
bin=${CHUTEFLOW:-build/src/chuteflow}
[ -x "$bin" ] || bash scripts/build.sh
# name | overrides
POINTS=(
  "theta48_H8|--set flow.angle_deg=48 --set flow.mass_holdup=8"
  "theta18_H5_random|--set flow.angle_deg=18 --set flow.mass_holdup=5 --set init.packing=random"
  "theta20_H10|--set flow.angle_deg=20 --set flow.mass_holdup=10"
  "theta26_H12|--set flow.angle_deg=26 --set flow.mass_holdup=12"
)
child=
trap '[ -n "$child" ] && kill -TERM "$child" 2>/dev/null; wait; exit 143' TERM INT HUP
mkdir -p "$out"
for entry in "${POINTS[@]}"; do
    IFS='|' read -r name overrides <<< "$entry"
    [ -f "$out/$name/performance.json" ] && continue
    # shellcheck disable=SC2086 # the overrides are words
    "$bin" run examples/regime_search.toml --out "$out/$name" $overrides &
    child=$!
    wait "$child"
    child=
done
echo "regime_search: every point finished in $out"
