"""chuteflow's Python package: the loader of run, sweep, frame and snapshot files
(chuteflow.data), which every script in python/ reads through.

    import sys; sys.path.insert(0, "/path/to/chuteflow/python")   # or P/share/chuteflow/python
    import chuteflow as cd
    run = cd.load_run("runs/default")
"""
from .data import (MIN_GRAIN_SAMPLES, UNITS, Frame, Maps, MissingData, Point, Run, Snapshot,
                   Sweep, grain_samples, grid, load_frames, load_point, load_run, load_snapshots,
                   load_sweep, need, read_columns, read_json, read_rows, read_toml,
                   read_vtk_array)

__all__ = ["MIN_GRAIN_SAMPLES", "UNITS", "Frame", "Maps", "MissingData", "Point", "Run",
           "Snapshot", "Sweep", "grain_samples", "grid", "load_frames", "load_point", "load_run",
           "load_snapshots", "load_sweep", "need", "read_columns", "read_json", "read_rows",
           "read_toml", "read_vtk_array"]
