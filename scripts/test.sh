#!/usr/bin/env bash
# README command (b): install, build, run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
cd build
# The tests' files go under a temporary folder of this run's own (short: MPI puts its
# sockets there), so that two suites (two checkouts, or this and the sanitized one) run side
# by side without sharing the tests' fixed names; removed when they pass.
TMPDIR="$(mktemp -d /tmp/chuteflow_tests.XXXXXX)"
export TMPDIR
ctest --output-on-failure -j "$(nproc)" --timeout 600
rm -rf "$TMPDIR"
