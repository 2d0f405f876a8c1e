#!/usr/bin/env python3
"""The numerics check of docs/validation.md (issue 15, section 3): one (33 deg, 5) state run
with the default numerics, dt/2 and k_n = 1e6; a Markdown table of their summaries.

    python3 python/numerics_table.py validation/numerics_theta33_H5
"""
import csv
import json
import math
import pathlib
import sys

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


def cell(summary, key, err, fmt):
    value = summary.get(key)
    if value is None:
        return "—"
    text = fmt.format(value)
    if err and summary.get(err) is not None:
        text += " ± " + fmt.format(summary[err])
    return text


def drift(directory, blocks=10):
    """vx_mean's slope over the run (√(gD) per √(D/g)), fitted to `blocks` block means (a
    block of 10 √(D/g) is longer than the speed's correlation time), with its standard
    error."""
    rows = list(csv.DictReader(open(directory / "timeseries.csv")))
    t = [float(r["t"]) for r in rows]
    v = [float(r["vx_mean"]) for r in rows]
    size = len(t) // blocks
    bt = [sum(t[k * size:(k + 1) * size]) / size for k in range(blocks)]
    bv = [sum(v[k * size:(k + 1) * size]) / size for k in range(blocks)]
    mt, mv = sum(bt) / blocks, sum(bv) / blocks
    sxx = sum((a - mt) ** 2 for a in bt)
    slope = sum((a - mt) * (b - mv) for a, b in zip(bt, bv)) / sxx
    residual = sum((b - mv - slope * (a - mt)) ** 2 for a, b in zip(bt, bv))
    return slope, math.sqrt(residual / (blocks - 2) / sxx)


def main(root):
    runs = [("default (dt 9.93e-5, k_n 2e5)", "baseline"), ("dt / 2", "dt_half"),
            ("k_n = 1e6 (dt 4.44e-5)", "kn1e6")]
    summaries = [json.loads((pathlib.Path(root) / d / "summary.json").read_text())
                 for _, d in runs]
    print("| quantity | " + " | ".join(label for label, _ in runs) + " |")
    print("|---" * (len(runs) + 1) + "|")
    for label, key, err, fmt in ROWS:
        print(f"| {label} | " + " | ".join(cell(s, key, err, fmt) for s in summaries) + " |")
    # A state that is not the new numerics' steady state relaxes towards it with the flow's
    # saturation time (tau of the validation point): V_inf ~ vx_mean + slope * tau.
    tau = json.loads(pathlib.Path("validation/theta33_H5/summary.json").read_text())["tau"]
    slopes = [drift(pathlib.Path(root) / d) for _, d in runs]
    print("| v_x drift (√(gD) per √(D/g)) | " +
          " | ".join(f"{a:.4f} ± {e:.4f}" for a, e in slopes) + " |")
    print(f"| v_x it tends to, v_x + drift × τ (τ = {tau:.0f}) | " +
          " | ".join(f"{s['vx_mean'] + a * tau:.2f} ± {e * tau:.2f}"
                     for s, (a, e) in zip(summaries, slopes)) + " |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "validation/numerics_theta33_H5")
