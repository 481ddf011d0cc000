#!/usr/bin/python3
"""Unit tests of the analysis definitions on synthetic series (no processes).

usage: test_analyze.py TOOLS_SCENARIO_DIR
"""
import sys
import unittest

import numpy as np

sys.path.insert(0, sys.argv.pop(1))
import analyze  # noqa: E402
import opt_vs_sim  # noqa: E402
import scenario as scen  # noqa: E402


def scen_with(profile, duration, **kw):
    raw = {"duration_s": duration, "velocity_profile": profile}
    raw.update(kw)
    return scen.validate(raw)


class FlatSegmentsTest(unittest.TestCase):
    def test_finds_flat_nonzero_segments_and_extends_the_last_point_to_the_end(self):
        segs = analyze._flat_segments([[0, 0], [3, 0], [8, 1], [12, 1], [17, 0], [20, 0]], 20)
        self.assertEqual(segs, [(8, 12, 1)])
        segs = analyze._flat_segments([[0, 0], [3, 0], [4, 0.2]], 20)
        self.assertEqual(segs, [(4, 20, 0.2)])
        segs = analyze._flat_segments([[0, 0], [4, 0.2], [20, 0.2]], 20)
        self.assertEqual(segs, [(4, 20, 0.2)])


class HullTest(unittest.TestCase):
    def test_point_inside_two_soles_hull_but_not_outside(self):
        pts = analyze._sole_corners(0.0, 0.075) + analyze._sole_corners(0.2, -0.075)
        self.assertTrue(analyze._in_hull(0.1, 0.0, pts))
        self.assertTrue(analyze._in_hull(0.0, 0.075, pts))
        self.assertFalse(analyze._in_hull(0.3, 0.0, pts))
        self.assertFalse(analyze._in_hull(0.0, -0.075, pts))
        self.assertFalse(analyze._in_hull(0.0, 0.0, [(0, 0), (1, 1)]), "degenerate support")


class SpeedMetricsTest(unittest.TestCase):
    def test_plateau_error_skips_settling_steps_and_uses_step_means(self):
        s = scen_with([[0, 0], [2, 1], [10, 1]], 10)
        t = np.arange(0, 10, 0.001)
        vx = np.where(t < 5, 0.5, 1.1)  # 0.1 m/s too fast once settled
        a = {"t": t, "com_vel": np.stack([vx, 0 * t, 0 * t], axis=1)}
        steps = [(x, x + 0.5) for x in np.arange(2.0, 9.5, 0.5)]
        out = {}
        analyze._speed_metrics(s, a, steps, out)
        # Steps start >= 4 s (2 s settle after the plateau starts at 2 s): 4.0-4.5 and
        # 4.5-5.0 are at 0.5 (error 0.5), the nine from 5.0 to 9.0 at 1.1 (error 0.1).
        self.assertEqual(out["plateau_steps"], 11)
        self.assertAlmostEqual(out["plateau_speed_error_mps"], (2 * 0.5 + 9 * 0.1) / 11, places=6)
        self.assertAlmostEqual(out["max_step_speed_mps"], 1.1, places=6)

    def test_no_plateau_step_gives_none_and_the_criterion_fails(self):
        s = scen_with([[0, 0], [10, 1]], 10, **{"pass": {"max_plateau_speed_error_mps": 0.05}})
        t = np.arange(0, 10, 0.001)
        a = {"t": t, "com_vel": np.zeros((len(t), 3))}
        out = {}
        analyze._speed_metrics(s, a, [(1, 1.5)], out)
        self.assertIsNone(out["plateau_speed_error_mps"])
        out.update(fell=False, com_z_range_m=[0, 0])
        self.assertEqual(len(analyze.check_pass(s, out)), 1)


class PassCriteriaTest(unittest.TestCase):
    def test_each_criterion_fails_on_its_own(self):
        s = scen_with([[0, 1]], 5, **{"pass": {"no_fall": True, "max_plateau_speed_error_mps": 0.05,
                                              "com_z_band_m": [-0.03, 0.02]}})
        good = {"fell": False, "fall_time_s": None, "estop": False, "plateau_speed_error_mps": 0.04,
                "com_z_range_m": [-0.02, 0.01]}
        self.assertEqual(analyze.check_pass(s, good), [])
        for k, v in (("fell", True), ("plateau_speed_error_mps", 0.06), ("com_z_range_m", [-0.04, 0.0]),
                     ("com_z_range_m", [-0.01, 0.03])):
            bad = dict(good, **{k: v})
            fails = analyze.check_pass(s, bad)
            self.assertEqual(len(fails), 1, (k, v, fails))


