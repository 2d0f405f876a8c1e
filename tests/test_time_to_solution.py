#!/usr/bin/env python3
"""python/time_to_solution.py on hand-made run directories whose stops and costs are worked
out by hand below (ctest runs this file)."""
import json
import math
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

SOURCE = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(SOURCE / "python"))
import time_to_solution as tts  # noqa: E402


def make_run(root, name, angle, holdup, n, window, window_end, seen, at_rest, rate, threads,
             segments=None):
    """`segments`: (grain-steps, core-seconds) of each; none: a build before segments."""
    d = Path(root) / name
    d.mkdir()
    (d / "summary.json").write_text(json.dumps({
        "N": n, "angle_deg": angle, "mass_holdup": holdup, "window_end": window_end,
        "steady_seen_at": seen, "steady_at_rest": at_rest}))
    perf = {"threads": threads, "grain_steps_per_s": rate, "dt": 1e-4}
    if segments is not None:
        perf["segments"] = [{"steps": g / n, "elapsed_s": c} for g, c in segments]
        perf["grain_steps_per_core_s"] = sum(g for g, _ in segments) / sum(c for _, c in segments)
    (d / "performance.json").write_text(json.dumps(perf))
    (d / "config.toml").write_text(f"[output]\nfield_window = {window}\n")
    return d


