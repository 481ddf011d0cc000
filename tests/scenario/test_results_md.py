#!/usr/bin/python3
"""Unit tests of docs/results.md's row logic (results_md.py, opt_claims.py) and the per-step
table it reads (analyze.step_table), on synthetic data: each claim is made to hold, then
broken one way at a time.

usage: test_results_md.py TOOLS_SCENARIO_DIR
"""
import copy
import math
import sys
import unittest

import numpy as np

sys.path.insert(0, sys.argv.pop(1))
import analyze  # noqa: E402
import opt_claims  # noqa: E402
import results_md  # noqa: E402
import scenario as scen  # noqa: E402

OK, NOT = results_md.verdict(True), results_md.verdict(False)


# --- a synthetic 4-step optimiser solution (opt_claims) ---

def synthetic_gait(slope_deg=0.0, n=9, ts=0.3, v=0.9):
    """Step s: left stance if s even; the stance sole still, the swing sole moving along the
    ground with speed 3 sin(pi tau) (zero at both ends), landing at 3 m/s into the ground; ankle torque
    6 N m in stance and 0.3 N m in swing."""
    a = math.radians(slope_deg)
    t_dir, n_dir = np.array([math.cos(a), 0, math.sin(a)]), np.array([-math.sin(a), 0, math.cos(a)])
    nodes = []
    for s in range(4):
        for k in range(n):
            tau = k / (n - 1)
            t = s * ts + tau * ts
            st, sw = ("lsole", "rsole") if s % 2 == 0 else ("rsole", "lsole")
            u = [0.0] * 10
            u[4 if s % 2 == 0 else 9] = 6.0
            u[9 if s % 2 == 0 else 4] = 0.3
            vsw = 3 * math.sin(math.pi * tau) * t_dir - (3.0 if k == n - 1 else 0.0) * n_dir
            nodes.append({"t": t, "step": s, "com": [v * t, 0, 0.6], "u": u,
                          st: [0.3 * s, 0, 0], st + "_v": [0, 0, 0],
                          sw: [0.3 * s + 0.1, 0, 0.05], sw + "_v": list(vsw)})
    return nodes


class GaitClaimsTest(unittest.TestCase):
    def test_a_gait_that_satisfies_the_claims_passes_all_three(self):
        c = opt_claims.gait_claims(synthetic_gait())
        self.assertAlmostEqual(c["cog_speed_mps"], 0.9)
        self.assertEqual(opt_claims.claims_hold(c), (True, True, True))
        self.assertAlmostEqual(c["ankle_swing_ratio"], 0.05)

    def test_slope_speeds_are_taken_along_the_ground(self):
        # On 5 deg, landing straight into the ground has a world vx; along the ground it is 0.
        c = opt_claims.gait_claims(synthetic_gait(slope_deg=5.0), slope_deg=5.0)
        self.assertEqual(opt_claims.claims_hold(c), (True, True, True))
        c0 = opt_claims.gait_claims(synthetic_gait(slope_deg=5.0), slope_deg=0.0)
        self.assertFalse(opt_claims.claims_hold(c0)[1], "world-x speeds see the landing as sliding")

    def test_each_claim_fails_on_its_own(self):
        base = synthetic_gait()
        drift = copy.deepcopy(base)
        drift[12]["rsole"] = [0.3 + 0.002, 0, 0]          # step 1 stance sole moves 2 mm
        fast = copy.deepcopy(base)
        fast[14]["rsole_v"] = [0.3, 0, 0]                 # stance sole at 10 % of the swing peak
        lift = copy.deepcopy(base)
        lift[9]["lsole_v"] = [0.4, 0, 0]                  # step 1 lifts off at 13 % of the peak
        up = copy.deepcopy(base)
        up[17]["lsole_v"] = [0, 0, 0.1]                   # step 1 lands moving up
        ankle = copy.deepcopy(base)
        for nd in ankle[9:18]:
            nd["u"][4] = 3.0                              # step 1 swing ankle at half the stance
        for nodes, want in ((drift, (False, True, True)), (fast, (False, True, True)),
                            (lift, (True, False, True)), (up, (True, False, True)),
                            (ankle, (True, True, False))):
            self.assertEqual(opt_claims.claims_hold(opt_claims.gait_claims(nodes)), want)

    def test_step0_lift_off_is_reported_but_not_judged(self):
        nodes = synthetic_gait()
        nodes[0]["rsole_v"] = [2.5, 0, 0]
        for nd in nodes[:9]:
            nd["u"][9] = 6.0     # step 0's swing ankle as loaded as a stance ankle
        c = opt_claims.gait_claims(nodes)
        self.assertAlmostEqual(c["step0_swing_start_mps"], 2.5)
        self.assertEqual(opt_claims.claims_hold(c), (True, True, True))


