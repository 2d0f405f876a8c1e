#!/usr/bin/env python3
"""The streamwise force balance of the validation points, from their time series.

    python3 python/force_balance.py [validation]

For each committed point (validation/theta<θ>_H<H̃>/), over its averaging window (that of
summary.json's means): the base's and the walls' streamwise forces (what the grains exert on them, from
timeseries.csv) in units of the driving force N m g sin θ (their sum is 1 in a steady flow;
less while the flow accelerates), the base friction μ_b = base_fx / base_fz, and
tan θ (1 − walls' share), the μ_b a base carrying the whole weight and the rest of the
drag would show. Prints docs/validation.md's table, so that no number is typed by hand.
"""
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import chuteflow as cd  # noqa: E402


def grain_mass(d):
    """Mean grain mass (density 6/π, so a unit grain weighs 1): d³ (1 + p²) for diameters
    uniform in [d (1 - p), d (1 + p)]."""
    grains = cd.read_toml(d / "config.toml").get("grains", {})
    diameter, p = grains.get("diameter", 1.0), grains.get("polydispersity", 0.0)
    return diameter ** 3 * (1 + p * p)


def row(d):
    s = cd.read_json(d / "summary.json")
    ts = cd.read_columns(d / "timeseries.csv")
    theta = math.radians(s["angle_deg"])
    sel = (ts["t"] >= s["window_start"]) & (ts["t"] <= s["window_end"])
    drive = s["N"] * grain_mass(d) * math.sin(theta)
    base, walls = ts["base_fx"][sel].mean() / drive, ts["walls_fx"][sel].mean() / drive
    mu_b = abs(ts["base_fx"][sel].mean() / ts["base_fz"][sel].mean())
    return (f"| ({s['angle_deg']:g}°, {s['mass_holdup']:.3g}) | {base:.3f} | {walls:.3f} | "
            f"{base + walls:.3f} | {mu_b:.3f} | {math.tan(theta) * (1 - walls):.3f} |")


def main():
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("validation")
    print("| point | base | walls | sum (1 = steady) | μ_b | tan θ (1 − walls) |")
    print("| --- | --- | --- | --- | --- | --- |")
    points = sorted(root.glob("theta*_H*"), key=lambda d: cd.read_json(
        d / "summary.json")["angle_deg"] if (d / "summary.json").exists() else 0)
    for d in points:
        if (d / "summary.json").exists():
            print(row(d))
    return 0


if __name__ == "__main__":
    sys.exit(main())
