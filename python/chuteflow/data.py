"""Read chuteflow's run and sweep directories into NumPy structures: the one loader of the
project's scripts (python/*.py), and for notebooks.

    import sys; sys.path.insert(0, "/path/to/chuteflow/python")   # or P/share/chuteflow/python
    import chuteflow as cd
    run = cd.load_run("runs/default")
    point = cd.load_point("runs/default")          # summary, config, performance, stop: no maps
    run.summary["regime"], run.timeseries["vx_mean"], run.fields["T"]   # T[iz, iy]
    run.fields["s_xz"], run.fields["mu_eff"], run.walls["walls_fz"]     # stress, rheology
    run.fields.y, run.fields.z                                           # bin centres (D)
    run.timeseries["core_y"], run.base["nu"]             # the core's position, basal layers
    sweep = cd.load_sweep("runs/reduced_sweep")
    sweep.table["V_L"], sweep.scaling["velocity_alpha_quarter"]["A"]
    for snap in cd.load_snapshots("runs/default"):                      # output.snapshot_interval
        snap.time, snap.position, snap.data["angular_velocity"], snap.grains  # glued base grains last

Units are the design's (DESIGN.md): lengths in D, times in sqrt(D/g), velocities in
sqrt(gD), energies in mgD, forces in mg; UNITS names each column's.
"""
import base64
import csv
import json
import math
import struct
import tomllib
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

UNITS = {
    "t": "sqrt(D/g)", "vx_mean": "sqrt(gD)", "kinetic_energy": "mgD", "com_z": "D",
    "median_z": "D", "com_y": "D", "core_y": "D", "base_fx": "mg", "base_fy": "mg", "base_fz": "mg",
    "walls_fx": "mg", "walls_fy": "mg", "walls_fz": "mg", "walls_fn": "mg", "y": "D", "z": "D",
    "nu": "1", "vx": "sqrt(gD)", "vy": "sqrt(gD)", "vz": "sqrt(gD)", "T": "gD",
    "pressure": "mg/D^2", "shear_stress": "mg/D^2", "mu_eff": "1", "shear_rate": "sqrt(g/D)",
    "inertial_number": "1", "walls_normal": "mg",
    **{f"s_{c}": "mg/D^2" for c in ("xx", "yy", "zz", "xy", "xz", "yz", "yx", "zx", "zy")},
    **{f"s_kin_{c}": "mg/D^2" for c in ("xx", "yy", "zz", "xy", "xz", "yz")},
}


# A bin's velocity, temperature or stress is used only where it held at least this many
# grains over the averaging window (sum over samples of the grains' shares): fewer are noise.
MIN_GRAIN_SAMPLES = 50


def grain_samples(nu, cell_volume, samples):
    """Grains seen in a bin over the window: nu x bin volume / grain volume x samples."""
    return nu * cell_volume / (math.pi / 6) * samples


class MissingData(Exception):
    pass


def need(path):
    path = Path(path)
    if not path.exists():
        raise MissingData(f"{path} is missing")
    return path


