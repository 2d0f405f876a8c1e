#!/usr/bin/env python3
"""Figures of a chuteflow run or sweep, and one self-contained report.html.

    python3 chuteflow_report.py DIR [--out DIR/report]

Called by `chuteflow report DIR`. A run directory (summary.json, timeseries.csv,
profile.csv, fields.csv) gives the paper's Fig. 2, 3 and 5 style figures: V(t) with its
fitted saturation, the kinetic energy, vertical profiles of nu, v_x and T with the centre
of mass and the median marked, (y, z) maps of nu and T, and the secondary flow (v_y, v_z);
with the stress columns, maps of P, mu_eff and I, mu(I) with its fit, the kinetic-theory
pressure ratio of the gas and the momentum balance (python/rheology.py).
A sweep directory (phase_diagram.csv, scaling.json) gives the phase diagram with regime
labels (Fig. 5), mu_b and mu_w against theta (Fig. 4a), C_M against tan(theta) with its fit
(Fig. 4b), the wall weight ratio (Fig. 6) and the scaling collapse V_L / H^(1/4) against
sin(theta) (Fig. 7b). Exit status 2 with one line on stderr when data is missing.
"""
import argparse
import base64
import html
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import chuteflow as cd  # noqa: E402
import rheology as rh  # noqa: E402

REGIME_COLOURS = {"U": "tab:gray", "R": "tab:blue", "S": "tab:purple", "C": "tab:red",
                  "A": "tab:orange", "B": "tab:green", "G": "tab:cyan", "rest": "black"}

# The paper's velocity law V_L / H^(1/4) = A sin(theta) + B (Brodu et al. 2015, Fig. 7b).
PAPER_VELOCITY_LAW = (122.0, -37.0)

# The maps span the height below which this fraction of the mass lies (then 3 D more): the
# flow and the base of its atmosphere, not the few grains highest in it (at (33 deg, 5) 5 %
# of the mass lies above z = 38, and grains reach z = 150).
MASS_FRACTION_SHOWN = 0.95


MissingData, need, read_columns = cd.MissingData, cd.need, cd.read_columns
MIN_GRAIN_SAMPLES, grain_samples = cd.MIN_GRAIN_SAMPLES, cd.grain_samples


def save(fig, out, name, figures):
    path = out / name
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    figures.append(path)


def grid(fields):
    """(ys, zs, {name: array[iz, iy]}) of fields.csv's columns."""
    m = cd.grid(fields)
    return m.y, m.z, m.values


def run_length(d):
    """The channel's periodic length L, from the run's config.toml."""
    return float(cd.read_toml(d / "config.toml")["geometry"]["length"])


def flow_top(zs, nu_by_z):
    """The height below which MASS_FRACTION_SHOWN of the mass lies, plus 3 D."""
    mass = np.cumsum(nu_by_z)
    if mass[-1] <= 0:
        return zs[-1]
    return min(zs[-1], zs[np.searchsorted(mass, MASS_FRACTION_SHOWN * mass[-1])] + 3.0)


def masked(values, seen):
    return np.where(seen >= MIN_GRAIN_SAMPLES, values, np.nan)


# ---------------------------------------------------------------- one run

