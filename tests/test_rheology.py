#!/usr/bin/env python3
"""python/rheology.py on a hand-made run directory: a uniform layer of nu = 0.6, 10 D deep,
in steady flow on a 30 degree incline, whose stress is the hydrostatic one worked out below,
and whose walls carry a known share of its weight (ctest runs this file)."""
import json
import math
import sys
import tempfile
import unittest
from pathlib import Path

import numpy as np

SOURCE = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(SOURCE / "python"))
import rheology as rh  # noqa: E402

ANGLE, NU, DEPTH, LENGTH, WIDTH = 30.0, 0.6, 10, 20.0, 4
# The walls carry this vertical force per unit height (both, over the length: mg/D), and
# this drag, in the layer.
WALL_FZ, WALL_FX = -2.0, 3.0


def make_run(root):
    """Rows of 1 D bins; s_zz(z) the slab mean of the load above: per unit width,
    rho nu (cos(theta) g (10 - z) - walls' share), the walls' share spread over the width."""
    d = Path(root) / "run"
    d.mkdir()
    rho = rh.GRAIN_DENSITY * NU
    t = math.radians(ANGLE)
    rows = ["y,z,nu,vx,vy,vz,T,s_xx,s_yy,s_zz,s_xy,s_xz,s_yz,s_yx,s_zx,s_zy,"
            "s_kin_xx,s_kin_yy,s_kin_zz,s_kin_xy,s_kin_xz,s_kin_yz,pressure,shear_stress,"
            "mu_eff,shear_rate,inertial_number"]
    for iz in range(DEPTH + 2):
        z = iz + 0.5
        depth = max(0.0, DEPTH - z)  # the slab mean of (10 - z') over the row
        nu = NU if iz < DEPTH else 0.0
        # Per unit length: what the walls carry above z (a uniform share per unit height).
        walls_z = -WALL_FZ * depth / LENGTH
        walls_x = WALL_FX * depth / LENGTH
        szz = (math.cos(t) * rho * depth * WIDTH - walls_z) / WIDTH
        sxz = -(math.sin(t) * rho * depth * WIDTH - walls_x) / WIDTH
        # mu(I) = 0.4 + 0.3 / (1 + 0.3 / I) across the bins (I from 0.01 to 1).
        for iy in range(WIDTH):
            I = 10 ** (-2 + 2 * (iz * WIDTH + iy) / (DEPTH * WIDTH))
            mu = 0.4 + 0.3 / (1 + 0.3 / I)
            values = [iy + 0.5, z, nu, 1.0, 0, 0, 0.1, szz, szz, szz, 0, sxz, 0, 0, sxz, 0,
                      0, 0, 0, 0, 0, 0, szz, abs(sxz), mu, 1.0, I]
            rows.append(",".join(str(v) for v in values))
    (d / "fields.csv").write_text("\n".join(rows) + "\n")
    walls = ["z,walls_fx,walls_fz,walls_normal"]
    for iz in range(DEPTH + 2):
        inside = 1.0 if iz < DEPTH else 0.0
        walls.append(f"{iz + 0.5},{WALL_FX * inside},{WALL_FZ * inside},1.0")
    (d / "wall_profile.csv").write_text("\n".join(walls) + "\n")
    (d / "summary.json").write_text(json.dumps({
        "angle_deg": ANGLE, "mass_holdup": 6.0, "window_samples": 1000, "window_start": 0,
        "window_end": 1}))
    (d / "config.toml").write_text(f"[geometry]\nlength = {LENGTH}\n[contact]\n"
                                   "restitution = 0.9\n")
    (d / "timeseries.csv").write_text("t,base_fx,base_fz\n0.5,100,-200\n")
    return d


class Rheology(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.run = make_run(self.tmp.name)

    def tearDown(self):
        self.tmp.cleanup()

    def test_hydrostatic_layer_balances_in_every_row(self):
        b = rh.Window(self.run).balance()
        # The load's row values are face means, exact for a linear load.
        np.testing.assert_allclose(b["flux_z"], b["load_z"], atol=1e-9)
        np.testing.assert_allclose(b["flux_x"], b["load_x"], atol=1e-9)
        # The base row: the whole layer's weight less the walls', per unit length, at z=0.5.
        rho = rh.GRAIN_DENSITY * NU
        expected = (math.cos(math.radians(ANGLE)) * rho * WIDTH + WALL_FZ / LENGTH) * 9.5
        self.assertAlmostEqual(b["load_z"][0], expected, places=9)

    def test_a_missing_weight_shows(self):
        # A stress 10 % short in one row is seen there, and only there.
        w = rh.Window(self.run)
        w.maps.values["s_zz"][3] *= 0.9
        b = w.balance()
        dev = np.abs(b["flux_z"] - b["load_z"])
        self.assertGreater(dev[3], 1.0)
        self.assertLess(np.delete(dev, 3).max(), 1e-9)

    def test_mu_of_i_fit_recovers_its_law(self):
        I, mu = rh.Window(self.run).dense_mu_i()
        fit = rh.fit_mu_of_i(I, mu)
        self.assertAlmostEqual(fit["mu_s"], 0.4, places=6)
        self.assertAlmostEqual(fit["mu_2"], 0.7, places=6)
        self.assertAlmostEqual(fit["I_0"], 0.3, places=6)
        self.assertEqual(fit["bins"], DEPTH * WIDTH)
        self.assertTrue(fit["constrained"])
        # Over a short range of I, with scatter, the law is its linear limit: said so.
        Is = np.linspace(0.08, 0.26, 90)
        scatter = 0.02 * np.sin(37.0 * np.arange(90))
        linear = rh.fit_mu_of_i(Is, 0.13 + 0.66 * Is + scatter)
        self.assertFalse(linear["constrained"])
        self.assertAlmostEqual(linear["slope_at_small_I"], 0.66, delta=0.1)

    def test_kinetic_theory_pressure(self):
        # Dilute limit: the ideal gas rho nu T; at nu = 0.3 the Carnahan-Starling factor.
        self.assertAlmostEqual(rh.kinetic_theory_pressure(1e-9, 2.0, 0.9) / 1e-9,
                               rh.GRAIN_DENSITY * 2.0, places=6)
        g0 = (1 - 0.15) / 0.7 ** 3
        self.assertAlmostEqual(float(rh.kinetic_theory_pressure(0.3, 1.0, 0.9)),
                               rh.GRAIN_DENSITY * 0.3 * (1 + 2 * 1.9 * 0.3 * g0), places=12)
        # Continuous where the forms meet.
        self.assertAlmostEqual(float(rh.radial_distribution(0.49 - 1e-9)),
                               float(rh.radial_distribution(0.49)), places=5)


if __name__ == "__main__":
    unittest.main()
