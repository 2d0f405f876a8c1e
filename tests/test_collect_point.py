#!/usr/bin/env python3
"""python/collect_point.py on a small run with frames (ctest passes the chuteflow binary):
the small files and frames.bin are copied and reproduce the summary; an unfinished run is
refused in one line."""
import subprocess
import sys

from script_case import SOURCE, ScriptCase, main


class CollectPoint(ScriptCase):
    def collect(self, *args):
        return subprocess.run([sys.executable, str(SOURCE / "python" / "collect_point.py"),
                               *map(str, args), "--chuteflow", self.binary],
                              capture_output=True, text=True)

    def test_a_finished_run_with_frames_is_copied_and_reproduces_its_summary(self):
        d = self.d
        (d / "run.toml").write_text(
            "[geometry]\nlength = 6\nwidth = 8\n[run]\nduration = 3\nthreads = 1\n"
            "[output]\nfield_window = 2\nfield_bin = 0.5\nframe_interval = 0.5\n")
        subprocess.run([self.binary, "run", str(d / "run.toml"), "--out", str(d / "run")],
                       check=True, capture_output=True)
        r = self.collect(d / "run", d / "kept", "--frames")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("reproduces summary.json", r.stdout)
        for name in ("config.toml", "summary.json", "timeseries.csv", "fields.csv", "frames.bin"):
            self.assertEqual((d / "kept" / name).read_bytes(), (d / "run" / name).read_bytes(),
                             name)
        self.assertFalse(list((d / "kept").glob("checkpoint*")))
        self.assertFalse((d / "kept" / "final_state.csv").exists())
        # With --final-state, its final grains too (from its last checkpoint).
        r = self.collect(d / "run", d / "with_state", "--final-state")
        self.assertEqual(r.returncode, 0, r.stderr)
        subprocess.run([self.binary, "export-state", str(d / "run"), str(d / "state.csv")],
                       check=True, capture_output=True)
        self.assertEqual((d / "with_state" / "final_state.csv").read_bytes(),
                         (d / "state.csv").read_bytes())

    def test_an_unfinished_run_is_refused_in_one_line(self):
        (self.d / "half").mkdir()
        (self.d / "half" / "config.toml").write_text("")
        r = self.collect(self.d / "half", self.d / "kept")
        self.assertEqual(r.returncode, 1)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        self.assertIn("not a finished run", r.stderr)
        self.assertFalse((self.d / "kept").exists())


if __name__ == "__main__":
    main()