def run_figures(d, out):
    summary = cd.read_json(d / "summary.json")
    ts = read_columns(d / "timeseries.csv")
    profile = read_columns(d / "profile.csv")
    fields = read_columns(d / "fields.csv")
    figures = []

    t, v = ts["t"], ts["vx_mean"]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(t, v, lw=1, label="V(t) = <v_x>")
    if summary.get("fit_converged") and summary.get("V_L") is not None:
        vl, v0, tau = summary["V_L"], summary["V_0"], summary["tau"]
        ax.plot(t, vl - (vl - v0) * np.exp(-t / tau), "k--", lw=1,
                label=f"fit: V_L = {vl:.3g} ± {summary['V_L_err']:.2g}, τ = {tau:.3g}")
    # The averaging window, and with run.stop_when_known where saturation was seen and why
    # the run stopped.
    ax.axvspan(summary["window_start"], summary["window_end"], color="tab:green", alpha=0.1,
               label=f"window {summary['window_start']:g}–{summary['window_end']:g}"
               + (f" (stop: {summary['stop']})" if summary.get("stop") else ""))
    seen = summary.get("stop_saturation_seen_at", summary.get("stop_saturated_at"))
    if seen is not None:
        ax.axvline(seen, color="tab:green", lw=1, ls=":", label=f"saturated at {seen:g}")
    ax.set_xlabel("t  [√(D/g)]")
    ax.set_ylabel("V  [√(gD)]")
    ax.set_title(f"θ = {summary['angle_deg']}°, H̃ = {summary['mass_holdup']:.3g}, "
                 f"N = {summary['N']}")
    ax.legend(fontsize=8)
    save(fig, out, "velocity.png", figures)

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(t, ts["kinetic_energy"], lw=1)
    ax.set_xlabel("t  [√(D/g)]")
    ax.set_ylabel("kinetic energy  [mgD]")
    save(fig, out, "kinetic_energy.png", figures)

    # The lateral position: the dense core's own (core_y, where the run recorded it) and the
    # whole mass's, which the gas dilutes (docs/regimes.md, asymmetry).
    fig, ax = plt.subplots(figsize=(6, 4))
    if "core_y" in ts:
        ax.plot(t, ts["core_y"], lw=1, label="core_y (the dense core)")
    ax.plot(t, ts["com_y"], lw=1, label="com_y (the whole mass)")
    ax.axvspan(summary["window_start"], summary["window_end"], color="tab:green", alpha=0.1)
    ax.set_xlabel("t  [√(D/g)]")
    ax.set_ylabel("y  [D]")
    if summary.get("regime_core_swing_period"):
        err = summary.get("regime_core_swing_coherence_err")
        ax.set_title(f"swing over the window: period {summary['regime_core_swing_period']:g}, "
                     f"coherence {summary['regime_core_swing_coherence']:.2f}"
                     + (f" ± {err:.2f} (a return counts above 2 errors)" if err else ""),
                     fontsize=9)
    ax.legend(fontsize=8)
    save(fig, out, "lateral_position.png", figures)

    length, samples = run_length(d), max(1, summary.get("window_samples") or 1)
    ys, zs, g = grid(fields)
    bin_y, bin_z = ys[1] - ys[0] if len(ys) > 1 else 2 * ys[0], 2 * zs[0]
    top = flow_top(zs, g["nu"].sum(axis=1))
    seen = grain_samples(g["nu"], length * bin_y * bin_z, samples)

    z = profile["z"]
    band = 10.0  # |y - W/2| <= 5 (FieldAccumulator::kProfileHalfBand)
    profile_seen = grain_samples(profile["nu"], length * band * (2 * z[0]), samples)
    fig, axes = plt.subplots(1, 3, figsize=(11, 4.5), sharey=True)
    for ax, key, label in zip(axes, ["nu", "vx", "T"], ["ν", "v_x  [√(gD)]", "T  [gD]"]):
        values = profile[key] if key == "nu" else masked(profile[key], profile_seen)
        ax.plot(values, z, lw=1.2)
        ax.set_ylim(0, top)
        for name, style in [("com_z", "r--"), ("median_z", "g:")]:
            if summary.get(name) is not None:
                ax.axhline(summary[name], color=style[0], ls=style[1:], lw=1,
                           label=f"{name} = {summary[name]:.3g}")
        ax.set_xlabel(label)
    axes[0].set_ylabel("z  [D]")
    axes[0].legend(fontsize=8)
    fig.suptitle("centre profiles (|y − W/2| ≤ 5)")
    save(fig, out, "profiles.png", figures)

    # Fig. 3 and Fig. 5's panels: nu and T averaged over x and the window (T masked where
    # the bin held fewer than MIN_GRAIN_SAMPLES grains), and nu at the run's last sample.
    final = d / "fields_final.csv"
    panels = [("nu", g["nu"], "ν (window mean)", "viridis"),
              ("T", masked(g["T"], seen), "T  [gD] (window mean)", "inferno")]
    if final.exists():
        _, _, gf = grid(read_columns(final))
        nz = min(gf["nu"].shape[0], len(zs))
        last = np.zeros_like(g["nu"])
        last[:nz] = gf["nu"][:nz]
        panels.append(("nu_final", last, f"ν at t = {summary.get('window_end', 0):.4g}", "viridis"))
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 2.6 * len(panels)), sharex=True)
    for ax, (key, values, label, cmap) in zip(axes, panels):
        mesh = ax.pcolormesh(ys, zs, values, shading="nearest", cmap=cmap)
        fig.colorbar(mesh, ax=ax, label=label)
        ax.set_ylim(0, top)
        ax.set_ylabel("z  [D]")
    axes[-1].set_xlabel("y  [D]")
    save(fig, out, "maps.png", figures)

    fig, ax = plt.subplots(figsize=(9, 4))
    mesh = ax.pcolormesh(ys, zs, g["nu"], shading="nearest", cmap="Greys")
    fig.colorbar(mesh, ax=ax, label="ν")
    vy = masked(g["vy"], seen)
    vz = masked(g["vz"], seen)
    speed = np.hypot(np.nan_to_num(vy), np.nan_to_num(vz))
    if np.nanmax(speed) > 0:
        ax.streamplot(ys, zs, np.nan_to_num(vy), np.nan_to_num(vz), density=1.2,
                      color=speed, cmap="autumn", linewidth=1)
    ax.set_ylim(0, top)
    ax.set_xlabel("y  [D]")
    ax.set_ylabel("z  [D]")
    ax.set_title(f"secondary flow (v_y, v_z); regime {summary.get('regime')}")
    save(fig, out, "secondary_flow.png", figures)

    frame_figures(d, out, figures, top)
    rheology_figures(d, out, figures, top)

    keys = ["N", "mass_holdup", "angle_deg", "V_L", "V_L_err", "tau", "mu_b", "mu_w", "com_z",
            "median_z", "wall_weight_ratio", "steady", "regime", "regime_ambiguous", "H_C"]
    table = [(k, summary.get(k)) for k in keys if k in summary]
    return figures, table, f"chuteflow run {d.name}"