class StatsTest(unittest.TestCase):
    def test_fit_slope_and_mean_diff(self):
        f = opt_claims.fit_slope([0, 1, 2, 3], [1, 3, 5, 7])
        self.assertAlmostEqual(f["slope"], 2.0)
        self.assertAlmostEqual(f["se"], 0.0)
        self.assertAlmostEqual(f["r"], 1.0)
        self.assertIsNone(opt_claims.fit_slope([1, 1, 1], [1, 2, 3]))
        d = opt_claims.mean_diff([1, 2, 3], [0, 0, 0, 0])
        self.assertAlmostEqual(d["diff"], 2.0)
        self.assertAlmostEqual(d["se"], math.sqrt(1 / 3))
        self.assertIsNone(opt_claims.mean_diff([1], [1, 2]))


# --- simulation rows on synthetic summaries ---

def summary_with_steps(rows):
    cols = list(analyze.STEP_TABLE_COLUMNS)
    return {"step_table": {"columns": cols, "rows": [[r.get(c) for c in cols] for r in rows]}}


def step(v, ref, rate=0.0, plateau=False, zr=0.01, phase=None, cop=0.04):
    return {"t_start_s": 0.0, "t_end_s": 0.3, "v_mean_mps": v, "ref_mid_mps": ref, "ref_rate_mps2": rate,
            "on_plateau": plateau, "cog_z_range_m": zr, "toe_cross_phase": phase, "cop_from_toe_mean_m": cop}


