#!/usr/bin/env python3
"""Figures of the phase-diagram bands (validation/bands, as python/bands_collect.py writes it).

    python3 python/bands_report.py BANDS_DIR OUT_DIR

Per holdup, `band_H<H>.png`: the regime against theta, each point's (y, z) maps of the volume
fraction nu and of the transverse velocity v_y averaged over its window (the paper's Fig. 5
panels), a descending chain's points in a row of their own. Then, over both holdups, the sweep
figures of chuteflow_report.py from the bands' phase_diagram.csv and scaling.json: mu_b and
mu_w against theta (Fig. 2a), the wall weight ratio (Fig. 4), C_M against tan(theta) with the
common-slope fit over the supported points (Fig. 2b), V_L / H^(1/4) against sin(theta) with
the paper's line (Fig. 7b), and the regime map.
"""
import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import chuteflow as cd  # noqa: E402
import chuteflow_report as cr  # noqa: E402


def band_points(bands, holdup):
    """(angle, dir, descending) of the holdup's points, by angle."""
    out = []
    for d in sorted((bands / f"H{holdup:g}").glob("theta*")):
        name = d.name[len("theta"):]
        down = name.endswith("_down")
        out.append((float(name.removesuffix("_down")), d, down))
    return sorted(out)


def band_figure(bands, holdup, out, figures):
    points = band_points(bands, holdup)
    rows = [[p for p in points if not p[2]], [p for p in points if p[2]]]
    rows = [r for r in rows if r]
    columns = max(len(r) for r in rows)
    fig, axes = plt.subplots(2 * len(rows), columns, figsize=(2.2 * columns, 2.6 * len(rows)),
                             squeeze=False, sharex=True)
    for ax in axes.flat:
        ax.set_visible(False)
    for k, row in enumerate(rows):
        for j, (angle, d, down) in enumerate(row):
            run = cd.load_run(d)
            m = run.fields
            top = cr.flow_top(m.z, m["nu"].sum(axis=1))
            extent = [m.y[0] - 0.5 * (m.y[1] - m.y[0]), m.y[-1] + 0.5 * (m.y[1] - m.y[0]),
                      0, m.z[-1] + 0.5 * (m.z[1] - m.z[0])]
            regime = run.summary.get("regime") or "?"
            # v_y only where the bin held enough grains over the window (as the run report).
            cell = cr.run_length(d) * (m.y[1] - m.y[0]) * (m.z[1] - m.z[0])
            seen = cr.grain_samples(m["nu"], cell, run.summary["window_samples"])
            for i, (name, cmap, lim) in enumerate([("nu", "viridis", (0, 0.65)),
                                                   ("vy", "RdBu_r", None)]):
                ax = axes[2 * k + i][j]
                ax.set_visible(True)
                values = m[name] if name == "nu" else cr.masked(m[name], seen)
                if lim is None:
                    v = np.nanmax(np.abs(values[m.z <= top])) or 1.0
                    lim = (-v, v)
                ax.imshow(values, origin="lower", extent=extent, aspect="auto", cmap=cmap,
                          vmin=lim[0], vmax=lim[1])
                ax.set_ylim(0, top)
                ax.tick_params(labelsize=6)
                if i == 0:
                    ax.set_title(f"{angle:g}°{' ↓' if down else ''}  {regime}", fontsize=9,
                                 color=cr.REGIME_COLOURS.get(regime, "black"))
                if j == 0:
                    ax.set_ylabel(f"{'ν' if i == 0 else 'v_y'}   z [D]", fontsize=8)
    fig.suptitle(f"H̃ = {holdup:g}: regimes and (y, z) maps of ν (0-0.65) and v_y "
                 "(±max, red +) over each point's window", fontsize=10, y=1.0 + 0.08 / len(rows))
    cr.save(fig, out, f"band_H{holdup:g}.png", figures)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("bands", type=Path)
    ap.add_argument("out", type=Path)
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    figures = []
    try:
        holdups = sorted(float(d.name[1:]) for d in args.bands.glob("H*") if d.is_dir())
        if not holdups:
            raise cd.MissingData(f"{args.bands}: no H<holdup>/ folder")
        for h in holdups:
            band_figure(args.bands, h, args.out, figures)
        more, _, _ = cr.sweep_figures(args.bands, args.out)
        figures += more
    except cd.MissingData as e:
        print(f"bands_report.py: error: {e}", file=sys.stderr)
        return 2
    for f in figures:
        print(f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