def rheology_figures(d, out, figures, top):
    """rheology_maps.png: pressure, mu_eff and I over (y, z); mu_of_I.png: mu_eff against I in
    the dense bins with the mu(I) fit; kinetic_theory.png: the measured pressure over the
    kinetic theory's in the gas; stress_balance.png: the momentum flux across each row
    against the weight above it less the walls' share (python/rheology.py). Nothing for a
    fields.csv without the stress columns."""
    try:
        w = rh.Window(d)
    except MissingData:
        return
    m = w.maps
    ys, zs = m.y, m.z
    panels = [("pressure", "P  [mg/D²]", "magma", m["pressure"]),
              ("mu_eff", "μ_eff = |τ| / P", "coolwarm", np.clip(m["mu_eff"], 0, 1.5)),
              ("inertial_number", "log₁₀ I", "viridis",
               np.log10(np.where(m["inertial_number"] > 0, m["inertial_number"], np.nan)))]
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 2.6 * len(panels)), sharex=True)
    for ax, (key, label, cmap, values) in zip(axes, panels):
        mesh = ax.pcolormesh(ys, zs, np.where(w.seen, values, np.nan), shading="nearest",
                             cmap=cmap)
        fig.colorbar(mesh, ax=ax, label=label)
        ax.set_ylim(0, top)
        ax.set_ylabel("z  [D]")
    axes[-1].set_xlabel("y  [D]")
    save(fig, out, "rheology_maps.png", figures)

    I, mu = w.dense_mu_i()
    fit = rh.fit_mu_of_i(I, mu)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.semilogx(I, mu, ".", ms=3, alpha=0.5, label=f"bins with ν ≥ {rh.DENSE_NU}")
    if fit:
        grid_i = np.geomspace(max(fit["I_range"][0], 1e-4), fit["I_range"][1], 100)
        if fit["constrained"]:
            label = (f"μ_s = {fit['mu_s']:.3f} ± {fit['mu_s_err']:.2g}, "
                     f"μ₂ = {fit['mu_2']:.3f} ± {fit['mu_2_err']:.2g}, "
                     f"I₀ = {fit['I_0']:.3g} ± {fit['I_0_err']:.2g}")
        else:  # the range of I too short for the law: its linear limit
            label = (f"μ(I) unconstrained over I = {fit['I_range'][0]:.2g}–"
                     f"{fit['I_range'][1]:.2g}: μ_s = {fit['mu_s']:.3f} ± "
                     f"{fit['mu_s_err']:.2g}, slope {fit['slope_at_small_I']:.3g}")
        ax.semilogx(grid_i, rh.mu_of_i(grid_i, fit["mu_s"], fit["mu_2"], fit["I_0"]), "k-",
                    label=label)
    ax.set_xlabel("I")
    ax.set_ylabel("μ_eff")
    ax.legend(fontsize=7)
    save(fig, out, "mu_of_I.png", figures)

    ratio = w.kinetic_ratio()
    if np.isfinite(ratio).any():
        fig, ax = plt.subplots(figsize=(9, 4))
        mesh = ax.pcolormesh(ys, zs, ratio, shading="nearest", cmap="RdBu_r", vmin=0, vmax=2)
        fig.colorbar(mesh, ax=ax, label="P / P_kinetic theory")
        ax.set_xlabel("y  [D]")
        ax.set_ylabel("z  [D]")
        ax.set_title(f"gas bins (ν < {rh.GAS_NU}), e = {w.restitution:g}")
        save(fig, out, "kinetic_theory.png", figures)

    b = w.balance()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5), sharey=True)
    for ax, flux, load, label in [(axes[0], "flux_z", "load_z", "z"),
                                  (axes[1], "flux_x", "load_x", "x")]:
        ax.plot(b[flux], b["z"], "b-", label=f"momentum flux across z ({label})")
        ax.plot(b[load], b["z"], "k--", label="weight above − walls' share")
        ax.set_xlabel("per unit length  [mg/D]")
        ax.legend(fontsize=7)
    axes[0].set_ylabel("z  [D]")
    axes[0].set_ylim(0, top)
    save(fig, out, "stress_balance.png", figures)