class TrendRowsTest(unittest.TestCase):
    def test_z_variation_must_grow_with_speed_beyond_two_standard_errors(self):
        rng = np.random.default_rng(3)
        v = np.linspace(0, 1, 30)
        grow = summary_with_steps([step(x, x, zr=0.008 + 0.01 * x + 0.0005 * rng.standard_normal()) for x in v])
        self.assertEqual(results_md.cog_z_trend_row(grow)[0][2], OK)
        flat = summary_with_steps([step(x, x, zr=0.012 + 0.002 * rng.standard_normal()) for x in v])
        self.assertEqual(results_md.cog_z_trend_row(flat)[0][2], NOT)
        self.assertEqual(results_md.cog_z_trend_row({})[0][2], results_md.verdict(None))

    def test_toe_crossing_earlier_when_accelerating_than_steady(self):
        steady = [step(1, 1, plateau=True, phase=p) for p in (0.57, 0.58, 0.56, 0.59, 0.57)]
        early = [step(0.6, 0.6 + 0.05 * k, rate=0.2, phase=p) for k, p in enumerate((0.45, 0.47, 0.44, 0.46))]
        same = [step(0.6, 0.6 + 0.05 * k, rate=0.2, phase=p) for k, p in enumerate((0.57, 0.58, 0.56, 0.58))]
        slow = [step(0.2, 0.2, rate=0.2, phase=0.3) for _ in range(4)]   # below 0.4 m/s: not counted
        self.assertEqual(results_md.toe_accel_row(summary_with_steps(steady + early + slow))[0][2], OK)
        self.assertEqual(results_md.toe_accel_row(summary_with_steps(steady + same + slow))[0][2], NOT)
        before_half = [dict(x, toe_cross_phase=x["toe_cross_phase"] - 0.2) for x in steady + early]
        self.assertEqual(results_md.toe_accel_row(summary_with_steps(before_half))[0][2], NOT,
                         "the steady crossing must come after half the step")

    def test_fig12_slope_against_level_slow_ramp(self):
        level = summary_with_steps([step(0.2, r, rate=0.2, phase=p, cop=c) for r, p, c in
                                    ((0.1, 0.6, 0.040), (0.2, 0.55, 0.041), (0.3, 0.6, 0.039), (0.35, 0.5, 0.040),
                                     (0.8, 0.1, 0.001))])   # above 0.4 m/s: not counted
        near = summary_with_steps([step(0.2, 0.2, plateau=True, phase=p, cop=c) for p, c in
                                   ((0.8, 0.030), (0.85, 0.031), (None, 0.029), (0.9, 0.030))])
        cop_row, toe_row = results_md.fig12_rows(level, near)
        self.assertEqual((cop_row[2], toe_row[2]), (OK, OK))
        # 2 mm nearer the toe: within the 4.25 mm margin.
        close = summary_with_steps([step(0.2, 0.2, plateau=True, phase=0.58, cop=c)
                                    for c in (0.038, 0.0381, 0.0379, 0.038)])
        cop_row, toe_row = results_md.fig12_rows(level, close)
        self.assertEqual((cop_row[2], toe_row[2]), (NOT, NOT))

    def test_fig9_accelerating_means_the_ramp_below_0_3(self):
        reg = {"accelerating": {"cog_ahead_of_toe_fraction": 0.5, "samples": 10},
               "accelerating_to_0.3": {"cog_ahead_of_toe_fraction": 0.0, "samples": 10},
               "in_place": {"cog_ahead_of_toe_fraction": 0.0}}
        s = dict(summary_with_steps([step(0.3, 0.31, rate=0.2, phase=0.9)]), regimes=reg)
        row = results_md.fig9_accel_row(s)[0]
        self.assertEqual(row[2], NOT)
        self.assertIn("0.310 m/s", row[1])
        reg["accelerating_to_0.3"]["cog_ahead_of_toe_fraction"] = 0.2
        self.assertEqual(results_md.fig9_accel_row(s)[0][2], OK)

    def test_fig10_compares_in_place_with_walking(self):
        reg = lambda bc_ip, bc_w, bf_ip, bf_f: {"regimes": {  # noqa: E731
            "in_place": {"body_minus_cog_x_mean_m": bc_ip, "body_minus_stance_sole_x_mean_m": bf_ip},
            "walking": {"body_minus_cog_x_mean_m": bc_w},
            "fast": {"body_minus_stance_sole_x_mean_m": bf_f}}}
        same_sign = results_md.fig10_rows(reg(-0.024, -0.023, -0.02, 0.0))
        self.assertEqual([x[2] for x in same_sign], [NOT, OK])
        regime = results_md.fig10_rows(reg(-0.03, -0.01, -0.002, 0.0))
        self.assertEqual([x[2] for x in regime], [OK, NOT])

    def test_sim_faster_than_optimiser_in_every_window_step(self):
        def ovs(per_step):
            return ("run", {"opt_vs_sim": {"status": "ok", "speed_mps": 1.0, "window_s": [1, 2], "optimiser": {
                "mean_sim_minus_optimiser_cog_vx_per_step": per_step,
                "mean_sim_minus_optimiser": {"cog_vx": sum(per_step) / 3}}}})
        row = [x for x in results_md.ovs_rows(ovs([0.01, 0.03, 0.08])) if "faster" in x[0]][0]
        self.assertEqual(row[2], OK)
        row = [x for x in results_md.ovs_rows(ovs([0.05, -0.01, 0.08])) if "faster" in x[0]][0]
        self.assertEqual(row[2], NOT)


