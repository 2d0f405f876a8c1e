#!/usr/bin/env python3
"""Runs of one point side by side (docs/validation.md, issue 15's section 3): a Markdown
table of their summaries, V(t) at given times, and optionally each run's drift.

    python3 python/compare_runs.py [--at T,T,...] [--drift-tau SUMMARY.json] DIR=LABEL ...

--at: V(t) (vx_mean at the sample nearest each time) of every run, for runs from rest that
should follow the same saturation; --drift-tau: the speed's slope over each run and where a
run relaxes to with that summary's tau (for runs of an already developed state).
"""
import argparse
import math
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import chuteflow as cd  # noqa: E402

ROWS = [  # (label, key, error key or None, format)
    ("regime", "regime", None, "{}"),
    ("core ν (max)", "nu_core_max", None, "{:.3f}"),
    ("core altitude z_core (D)", "z_core", None, "{:.1f}"),
    ("basal ν (min)", "nu_basal_min", None, "{:.3f}"),
    ("gas at the walls ν", "regime_wall_nu", None, "{:.3f}"),
    ("wall-weight ratio", "wall_weight_ratio", "wall_weight_ratio_err", "{:.4f}"),
    ("μ_b", "mu_b", "mu_b_err", "{:.4f}"),
    ("μ_w", "mu_w", "mu_w_err", "{:.4f}"),
    ("C_M (D)", "com_z", "com_z_err", "{:.2f}"),
    ("median altitude (D)", "median_z", "median_z_err", "{:.2f}"),
    ("mean velocity v_x (√(gD))", "vx_mean", "vx_mean_err", "{:.3f}"),
]
SATURATION = [("V_L (√(gD))", "V_L", "V_L_err", "{:.2f}"), ("τ (√(D/g))", "tau", "tau_err", "{:.1f}"),
              ("window", "window_start", None, "{:g}"), ("steady", "steady", None, "{}"),
              ("steady_seen_at", "steady_seen_at", None, "{:g}")]


def cell(summary, key, err, fmt):
    value = summary.get(key)
    if value is None:
        return "—"
    text = fmt.format(value)
    if err and summary.get(err) is not None:
        text += " ± " + fmt.format(summary[err])
    return text


def series(directory):
    columns = cd.read_columns(directory / "timeseries.csv")
    return list(columns["t"]), list(columns["vx_mean"])


def drift(t, v, blocks=10):
    """vx_mean's slope over the run (√(gD) per √(D/g)), fitted to `blocks` block means (a
    block of 10 √(D/g) is longer than the speed's correlation time), with its standard
    error; t, v: the run's series."""
    size = len(t) // blocks
    bt = [sum(t[k * size:(k + 1) * size]) / size for k in range(blocks)]
    bv = [sum(v[k * size:(k + 1) * size]) / size for k in range(blocks)]
    mt, mv = sum(bt) / blocks, sum(bv) / blocks
    sxx = sum((a - mt) ** 2 for a in bt)
    slope = sum((a - mt) * (b - mv) for a, b in zip(bt, bv)) / sxx
    residual = sum((b - mv - slope * (a - mt)) ** 2 for a, b in zip(bt, bv))
    return slope, math.sqrt(residual / (blocks - 2) / sxx)


def velocity_at(t, v, time):
    k = min(range(len(t)), key=lambda i: abs(t[i] - time))
    return v[k] if abs(t[k] - time) <= 1.0 else None


def table(runs, at=(), drift_tau=None, rows=ROWS + SATURATION):
    """runs: [(label, directory)]; prints the table."""
    dirs = [pathlib.Path(d) for _, d in runs]
    summaries = [cd.read_json(d / "summary.json") for d in dirs]
    speeds = [series(d) for d in dirs] if at or drift_tau else []
    print("| quantity | " + " | ".join(label for label, _ in runs) + " |")
    print("|---" * (len(runs) + 1) + "|")
    for label, key, err, fmt in rows:
        print(f"| {label} | " + " | ".join(cell(s, key, err, fmt) for s in summaries) + " |")
    for time in at:
        values = [velocity_at(t, v, time) for t, v in speeds]
        print(f"| V(t = {time:g}) | " +
              " | ".join("—" if v is None else f"{v:.2f}" for v in values) + " |")
    if drift_tau is None:
        return
    # A state that is not the new numerics' steady state relaxes towards it with the flow's
    # saturation time (tau of the validation point): V_inf ~ vx_mean + slope * tau.
    tau = cd.read_json(drift_tau)["tau"]
    slopes = [drift(t, v) for t, v in speeds]
    print("| v_x drift (√(gD) per √(D/g)) | " +
          " | ".join(f"{a:.4f} ± {e:.4f}" for a, e in slopes) + " |")
    print(f"| v_x it tends to, v_x + drift × τ (τ = {tau:.0f}) | " +
          " | ".join(f"{s['vx_mean'] + a * tau:.2f} ± {e * tau:.2f}"
                     for s, (a, e) in zip(summaries, slopes)) + " |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--at", default="", help="times for V(t), comma separated")
    parser.add_argument("--drift-tau", help="summary.json whose tau the drifts relax with")
    parser.add_argument("runs", nargs="+", help="DIR=LABEL")
    a = parser.parse_args()
    runs = [(r.split("=", 1)[1] if "=" in r else r, r.split("=", 1)[0]) for r in a.runs]
    at = [float(x) for x in a.at.split(",") if x]
    table(runs, at, a.drift_tau)


if __name__ == "__main__":
    main()
