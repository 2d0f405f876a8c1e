#!/usr/bin/env python3
"""scripts/park.sh on a real run (ctest passes the chuteflow binary): a run stopped by SIGTERM
is parked, its runs folder deleted, put back, and resumed: it ends as the run that was never
stopped, byte for byte; finished points are not parked; unpark leaves a finished point and a
newer checkpoint alone and replaces a folder without a checkpoint."""
import json
import os
import shutil
import signal
import subprocess
import time

from script_case import SOURCE, ScriptCase, main

PARK = SOURCE / "scripts" / "park.sh"


class Park(ScriptCase):
    def setUp(self):
        super().setUp()
        (self.d / "base.toml").write_text(
            "[geometry]\nlength = 6\nwidth = 8\n[flow]\nangle_deg = 30\nmass_holdup = 2\n"
            "[run]\nduration = 40\nthreads = 1\n"
            "[output]\nfield_window = 2\nfield_bin = 0.5\ncheckpoint_interval = 0.5\n")

    def stopped_run(self, out):
        """A run of base.toml into `out` stopped by SIGTERM after its first checkpoint."""
        p = subprocess.Popen([self.binary, "run", str(self.d / "base.toml"), "--out", str(out)],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        while not (out / "checkpoint.bin").exists() and p.poll() is None:
            time.sleep(0.01)
        p.send_signal(signal.SIGTERM)
        self.assertEqual(p.wait(), 128 + signal.SIGTERM, "the run ended before it was stopped")
        self.assertFalse((out / "performance.json").exists())

    def test_a_parked_run_resumes_as_if_never_stopped(self):
        d = self.d
        self.run_ok(self.binary, "run", d / "base.toml", "--out", d / "whole")
        runs, parked = d / "runs", d / "parked"
        self.stopped_run(runs / "point")
        shutil.copytree(d / "whole", runs / "done")
        out = self.run_ok("bash", PARK, "park", runs, parked)
        self.assertIn("parked point", out)
        self.assertEqual(sorted(p.name for p in parked.iterdir()), ["point.tar.xz"])
        shutil.rmtree(runs)
        self.assertIn("point put back", self.run_ok("bash", PARK, "unpark", parked, runs))
        self.assertFalse((runs / "point" / "run.lock").exists())
        resumed_from = self.run_ok(self.binary, "run", d / "base.toml", "--out", runs / "point")
        self.assertIn("continuing from the checkpoint at t = ", resumed_from)
        segments = json.loads((runs / "point" / "performance.json").read_text())["segments"]
        self.assertEqual(len(segments), 2)
        for name in ["timeseries.csv", "fields.csv", "summary.json"]:
            whole = (d / "whole" / name).read_text()
            resumed = (runs / "point" / name).read_text()
            if name == "summary.json":  # its provenance and timing lines may differ
                whole, resumed = ([ln for ln in s.splitlines() if '"V_L"' in ln or '"regime"' in ln]
                                  for s in (whole, resumed))
            self.assertEqual(resumed, whole, name)
        # Finished now: not put back again, and a park of finished points only empties it.
        self.assertEqual(self.run_ok("bash", PARK, "unpark", parked, runs), "")
        self.run_ok("bash", PARK, "park", runs, parked)
        self.assertFalse(parked.exists())

    def test_unpark_keeps_a_newer_checkpoint_and_replaces_a_folder_without_one(self):
        d = self.d
        runs, parked = d / "runs", d / "parked"
        self.stopped_run(runs / "point")
        self.run_ok("bash", PARK, "park", runs, parked)
        checkpoint = runs / "point" / "checkpoint.bin"
        later = time.time() + 60
        os.utime(checkpoint, (later, later))
        self.assertEqual(self.run_ok("bash", PARK, "unpark", parked, runs), "")
        # A committed copy restored without checkpoints (bands_restore.py) is superseded.
        for f in (runs / "point").iterdir():
            if f.name != "config.toml":
                f.unlink()
        (runs / "point" / "performance.json").write_text("{}\n")
        self.assertIn("point put back", self.run_ok("bash", PARK, "unpark", parked, runs))
        self.assertTrue(checkpoint.exists())
        self.assertFalse((runs / "point" / "performance.json").exists())

    def test_a_missing_runs_folder_is_refused_and_the_park_kept(self):
        d = self.d
        self.stopped_run(d / "runs" / "point")
        self.run_ok("bash", PARK, "park", d / "runs", d / "parked")
        r = subprocess.run(["bash", str(PARK), "park", str(d / "nothing"), str(d / "parked")],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr.strip(), f"park.sh: no folder {d / 'nothing'}")
        self.assertTrue((d / "parked" / "point.tar.xz").exists())


if __name__ == "__main__":
    main()
