#!/usr/bin/env bash
# The deep bed side by side with LAMMPS' GRANULAR package, one core each, in turns
# (docs/performance.md; ../shared/anchors/lammps/README.md builds LAMMPS):
#
#   bash bench/lammps/deep_in_turns.sh WORKDIR LMP CHUTEFLOW ROUNDS
#
# Prepares WORKDIR once (chuteflow's lattice start at H = 20, theta = 35 deg, dt = 1e-4, run
# 6 sqrt(D/g) into its collapse, exported with export-state to init.csv and, by make_data.py,
# to LAMMPS' data.deep), then times 1 sqrt(D/g) of each engine from that state, ROUNDS pairs,
# and prints each command's wall time (s). Stop other work on the machine meanwhile.
set -euo pipefail
[ $# -eq 4 ] || { echo "usage: $0 WORKDIR LMP CHUTEFLOW ROUNDS" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
work=$1 lmp=$(realpath "$2") cf=$(realpath "$3") rounds=$4
mkdir -p "$work" && cd "$work"
cp "$here/in.deep" "$here/deep.toml" .
if [ ! -f init.csv ]; then
    "$cf" run "$here/../../examples/default.toml" --out collapse --set flow.angle_deg=35 \
        --set flow.mass_holdup=20 --set run.dt=1e-4 --set run.duration=6 --set run.threads=1 \
        --set output.field_window=1 > collapse.log 2>&1
    "$cf" export-state collapse init.csv
fi
[ -f data.deep ] || python3 "$here/make_data.py" init.csv data.deep
# A command's wall time (s); a command that fails stops the comparison (its log kept).
wall() {
    local s e
    s=$(date +%s.%N)
    "$@" > wall.log 2>&1 || { echo "failed: $* (see $work/wall.log)" >&2; exit 1; }
    e=$(date +%s.%N)
    echo "$e - $s" | bc
}
for ((r = 1; r <= rounds; ++r)); do
    t=$(OMP_NUM_THREADS=1 wall "$lmp" -in in.deep -log "lammps_$r.log")
    echo "lammps $r $t"
    rm -rf "chuteflow_$r"
    t=$(wall "$cf" run deep.toml --out "chuteflow_$r")
    echo "chuteflow $r $t"
done