class OptRowsTest(unittest.TestCase):
    def lib(self, v=0.9, ankle=0.3):
        nodes = synthetic_gait(v=v)
        for nd in nodes:
            nd["u"] = [ankle if (i in (4, 9) and x == 0.3) else x for i, x in enumerate(nd["u"])]
        return {"level_1.00": ({"slope_deg": 0.0, "torso_speed_per_step_mps": [1.0] * 4}, nodes)}

    def test_cog_speed_and_fig3_5_rows(self):
        r = results_md.opt_rows(self.lib(), None)
        self.assertEqual([x[2] for x in r[:4]], [OK, OK, OK, OK])
        r = results_md.opt_rows(self.lib(v=0.984, ankle=3.0), None)
        self.assertEqual([x[2] for x in r[:4]], [NOT, OK, OK, NOT])
        self.assertIn("1.000, 1.000", r[0][1], "the cause: the torso speed the NLP holds")
        r = results_md.opt_rows({}, None)
        self.assertEqual({x[2] for x in r}, {results_md.verdict(None)})

    def test_ablation_rows(self):
        def abl(spread_a, dq_a, trend_c, e_c):
            flags = lambda crit, per: {"stability_criterion": crit, "periodicity": per}  # noqa: E731
            return [{"name": "a_x", **flags(True, False), "converged": True, "spread_j": spread_a, "stride_dq": dq_a, "stride_dqd": dq_a,
                     "trend_j_per_step": 0.05, "e_starts": [1, 1, 1, 1]},
                    {"name": "b_x", **flags(False, False), "converged": True, "spread_j": 25.0, "stride_dq": 0.14, "stride_dqd": 0.14,
                     "trend_j_per_step": -1.0, "e_starts": [1, 1, 1, 1]},
                    {"name": "c_x", **flags(False, True), "converged": True, "spread_j": 20.0, "stride_dq": 0.0, "stride_dqd": 0.0,
                     "trend_j_per_step": trend_c, "e_starts": e_c}]
        paper = results_md.ablation_rows(abl(0.1, 0.001, 0.5, [200, 200.5, 201, 201.5]))
        self.assertEqual([x[2] for x in paper], [OK, OK, OK])
        here = results_md.ablation_rows(abl(3.0, 0.14, -0.43, [200.8, 199.5, 200.8, 199.5]))
        self.assertEqual([x[2] for x in here], [NOT, NOT, NOT])
        self.assertIn("every two steps", here[2][1])
        bad = abl(0.1, 0.001, 0.5, [200, 200.5, 201, 201.5])
        bad[1]["converged"] = False
        self.assertEqual({x[2] for x in results_md.ablation_rows(bad)}, {results_md.verdict(None)})
        self.assertEqual({x[2] for x in results_md.ablation_rows(None)}, {results_md.verdict(None)})


# --- the per-step table from synthetic time series (analyze) ---

class StepTableTest(unittest.TestCase):
    def test_toe_crossing_phase_z_range_and_plateau(self):
        s = scen.validate({"duration_s": 10, "velocity_profile": [[0, 0], [2, 1], [10, 1]]})
        t = np.arange(0, 10, 0.001)
        L = analyze.SOLE_HALF_LEN_M
        steps = [(4.0, 4.5), (4.5, 5.0), (1.0, 1.5)]
        # Left stance in every step, sole at x = 0; the CoG x goes from the sole's centre to
        # 2 L ahead over each step, so it passes the toe (x = L) at half the step.
        ph = np.zeros_like(t)
        for t0, t1 in steps:
            sel = (t >= t0) & (t < t1)
            ph[sel] = (t[sel] - t0) / (t1 - t0)
        com = np.stack([2 * L * ph, 0 * t, 0.6 + 0.01 * np.sin(2 * np.pi * ph)], axis=1)
        a = {"t": t, "tel_t": t, "tel_stance": np.zeros(len(t)), "com_pos": com,
             "com_vel": np.stack([np.full(len(t), 0.5), 0 * t, 0 * t], axis=1),
             "base_pos": com, "cop": com * 0.5, "ground_com": 0 * t,
             "foot_pos": np.zeros((len(t), 2, 3)), "foot_contact": np.ones((len(t), 2))}
        tab = analyze.step_table(s, a, steps)
        self.assertEqual(tab["columns"], list(analyze.STEP_TABLE_COLUMNS))
        rows = [dict(zip(tab["columns"], r)) for r in tab["rows"]]
        for r in rows:
            self.assertAlmostEqual(r["toe_cross_phase"], 0.5, places=2)
            self.assertAlmostEqual(r["cog_z_range_m"], 0.02, places=3)
            self.assertAlmostEqual(r["v_mean_mps"], 0.5)
        self.assertEqual([r["on_plateau"] for r in rows], [True, True, False])
        self.assertAlmostEqual(rows[2]["ref_rate_mps2"], 0.5)
        self.assertAlmostEqual(rows[2]["ref_mid_mps"], 0.625)
        a["foot_pos"][:, 0, 0] = 1.0   # the sole far ahead: the CoG never passes its toe
        self.assertIsNone(dict(zip(tab["columns"], analyze.step_table(s, a, steps)["rows"][0]))["toe_cross_phase"])


