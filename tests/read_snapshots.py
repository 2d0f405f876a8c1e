#!/usr/bin/env python3
"""Reads a run's snapshots back with an XML reader (the tests' independent check of the
VTK files): snapshots/snapshots.pvd, then every .vtp it lists. Prints one JSON object:
per snapshot its time, point count, whether ids are 0..N-1 in order, the mean velocity,
the mean radius, the coordination numbers' mean and whether they equal an O(N^2) count of
overlapping pairs (minimum image along x, channel length given), over the grains; and the
count of glued base grains (points marked glued = 1, which follow the grains), whether they
all rest on z = 0 and stand still."""
import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "python"))
from base_layer import touching_counts  # noqa: E402
from chuteflow import read_vtk_array as read_array  # noqa: E402


def main(run_dir, length):
    snap_dir = Path(run_dir) / "snapshots"
    collection = ET.parse(snap_dir / "snapshots.pvd").getroot()
    assert collection.get("type") == "Collection"
    out = []
    for ds in collection.iter("DataSet"):
        root = ET.parse(snap_dir / ds.get("file")).getroot()
        assert root.get("type") == "PolyData" and root.get("header_type") == "UInt64"
        piece = root.find("PolyData/Piece")
        n = int(piece.get("NumberOfPoints"))
        arrays = {a.get("Name"): read_array(a) for a in piece.find("PointData")}
        pos = read_array(piece.find("Points/DataArray"))
        verts = {a.get("Name"): read_array(a) for a in piece.find("Verts")}
        assert pos.shape == (n, 3) and len(verts["offsets"]) == n
        glued = arrays["glued"] == 1
        assert not glued[: n - int(glued.sum())].any(), "glued points must follow the grains"
        base = {"glued": int(glued.sum()),
                "glued_on_the_plane": bool(np.allclose(pos[glued, 2], arrays["radius"][glued])),
                "glued_still": bool((arrays["velocity"][glued] == 0).all())}
        n = n - int(glued.sum())
        pos = pos[:n]
        arrays = {k: v[:n] for k, v in arrays.items()}
        along_x, across = touching_counts(pos, arrays["radius"], length)
        out.append({
            "time": float(ds.get("timestep")),
            "field_time": float(root.find("PolyData/FieldData/DataArray").text),
            "points": n,
            "ids_in_order": bool(np.array_equal(arrays["id"], np.arange(n))),
            "mean_velocity": arrays["velocity"].mean(axis=0).tolist(),
            "mean_radius": float(arrays["radius"].mean()),
            "spin_shape": list(arrays["angular_velocity"].shape),
            "mean_coordination": float(arrays["coordination"].mean()),
            "coordination_matches": bool(np.array_equal(arrays["coordination"],
                                                         along_x + across)),
            **base,
        })
    print(json.dumps(out))


if __name__ == "__main__":
    main(sys.argv[1], float(sys.argv[2]))
