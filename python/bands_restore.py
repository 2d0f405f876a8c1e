#!/usr/bin/env python3
"""Rebuilds a band sweep's output folder from the committed points, after runs/ was lost.

    python3 python/bands_restore.py VALIDATION_DIR RUNS_DIR

VALIDATION_DIR is validation/bands (as python/bands_collect.py writes it); RUNS_DIR the
sweep's output folder (runs/bands). Each finished point of VALIDATION_DIR/phase_diagram.csv
gets its run directory back: its committed files, its final grains (final_state.csv, what a
point continuing from it starts with) and its own start (initial_state.csv, a copy of its
predecessor's final_state.csv), with config.toml's init.file naming that file where it now
lies. `chuteflow sweep` then finds these points finished and continues their chains: a lost
runs/ costs the points that were running, not the bands. A point already in RUNS_DIR is left
as it is. A point committed without its final_state.csv is restored, but nothing can continue
from it (its successors' start is gone): the script names it, and deleting its folder makes
the sweep run it again (its chain from the last point that kept its state).
"""
import argparse
import re
import shutil
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bands_collect as bc  # noqa: E402
import chuteflow as cd  # noqa: E402

INITIAL_STATE = "initial_state.csv"


def restore_point(validation, target, row, by_dir):
    """Writes TARGET (a folder not there yet) from the committed point of ROW."""
    source = bc.destination(validation, row)
    target.mkdir(parents=True)
    for name in bc.SMALL_FILES + [bc.FINAL_STATE]:
        if (source / name).exists():
            shutil.copyfile(source / name, target / name)
    start = row["start"]
    if start and start != "lattice":
        config = target / "config.toml"
        text, n = re.subn(r"(?m)^file = '[^']*'$", f"file = '{(target / INITIAL_STATE).resolve()}'",
                          config.read_text())
        if n != 1:
            bc.fail(f"{source / 'config.toml'}: a chained point without one [init] file line")
        config.write_text(text)
        # Without it the point is still found finished (the sweep compares its config.toml).
        before = by_dir.get(start)
        state = bc.destination(validation, before) / bc.FINAL_STATE if before else None
        if state and state.exists():
            shutil.copyfile(state, target / INITIAL_STATE)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("validation", type=Path)
    ap.add_argument("runs", type=Path)
    args = ap.parse_args()
    table = args.validation / "phase_diagram.csv"
    if not table.exists():
        bc.fail(f"{table}: no such file (not a folder written by bands_collect.py)")
    rows = [r for r in cd.read_rows(table) if r["status"] == "finished"]
    by_dir = {r["dir"]: r for r in rows}
    args.runs.mkdir(parents=True, exist_ok=True)
    restored = 0
    for r in rows:
        target = args.runs / r["dir"]
        if target.exists():
            continue
        restore_point(args.validation, target, r, by_dir)
        restored += 1
        if not (target / bc.FINAL_STATE).exists():
            print(f"{target}: restored without {bc.FINAL_STATE}: a point continuing from it "
                  "cannot start; delete the folder to rerun it")
    print(f"{args.runs}: {restored} points restored from {args.validation}, "
          f"{len(rows) - restored} already there")


if __name__ == "__main__":
    main()
