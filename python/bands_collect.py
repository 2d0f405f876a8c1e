#!/usr/bin/env python3
"""Copies a band sweep's finished points into the validation set, and prices them.

    python3 python/bands_collect.py RUNS_DIR VALIDATION_DIR [--chuteflow BIN]
        [--baseline RUN_DIR...] [--grid SWEEP.toml]

RUNS_DIR is a sweep's output folder (runs/bands); VALIDATION_DIR is validation/bands. First
`chuteflow analyze RUNS_DIR` refreshes its tables. Then each finished point's small files
(config.toml, summary.json, stop.toml, performance.json, timeseries.csv, profile.csv,
fields.csv, fields_final.csv) and its final grains (final_state.csv, an init file: what its
chain continues from, python/bands_restore.py) go to VALIDATION_DIR/H<H>/theta<angle>[_down]/, and
`chuteflow analyze` of that copy must write its summary.json byte for byte (else the point is
refused, exit 1). phase_diagram.csv and scaling.json are copied beside them, and
time_to_solution.json is written: each point's cost and stop (python/time_to_solution.py's
reading), the fraction of the 2-degree grid the bands ran (once every planned point has
finished; 1 until then), and the extrapolated cost of the
paper's grid (--grid, default examples/paper_sweep.toml) under the stop, continuation and
refinement (`paper_grid_core_hours`), with the same grid priced from the --baseline runs
(today's rule, every point from the lattice: `paper_grid_core_hours_baseline`) beside it.
Refused, before anything is written, when RUNS_DIR has not finished a point that
VALIDATION_DIR's table holds (runs/ lost and the point running again): its tables would
drop it.
"""
import argparse
import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import chuteflow as cd  # noqa: E402
import time_to_solution as tts  # noqa: E402

SMALL_FILES = ["config.toml", "summary.json", "stop.toml", "performance.json", "timeseries.csv",
               "profile.csv", "base_profile.csv", "wall_profile.csv", "fields.csv",
               "fields_final.csv"]
FINAL_STATE = "final_state.csv"
# The resolution the bands are refined to, and the paper's.
ANGLE_STEP = 2.0


def fail(message):
    print(f"bands_collect.py: error: {message}", file=sys.stderr)
    sys.exit(1)


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"{' '.join(map(str, cmd))}: {r.stderr.strip() or r.stdout.strip()}")


def destination(validation, row):
    down = "_down" if row["dir"].endswith("_down") else ""
    return validation / f"H{float(row['mass_holdup']):g}" / f"theta{float(row['angle_deg']):g}{down}"


def copy_point(chuteflow, source, target, final_state=True, extra=()):
    """SOURCE's small files (and `extra` ones) into TARGET; refused unless analyze of a copy
    reproduces its summary.json."""
    target.mkdir(parents=True, exist_ok=True)
    for name in SMALL_FILES + list(extra):
        if (source / name).exists():
            shutil.copyfile(source / name, target / name)
    # The grains the point ended with, so that its chain continues from the committed files
    # when runs/ is lost (python/bands_restore.py): the sweep writes them as a point finishes;
    # for a point finished without them they come from its final checkpoint (a point restored
    # without either has none to give).
    if final_state and (source / FINAL_STATE).exists():
        shutil.copyfile(source / FINAL_STATE, target / FINAL_STATE)
    elif final_state and any(source.glob("checkpoint*.bin")):
        run([chuteflow, "export-state", source, target / FINAL_STATE])
    # analyze of a copy (no checkpoint, no initial state) reproduces the summary.
    with tempfile.TemporaryDirectory() as tmp:
        copy = Path(tmp) / "point"
        shutil.copytree(target, copy)
        run([chuteflow, "analyze", copy])
        if (copy / "summary.json").read_bytes() != (target / "summary.json").read_bytes():
            fail(f"analyze of a copy of {source} does not reproduce its summary.json")


