#!/usr/bin/env python3
"""Where runs stop, what each cost, and what a whole sweep would cost (issue 17).

    python3 python/time_to_solution.py RUN_DIR... [--grid SWEEP.toml] [--cores 2] [--cap 2000]

Each RUN_DIR is a run's or a sweep point's directory (summary.json, config.toml,
performance.json). Its stop is read off its own summary, so that runs made without
run.stop_when_steady count too: the stop test (src/analysis/steady_state.hpp) is a function of
the time series up to each time, so a run that went on past the time its test passed
(`steady_seen_at`) followed the same trajectory as one that stopped there. A run stops
`field_window` after that time (its own window), or at the cap; a run that ended before its
test passed gives a lower bound (">").

The cost of a point is its grain-steps at the stop (N t_stop / dt) over its rate per core
(a rate measured while the other core ran another point, as a sweep runs them): the
grain-steps of all its measured segments over their core-seconds (performance.json's
`grain_steps_per_core_s`: a run resumed n times has n + 1 segments, each timed), or, from a
build before segments, its last segment's rate over its threads.

With --grid, each point of the sweep's grid is given the stop time of the nearest measured run
in (angle / the grid's angle span, holdup / its holdup span) and the rate per core of the
measured run with the nearest N (log N; of runs with the same N, the nearest in angle and
holdup), N growing as the runs' N / H; the wall time is the summed core-seconds over --cores
points at a time, and the points and days each run's stop accounts for follow. That is an
extrapolation from the runs given, and a lower bound wherever a run's stop is one.
"""
import argparse
import json
import math
import sys
import tomllib
from dataclasses import dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import chuteflow as cd  # noqa: E402


@dataclass
class Measured:
    name: str
    angle: float
    holdup: float
    n: int
    window: float
    t_end: float
    t_stop: float
    stop: str  # rest, steady, cap, or "not seen" (t_stop is then a lower bound)
    dt: float
    rate_per_thread: float  # grain-steps/s a core
    rate_from: str  # "3 segments", or "last segment, 2 threads"

    @property
    def lower_bound(self):
        return self.stop == "not seen"

    @property
    def grain_steps(self):
        return self.n * self.t_stop / self.dt

    @property
    def core_hours(self):
        return self.grain_steps / self.rate_per_thread / 3600.0


def fail(message):
    print(f"time_to_solution.py: error: {message}", file=sys.stderr)
    sys.exit(1)


def read(reader, path):
    """reader(path) (a chuteflow loader function), or the run stops with one line naming path."""
    try:
        return reader(path)
    except (OSError, cd.MissingData, json.JSONDecodeError, tomllib.TOMLDecodeError) as e:
        fail(f"{path}: {e}")


def measure(run_dir, cap):
    d = Path(run_dir)
    summary = read(cd.read_json, d / "summary.json")
    perf = read(cd.read_json, d / "performance.json")
    config = read(cd.read_toml, d / "config.toml")
    window = float(config.get("output", {}).get("field_window", 0.0))
    t_end = float(summary["window_end"])
    seen = summary.get("steady_seen_at")
    if summary.get("stop"):
        # run.stop_when_known stopped it itself (saturated, rest or cap): where it ended.
        t_stop, stop = t_end, summary["stop"]
        window = t_end - float(summary["window_start"])
    elif seen is not None and seen + window <= cap:
        t_stop, stop = seen + window, "rest" if summary.get("steady_at_rest") else "steady"
    elif t_end >= cap or (seen is not None and seen + window > cap):
        t_stop, stop = cap, "cap"
    else:
        t_stop, stop = t_end, "not seen"
    # The CPU time's rate where the run recorded it (its cost whatever shared the machine),
    # else wall time times threads (which other work on the cores inflates).
    per_cpu = perf.get("grain_steps_per_cpu_s")
    per_core = perf.get("grain_steps_per_core_s")
    if per_cpu is not None:
        segments = len(perf.get("segments", []))
        rate, rate_from = float(per_cpu), f"CPU time, {segments} segment{'s' if segments != 1 else ''}"
    elif per_core is not None:
        segments = len(perf.get("segments", []))
        rate, rate_from = float(per_core), f"{segments} segment{'s' if segments != 1 else ''}"
    else:
        threads = int(perf["threads"])
        rate = float(perf["grain_steps_per_s"]) / threads
        rate_from = f"last segment, {threads} thread{'s' if threads != 1 else ''}"
    # Named as given: the bands' points share their last component (H4/theta28, H8/theta28).
    return Measured(str(run_dir), float(summary["angle_deg"]), float(summary["mass_holdup"]),
                    int(summary["N"]), window, t_end, t_stop, stop, float(perf["dt"]), rate,
                    rate_from)


