#!/usr/bin/env bash
# Compares chuteflow binaries in turns (A B A B ...), so that the machine's drift and its
# neighbours' load fall on both alike: `chuteflow bench NAME` on each, ROUNDS times, then
# min / median / max of each phase's grain-steps/s per binary.
#
#   bash bench/in_turns.sh ROUNDS "BENCH ARGS" BIN...
#   e.g. bash bench/in_turns.sh 5 "protocol --threads 1 --time-scale 0.3" \
#            build/src/chuteflow build-v3/src/chuteflow
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: $0 ROUNDS \"BENCH ARGS\" BIN..." >&2; exit 2; }
rounds=$1 args=$2
shift 2
log=$(mktemp)
for ((r = 1; r <= rounds; ++r)); do
    for bin in "$@"; do
        # shellcheck disable=SC2086 # the bench arguments are words
        "$bin" bench $args | sed "s|^|$bin |" >> "$log"
    done
done
/usr/bin/python3 - "$log" "$@" <<'PY'
import re, statistics, sys
log, bins = sys.argv[1], sys.argv[2:]
rates = {}
for line in open(log):
    m = re.match(r"(\S+) (\w+)\s+(\w+)\s+threads (\d+).*?([\d.]+) M grain-steps/s", line)
    if m:
        b, bench, phase, threads, rate = m.groups()
        rates.setdefault((bench, phase, threads), {}).setdefault(b, []).append(float(rate))
print("bench phase threads | " + " | ".join(f"{b}: min / median / max (M grain-steps/s)" for b in bins)
      + " | median ratio to the first")
for key, by_bin in rates.items():
    cells, first = [], statistics.median(by_bin[bins[0]])
    for b in bins:
        v = by_bin.get(b, [])
        cells.append(f"{min(v):.2f} / {statistics.median(v):.2f} / {max(v):.2f}" if v else "-")
    ratios = [f"{statistics.median(by_bin[b]) / first:.3f}" for b in bins[1:] if b in by_bin]
    print(" ".join(key) + " | " + " | ".join(cells) + " | " + ", ".join(ratios))
PY
rm -f "$log"
