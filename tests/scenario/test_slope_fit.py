#!/usr/bin/python3
"""Unit tests of the slope criteria of Case 2 (analyze._slope_fit, check_pass) on synthetic
CoM series (no processes).

usage: test_slope_fit.py TOOLS_SCENARIO_DIR
"""
import math
import sys
import unittest

import numpy as np

sys.path.insert(0, sys.argv.pop(1))
import analyze  # noqa: E402
import scenario as scen  # noqa: E402

PASS = {"max_slope_fit_residual_m": 0.005, "max_slope_rate_error_frac": 0.15}


def slope_scen():
    return scen.validate({"duration_s": 20.0, "velocity_profile": [[0, 0], [3, 0], [4, 0.2], [20, 0.2]],
                          "slope_deg": 5.0, "pass": dict(PASS)})


def fit(z_of_t, fall_t=None):
    s = slope_scen()
    t = np.arange(0, 20, 0.001)
    a = {"t": t, "com_pos": np.stack([0 * t, 0 * t, z_of_t(t)], axis=1)}
    out = {"fall_time_s": fall_t}
    analyze._slope_fit(s, a, out)
    return s, out


class SlopeFitTest(unittest.TestCase):
    rate = 0.2 * math.tan(math.radians(5.0))

    def test_a_linear_climb_with_step_ripple_passes_and_reports_its_residual(self):
        s, out = fit(lambda t: 0.63 + self.rate * t + 0.003 * np.sin(2 * np.pi * t / 0.35))
        self.assertEqual(out["slope_fit_window_s"][0], 7.0, "plateau at 4 s + 3 s settle")
        self.assertAlmostEqual(out["slope_fit_residual_m"], 0.003 / math.sqrt(2), delta=2e-4)
        self.assertLess(out["slope_rate_error_frac"], 0.01)
        self.assertEqual(analyze.check_pass(s, out), [])

    def test_a_robot_that_stops_climbing_fails_the_rate(self):
        s, out = fit(lambda t: 0.63 + 0.5 * self.rate * t)
        fails = analyze.check_pass(s, out)
        self.assertEqual(len(fails), 1)
        self.assertIn("max_slope_rate_error_frac", fails[0])

    def test_a_climb_that_is_not_linear_fails_the_residual(self):
        s, out = fit(lambda t: 0.63 + self.rate * t + 0.02 * np.sin(2 * np.pi * t / 10))
        self.assertTrue(any("max_slope_fit_residual_m" in f for f in analyze.check_pass(s, out)))

    def test_a_fall_before_the_window_leaves_no_fit_and_fails_both(self):
        s, out = fit(lambda t: 0.63 + self.rate * t, fall_t=5.0)
        self.assertIsNone(out["slope_fit_residual_m"])
        self.assertEqual(len(analyze.check_pass(s, out)), 2)


if __name__ == "__main__":
    unittest.main()