def grid_fraction(rows):
    """Points run (primary chain) over the points of a 2-degree grid over the same angles and
    holdups: what the coarse grid and its refinement cost against the full grid."""
    primary = [r for r in rows if not r["dir"].endswith("_down")]
    holdups = {float(r["mass_holdup"]) for r in primary}
    angles = [float(r["angle_deg"]) for r in primary]
    full = (round((max(angles) - min(angles)) / ANGLE_STEP) + 1) * len(holdups)
    return len(primary), full


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", type=Path)
    ap.add_argument("validation", type=Path)
    ap.add_argument("--chuteflow", default="build/src/chuteflow")
    ap.add_argument("--baseline", nargs="*", default=[], help="runs priced with today's rule")
    ap.add_argument("--grid", default="examples/paper_sweep.toml")
    ap.add_argument("--cap", type=float, default=2000.0)
    args = ap.parse_args()
    run([args.chuteflow, "analyze", args.runs])
    rows = cd.read_rows(args.runs / "phase_diagram.csv")
    finished = [r for r in rows if r["status"] == "finished"]
    if not finished:
        fail(f"{args.runs}: no finished point yet")
    # The tables are the sweep's: a committed point it has not finished (runs/ lost, the point
    # running again) would drop out of them.
    committed = args.validation / "phase_diagram.csv"
    if committed.exists():
        have = {r["dir"] for r in finished}
        gone = [r["dir"] for r in cd.read_rows(committed)
                if r["status"] == "finished" and r["dir"] not in have]
        if gone:
            fail(f"{args.runs} has not finished {', '.join(gone)}, which {args.validation} holds: "
                 "its tables would drop them (finish them, or bands_restore.py what was lost)")
    args.validation.mkdir(parents=True, exist_ok=True)
    points = []
    for r in finished:
        target = destination(args.validation, r)
        copy_point(args.chuteflow, args.runs / r["dir"], target)
        m = tts.measure(target, args.cap)
        point = cd.load_point(target)
        perf, summary = point.performance, point.summary
        points.append({"dir": str(target.relative_to(args.validation)), "angle_deg": m.angle,
                       "mass_holdup": m.holdup, "N": m.n, "start": r["start"],
                       "regime": r["regime"], "stop": m.stop, "t_end": m.t_stop,
                       # where saturation was seen (the window may have moved on from it)
                       "saturated_at": summary.get("stop_saturation_seen_at",
                                                   summary.get("stop_saturated_at")),
                       "grain_steps": m.grain_steps, "core_s": perf.get("core_s"),
                       "grain_steps_per_core_s": m.rate_per_thread})
        print(f"{target}: {m.stop} at {m.t_stop:g}, {m.core_hours:.2f} core-hours")
    for name in ("phase_diagram.csv", "scaling.json"):
        shutil.copyfile(args.runs / name, args.validation / name)

    grid = cd.read_toml(args.grid)
    angles = tts.grid_axis(grid.get("angles_deg"), "angles_deg")
    holdups = tts.grid_axis(grid.get("mass_holdups"), "mass_holdups")
    measured = [tts.measure(args.validation / p["dir"], args.cap) for p in points
                if not p["dir"].endswith("_down")]
    # Refinement's saving is known once the sweep has run every point it planned: until then
    # the grid is priced unrefined (fraction 1).
    complete = all(r["status"] == "finished" for r in rows)
    run_points, full = grid_fraction([r for r in finished])
    fraction = run_points / full if complete else 1.0
    # Both rules' grids are priced at the baseline runs' rates when given (their ratio is then
    # that of grain-steps): the band points' own rates are wall time times threads where their
    # build did not record CPU time, inflated by whatever else shared the cores.
    base = [tts.measure(d, args.cap) for d in args.baseline]
    core_s, bound, steps = tts.sweep_cost(measured, angles, holdups, rates=base or None)
    own_s, _, _ = tts.sweep_cost(measured, angles, holdups)
    out = {"points": points,
           "grid": args.grid, "grid_points": len(angles) * len(holdups),
           "bands_complete": complete,
           "band_points_run": run_points, "band_grid_points": full,
           "refined_fraction": fraction,
           "paper_grid_grain_steps": steps * fraction,
           "paper_grid_core_hours": core_s * fraction / 3600.0,
           "paper_grid_core_hours_is_lower_bound": bound,
           "paper_grid_core_hours_unrefined": core_s / 3600.0,
           "paper_grid_priced_at": "the baseline runs' rates" if base else "the band points' rates",
           "paper_grid_core_hours_at_band_rates": own_s * fraction / 3600.0}
    if base:
        base_s, base_bound, base_steps = tts.sweep_cost(base, angles, holdups)
        out["paper_grid_grain_steps_baseline"] = base_steps
        out["paper_grid_core_hours_baseline"] = base_s / 3600.0
        out["paper_grid_core_hours_baseline_is_lower_bound"] = base_bound
        out["baseline_runs"] = [str(d) for d in args.baseline]
    (args.validation / "time_to_solution.json").write_text(json.dumps(out, indent=1) + "\n")
    print(f"{args.validation / 'time_to_solution.json'}: paper grid "
          f"{out['paper_grid_core_hours']:.0f} core-hours ({run_points} of {full} band points "
          f"run; {out['paper_grid_core_hours_unrefined']:.0f} unrefined)"
          + (f", baseline {out['paper_grid_core_hours_baseline']:.0f}" if args.baseline else ""))


if __name__ == "__main__":
    main()
