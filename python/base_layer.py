#!/usr/bin/env python3
"""How the grains on a flat base move: rolling or sliding, from a run's snapshots.

    python3 python/base_layer.py RUN_DIR > base_layer.csv

RUN_DIR is a run made with output.snapshot_interval. One CSV row a snapshot: t; the base
layer (the grains whose bottom is within 0.05 D of the base, z - r < 0.05): their number,
mean v_x, mean r omega_y and mean |v_x - r omega_y|, the slip of their contact point with the
base along the flow (0 for a sphere rolling without sliding, v_x for one sliding without
spin), and how many base neighbours each touches one behind the other along the flow
(|dx| > |dy|; two such grains rolling alike rub at their contact) and side by side across it
(they do not); then the same means of v_x and r omega_y for the grains above. A layer riding on base
grains that roll is a bearing: the tops of those grains move at 2 v_x. Units: sqrt(gD).
A bumpy base (glued grains in the snapshots) is refused: its grains touch no plane.
"""
import sys
import tomllib
from xml.etree.ElementTree import ParseError
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import chuteflow as cd  # noqa: E402

COLUMNS = ["t", "base_grains", "base_vx", "base_r_wy", "base_slip", "base_touching_x",
           "base_touching_y", "upper_grains", "upper_vx", "upper_r_wy"]
GAP = 0.05  # D: how far above the base a grain's bottom may be to count as on it


def touching_counts(position, radius, length):
    """Per grain: how many others it touches lying more along x (|dx| > |dy|) and more along
    y, the channel periodic along x over `length`."""
    d = position[:, None, :] - position[None, :, :]
    d[:, :, 0] -= length * np.round(d[:, :, 0] / length)
    reach = radius[:, None] + radius[None, :]
    touching = (np.einsum("ijk,ijk->ij", d, d) < reach**2) & ~np.eye(len(radius), dtype=bool)
    along_x = np.abs(d[:, :, 0]) > np.abs(d[:, :, 1])
    return (touching & along_x).sum(axis=1), (touching & ~along_x).sum(axis=1)


def layers(snapshot, length):
    """The row of one snapshot (COLUMNS' values); `length`: the channel's, L."""
    n = snapshot.grains
    z = snapshot.position[:n, 2]
    r = snapshot.data["radius"][:n]
    vx = snapshot.data["velocity"][:n, 0]
    r_wy = r * snapshot.data["angular_velocity"][:n, 1]
    base = z - r < GAP

    def mean(values, mask=None):
        values = values if mask is None else values[mask]
        return float(values.mean()) if len(values) else float("nan")

    along_x, across = touching_counts(snapshot.position[:n][base], r[base], length)
    return [snapshot.time, int(base.sum()), mean(vx, base), mean(r_wy, base),
            mean(abs(vx - r_wy), base), mean(along_x), mean(across), int((~base).sum()),
            mean(vx, ~base), mean(r_wy, ~base)]


def main():
    if len(sys.argv) != 2:
        print("usage: base_layer.py RUN_DIR", file=sys.stderr)
        sys.exit(2)
    try:
        snapshots = cd.load_snapshots(sys.argv[1])
        length = float(cd.read_toml(Path(sys.argv[1]) / "config.toml")["geometry"]["length"])
    except (cd.MissingData, OSError, ParseError, tomllib.TOMLDecodeError, KeyError) as e:
        print(f"base_layer.py: error: {e}", file=sys.stderr)
        sys.exit(1)
    if not snapshots:
        print(f"base_layer.py: error: {sys.argv[1]} has no snapshots", file=sys.stderr)
        sys.exit(1)
    if any(s.grains < len(s.position) for s in snapshots):
        print(f"base_layer.py: error: {sys.argv[1]} has a bumpy base (glued grains): "
              "this reads flat bases only", file=sys.stderr)
        sys.exit(1)
    print(",".join(COLUMNS))
    for s in snapshots:
        print(",".join(f"{v:.6g}" for v in layers(s, length)))


if __name__ == "__main__":
    main()