class PeriodTest(unittest.TestCase):
    def test_alternating_steps_show_period_two_and_repeating_steps_period_one(self):
        ph = np.linspace(0, 1, opt_vs_sim.NPH)
        base = np.sin(2 * np.pi * ph)
        alt = [base + (0.5 if k % 2 else -0.5) * ph for k in range(8)]
        self.assertEqual(opt_vs_sim.period_test(alt)["period_steps"], 2)
        rng = np.random.default_rng(1)
        same = [base + 0.05 * rng.standard_normal(len(ph)) for _k in range(8)]
        self.assertEqual(opt_vs_sim.period_test(same)["period_steps"], 1)
        self.assertIsNone(opt_vs_sim.period_test(alt[:3])["period_steps"], "too few steps")
        self.assertEqual(opt_vs_sim._scalar_period([0.3, 0.4] * 4)["period_steps"], 2)

    def test_the_period_follows_the_lag_ratio_on_either_side_of_the_threshold(self):
        # Steps alternate by +-a and each step differs from all others by an independent
        # offset b: lag 1 sees both, lag 2 only b.
        ph = np.linspace(0, 1, opt_vs_sim.NPH)
        for b, want in ((0.2, 2), (0.45, 1)):
            shapes = [np.sin(2 * np.pi * ph) + (0.5 if k % 2 else -0.5) * ph + b * (k % 3) for k in range(9)]
            r = opt_vs_sim.period_test(shapes)
            self.assertEqual(r["period_steps"], 2 if r["lag2_rms"] < opt_vs_sim.PERIOD_RATIO * r["lag1_rms"] else 1)
            self.assertEqual(r["period_steps"], want, r)

    def test_sim_period_is_the_energy_waveform_test(self):
        blk = {"period_tests": {"energy": {"period_steps": 2}, "cog_vx": {"period_steps": 1}}}
        self.assertEqual(opt_vs_sim.sim_period(blk), 2)
        blk["period_tests"]["energy"]["period_steps"] = 1
        blk["period_tests"]["cog_vx"]["period_steps"] = 2
        self.assertEqual(opt_vs_sim.sim_period(blk), 1)
        self.assertIsNone(opt_vs_sim.sim_period({"status": "no plateau"}))


def _gait(name, v, knee_l, knee_r, step_time=0.4):
    n = 51
    q = np.zeros((n, 10))
    q[:, opt_vs_sim.L_KNEE], q[:, opt_vs_sim.R_KNEE] = knee_l, knee_r
    return {"name": name, "slope": 0.0, "target_speed": v, "step_time": step_time,
            "com_x": list(np.linspace(-0.1, 0.1, n) * (1 + v)), "com_z": [0.6] * n,
            "q": q.tolist(), "qd": q.tolist(), "tau": q.tolist()}


class ControllerGaitTest(unittest.TestCase):
    def test_lookup_mixes_the_picked_gaits_by_their_weights(self):
        # The selection itself is rtc_gait_select's (C, tests/rt_control GaitSelectTest and
        # tests/scenario/test_gait_pick.py); here only the mix of a given pick.
        lib = {"gaits": [_gait("a", 0.0, 1.0, 2.0), _gait("b", 0.4, 3.0, 4.0, 0.3)]}
        pick = {"names": ["a", "b"], "w": [0.75, 0.25]}
        g = opt_vs_sim.header_lookup(lib, 0.1, None, pick=pick)
        self.assertAlmostEqual(g["weight"], 0.25)
        self.assertAlmostEqual(g["qd"][0, opt_vs_sim.L_KNEE], 1.5)
        self.assertAlmostEqual(float(g["step_time"]), 0.375)
        with self.assertRaises(opt_vs_sim.GaitError):
            opt_vs_sim.header_lookup(lib, 0.1, None, pick={"names": ["c"], "w": [1.0]})

    def test_right_stance_steps_show_the_swing_knee_as_the_left_knee(self):
        g = opt_vs_sim.header_lookup({"gaits": [_gait("a", 0.0, 1.0, 2.0)]}, 0.0, None,
                                     pick={"names": ["a"], "w": [1.0]})
        h = opt_vs_sim.header_series(g, 4)
        self.assertEqual(list(h["knee_qd"][h["step"] == 0][:1]), [1.0])
        self.assertEqual(list(h["knee_qd"][h["step"] == 1][:1]), [2.0])
        self.assertAlmostEqual(h["t"][-1], 1.6)
        self.assertAlmostEqual(float(np.mean(h["cog_vx"])), 0.2 / 0.4)


if __name__ == "__main__":
    unittest.main(verbosity=2)
