"""The V_L offset's sensitivity table (docs/validation.md): the supported flow (33 deg, 5)
run on from its developed state with one contact-model choice changed per variant
(examples/vl_sensitivity.points), against the control (the same law continued).

    /usr/bin/python3 python/vl_sensitivity.py runs/vl_sensitivity [--out TABLE.json]

For each finished variant: the window's mean speed <v_x> with its batch-means error
(summary.json's vx_mean), the fit's V_L and tau where the fit saw the saturation (a variant
whose speed relaxes to a new value), and both relative to the control's <v_x>. Variants not
finished yet are listed as such."""
import argparse
import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import chuteflow as cd  # noqa: E402

CHANGES = {
    "control": "none (the paper's defaults continued)",
    "control_to_2000": "none, on to t = 2000 (window 1500-2000)",
    "tangential_stiffness_1": "k_t / k_n = 1 (instead of 2/7)",
    "hertz": "Hertz-Mindlin (instead of the linear spring-dashpot), same e and mu",
    "tangential_damping_1": "tangential damping = the normal one (instead of none)",
    "tangential_stiffness_082": "k_t / k_n = 0.82, Mindlin's at nu = 0.3 (the linear law)",
    "theta36_H2": "another point: (36 deg, 2) from a lattice, for alpha at 36 deg",
    "theta48_H4_tangential_stiffness_082":
        "another point: (48 deg, 4) from a lattice, k_t / k_n = 0.82, against the band's",
    "hertz_viscoelastic_2": "Hertz-Mindlin, viscoelastic damping: e_g, e_m at 2 sqrt(gD) only",
}


def row(d):
    s = cd.read_json(d / "summary.json")
    v, dv = s["vx_mean"], s["vx_mean_err"]
    return {"variant": d.name, "change": CHANGES.get(d.name, ""), "vx_mean": v, "vx_mean_err": dv,
            "V_L": s["V_L"], "V_L_err": s["V_L_err"], "tau": s["tau"],
            "window": [s["window_start"], s["window_end"]], "mu_b": s["mu_b"], "mu_w": s["mu_w"],
            "regime": s["regime"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--out")
    a = ap.parse_args()
    root = Path(a.dir)
    rows, pending = [], []
    for name in CHANGES:
        d = root / name
        (rows if (d / "performance.json").exists() else pending).append(
            row(d) if (d / "performance.json").exists() else name)
    control = next((r for r in rows if r["variant"] == "control"), None)
    print("| variant | change | <v_x> (window) | vs control | V_L (tau) | mu_b | mu_w | regime |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in rows:
        rel = ""
        if control and r is not control:
            c, dc = control["vx_mean"], control["vx_mean_err"]
            shift = r["vx_mean"] / c - 1
            err = math.hypot(r["vx_mean_err"] / c, r["vx_mean"] * dc / c**2)
            r["shift_vs_control"], r["shift_err"] = shift, err
            rel = f"{100 * shift:+.2f} ± {100 * err:.2f} %"
        fit = (f"{r['V_L']:.2f} ± {r['V_L_err']:.2f} ({r['tau']:.0f})"
               if r["V_L"] is not None else "no saturation seen")
        print(f"| {r['variant']} | {r['change']} | {r['vx_mean']:.3f} ± {r['vx_mean_err']:.3f} "
              f"| {rel} | {fit} | {r['mu_b']:.4f} | {r['mu_w']:.4f} | {r['regime']} |")
    for name in pending:
        print(f"| {name} | {CHANGES[name]} | not finished | | | | | |")
    if a.out:
        Path(a.out).write_text(json.dumps({"rows": rows, "pending": pending}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
