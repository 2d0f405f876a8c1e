#!/usr/bin/env python3
"""The paper's figures from the validation set (validation/theta<θ>_H<H̃>/).

    python3 python/validation_report.py [validation] [--out validation/report]

Draws, from each point's committed files (summary.json, timeseries.csv, profile.csv,
fields.csv, fields_final.csv):
  profiles.png     Fig. 2: ν(z) and v_x(z) at the channel centre, C_M (triangle) and the
                   median (circle) marked
  velocity.png     Fig. 7a: V(t) of each point with its fitted saturation
  variants.png     V(t) of each variant of a point (a directory <name>_theta<θ>_H<H̃> with a
                   time series, e.g. initial_state_theta33_H5: another start) against the
                   point's own, and their difference at the samples both have
  temperature.png  Fig. 3: the T map of (33°, 5) (bins with too few grains masked)
  centre_of_mass.png  Fig. 2b and 4b: C_M and the core's altitude against tan θ, one series
                   per holdup, with the paper's slope a = 54.6 D drawn through each holdup's
                   supported points (a reference line, not a fit)
  maps_<point>.png Fig. 5's panels: window-mean ν and v_y, and ν at the run's last sample
"""
import argparse
import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import chuteflow as cd  # noqa: E402
import chuteflow_report as cr  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# The paper's C_M = a tan(theta) + b(H): a = 54.6 D for every holdup (section 3).
PAPER_COM_SLOPE = 54.6


def load(d):
    s = cd.read_json(d / "summary.json")
    fields = cr.read_columns(d / "fields.csv")
    ys, zs, g = cr.grid(fields)
    length, samples = cr.run_length(d), max(1, s.get("window_samples") or 1)
    bin_y, bin_z = ys[1] - ys[0], 2 * zs[0]
    p = {"dir": d, "summary": s, "ts": cr.read_columns(d / "timeseries.csv"),
         "profile": cr.read_columns(d / "profile.csv"), "ys": ys, "zs": zs, "g": g,
         "seen": cr.grain_samples(g["nu"], length * bin_y * bin_z, samples),
         "top": cr.flow_top(zs, g["nu"].sum(axis=1))}
    final = d / "fields_final.csv"
    p["final"] = cr.grid(cr.read_columns(final))[2]["nu"] if final.exists() else None
    return p


