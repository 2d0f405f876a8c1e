#!/usr/bin/env python3
"""Copies one finished run's small files into the validation set.

    python3 python/collect_point.py RUN_DIR TARGET_DIR [--chuteflow BIN] [--frames]
        [--final-state]

For the queue's single points (scripts/queue.sh: runs/<entry>/<point>/, e.g. the regime
search's into validation/regime_search/<point>/): config.toml, summary.json, stop.toml,
performance.json, timeseries.csv, the profiles and the field maps (python/bands_collect.py's
list), with --frames also frames.bin (the window's time-resolved maps), with --final-state
its final grains (final_state.csv: a band point committed before its sweep's tables can be,
so that its chain survives a lost runs/). Refused (exit 1,
one line) unless the run has finished and `chuteflow analyze` of a copy of TARGET_DIR then
writes its summary.json byte for byte (the files stay in TARGET_DIR to be looked at).
"""
import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bands_collect as bc  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run", type=Path)
    ap.add_argument("target", type=Path)
    ap.add_argument("--chuteflow", default="build/src/chuteflow")
    ap.add_argument("--frames", action="store_true", help="also frames.bin")
    ap.add_argument("--final-state", action="store_true", help="also final_state.csv")
    args = ap.parse_args()
    if not (args.run / "performance.json").exists() or not (args.run / "summary.json").exists():
        bc.fail(f"{args.run}: not a finished run (no performance.json or summary.json)")
    bc.copy_point(args.chuteflow, args.run, args.target, final_state=args.final_state,
                  extra=["frames.bin"] if args.frames else [])
    size = sum(f.stat().st_size for f in args.target.iterdir()) / 1e6
    print(f"{args.target}: analyze on a copy reproduces summary.json ({size:.1f} MB)")


if __name__ == "__main__":
    main()
