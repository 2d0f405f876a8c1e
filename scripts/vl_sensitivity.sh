#!/usr/bin/env bash
# How the supported flow's saturated speed moves with the contact model (issue: the V_L
# offset): each variant runs examples/vl_sensitivity.toml, (33 deg, 5) from its developed
# state, with one choice changed, into OUT/<variant>; python/vl_sensitivity.py tabulates
# them. Resumable: a finished variant is skipped, an interrupted one resumes from its
# checkpoint; SIGTERM is passed to the running point, which checkpoints.
#   bash scripts/vl_sensitivity.sh runs/vl_sensitivity
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -eq 1 ] || { echo "usage: bash scripts/vl_sensitivity.sh OUT" >&2; exit 2; }
out=$1
bin=${CHUTEFLOW:-build/src/chuteflow}
[ -x "$bin" ] || bash scripts/build.sh
# name | overrides (the model choice changed from the paper's defaults)
VARIANTS=(
  "tangential_stiffness_1|--set contact.tangential_stiffness_ratio=1"
  "hertz|--set contact.law=hertz"
  "tangential_damping_1|--set contact.tangential_damping_ratio=1"
  "control|"
  # the same point on to t = 2000: does the saturated speed still drift after 1000?
  "control_to_2000|--set run.duration=1000 --set output.field_window=500"
)
child=
trap '[ -n "$child" ] && kill -TERM "$child" 2>/dev/null; wait; exit 143' TERM INT HUP
mkdir -p "$out"
for entry in "${VARIANTS[@]}"; do
    IFS='|' read -r name overrides <<< "$entry"
    [ -f "$out/$name/performance.json" ] && continue
    # shellcheck disable=SC2086 # the overrides are words
    "$bin" run examples/vl_sensitivity.toml --out "$out/$name" $overrides &
    child=$!
    wait "$child"
    child=
done
echo "vl_sensitivity: every variant finished in $out"
