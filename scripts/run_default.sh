#!/usr/bin/env bash
# README command (a): install, build, run the default example into runs/default.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
./build/src/chuteflow run examples/default.toml --out runs/default --fresh "$@"
