#!/usr/bin/env python3
"""python/bands_collect.py and python/bands_restore.py on a small chained sweep (ctest passes
the chuteflow binary): the collected points keep their final grains; a runs/ folder rebuilt
from them alone (no checkpoint) is found finished by the sweep, whose next angle then starts
from the committed final state and runs as it did in the sweep that never lost its folder;
the rebuilt folder is collected again."""
import subprocess
import sys

from script_case import SOURCE, ScriptCase, main


def sweep_file(d, angles):
    (d / "sweep.toml").write_text(f"base = \"base.toml\"\nangles_deg = {angles}\n"
                                  "mass_holdups = [2]\nchain = \"ascending\"\n")


class BandsRestore(ScriptCase):
    def setUp(self):
        super().setUp()
        (self.d / "base.toml").write_text(
            "[geometry]\nlength = 6\nwidth = 8\n[run]\nduration = 3\nthreads = 1\n"
            "[output]\nfield_window = 2\nfield_bin = 0.5\ncheckpoint_interval = 1\n")

    def test_a_lost_runs_folder_is_rebuilt_from_the_committed_points(self):
        d = self.d
        sweep_file(d, "[25, 30, 35]")
        self.run_ok(self.binary, "sweep", d / "sweep.toml", "--out", d / "whole")
        sweep_file(d, "[25, 30]")
        self.run_ok(self.binary, "sweep", d / "sweep.toml", "--out", d / "runs")
        self.run_ok(sys.executable, SOURCE / "python" / "bands_collect.py", d / "runs",
                    d / "validation", "--chuteflow", self.binary)
        committed = d / "validation" / "H2" / "theta30" / "final_state.csv"
        self.assertEqual(committed.read_bytes(),
                         (d / "runs" / "theta30_H2" / "final_state.csv").read_bytes())
        # A folder that lacks a committed point would drop it from the tables: refused.
        sweep_file(d, "[25]")
        self.run_ok(self.binary, "sweep", d / "sweep.toml", "--out", d / "partial")
        partial = subprocess.run([sys.executable, str(SOURCE / "python" / "bands_collect.py"),
                                  str(d / "partial"), str(d / "validation"), "--chuteflow",
                                  str(self.binary)], capture_output=True, text=True, cwd=SOURCE)
        self.assertEqual(partial.returncode, 1)
        self.assertIn("has not finished theta30_H2", partial.stderr)
        restore = [sys.executable, SOURCE / "python" / "bands_restore.py", d / "validation",
                   d / "restored"]
        out = self.run_ok(*restore)
        self.assertIn("2 points restored", out)
        self.assertFalse(list((d / "restored").rglob("checkpoint*")))
        # A second restore leaves what is there alone.
        self.assertIn("0 points restored from", self.run_ok(*restore))
        sweep_file(d, "[25, 30, 35]")
        out = self.run_ok(self.binary, "sweep", d / "sweep.toml", "--out", d / "restored")
        self.assertIn("3 points (2 already finished)", out)
        point = d / "restored" / "theta35_H2"
        self.assertEqual((point / "initial_state.csv").read_bytes(), committed.read_bytes())
        self.assertEqual((point / "timeseries.csv").read_bytes(),
                         (d / "whole" / "theta35_H2" / "timeseries.csv").read_bytes())
        # The rebuilt folder collects again, a point restored without its final state (as
        # those committed before the sweep wrote it) with none.
        (d / "restored" / "theta25_H2" / "final_state.csv").unlink()
        self.run_ok(sys.executable, SOURCE / "python" / "bands_collect.py", d / "restored",
                    d / "again", "--chuteflow", self.binary)
        self.assertFalse((d / "again" / "H2" / "theta25" / "final_state.csv").exists())
        self.assertEqual((d / "again" / "H2" / "theta35" / "final_state.csv").read_bytes(),
                         (point / "final_state.csv").read_bytes())

    def test_a_folder_without_the_collected_table_is_refused_in_one_line(self):
        r = subprocess.run([sys.executable, str(SOURCE / "python" / "bands_restore.py"),
                            str(self.d / "nothing"), str(self.d / "runs")],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 1)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        self.assertIn("phase_diagram.csv", r.stderr)
        self.assertFalse((self.d / "runs").exists())


if __name__ == "__main__":
    main()
