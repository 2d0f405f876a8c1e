#!/usr/bin/env bash
# README command (a): install, build, run the main job (the paper's supported flow at
# theta = 33 deg, H~ = 5, from a developed state: examples/supported_flow.toml) into
# runs/default, and draw its figures into runs/default/report/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
./build/src/chuteflow run examples/supported_flow.toml --out runs/default --fresh "$@"
./build/src/chuteflow report runs/default
