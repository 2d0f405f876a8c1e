#!/usr/bin/env python3
"""Rheology read off a run's stress fields (docs/rheology.md): mu(I) of the dense bins, the
kinetic-theory pressure of the gas, and the momentum balance across every horizontal plane.

    python3 rheology.py RUN [RUN_B] [--json OUT.json]

With one run directory, its window's means; with two (scripts/stress_window.sh's halves a and
b), their mean with half their difference as the error. Prints the balance and the fits and
writes them as JSON with --json. The report (chuteflow_report.py) draws the same quantities.
"""
import argparse
import json
import math
import sys
import tomllib
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import chuteflow as cd  # noqa: E402

GRAIN_DENSITY = 6.0 / math.pi  # m / D^3
# The bins mu(I) is fitted on: dense ones. Above nu = 0.45 the contacts carry most of the
# pressure and the flow is the dense branch that mu(I) describes (GDR MiDi 2004 collect it
# from nu ~ 0.5 down to its dilute end); below it the kinetic pressure dominates.
DENSE_NU = 0.45
# The bins the kinetic-theory pressure is compared in: the gas, where binary collisions
# carry the pressure (nu below 0.3, with at least cd.MIN_GRAIN_SAMPLES grains seen).
GAS_NU = 0.3
# g0 switches from Carnahan-Starling to Torquato's form (which diverges at random close
# packing) at the freezing fraction.
FREEZING_NU, RANDOM_CLOSE_NU = 0.49, 0.64
# Jop, Forterre & Pouliquen (2006), glass beads: the fit's starting point.
MU_I_START = (0.38, 0.64, 0.28)


def radial_distribution(nu):
    """g0(nu) at contact: Carnahan-Starling below freezing, Torquato (1995) above it."""
    nu = np.asarray(nu, dtype=float)
    cs = (1 - nu / 2) / (1 - nu) ** 3
    frozen = ((1 - FREEZING_NU / 2) / (1 - FREEZING_NU) ** 3
              * (RANDOM_CLOSE_NU - FREEZING_NU) / np.maximum(RANDOM_CLOSE_NU - nu, 1e-9))
    return np.where(nu < FREEZING_NU, cs, frozen)


def kinetic_theory_pressure(nu, T, e):
    """P = rho_p nu T (1 + 2 (1 + e) nu g0(nu)) (mg/D^2 with T in gD)."""
    return GRAIN_DENSITY * nu * T * (1 + 2 * (1 + e) * nu * radial_distribution(nu))


def mu_of_i(I, mu_s, mu_2, I_0):
    return mu_s + (mu_2 - mu_s) / (1 + I_0 / I)


def fit_mu_of_i(I, mu):
    """mu(I) = mu_s + (mu_2 - mu_s) / (1 + I_0 / I) by least squares: parameters, their
    one-sigma errors, and the bins used; None if fewer than 5 bins or no convergence."""
    ok = np.isfinite(I) & np.isfinite(mu) & (I > 0)
    I, mu = I[ok], mu[ok]
    if len(I) < 5:
        return None
    from scipy.optimize import curve_fit
    try:
        p, cov = curve_fit(mu_of_i, I, mu, p0=MU_I_START, maxfev=20000)
    except (RuntimeError, ValueError):
        return None
    err = np.sqrt(np.diag(cov))
    rms = float(np.sqrt(np.mean((mu - mu_of_i(I, *p)) ** 2)))
    # Over a range of I short next to I_0 the law is its linear limit, mu_s + slope I: mu_2
    # and I_0 then run off together, their errors larger than themselves.
    constrained = bool(np.all(np.isfinite(err)) and np.all(err < np.abs(p)))
    return {"mu_s": p[0], "mu_2": p[1], "I_0": p[2], "mu_s_err": err[0], "mu_2_err": err[1],
            "I_0_err": err[2], "bins": int(len(I)), "rms": rms, "constrained": constrained,
            "slope_at_small_I": float((p[1] - p[0]) / p[2]),
            "I_range": [float(I.min()), float(I.max())]}