def measured_table(runs):
    lines = ["| run | θ (°) | H̃ | N | window | run to | stop | t_stop | grain-steps | "
             "M grain-steps/s a core (from) | core-hours |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in runs:
        bound = ">" if r.lower_bound else ""
        lines.append(f"| {r.name} | {r.angle:g} | {r.holdup:.3g} | {r.n} | {r.window:g} | "
                     f"{r.t_end:g} | {r.stop} | {bound}{r.t_stop:g} | {bound}{r.grain_steps:.3g} | "
                     f"{r.rate_per_thread / 1e6:.1f} ({r.rate_from}) | "
                     f"{bound}{r.core_hours:.2f} |")
    return "\n".join(lines)


def grid_axis(value, name):
    if isinstance(value, list):
        return [float(v) for v in value]
    if isinstance(value, dict):
        start, stop, step = (float(value[k]) for k in ("start", "stop", "step"))
        count = int(math.floor((stop - start) / step + 1e-9)) + 1
        return [start + k * step for k in range(count)]
    fail(f"the grid's {name} is neither a list nor {{start, stop, step}}")


def grid_points(runs, angles, holdups, rates=None):
    """Each point of the grid (angles x holdups): the run whose stop it takes, its
    core-seconds and its grain-steps. The rate per core is that of the run of nearest N among
    `rates` (default: `runs` themselves): pricing two rules' grids at the same runs' rates
    makes their ratio that of grain-steps, whatever shared the machine while each ran."""
    rates = rates or runs
    angle_span = max(max(angles) - min(angles), 1.0)
    holdup_span = max(max(holdups) - min(holdups), 1.0)
    grains_per_holdup = sum(r.n / r.holdup for r in runs) / len(runs)
    for a in angles:
        for h in holdups:
            def distance(r):
                return math.hypot((r.angle - a) / angle_span, (r.holdup - h) / holdup_span)

            stop_from = min(runs, key=distance)
            n = grains_per_holdup * h
            # Among runs of the same N (a bed at rest and a flow at one holdup run at rates
            # apart), the nearest in (angle, holdup), not the first given.
            rate_from = min(rates, key=lambda r: (abs(math.log(r.n / n)), distance(r)))
            grain_steps = n * stop_from.t_stop / stop_from.dt
            yield stop_from, grain_steps / rate_from.rate_per_thread, grain_steps


def sweep_cost(runs, angles, holdups, rates=None):
    """Core-seconds of the grid from the measured runs (priced at `rates`' runs, see
    grid_points), whether that is a lower bound, and its grain-steps."""
    points = list(grid_points(runs, angles, holdups, rates))
    return (sum(seconds for _, seconds, _ in points),
            any(stop_from.lower_bound for stop_from, _, _ in points),
            sum(steps for _, _, steps in points))


def extrapolate(runs, grid_path, cores):
    grid = read(cd.read_toml, grid_path)
    angles = grid_axis(grid.get("angles_deg"), "angles_deg")
    holdups = grid_axis(grid.get("mass_holdups"), "mass_holdups")
    core_seconds, bound, _ = sweep_cost(runs, angles, holdups)
    at_least = "at least " if bound else ""
    lines = [f"{len(angles) * len(holdups)} points ({grid_path}): {at_least}"
             f"{core_seconds / 3600.0:.0f} core-hours, {at_least}"
             f"{core_seconds / cores / 86400.0:.1f} days on {cores} cores "
             f"(extrapolated from {len(runs)} runs); by the run whose stop they take:"]
    by_run = {}
    for stop_from, seconds, _ in grid_points(runs, angles, holdups):
        count, total = by_run.get(stop_from.name, (0, 0.0))
        by_run[stop_from.name] = (count + 1, total + seconds)
    for name, (count, total) in sorted(by_run.items(), key=lambda item: -item[1][1]):
        lines.append(f"  {name}: {count} points, {total / cores / 86400.0:.1f} days")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", help="run or sweep-point directories")
    ap.add_argument("--grid", help="a sweep file whose grid to extrapolate to")
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--cap", type=float, default=2000.0, help="the stop's cap (run.duration)")
    args = ap.parse_args()
    if args.cores < 1:
        fail("--cores must be at least 1")
    runs = []
    for d in args.runs:
        if not (Path(d) / "summary.json").exists() and (Path(d) / "config.toml").exists():
            print(f"time_to_solution.py: {d} has not finished (no summary.json yet): "
                  "left out", file=sys.stderr)
            continue
        runs.append(measure(d, args.cap))
    if not runs:
        fail("no finished run among those given")
    print(measured_table(runs))
    if args.grid:
        print()
        print(extrapolate(runs, args.grid, args.cores))


if __name__ == "__main__":
    main()