# Frames drawn in the strip of a run's time-resolved maps.
FRAMES_IN_STRIP = 8


def frame_figures(d, out, figures, top):
    """frames.png: a strip of the run's frames (output.frame_interval), nu over v_y, evenly
    spaced over its window; frames.gif: all of them, animated (an A core swinging, rolls
    turning). Nothing without frames.bin."""
    frames = cd.load_frames(d)
    if not frames:
        return
    picked = [frames[round(k * (len(frames) - 1) / max(1, FRAMES_IN_STRIP - 1))]
              for k in range(min(FRAMES_IN_STRIP, len(frames)))]
    vmax = max(float(np.nanmax(np.abs(f.maps["vy"]))) for f in picked) or 1.0

    def extent(m):
        return [0, m.y[-1] + 0.5 * (m.y[1] - m.y[0]) if len(m.y) > 1 else 1, 0,
                m.z[-1] + 0.5 * (m.z[1] - m.z[0]) if len(m.z) > 1 else 1]

    fig, axes = plt.subplots(2, len(picked), figsize=(2.0 * len(picked), 4.2), squeeze=False,
                             sharey=True)
    for j, f in enumerate(picked):
        for i, (name, cmap, lim) in enumerate([("nu", "viridis", (0, 0.65)),
                                               ("vy", "RdBu_r", (-vmax, vmax))]):
            ax = axes[i][j]
            ax.imshow(f.maps[name], origin="lower", extent=extent(f.maps), aspect="auto",
                      cmap=cmap, vmin=lim[0], vmax=lim[1])
            ax.set_ylim(0, top)
            ax.tick_params(labelsize=6)
        axes[0][j].set_title(f"t = {f.time:g}", fontsize=8)
    axes[0][0].set_ylabel("ν   z [D]", fontsize=8)
    axes[1][0].set_ylabel(f"v_y (±{vmax:.2g})   z [D]", fontsize=8)
    fig.suptitle(f"{len(frames)} frames of the x-averaged maps, one sample each", fontsize=9)
    save(fig, out, "frames.png", figures)

    from matplotlib import animation
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.2), sharey=True)
    first = frames[0].maps
    im1 = a1.imshow(first["nu"], origin="lower", extent=extent(first), aspect="auto",
                    cmap="viridis", vmin=0, vmax=0.65)
    im2 = a2.imshow(first["vy"], origin="lower", extent=extent(first), aspect="auto",
                    cmap="RdBu_r", vmin=-vmax, vmax=vmax)
    for ax, name in [(a1, "ν"), (a2, "v_y")]:
        ax.set_ylim(0, top)
        ax.set_xlabel("y  [D]")
        ax.set_title(name)
    a1.set_ylabel("z  [D]")
    label = fig.suptitle("")

    def show(k):
        m = frames[k].maps
        for im, name in [(im1, "nu"), (im2, "vy")]:
            im.set_data(m[name])
            im.set_extent(extent(m))
        label.set_text(f"t = {frames[k].time:g}")
        return im1, im2, label

    anim = animation.FuncAnimation(fig, show, frames=len(frames))
    path = out / "frames.gif"
    anim.save(path, writer=animation.PillowWriter(fps=8), dpi=70)
    plt.close(fig)
    figures.append(path)


