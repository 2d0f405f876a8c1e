#!/usr/bin/env python3
"""Bagnold's profile on a run's x-y averaged profile (profile.csv): the classic check of a
dense flow down a bumpy base (Silbert et al. 2001, Phys. Rev. E 64, 051302).

    python3 python/bagnold_check.py RUN_DIR [--base-top D]   (prints one JSON object)

The dense layer: bins above the base's top (the glued grains' tops, d_b; 0 for a flat base)
where nu is at least half its median over the layer. The free surface h is where nu falls
through half that median (interpolated). Fitted over the dense layer, by least squares:
    Bagnold: v(z) = v_b + A [h_e^(3/2) - (h - z)^(3/2)],  h_e = h - z_b
(v_b the slip at the base's top z_b) and, for comparison, a straight line. Printed: h, the
fitted v_b and A, the slip ratio v_b / v(h), each fit's rms residual over the layer
relative to v(h), and the first bin's measured velocity."""
import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import chuteflow as cd  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("--base-top", type=float, default=None,
                    help="the base's top (D); default: base.grain_diameter of a bumpy base, else 0")
    a = ap.parse_args()
    run = Path(a.run)
    prof = cd.read_columns(run / "profile.csv")
    z, nu, vx = prof["z"], prof["nu"], prof["vx"]
    if a.base_top is not None:
        z_b = a.base_top
    else:
        text = (run / "config.toml").read_text()
        bumpy = 'kind = "bumpy"' in text or "kind = 'bumpy'" in text
        z_b = 0.0
        if bumpy:
            for line in text.splitlines():
                if line.startswith("grain_diameter"):
                    z_b = float(line.split("=")[1])
    above = z > z_b
    nu_ref = float(np.median(nu[above & (nu > 0.1)]))
    dense = above & (nu >= 0.5 * nu_ref)
    last = np.nonzero(dense)[0].max()
    # The surface: where nu crosses nu_ref / 2 between the last dense bin and the next.
    if last + 1 < len(z):
        f = (nu[last] - 0.5 * nu_ref) / (nu[last] - nu[last + 1])
        h = z[last] + f * (z[last + 1] - z[last])
    else:
        h = z[last] + 0.5
    zs, vs = z[dense], vx[dense]
    basis = np.column_stack([np.ones_like(zs), (h - z_b) ** 1.5 - np.clip(h - zs, 0, None) ** 1.5])
    (v_b, amp), *_ = np.linalg.lstsq(basis, vs, rcond=None)
    bagnold = basis @ np.array([v_b, amp])
    v_surface = v_b + amp * (h - z_b) ** 1.5
    line = np.polyval(np.polyfit(zs, vs, 1), zs)
    rms = lambda fit: float(np.sqrt(np.mean((vs - fit) ** 2)) / v_surface)  # noqa: E731
    print(json.dumps({
        "run": str(run), "base_top": z_b, "nu_layer_median": nu_ref, "surface_h": float(h),
        "layer_bins": int(dense.sum()), "slip_v_b": float(v_b), "bagnold_A": float(amp),
        "v_surface": float(v_surface), "slip_ratio": float(v_b / v_surface),
        "first_bin_vx": float(vs[0]), "first_bin_z": float(zs[0]),
        "bagnold_rms_relative": rms(bagnold), "line_rms_relative": rms(line),
    }, indent=1))


if __name__ == "__main__":
    main()