class RegimesTest(unittest.TestCase):
    def test_accelerating_to_0_3_is_the_start_of_the_ramp_and_walking_excludes_in_place(self):
        s = scen.validate({"duration_s": 10, "velocity_profile": [[0, 0], [2, 0], [5, 0.6], [10, 0.6]]})
        t = np.arange(0, 10, 0.001)
        n = len(t)
        L = analyze.SOLE_HALF_LEN_M
        # The CoG is 2 L ahead of the stance sole while the reference ramps from 0 to 0.3 m/s
        # (rising from 1.95 s: the regimes look 50 ms ahead; 0.3 m/s at 3.5 s), on it otherwise.
        cx = 0.1 + np.where((t >= 1.95) & (t < 3.5), 2 * L, 0.0)
        com = np.stack([cx, 0 * t, 0 * t + 0.6], axis=1)
        feet = np.zeros((n, 2, 3))
        feet[:, :, 0] = 0.1
        a = {"t": t, "tel_t": t, "tel_stance": np.zeros(n), "com_pos": com, "base_pos": com - [0.01, 0, 0],
             "cop": np.zeros((n, 3)), "foot_pos": feet, "foot_contact": np.ones((n, 2))}
        reg = analyze._regimes(s, a, np.ones(n, bool))
        self.assertAlmostEqual(reg["accelerating_to_0.3"]["cog_ahead_of_toe_fraction"], 1.0, places=2)
        self.assertAlmostEqual(reg["accelerating"]["cog_ahead_of_toe_fraction"], 1.55 / 3.05, places=3)
        self.assertAlmostEqual(reg["walking"]["cog_ahead_of_toe_fraction"], 1.5 / 8, places=2)
        self.assertAlmostEqual(reg["in_place"]["cog_ahead_of_toe_fraction"], 0.0, places=2)
        self.assertAlmostEqual(reg["in_place"]["body_minus_stance_sole_x_mean_m"], -0.01, places=3)


class ClosedLoopSectionTest(unittest.TestCase):
    def test_section_lists_every_library_and_says_when_not_measured(self):
        import json
        import tempfile
        walk = {"case1": {"fell": False, "compared": True, "plateau_error_mps": 0.01, "plateau_vx_mean_mps": 1.01,
                          "rms_cog_vx_mps": 0.05, "rms_cog_z_m": 0.008, "rms_knee_qd_radps": 2.2,
                          "rms_knee_tau_nm": 6.8, "gait_step_time_s": 0.32, "step_time_left_s": 0.30,
                          "step_time_right_s": 0.30},
                "slope": {"fell": False, "vx_mean_mps": 0.19},
                "push_x": {"largest_survived_ns": 20.6, "fractions_survived": True},
                "push_y": {"largest_survived_ns": 8.9, "fractions_survived": True}}
        with tempfile.TemporaryDirectory() as d:
            path = d + "/r.json"
            with open(path, "w") as f:
                json.dump({"libraries": {"committed": walk, "ablation_b": walk}}, f)
            L = results_md.closed_loop_section(path)
            self.assertEqual(sum(1 for l in L if l.startswith("| committed |") or l.startswith("| ablation_b |")), 2)
            self.assertTrue(any("20.6 / 8.9" in l for l in L))
            self.assertIn("not measured", results_md.closed_loop_section(d + "/missing.json")[-1])


if __name__ == "__main__":
    unittest.main(verbosity=2)
