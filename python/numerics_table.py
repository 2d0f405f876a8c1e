#!/usr/bin/env python3
"""The numerics check of docs/validation.md (issue 15, section 3): one (33 deg, 5) state run
with the default numerics, dt/2, k_n = 1e6, and the coarser automatic steps of
run.steps_per_contact = 25 and 12.5 (dt x 2, x 4); a Markdown table of their summaries.

    python3 python/numerics_table.py validation/numerics_theta33_H5
"""
import pathlib
import sys

from compare_runs import ROWS, table

if __name__ == "__main__":
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "validation/numerics_theta33_H5")
    table([("default (dt 9.93e-5, k_n 2e5)", root / "baseline"), ("dt / 2", root / "dt_half"),
           ("k_n = 1e6 (dt 4.44e-5)", root / "kn1e6"), ("dt × 2 (t_c/25)", root / "dt_double"),
           ("dt × 4 (t_c/12.5)", root / "dt_quadruple")],
          drift_tau="validation/theta33_H5/summary.json", rows=ROWS)