class Window:
    """One run's window: its maps, wall profile and configuration."""

    def __init__(self, path):
        d = Path(path)
        self.dir = d
        self.maps = cd.grid(cd.read_columns(d / "fields.csv"))
        if "s_zz" not in self.maps.values:
            raise cd.MissingData(f"{d}/fields.csv has no stress columns")
        self.walls = cd.read_columns(d / "wall_profile.csv")
        self.summary = cd.read_json(d / "summary.json")
        try:
            config = cd.read_toml(d / "config.toml")
            self.length = float(config["geometry"]["length"])
            self.restitution = float(config["contact"]["restitution"])
        except (tomllib.TOMLDecodeError, KeyError) as e:
            raise cd.MissingData(f"{d}/config.toml: {e}")
        self.angle = math.radians(self.summary["angle_deg"])
        y, z = self.maps.y, self.maps.z
        self.bin_y = y[1] - y[0] if len(y) > 1 else 2 * y[0]
        self.bin_z = 2 * z[0]
        samples = max(1, self.summary.get("window_samples") or 1)
        self.seen = cd.grain_samples(self.maps["nu"], self.length * self.bin_y * self.bin_z,
                                     samples) >= cd.MIN_GRAIN_SAMPLES

    def balance(self):
        """Per row of bins: the momentum flux across it, summed over the width, against the
        weight above it less what the side walls carry above it (per unit length, mg/D):
        z: sum_y (s_zz + rho nu v_z^2) dy = cos(theta) M(z) + F_walls,z(z);
        x: -sum_y (s_xz + rho nu v_x v_z) dy = sin(theta) M(z) - F_walls,x(z);
        M the mass per unit length above z (from nu), the walls' terms from wall_profile.csv;
        each row's right side the mean of its two faces' (its left side is the mean over
        the row's planes)."""
        m, dy, dz = self.maps, self.bin_y, self.bin_z
        rho = GRAIN_DENSITY * m["nu"]
        flux_z = ((m["s_zz"] + rho * m["vz"] ** 2) * dy).sum(axis=1)
        flux_x = (-(m["s_xz"] + rho * m["vx"] * m["vz"]) * dy).sum(axis=1)
        mass_row = (rho * dy * dz).sum(axis=1)
        rows = len(mass_row)
        wall_z = np.zeros(rows)
        wall_x = np.zeros(rows)
        n = min(rows, len(self.walls["z"]))
        wall_z[:n] = self.walls["walls_fz"][:n] * dz / self.length
        wall_x[:n] = self.walls["walls_fx"][:n] * dz / self.length

        def above(per_row):  # at each row's lower face, then the face mean
            faces = np.append(np.cumsum(per_row[::-1])[::-1], 0.0)
            return 0.5 * (faces[:-1] + faces[1:])

        M = above(mass_row)
        return {"z": m.z, "flux_z": flux_z, "load_z": math.cos(self.angle) * M + above(wall_z),
                "flux_x": flux_x, "load_x": math.sin(self.angle) * M - above(wall_x),
                "weight_z": math.cos(self.angle) * M}

    def dense_mu_i(self):
        m = self.maps
        dense = (m["nu"] >= DENSE_NU) & self.seen
        return m["inertial_number"][dense], m["mu_eff"][dense]

    def kinetic_ratio(self):
        """P / P_kinetic-theory in the gas bins (NaN elsewhere)."""
        m = self.maps
        gas = (m["nu"] < GAS_NU) & (m["nu"] > 0) & self.seen
        kt = kinetic_theory_pressure(m["nu"], m["T"], self.restitution)
        return np.where(gas & (kt > 0), m["pressure"] / np.where(kt > 0, kt, 1), np.nan)


def combine(a, b):
    """Mean of two windows' arrays and half their difference (the error of the mean)."""
    n = min(len(a), len(b))
    return 0.5 * (a[:n] + b[:n]), 0.5 * np.abs(a[:n] - b[:n])


