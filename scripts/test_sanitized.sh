#!/usr/bin/env bash
# The test suite built with AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCHUTEFLOW_SANITIZE=ON \
  -DCHUTEFLOW_BUILD_BENCH=OFF > /dev/null
cmake --build build-asan -j "$(nproc)"
cd build-asan
TMPDIR="$(mktemp -d /tmp/chuteflow_asan.XXXXXX)" # a temporary folder of its own (scripts/test.sh)
export TMPDIR
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --output-on-failure -j "$(nproc)" --timeout 900
rm -rf "$TMPDIR"