class TimeToSolution(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        root = self.tmp.name
        # At rest from 82: stops at 82 + 500.
        self.rest = make_run(root, "rest", 10, 2, 5000, 500, 582, 82, True, 2e7, 1)
        # Never steady within the cap: runs to 2000; two threads at 1.6e7 are 8e6 a thread.
        self.cap = make_run(root, "cap", 40, 20, 50000, 500, 2000, None, False, 1.6e7, 2)
        # Steady from 960 though run to 1000 only: would stop at 1460.
        self.steady = make_run(root, "steady", 33, 5, 12500, 500, 1000, 960, False, 2e7, 1)
        # Steady at 1700: the window would end past the cap, so the cap stops it.
        self.late = make_run(root, "late", 40, 5, 12500, 500, 2000, 1700, False, 2e7, 1)
        # Ended at 600 before its test passed: a lower bound.
        self.short = make_run(root, "short", 18, 5, 12500, 300, 600, None, False, 2e7, 1)

    def tearDown(self):
        self.tmp.cleanup()

    def test_each_run_stops_where_its_own_test_says(self):
        expected = {self.rest: (582, "rest"), self.cap: (2000, "cap"),
                    self.steady: (1460, "steady"), self.late: (2000, "cap"),
                    self.short: (600, "not seen")}
        for d, (t_stop, stop) in expected.items():
            r = tts.measure(d, 2000.0)
            self.assertEqual((r.t_stop, r.stop), (t_stop, stop), d.name)
        self.assertTrue(tts.measure(self.short, 2000.0).lower_bound)
        self.assertFalse(tts.measure(self.late, 2000.0).lower_bound)

    def test_a_run_that_stopped_when_its_answers_were_known_ends_where_it_says(self):
        # run.stop_when_known: summary.json's stop and window, whatever its steady test says.
        d = make_run(self.tmp.name, "known", 36, 8, 20000, 500, 812.5, 300, False, 2e7, 1)
        summary = json.loads((d / "summary.json").read_text())
        summary.update({"stop": "saturated", "window_start": 612.5})
        (d / "summary.json").write_text(json.dumps(summary))
        r = tts.measure(d, 2000.0)
        self.assertEqual((r.t_stop, r.stop, r.window), (812.5, "saturated", 200.0))
        self.assertFalse(r.lower_bound)

    def test_the_cost_of_a_point_is_its_grain_steps_over_its_one_thread_rate(self):
        rest = tts.measure(self.rest, 2000.0)
        self.assertAlmostEqual(rest.grain_steps, 5000 * 582 / 1e-4, delta=1.0)
        self.assertAlmostEqual(rest.core_hours, 5000 * 582 / 1e-4 / 2e7 / 3600, places=9)
        cap = tts.measure(self.cap, 2000.0)
        self.assertAlmostEqual(cap.core_hours, 50000 * 2000 / 1e-4 / 8e6 / 3600, places=9)

    def test_a_resumed_run_costs_what_all_its_segments_took(self):
        # Three segments: 1e11 grain-steps in 1e4 core-s, 2e11 in 3e4, 1e11 in 1e4 (its last
        # segment's rate, 1e7, is not the run's: 4e11 / 5e4 = 8e6 a core).
        d = make_run(self.tmp.name, "resumed", 10, 20, 50000, 500, 800, 300, True, 1e7, 1,
                     [(1e11, 1e4), (2e11, 3e4), (1e11, 1e4)])
        r = tts.measure(d, 2000.0)
        self.assertEqual(r.rate_per_thread, 8e6)
        self.assertEqual(r.rate_from, "3 segments")
        self.assertAlmostEqual(r.core_hours, 50000 * 800 / 1e-4 / 8e6 / 3600, places=9)

    def test_a_run_that_recorded_its_cpu_time_is_priced_by_it(self):
        # The same segments, the machine shared: 5e4 core-s of wall clock, but the process
        # used 2.5e4 s of CPU (4e11 / 2.5e4 = 1.6e7 grain-steps a CPU second).
        d = make_run(self.tmp.name, "shared", 10, 20, 50000, 500, 800, 300, True, 1e7, 1,
                     [(1e11, 1e4), (2e11, 3e4), (1e11, 1e4)])
        perf = json.loads((d / "performance.json").read_text())
        perf.update({"cpu_s": 2.5e4, "grain_steps_per_cpu_s": 4e11 / 2.5e4})
        (d / "performance.json").write_text(json.dumps(perf))
        r = tts.measure(d, 2000.0)
        self.assertEqual(r.rate_per_thread, 1.6e7)
        self.assertEqual(r.rate_from, "CPU time, 3 segments")

    def test_a_grid_of_the_measured_points_costs_their_sum(self):
        runs = [tts.measure(d, 2000.0) for d in (self.rest, self.cap)]
        # N / H is 2500 for both, so N is 5000 at H 2 and 50000 at H 20, each with its run's
        # rate. Distances over the grid's spans (34 deg, 18): (10, 20) is 1 from the rest run,
        # 30/34 from the cap run; (44, 2) is 1 from the rest run, hypot(4/34, 1) from the cap.
        seconds, bound, steps = tts.sweep_cost(runs, [10.0, 44.0], [2.0, 20.0])
        rest_s = 5000 * 582 / 1e-4 / 2e7
        cap_s = 50000 * 2000 / 1e-4 / 8e6
        self.assertTrue(math.isclose(seconds, 2 * rest_s + 2 * cap_s, rel_tol=1e-12))
        self.assertTrue(math.isclose(steps, 2 * 5000 * 582 / 1e-4 + 2 * 50000 * 2000 / 1e-4,
                                     rel_tol=1e-12))
        self.assertFalse(bound)
        _, bound, _ = tts.sweep_cost(runs + [tts.measure(self.short, 2000.0)], [18.0], [5.0])
        self.assertTrue(bound)
        # Priced at other runs' rates (the baseline's): the same grain-steps, their rates. A
        # copy of the rest run at a quarter of its rate prices the small points 4x dearer.
        slow = tts.measure(self.rest, 2000.0)
        slow.rate_per_thread /= 4
        priced, _, same_steps = tts.sweep_cost(runs, [10.0, 44.0], [2.0, 20.0],
                                               rates=[slow, runs[1]])
        self.assertEqual(same_steps, steps)
        self.assertTrue(math.isclose(priced, 8 * rest_s + 2 * cap_s, rel_tol=1e-12))

    def test_runs_of_the_same_size_give_their_rates_to_the_points_nearest_them(self):
        # A bed at rest and a flow of the same N (50000 at H 20): (10, 20) takes the rest
        # run's stop and rate, (44, 20) the flow's, whichever is given first.
        at_rest = tts.measure(make_run(self.tmp.name, "deep_rest", 10, 20, 50000, 500, 600,
                                       100, True, 5e6, 1), 2000.0)
        flow = tts.measure(self.cap, 2000.0)
        rest_s = 50000 * 600 / 1e-4 / 5e6
        flow_s = 50000 * 2000 / 1e-4 / 8e6
        for runs in ([at_rest, flow], [flow, at_rest]):
            points = list(tts.grid_points(runs, [10.0, 44.0], [20.0]))
            self.assertEqual([Path(r.name).name for r, _, _ in points], ["deep_rest", "cap"])
            self.assertTrue(math.isclose(points[0][1], rest_s, rel_tol=1e-12))
            self.assertTrue(math.isclose(points[1][1], flow_s, rel_tol=1e-12))

    def test_the_command_prints_the_table_and_fails_on_a_missing_run(self):
        script = str(SOURCE / "python" / "time_to_solution.py")
        ok = subprocess.run([sys.executable, script, str(self.rest), str(self.cap)],
                            capture_output=True, text=True)
        self.assertEqual(ok.returncode, 0, ok.stderr)
        # Each run named as given (two bands' points share their folder's name).
        self.assertIn(f"| {self.rest} | 10 | 2 | 5000 | 500 | 582 | rest | 582 |", ok.stdout)
        # The grid of the grid test, from a sweep file: two points take each run's stop, the
        # cap run's first: 2 x 1.25e5 s against the rest run's 2 x 1455 s, on 2 cores 1.45 and
        # 0.017 days.
        grid = Path(self.tmp.name) / "grid.toml"
        grid.write_text("angles_deg = [10, 44]\nmass_holdups = [2, 20]\n")
        swept = subprocess.run([sys.executable, script, str(self.rest), str(self.cap),
                                "--grid", str(grid)], capture_output=True, text=True)
        self.assertEqual(swept.returncode, 0, swept.stderr)
        tail = swept.stdout.strip().splitlines()[-2:]
        self.assertEqual(tail, [f"  {self.cap}: 2 points, 1.4 days",
                                f"  {self.rest}: 2 points, 0.0 days"])
        bad = subprocess.run([sys.executable, script, str(Path(self.tmp.name) / "none")],
                             capture_output=True, text=True)
        self.assertNotEqual(bad.returncode, 0)
        self.assertEqual(len(bad.stderr.strip().splitlines()), 1, bad.stderr)
        self.assertIn("summary.json", bad.stderr)


if __name__ == "__main__":
    unittest.main()