# ---------------------------------------------------------------- a sweep

def by_holdup(pd):
    for h in np.unique(pd["mass_holdup"]):
        sel = pd["mass_holdup"] == h
        order = np.argsort(pd["angle_deg"][sel])
        yield h, {k: np.asarray(v)[sel][order] for k, v in pd.items()}


def sweep_figures(d, out):
    pd = read_columns(d / "phase_diagram.csv")
    scaling = cd.read_json(d / "scaling.json")
    figures = []
    theta, holdup = pd["angle_deg"].astype(float), pd["mass_holdup"].astype(float)
    regimes = [str(r) for r in pd["regime"]]

    fig, ax = plt.subplots(figsize=(7, 5))
    for x, y, r, amb in zip(theta, holdup, regimes, pd["regime_ambiguous"]):
        label = r if r in REGIME_COLOURS else "·"
        ax.text(x, y, label + ("?" if amb == 1 else ""), ha="center", va="center",
                fontsize=12, weight="bold", color=REGIME_COLOURS.get(r, "black"))
    ax.set_xlim(theta.min() - 3, theta.max() + 3)
    ax.set_ylim(0, holdup.max() * 1.1 + 0.5)
    ax.set_xlabel("θ  [deg]")
    ax.set_ylabel("H̃")
    ax.set_title("phase diagram (? = ambiguous)")
    save(fig, out, "phase_diagram.png", figures)

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
    for h, p in by_holdup(pd):
        a1.errorbar(p["angle_deg"], p["mu_b"], p["mu_b_err"], marker="o", ms=4, label=f"H̃={h:g}")
        a2.errorbar(p["angle_deg"], p["mu_w"], p["mu_w_err"], marker="s", ms=4, label=f"H̃={h:g}")
    for ax, name in [(a1, "μ_b"), (a2, "μ_w")]:
        ax.axhline(0.596, color="k", ls=":", lw=1, label="μ_m")
        ax.set_xlabel("θ  [deg]")
        ax.set_ylabel(name)
    a1.legend(fontsize=8)
    save(fig, out, "frictions.png", figures)

    fig, ax = plt.subplots(figsize=(6, 4.5))
    supported = np.array([r in ("C", "A") for r in regimes])
    for h, p in by_holdup(pd):
        tan = np.tan(np.radians(p["angle_deg"].astype(float)))
        line, = ax.plot(tan, p["com_z"], "-", lw=0.8, label=f"H̃={h:g}")
        sup = np.array([r in ("C", "A") for r in p["regime"]])
        ax.plot(tan[sup], p["com_z"][sup], "o", color=line.get_color())
        ax.plot(tan[~sup], p["com_z"][~sup], "o", mfc="none", color=line.get_color())
    fit = scaling["centre_of_mass"]
    if fit["converged"]:
        x = np.linspace(0, np.tan(np.radians(theta.max())), 50)
        for k, (name, b) in enumerate(scaling.get("centre_of_mass_intercepts", {}).items()):
            if b["b"] is None:
                continue
            label = (f"a = {fit['a']:.3g} ± {fit['a_err']:.2g} "
                     f"(W/2μ_m = {scaling['W_over_2mu_m']:.3g}), b({name})") if k == 0 else None
            ax.plot(x, fit["a"] * x + b["b"], "k--", lw=1, label=label)
    ax.set_xlabel("tan θ")
    ax.set_ylabel("C_M  [D]")
    ax.set_title(f"centre of mass (filled: supported C/A, {supported.sum()} points)")
    ax.legend(fontsize=8)
    save(fig, out, "centre_of_mass.png", figures)

    fig, ax = plt.subplots(figsize=(6, 4))
    for h, p in by_holdup(pd):
        ax.errorbar(p["angle_deg"], p["wall_weight_ratio"], p["wall_weight_ratio_err"],
                    marker="o", ms=4, label=f"H̃={h:g}")
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xlabel("θ  [deg]")
    ax.set_ylabel("wall weight ratio")
    ax.legend(fontsize=8)
    save(fig, out, "wall_weight_ratio.png", figures)

    fig, ax = plt.subplots(figsize=(6, 4.5))
    for h, p in by_holdup(pd):
        s = np.sin(np.radians(p["angle_deg"].astype(float)))
        ax.plot(s, p["V_L"] / h**0.25, "o", label=f"H̃={h:g}")
    quarter = scaling["velocity_alpha_quarter"]
    if quarter["converged"]:
        x = np.linspace(0, np.sin(np.radians(theta.max())), 50)
        ax.plot(x, quarter["A"] * x + quarter["B"], "k--", lw=1,
                label=f"A = {quarter['A']:.3g}, B = {quarter['B']:.3g}")
    # The paper's law (its Fig. 7b), for comparison.
    x = np.linspace(0, np.sin(np.radians(theta.max())), 50)
    ax.plot(x, PAPER_VELOCITY_LAW[0] * x + PAPER_VELOCITY_LAW[1], ":", color="tab:red", lw=1,
            label="paper: 122 sin θ − 37")
    free = scaling["velocity"]
    if free["converged"]:
        ax.set_title(f"α free: {free['alpha']:.3f} ± {free['alpha_err']:.2g}")
    ax.set_xlabel("sin θ")
    ax.set_ylabel("V_L / H̃^¼")
    ax.legend(fontsize=8)
    save(fig, out, "scaling.png", figures)

    columns = ["angle_deg", "mass_holdup", "N", "V_L", "tau", "mu_b", "mu_w", "com_z",
               "median_z", "wall_weight_ratio", "regime", "steady", "status"]
    rows = list(zip(*[pd[c] for c in columns]))
    return figures, (columns, rows), f"chuteflow sweep {d.name}"