def read_columns(path):
    """A numeric CSV as a dict of numpy arrays (empty cells become NaN; text stays text)."""
    with open(need(path), newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        raise MissingData(f"{path} holds no data row")
    header, body = rows[0], [r for r in rows[1:] if len(r) == len(rows[0])]
    cols = {}
    for k, name in enumerate(header):
        values = [r[k] for r in body]
        try:
            cols[name] = np.array([float(v) if v != "" else math.nan for v in values])
        except ValueError:
            cols[name] = np.array(values, dtype=object)
    return cols


def read_rows(path):
    """A CSV as a list of rows, each a dict of its cells (text), in the file's order."""
    with open(need(path), newline="") as f:
        return list(csv.DictReader(f))


def read_json(path):
    """A JSON file (summary.json, performance.json, scaling.json) as a dict."""
    return json.loads(need(path).read_text())


def read_toml(path):
    """A TOML file (config.toml, stop.toml, a sweep file) as a dict."""
    with open(need(path), "rb") as f:
        return tomllib.load(f)


@dataclass
class Point:
    """A run directory's small records, without its maps."""
    dir: Path
    summary: dict
    config: dict
    performance: dict | None  # written when the run finished
    stop: dict | None         # stop.toml (run.stop_when_known), when written


def load_point(path):
    d = Path(path)
    perf, stop = d / "performance.json", d / "stop.toml"
    return Point(d, read_json(d / "summary.json"), read_toml(d / "config.toml"),
                 read_json(perf) if perf.exists() else None,
                 read_toml(stop) if stop.exists() else None)


@dataclass
class Maps:
    """(y, z) maps: each field as an array [iz, iy] over the bin centres y and z."""
    y: np.ndarray
    z: np.ndarray
    values: dict = field(default_factory=dict)

    def __getitem__(self, key):
        return self.values[key]


def grid(columns):
    """fields.csv's rows (y fastest) as Maps."""
    ys, zs = np.unique(columns["y"]), np.unique(columns["z"])
    shape = (len(zs), len(ys))
    return Maps(ys, zs, {k: np.asarray(v, dtype=float).reshape(shape)
                         for k, v in columns.items() if k not in ("y", "z")})


@dataclass
class Run:
    dir: Path
    summary: dict
    timeseries: dict
    profile: dict
    fields: Maps
    final: Maps | None  # the maps of the last sample (fields_final.csv), when written
    performance: dict | None
    walls: dict | None = None  # wall_profile.csv (the side walls' load by height), when written
    base: dict | None = None   # base_profile.csv (z, nu, vx in 0.1 D bins), when written


def load_run(path):
    d = Path(path)
    final = d / "fields_final.csv"
    perf = d / "performance.json"
    walls = d / "wall_profile.csv"
    base = d / "base_profile.csv"
    return Run(d, read_json(d / "summary.json"),
               read_columns(d / "timeseries.csv"), read_columns(d / "profile.csv"),
               grid(read_columns(d / "fields.csv")),
               grid(read_columns(final)) if final.exists() else None,
               read_json(perf) if perf.exists() else None,
               read_columns(walls) if walls.exists() else None,
               read_columns(base) if base.exists() else None)


@dataclass
class Sweep:
    dir: Path
    table: dict    # phase_diagram.csv's columns
    scaling: dict  # scaling.json


def load_sweep(path):
    d = Path(path)
    return Sweep(d, read_columns(d / "phase_diagram.csv"), read_json(d / "scaling.json"))


@dataclass
class Frame:
    """One frame of frames.bin: the x-averaged maps of a single sample at time t."""
    time: float
    maps: Maps


FRAME_FIELDS = ("nu", "vx", "vy", "vz", "T")


def load_frames(path):
    """frames.bin of a run (output.frame_interval): its frames in time order (src/io/
    frame_file.hpp gives the layout); [] when the run wrote none."""
    f = Path(path) / "frames.bin"
    if not f.exists():
        return []
    data = f.read_bytes()
    if data[:8] != b"CHUTEFRM":
        raise MissingData(f"{f} is not a chuteflow frames file")
    version, count = struct.unpack_from("<IQ", data, 8)
    if version != 1:
        raise MissingData(f"{f}: version {version}, this reader knows 1")
    at, frames = 20, []
    for _ in range(count):
        t, ny, nz, bin_y, bin_z = struct.unpack_from("<dQQdd", data, at)
        at += 40
        n = ny * nz
        values = {}
        for name in FRAME_FIELDS:
            values[name] = np.frombuffer(data, dtype="<f4", count=n, offset=at).reshape(nz, ny)
            at += 4 * n
        frames.append(Frame(t, Maps((np.arange(ny) + 0.5) * bin_y, (np.arange(nz) + 0.5) * bin_z,
                                    values)))
    return frames


VTK_TYPES = {"Float64": ("d", 8), "Int64": ("q", 8), "Int32": ("i", 4)}


def read_vtk_array(element):
    """One DataArray of a snapshot (base64 binary, a UInt64 byte count first) as numpy."""
    code, _ = VTK_TYPES[element.get("type")]
    raw = base64.b64decode(element.text.strip())
    (nbytes,) = struct.unpack("<Q", raw[:8])
    if nbytes != len(raw) - 8:
        raise MissingData(f"a {element.get('Name')} array's header size does not match its data")
    values = np.frombuffer(raw[8:], dtype="<" + code)
    comps = int(element.get("NumberOfComponents", "1"))
    return values.reshape(-1, comps) if comps > 1 else values


@dataclass
class Snapshot:
    time: float
    position: np.ndarray  # (n, 3), wrapped into the periodic cell
    data: dict            # radius, velocity, angular_velocity, id, coordination, glued
    grains: int           # the mobile grains come first; glued base grains (bumpy base) after


def load_snapshots(path):
    """A run's snapshots/ (snapshots.pvd and the .vtp files it lists), in time order."""
    snap_dir = Path(path) / "snapshots"
    out = []
    for ds in ET.parse(need(snap_dir / "snapshots.pvd")).getroot().iter("DataSet"):
        piece = ET.parse(need(snap_dir / ds.get("file"))).getroot().find("PolyData/Piece")
        data = {a.get("Name"): read_vtk_array(a) for a in piece.find("PointData")}
        out.append(Snapshot(float(ds.get("timestep")), read_vtk_array(piece.find("Points/DataArray")),
                            data, int((data["glued"] == 0).sum())))
    return out