def label(p):
    s = p["summary"]
    return f"θ={s['angle_deg']:g}°, H̃={s['mass_holdup']:.3g} ({s.get('regime')})"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("validation", type=Path, nargs="?", default=Path("validation"))
    ap.add_argument("--out", type=Path)
    args = ap.parse_args()
    out = args.out or args.validation / "report"
    try:
        points = [load(d) for d in sorted(args.validation.glob("theta*_H*")) if d.is_dir()]
        if not points:
            raise cr.MissingData(f"{args.validation} holds no theta*_H* point")
    except cr.MissingData as e:
        print(f"validation_report: error: {e}", file=sys.stderr)
        return 2
    out.mkdir(parents=True, exist_ok=True)
    figures = []

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 5), sharey=True)
    top = max(p["top"] for p in points)
    for p in points:
        pr, s = p["profile"], p["summary"]
        seen = cr.grain_samples(pr["nu"], cr.run_length(p["dir"]) * 10.0 * 2 * pr["z"][0],
                                max(1, s.get("window_samples") or 1))
        line, = a1.plot(pr["nu"], pr["z"], lw=1.2, label=label(p))
        a2.plot(cr.masked(pr["vx"], seen), pr["z"], lw=1.2, color=line.get_color())
        for ax, key in [(a1, "nu"), (a2, "vx")]:
            for name, marker in [("com_z", "^"), ("median_z", "o")]:
                z = s.get(name)
                if z is not None:
                    x = np.interp(z, pr["z"], np.nan_to_num(pr[key]))
                    ax.plot([x], [z], marker, color=line.get_color(), ms=7)
    a1.set_xlabel("ν")
    a2.set_xlabel("v_x  [√(gD)]")
    a1.set_ylabel("z  [D]")
    a1.set_ylim(0, top)
    a1.legend(fontsize=8)
    fig.suptitle("centre profiles (|y − W/2| ≤ 5); ▲ centre of mass, ● median")
    cr.save(fig, out, "profiles.png", figures)

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for p in points:
        t, v, s = p["ts"]["t"], p["ts"]["vx_mean"], p["summary"]
        line, = ax.plot(t, v, lw=1, label=label(p))
        if s.get("fit_converged"):
            ax.plot(t, s["V_L"] - (s["V_L"] - s["V_0"]) * np.exp(-t / s["tau"]), "--",
                    color=line.get_color(), lw=0.8)
    ax.set_xlabel("t  [√(D/g)]")
    ax.set_ylabel("V  [√(gD)]")
    ax.legend(fontsize=8)
    ax.set_title("V(t) and its fitted saturation (dashed)")
    cr.save(fig, out, "velocity.png", figures)

    by_name = {p["dir"].name: p for p in points}
    variants = []
    for d in sorted(args.validation.iterdir()):
        m = re.fullmatch(r".+_(theta[^_]+_H[^_]+)", d.name)
        # (a directory of several runs of a point, as numerics_theta33_H5, is no variant)
        if m and m.group(1) in by_name and (d / "timeseries.csv").is_file():
            variants.append((d, by_name[m.group(1)]))
    if variants:
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True,
                                     gridspec_kw={"height_ratios": [2, 1]})
        for d, point in variants:
            ts = cr.read_columns(d / "timeseries.csv")
            t0, v0 = point["ts"]["t"], point["ts"]["vx_mean"]
            line, = a1.plot(t0, v0, lw=1, label=f"{label(point)}, {point['dir'].name}")
            a1.plot(ts["t"], ts["vx_mean"], "--", lw=1, color=line.get_color(), label=d.name)
            both = np.isin(np.round(ts["t"], 6), np.round(t0, 6))
            a2.plot(ts["t"][both], ts["vx_mean"][both] - np.interp(ts["t"][both], t0, v0),
                    lw=0.8, color=line.get_color(), label=f"{d.name} − {point['dir'].name}")
        a2.axhline(0, color="k", lw=0.5)
        a2.legend(fontsize=8)
        a1.set_ylabel("V  [√(gD)]")
        a2.set_ylabel("difference  [√(gD)]")
        a2.set_xlabel("t  [√(D/g)]")
        a1.legend(fontsize=8)
        a1.set_title("a point and its variants (another start)")
        cr.save(fig, out, "variants.png", figures)

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5), sharex=True)
    holdups = sorted({round(p["summary"]["mass_holdup"]) for p in points})
    for h in holdups:
        series = sorted((p["summary"] for p in points
                         if round(p["summary"]["mass_holdup"]) == h), key=lambda s: s["angle_deg"])
        tan = np.tan(np.radians([s["angle_deg"] for s in series]))
        sup = np.array([s.get("regime") in ("C", "A") for s in series])
        com = np.array([s["com_z"] for s in series])
        err = np.array([s.get("com_z_err") or 0.0 for s in series])
        core = np.array([s.get("z_core") if s.get("dense_core") else np.nan for s in series],
                        dtype=float)
        line = a1.errorbar(tan, com, err, ls="-", lw=0.8, marker="o", mfc="none",
                           label=f"H̃ = {h}")[0]
        a1.plot(tan[sup], com[sup], "o", color=line.get_color())
        a2.plot(tan, core, "-", lw=0.8, color=line.get_color())
        a2.plot(tan[sup], core[sup], "o", color=line.get_color(), label=f"H̃ = {h}")
        a2.plot(tan[~sup], core[~sup], "o", mfc="none", color=line.get_color())
        if sup.any():
            x = np.array([tan[sup].min() - 0.05, tan[sup].max() + 0.05])
            a1.plot(x, com[sup].mean() + PAPER_COM_SLOPE * (x - tan[sup].mean()), "--",
                    color=line.get_color(), lw=0.8)
    a1.plot([], [], "k--", lw=0.8, label=f"slope {PAPER_COM_SLOPE:g} D (the paper's a)")
    a1.set_xlabel("tan θ")
    a2.set_xlabel("tan θ")
    a1.set_ylabel("C_M  [D]")
    a2.set_ylabel("core altitude: z of the centre profile's ν maximum  [D]")
    a2.set_ylim(0, 1.25 * a2.get_ylim()[1])
    a1.legend(fontsize=8)
    a2.legend(fontsize=8)
    fig.suptitle("centre of mass and core altitude (filled: supported, C or A)")
    cr.save(fig, out, "centre_of_mass.png", figures)

    for p in points:
        s, ys, zs, g = p["summary"], p["ys"], p["zs"], p["g"]
        name = p["dir"].name
        if s["angle_deg"] == 33 and abs(s["mass_holdup"] - 5) < 0.01:
            fig, ax = plt.subplots(figsize=(9, 3.5))
            mesh = ax.pcolormesh(ys, zs, cr.masked(g["T"], p["seen"]), shading="nearest",
                                 cmap="inferno")
            fig.colorbar(mesh, ax=ax, label="T  [gD]")
            ax.set_ylim(0, p["top"])
            ax.set_xlabel("y  [D]")
            ax.set_ylabel("z  [D]")
            ax.set_title(f"granular temperature, {label(p)}")
            cr.save(fig, out, "temperature.png", figures)
        panels = [(g["nu"], "ν (window mean)", "viridis"),
                  (cr.masked(g["vy"], p["seen"]), "v_y  [√(gD)] (window mean)", "RdBu_r")]
        if p["final"] is not None:
            last = np.zeros_like(g["nu"])
            nz = min(len(zs), p["final"].shape[0])
            last[:nz] = p["final"][:nz]
            panels.append((last, f"ν at t = {s['window_end']:.4g}", "viridis"))
        fig, axes = plt.subplots(len(panels), 1, figsize=(9, 2.5 * len(panels)), sharex=True)
        for ax, (values, lab, cmap) in zip(axes, panels):
            kw = {}
            if cmap == "RdBu_r":
                lim = np.nanmax(np.abs(values)) if np.isfinite(values).any() else 1
                kw = {"vmin": -lim, "vmax": lim}
            mesh = ax.pcolormesh(ys, zs, values, shading="nearest", cmap=cmap, **kw)
            fig.colorbar(mesh, ax=ax, label=lab)
            ax.set_ylim(0, p["top"])
            ax.set_ylabel("z  [D]")
        axes[-1].set_xlabel("y  [D]")
        fig.suptitle(label(p))
        cr.save(fig, out, f"maps_{name}.png", figures)
    for f in figures:
        print(f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