# ---------------------------------------------------------------- html

def fmt(v):
    if isinstance(v, (float, np.floating)):
        return "" if math.isnan(v) else f"{v:.4g}"
    return html.escape(str(v))


def write_html(out, title, figures, table):
    parts = [f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}"
             "</title><style>body{font-family:sans-serif;margin:2em}table{border-collapse:"
             "collapse}td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}"
             "img{max-width:100%;margin:1em 0}</style></head><body>",
             f"<h1>{html.escape(title)}</h1>", "<table>"]
    if isinstance(table, tuple):
        columns, rows = table
        parts.append("<tr>" + "".join(f"<th>{c}</th>" for c in columns) + "</tr>")
        parts += ["<tr>" + "".join(f"<td>{fmt(v)}</td>" for v in r) + "</tr>" for r in rows]
    else:
        parts += [f"<tr><th>{k}</th><td>{fmt(v)}</td></tr>" for k, v in table]
    parts.append("</table>")
    for f in figures:
        data = base64.b64encode(f.read_bytes()).decode()
        mime = "image/gif" if f.suffix == ".gif" else "image/png"
        parts.append(f"<h2>{f.stem}</h2><img alt='{f.stem}' src='data:{mime};base64,{data}'>")
    parts.append("</body></html>\n")
    (out / "report.html").write_text("\n".join(parts))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir", type=Path)
    ap.add_argument("--out", type=Path)
    args = ap.parse_args()
    d = args.dir
    out = args.out or d / "report"
    try:
        if (d / "sweep.toml").exists():
            make = sweep_figures
        elif (d / "summary.json").exists():
            make = run_figures
        else:
            raise MissingData(f"{d} holds neither a run (summary.json) nor a sweep (sweep.toml)")
        out.mkdir(parents=True, exist_ok=True)
        figures, table, title = make(d, out)
    except MissingData as e:
        print(f"chuteflow report: error: {e}", file=sys.stderr)
        return 2
    except (ValueError, KeyError, IndexError) as e:
        # A garbled file (rows that do not form a grid, a missing column): one line, not a
        # traceback.
        print(f"chuteflow report: error: {d}: its files cannot be read as a chuteflow "
              f"{'sweep' if (d / 'sweep.toml').exists() else 'run'} ({type(e).__name__}: {e})",
              file=sys.stderr)
        return 2
    write_html(out, title, figures, table)
    for f in figures + [out / "report.html"]:
        print(f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
