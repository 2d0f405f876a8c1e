#!/usr/bin/env python3
"""python/base_layer.py on a run of two grains on a flat base inclined at 20 deg (ctest
passes the chuteflow binary): one resting on the base, which rolls without sliding (the base's
friction 0.596 exceeds the 2/7 tan 20 = 0.104 rolling needs) and so accelerates at
5/7 g sin 20; one released 4.5 D above it, in free fall until t = 3.1 (4.5 D at g cos 20),
which accelerates along the flow at g sin 20 without spin."""
import math
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

SOURCE = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(SOURCE / "python"))
import numpy as np  # noqa: E402

import base_layer  # noqa: E402
import chuteflow as cd  # noqa: E402

BINARY = None
SIN = math.sin(math.radians(20))


class BaseLayer(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        d = Path(cls.tmp.name)
        (d / "grains.csv").write_text("x,y,z,vx,vy,vz\n5,5,0.5,0,0,0\n2,5,5,0,0,0\n")
        (d / "run.toml").write_text(
            "[geometry]\nlength = 10\nwidth = 10\n[flow]\nangle_deg = 20\n"
            "[run]\nduration = 2\nthreads = 1\n[init]\nfile = \"grains.csv\"\n"
            "[output]\nsnapshot_interval = 1\nfield_window = 1\n")
        cls.run_dir = d / "run"
        subprocess.run([BINARY, "run", str(d / "run.toml"), "--out", str(cls.run_dir)],
                       check=True, capture_output=True)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_a_rolling_grain_and_a_falling_one(self):
        rows = [base_layer.layers(s, 10.0) for s in cd.load_snapshots(self.run_dir)]
        self.assertEqual([r[0] for r in rows], [0.0, 1.0, 2.0])
        for (t, base_n, base_vx, base_r_wy, slip, along_x, across, upper_n, upper_vx,
             upper_r_wy) in rows[1:]:
            self.assertEqual((base_n, upper_n, along_x, across), (1, 1, 0.0, 0.0))
            # Rolling: the tangential spring lets the contact point slip by a few 1e-3 of v.
            self.assertAlmostEqual(base_vx, 5 / 7 * SIN * t, delta=0.01 * base_vx)
            self.assertAlmostEqual(base_r_wy, base_vx, delta=0.01 * base_vx)
            self.assertLess(slip, 0.01 * base_vx)
            self.assertAlmostEqual(upper_vx, SIN * t, delta=1e-6)
            self.assertEqual(upper_r_wy, 0.0)

    def test_touching_neighbours_along_and_across_the_flow(self):
        # In a channel 10 long: 0 and 1 touch across the periodic end (dx 0.95), 2 and 3 side
        # by side across the flow (dy 0.98), 4 touches 3 diagonally but more along x (dx 0.8,
        # dy 0.55: 0.971 apart), 5 touches nobody.
        pos = np.array([[0.3, 2, 0.5], [9.35, 2, 0.5], [5, 5, 0.5], [5, 5.98, 0.5],
                        [5.8, 6.53, 0.5], [2, 8, 0.5]])
        along, across = base_layer.touching_counts(pos, np.full(6, 0.5), 10.0)
        self.assertEqual(along.tolist(), [1, 1, 0, 1, 1, 0])
        self.assertEqual(across.tolist(), [0, 0, 1, 1, 0, 0])

    def test_the_command_writes_csv_and_fails_in_one_line(self):
        script = str(SOURCE / "python" / "base_layer.py")
        ok = subprocess.run([sys.executable, script, str(self.run_dir)], capture_output=True,
                            text=True)
        self.assertEqual(ok.returncode, 0, ok.stderr)
        lines = ok.stdout.strip().splitlines()
        self.assertEqual(lines[0].split(","), base_layer.COLUMNS)
        self.assertEqual(len(lines), 4)
        bad = subprocess.run([sys.executable, script, str(Path(self.tmp.name) / "none")],
                             capture_output=True, text=True)
        self.assertEqual(bad.returncode, 1)
        self.assertEqual(len(bad.stderr.strip().splitlines()), 1, bad.stderr)
        self.assertIn("snapshots.pvd", bad.stderr)


if __name__ == "__main__":
    BINARY = sys.argv.pop(1)
    unittest.main()
