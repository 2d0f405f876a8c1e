#!/usr/bin/env bash
# Starts, or resumes, the phase-diagram bands (examples/bands_sweep.toml) in the background:
# one chain per core, niced, into runs/bands/ (progress in runs/bands.log). Every point
# checkpoints every 50 sqrt(D/g) and the sweep skips finished points, so running this again
# in a later session continues where the last one stopped. The binary is copied to
# runs/bands-bin/ at the first start, so that rebuilding the project does not change the runs
# under way (delete that copy to move the bands to a new build).
#   bash scripts/bands.sh          start or resume
#   bash scripts/bands.sh stop     SIGTERM the sweep: each point writes its checkpoint
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = stop ]; then
    [ -f runs/bands.pid ] && kill -TERM "$(cat runs/bands.pid)" 2>/dev/null || true
    exit 0
fi
if [ -f runs/bands.pid ] && kill -0 "$(cat runs/bands.pid)" 2>/dev/null; then
    echo "bands already running (pid $(cat runs/bands.pid))"
    exit 0
fi
mkdir -p runs/bands-bin
[ -x runs/bands-bin/chuteflow ] || { [ -x build/src/chuteflow ] || bash scripts/build.sh; cp build/src/chuteflow runs/bands-bin/; }
nohup nice -n 10 runs/bands-bin/chuteflow sweep examples/bands_sweep.toml --out runs/bands \
    --jobs 2 >> runs/bands.log 2>&1 &
echo $! > runs/bands.pid
echo "bands running (pid $!): tail -f runs/bands.log"
