#!/usr/bin/env bash
# The validation set (docs/validation.md): full-scale points of the paper's channel.
#
#   bash scripts/validation.sh run THETA H DURATION WINDOW [THREADS [--set KEY=VALUE ...]]
#       runs (or continues: same command again) the point from the lattice start into
#       runs/validation/theta<THETA>_H<H>/, averaging over its last WINDOW sqrt(D/g); the
#       --set options are passed on (e.g. run.skin=0.3: numerics only, docs/performance.md)
#   bash scripts/validation.sh collect THETA H
#       copies the point's small files into validation/theta<THETA>_H<H>/, rewrites its
#       summary.json with this build's analysis (`chuteflow analyze`: the run may have been
#       started by an older one) and checks that `chuteflow analyze` on a copy of the
#       committed files reproduces it
#   POINT=NAME bash scripts/validation.sh run|collect ...
#       the same into runs/validation/NAME/ and validation/NAME/ (a variant of a point, e.g.
#       POINT=initial_state_theta33_H5 ... --set init.packing=random; a NAME not of the form
#       theta*_H* stays out of the report and the table)
#   bash scripts/validation.sh report
#       draws validation/report/ from the committed points
#
# Every point: examples/default.toml (L = 20, W = 68, flat base, e 0.972 / 0.8, mu 0.33 /
# 0.596, k_n = 2e5) at THETA and H, samples every 0.5 sqrt(D/g) (a coarser time series than
# the default 0.1, to keep the committed files small; fields are sampled at the same rate).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=./build/src/chuteflow
python=${CHUTEFLOW_PYTHON:-/usr/bin/python3}
case "${1:-}" in
run)
    [ $# -ge 5 ] || { echo "usage: $0 run THETA H DURATION WINDOW [THREADS [--set K=V ...]]" >&2; exit 2; }
    name="${POINT:-theta$2_H$3}" theta=$2 holdup=$3 duration=$4 window=$5 threads=${6:-1}
    shift $(($# >= 6 ? 6 : 5))
    mkdir -p runs/validation
    exec "$bin" run examples/default.toml --out "runs/validation/$name" \
        --set flow.angle_deg="$theta" --set flow.mass_holdup="$holdup" \
        --set run.duration="$duration" --set output.field_window="$window" \
        --set run.threads="$threads" --set output.sample_interval=0.5 "$@"
    ;;
collect)
    [ $# -eq 3 ] || { echo "usage: $0 collect THETA H" >&2; exit 2; }
    name="${POINT:-theta$2_H$3}"
    src="runs/validation/$name" dst="validation/$name"
    [ -f "$src/performance.json" ] || { echo "$src: not finished" >&2; exit 2; }
    mkdir -p "$dst"
    for f in config.toml summary.json performance.json timeseries.csv fields.csv \
             profile.csv fields_final.csv; do
        cp "$src/$f" "$dst/$f"
    done
    "$bin" analyze "$dst" 2>/dev/null
    tmp=$(mktemp -d)
    cp "$dst"/{config.toml,timeseries.csv,fields.csv,profile.csv} "$tmp/"
    "$bin" analyze "$tmp" 2>/dev/null
    if cmp -s "$tmp/summary.json" "$dst/summary.json"; then
        echo "$dst: analyze on a copy reproduces summary.json"
    else
        echo "$dst: analyze on a copy gives another summary.json" >&2
        diff "$tmp/summary.json" "$dst/summary.json" >&2 || true
        exit 1
    fi
    rm -rf "$tmp"
    du -sh "$dst"
    ;;
report)
    "$python" python/validation_report.py validation --out validation/report
    ;;
*)
    echo "usage: $0 run|collect|report ..." >&2
    exit 2
    ;;
esac
