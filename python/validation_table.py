#!/usr/bin/env python3
"""docs/validation.md's table, from the committed points' summary.json and performance.json.

    python3 python/validation_table.py [validation]

Prints one markdown row per point: the paper's statement beside chuteflow's measurement
(value ± block-averaging or fit standard error), so that no number is typed by hand.
"""
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import chuteflow as cd  # noqa: E402

PAPER = {
    (33, 5): "supported (C): Fig. 3, Fig. 5 bottom right",
    (42, 8): "supported (C): Fig. 2, core ν ≈ 0.5–0.6, basal ν < 0.2",
    (36, 8): "supported: Fig. 2b, C_M on the line a tan θ + b",
    (48, 8): "supported: Fig. 2b, C_M on the line a tan θ + b",
    (18, 5): "unidirectional (U)",
    (26, 4): "rolls (R)",
}


def pm(s, key, digits=3):
    v, e = s.get(key), s.get(key + "_err")
    if v is None:
        return "—"
    if e is None or (isinstance(e, float) and math.isnan(e)):
        return f"{v:.{digits}g}"
    return f"{v:.{digits}g} ± {e:.2g}"


def row(d):
    point = cd.load_point(d)
    s, perf = point.summary, point.performance
    theta, h = s["angle_deg"], s["mass_holdup"]
    law = h ** 0.25 * (122 * math.sin(math.radians(theta)) - 37)
    steps = s["window_end"] / perf["dt"]
    grain_steps = steps * s["N"]
    regime = s.get("regime") or "—"
    if s.get("regime_ambiguous"):
        regime += f" (ambiguous: {s.get('regime_note')})"
    return ("| ({:g}°, {:.3g}) | {} | {} | {:.3g} | {:.3g} | {} | {} | {} | {} ({:.3g}) | {} "
            "vs {:.3g} | {} | {}, {:g}–{:g} | {:.2g} at {:.3g} M/s on {} |").format(
        theta, h, PAPER.get((round(theta), round(h)), ""), regime,
        s.get("nu_core_max", float("nan")), s.get("nu_basal_min", float("nan")),
        pm(s, "wall_weight_ratio", 2), pm(s, "mu_b"), pm(s, "mu_w"), pm(s, "com_z"),
        s.get("median_z", float("nan")), pm(s, "V_L"), law, pm(s, "tau"),
        "steady" if s.get("steady") else "not steady", s["window_start"], s["window_end"],
        grain_steps, perf["grain_steps_per_s"] / 1e6, f"{perf['threads']} thread(s)")


def main():
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("validation")
    print("| point (θ, H̃) | the paper | regime | core ν | basal ν | wall-weight ratio | μ_b | "
          "μ_w | C_M (median) | V_L vs H̃^¼(122 sin θ − 37) | τ | window | grain-steps, "
          "the last segment's rate |")
    print("|" + "---|" * 13)
    for d in sorted(root.glob("theta*_H*")):
        if (d / "summary.json").exists():
            print(row(d))
    return 0


if __name__ == "__main__":
    sys.exit(main())
