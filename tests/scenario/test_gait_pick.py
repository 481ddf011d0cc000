#!/usr/bin/python3
"""The scenario tools' view of the controller's gait: opt_vs_sim.header_lookup mixes the
dumped library with rtc_gait_select's own gaits and weights (build/rt_control/core/
rtc_gait_pick), so it is the gait the controller plays, not a Python copy of the selection.

usage: test_gait_pick.py TOOLS_SCENARIO_DIR BUILD_DIR
"""
import subprocess
import sys
import unittest

import numpy as np

sys.path.insert(0, sys.argv.pop(1))
BUILD = sys.argv.pop(1)
import opt_vs_sim  # noqa: E402


class GaitPickTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.lib = opt_vs_sim.header_gaits(BUILD)
        cls.by_name = {g["name"]: g for g in cls.lib["gaits"]}

    def test_a_library_speed_is_that_gait_alone(self):
        g = opt_vs_sim.header_lookup(self.lib, 0.5, BUILD)
        self.assertEqual(g["mixed"], ["level_0.50"])
        np.testing.assert_array_equal(g["q"], np.array(self.by_name["level_0.50"]["q"]))

    def test_between_speeds_is_the_weighted_mix_of_the_neighbours(self):
        g = opt_vs_sim.header_lookup(self.lib, 0.93, BUILD)
        self.assertEqual(g["mixed"], ["level_0.90", "level_1.00"])
        a, b = (np.array(self.by_name[n]["com_x"]) for n in g["mixed"])
        np.testing.assert_allclose(g["com_x"], 0.7 * a + 0.3 * b, atol=1e-12)

    def test_uphill_mixes_the_slope_family(self):
        pick = opt_vs_sim.header_pick(BUILD, 0.2, 0.0436)
        self.assertIn("slope_0.20", pick["names"])
        self.assertAlmostEqual(sum(pick["w"]), 1.0, places=12)

    def test_bad_arguments_exit_2_with_one_line(self):
        exe = f"{BUILD}/rt_control/core/rtc_gait_pick"
        r = subprocess.run([exe, "nan", "0"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1)


if __name__ == "__main__":
    unittest.main()