def measure(paths):
    windows = [Window(p) for p in paths]
    balances = [w.balance() for w in windows]
    out = {"runs": [str(p) for p in paths], "angle_deg": windows[0].summary["angle_deg"],
           "mass_holdup": windows[0].summary["mass_holdup"]}
    rows = {}
    for key in ("flux_z", "load_z", "flux_x", "load_x", "weight_z"):
        if len(balances) == 2:
            mean, err = combine(balances[0][key], balances[1][key])
        else:
            mean, err = balances[0][key], np.full(len(balances[0][key]), np.nan)
        rows[key], rows[key + "_err"] = mean, err
    n = len(rows["flux_z"])
    rows["z"] = balances[0]["z"][:n]
    out["balance"] = {k: [float(x) for x in v] for k, v in rows.items()}
    # Where the flow carries weight: the rows below the height above which 1 % of it lies.
    heavy = rows["weight_z"] > 0.01 * rows["weight_z"][0]
    def worst(flux, load, err):
        dev = np.abs(flux - load)[heavy]
        scale = np.abs(load)[heavy].max()
        sig = np.where(np.isfinite(err[heavy]) & (err[heavy] > 0), dev / err[heavy], np.nan)
        return {"max_abs_deviation": float(dev.max()), "relative_to_base_load":
                float(dev.max() / scale),
                "max_sigma": float(np.nanmax(sig)) if np.isfinite(sig).any() else None,
                "rows": int(heavy.sum())}
    out["balance_z"] = worst(rows["flux_z"], rows["load_z"], np.hypot(rows["flux_z_err"],
                                                                       rows["load_z_err"]))
    out["balance_x"] = worst(rows["flux_x"], rows["load_x"], np.hypot(rows["flux_x_err"],
                                                                       rows["load_x_err"]))
    # The base: the mean base force per unit length (timeseries, the window) against the
    # balance's load at z = 0.
    base = []
    for w in windows:
        ts = cd.read_columns(w.dir / "timeseries.csv")
        lo, hi = w.summary["window_start"], w.summary["window_end"]
        sel = (ts["t"] >= lo) & (ts["t"] <= hi)
        base.append((float(np.mean(ts["base_fx"][sel])) / w.length,
                     float(np.mean(ts["base_fz"][sel])) / w.length))
    out["base_shear_per_length"] = float(np.mean([b[0] for b in base]))
    out["base_normal_per_length"] = float(np.mean([-b[1] for b in base]))
    # The stress's own account of the base: the first two rows' fluxes (means over their
    # planes) extrapolated linearly to z = 0.
    out["base_shear_from_stress"] = float(1.5 * rows["flux_x"][0] - 0.5 * rows["flux_x"][1])
    out["base_normal_from_stress"] = float(1.5 * rows["flux_z"][0] - 0.5 * rows["flux_z"][1])
    # With two windows the fit is on their mean (bins paired by position, where both windows
    # hold the same dense bins), else on all their bins.
    pairs = [w.dense_mu_i() for w in windows]
    if len(pairs) == 2 and len(pairs[0][0]) == len(pairs[1][0]):
        I, mu = 0.5 * (pairs[0][0] + pairs[1][0]), 0.5 * (pairs[0][1] + pairs[1][1])
    else:
        I = np.concatenate([p[0] for p in pairs])
        mu = np.concatenate([p[1] for p in pairs])
    out["mu_of_I"] = fit_mu_of_i(np.asarray(I), np.asarray(mu))
    ratios = np.concatenate([w.kinetic_ratio().ravel() for w in windows])
    ratios = ratios[np.isfinite(ratios)]
    out["kinetic_theory_ratio"] = ({"median": float(np.median(ratios)),
                                    "p10": float(np.percentile(ratios, 10)),
                                    "p90": float(np.percentile(ratios, 90)),
                                    "bins": int(len(ratios))} if len(ratios) else None)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", type=Path)
    ap.add_argument("--json", type=Path)
    args = ap.parse_args()
    if len(args.runs) > 2:
        ap.error("one run, or the two halves of a window")
    try:
        out = measure(args.runs)
    except cd.MissingData as e:
        print(f"rheology: error: {e}", file=sys.stderr)
        return 2
    text = json.dumps(out, indent=1)
    if args.json:
        args.json.write_text(text + "\n")
    b = out["balance"]
    print(f"theta = {out['angle_deg']} deg, H = {out['mass_holdup']:.3g}")
    print("   z    sum s_zz+   load_z  (err)   |  -sum s_xz-   load_x  (err)")
    for k in range(0, len(b["z"])):
        if b["weight_z"][k] < 0.01 * b["weight_z"][0]:
            break
        print(f"{b['z'][k]:5.1f} {b['flux_z'][k]:10.3f} {b['load_z'][k]:9.3f} "
              f"({b['flux_z_err'][k]:.2g})  | {b['flux_x'][k]:10.3f} {b['load_x'][k]:9.3f} "
              f"({b['flux_x_err'][k]:.2g})")
    print(json.dumps({k: out[k] for k in ("balance_z", "balance_x", "base_shear_per_length",
                                          "base_shear_from_stress", "base_normal_per_length",
                                          "base_normal_from_stress", "mu_of_I",
                                          "kinetic_theory_ratio")}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
