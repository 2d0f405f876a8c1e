#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) into build-fuzz/ and runs each
# for FUZZ_SECONDS (default 20) from the seed corpus in fuzz/corpus. A crash fails.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${FUZZ_SECONDS:-20}"
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCHUTEFLOW_FUZZ=ON -DCHUTEFLOW_BUILD_TESTS=OFF -DCHUTEFLOW_BUILD_BENCH=OFF > /dev/null
cmake --build build-fuzz -j "$(nproc)" --target fuzz_config fuzz_init_file fuzz_sweep_file fuzz_checkpoint fuzz_csv
for target in config init_file sweep_file checkpoint csv; do
  work="build-fuzz/corpus_${target}"
  mkdir -p "$work"
  echo "fuzzing ${target} for ${seconds} s"
  ./build-fuzz/fuzz/fuzz_${target} -max_total_time="$seconds" -max_len=4096 \
    -print_final_stats=1 -artifact_prefix=build-fuzz/ "$work" "fuzz/corpus/${target}" > "build-fuzz/fuzz_${target}.log" 2>&1 || {
    grep -E "ERROR|SUMMARY|out-of-memory|Test unit" "build-fuzz/fuzz_${target}.log" | head -n 20
    echo "fuzzing ${target}: failed (full log: build-fuzz/fuzz_${target}.log)"
    exit 1
  }
  tail -n 4 "build-fuzz/fuzz_${target}.log"
done
echo "fuzzing: no crash"
