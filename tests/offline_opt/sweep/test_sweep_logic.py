#!/usr/bin/python3
"""Unit tests of cosmos_sweep's pure logic (no solver, no Slurm): the spec -> chains plan,
gait names, bad specs (one line, exit 2), --help, the ETA, timing-field stripping, atomic
writes, the resumable log, and the header -> JSON lines conversion, which must give
gaitlib_dump's fields and values exactly for the committed header (and gaitlib_dump
--data must read them back to the same gaits).

The spec's keys are checked against the real offline_opt's (--list-config-keys), so a key
the optimiser gains or drops needs no edit here or in the sweep.

Environment: COSMOS_SWEEP (the script), COSMOS_OFFLINE_OPT and GAITLIB_DUMP (the binaries),
COSMOS_MODEL_DIR, COSMOS_HEADER (the committed gaitlib/include/cosmos_gaitlib.h gaitlib_dump
is built with).
"""
import importlib.machinery
import json
import os
import subprocess
import sys
import tempfile
import unittest

SWEEP = os.environ["COSMOS_SWEEP"]
MODELS = os.environ["COSMOS_MODEL_DIR"]
sys.dont_write_bytecode = True  # nothing beside the script in the source tree
sw = importlib.machinery.SourceFileLoader("cosmos_sweep", SWEEP).load_module()
KEYS = sw.config_keys(os.environ["COSMOS_OFFLINE_OPT"])


def spec(**over):
    s = {"name": "t", "base": {"model": os.path.join(MODELS, "cosmos_opt.xml"),
                               "formulation": {"steps": 1, "nodes_per_step": 5}},
         "axes": {"speed_mps": [0.2, 0.0, 0.1], "slope_deg": [0.0, 5.0]}}
    s.update(over)
    return s


def plan(s):
    return sw.make_plan(s, "/", KEYS)


class Plan(unittest.TestCase):
    def test_chains_by_non_speed_axes_gaits_by_speed(self):
        p = plan(spec())
        self.assertEqual(len(p["chains"]), 2)
        self.assertEqual(p["gait_count"], 6)
        self.assertEqual([g["name"] for g in p["chains"][0]["gaits"]],
                         ["v0.00_s0.0_h0.10_cosmos", "v0.10_s0.0_h0.10_cosmos",
                          "v0.20_s0.0_h0.10_cosmos"])
        self.assertEqual(p["chains"][1]["gaits"][0]["name"], "v0.00_s5.0_h0.10_cosmos")

    def test_clearance_and_variants(self):
        s = spec(axes={"speed_mps": [0.3], "slope_deg": [5.0], "clearance_m": [0.05, 0.1],
                       "variants": [{"name": "cosmos"},
                                    {"name": "mu05", "formulation": {"friction_mu": 0.5}}]})
        p = plan(s)
        names = [g["name"] for c in p["chains"] for g in c["gaits"]]
        self.assertEqual(names, ["v0.30_s5.0_h0.05_cosmos", "v0.30_s5.0_h0.10_cosmos",
                                 "v0.30_s5.0_h0.05_mu05", "v0.30_s5.0_h0.10_mu05"])
        g = p["chains"][2]["gaits"][0]
        self.assertEqual(g["formulation"], {"friction_mu": 0.5, "clearance_m": 0.05})
        e = sw.gait_entry(g, "/x/a/prev.json", "/x/b")
        self.assertEqual(e["warm_start_from"], "../a/prev.json")
        self.assertEqual(e["warm_start"], "none")
        self.assertEqual(e["clearance_m"], 0.05)

    def test_header_subset(self):
        p = plan(spec(header={"select": {"slope_deg": [5.0]}}))
        self.assertEqual(p["header"]["gaits"], ["v0.00_s5.0_h0.10_cosmos",
                                                "v0.10_s5.0_h0.10_cosmos", "v0.20_s5.0_h0.10_cosmos"])
        with self.assertRaisesRegex(sw.SpecError, "more than max_gaits"):
            plan(spec(header={"max_gaits": 2}))

    def test_bad_specs(self):
        cases = [
            (spec(axes={"slope_deg": [0.0]}), "missing key 'speed_mps'"),
            (spec(axes={"speed_mps": [0.1, 0.1]}), "repeated"),
            (spec(axes={"speed_mps": [2.0]}), "out of range"),
            (spec(axes={"speed_mps": [0.301, 0.302]}), "not unique"),
            (spec(axes={"speed_mps": [0.1], "step_height": [0.05]}), "unknown key 'step_height'"),
            (spec(base={"formulation": {"steps": 1}}), "missing key 'model'"),
            (spec(base={"model": "/nonexistent.xml"}), "model file not found"),
            (spec(name="a b"), "spec.name"),
            (spec(cpus_per_task=0), "cpus_per_task"),
        ]
        for s, msg in cases:
            with self.assertRaisesRegex(sw.SpecError, msg):
                plan(s)

    def test_every_offline_opt_formulation_key_is_accepted(self):
        self.assertIn("energy_form", KEYS["formulation"])
        self.assertIn("hip_yaw_max_rad", KEYS["formulation"])
        for k in sorted(KEYS["formulation"]):
            # Only the names are the sweep's to check; offline_opt checks each value per gait.
            base = {"model": os.path.join(MODELS, "cosmos_opt.xml"), "formulation": {k: 0.1}}
            variant = {"name": "v", "formulation": {k: 0.1}}
            plan(spec(base=base))
            plan(spec(axes={"speed_mps": [0.1], "variants": [variant]}))

    def test_keys_offline_opt_does_not_know_or_the_sweep_sets_are_refused(self):
        model = os.path.join(MODELS, "cosmos_opt.xml")
        cases = [
            (spec(base={"model": model, "formulation": {"torque_regularizer": 1e-4}}),
             "unknown key 'torque_regularizer' in spec.base.formulation"),
            (spec(axes={"speed_mps": [0.1], "variants": [
                {"name": "v", "formulation": {"torque_regularizer": 1e-4}}]}),
             r"unknown key 'torque_regularizer' in spec.axes.variants\[0\].formulation"),
            (spec(base={"model": model, "gaits": []}), "unknown key 'gaits' in spec.base"),
            (spec(base={"model": model, "header_out": "h.h"}), "unknown key 'header_out'"),
        ]
        for s, msg in cases:
            with self.assertRaisesRegex(sw.SpecError, msg):
                plan(s)
        plan(spec(base={"model": model, "lbfgs_memory": 6, "accuracy_check": True}))

    def test_config_keys_from_a_program_that_is_not_offline_opt_is_one_line(self):
        for exe in ("/nonexistent/offline_opt", "/bin/true"):
            with self.assertRaisesRegex(sw.SpecError, "config keys") as e:
                sw.config_keys(exe)
            self.assertNotIn("\n", str(e.exception))

    def test_cli_bad_spec_one_line_exit_2(self):
        with tempfile.TemporaryDirectory() as d:
            bad = os.path.join(d, "bad.json")
            with open(bad, "w") as f:
                json.dump(spec(axes={"speed_mps": [9.0]}), f)
            notjson = os.path.join(d, "nj.json")
            with open(notjson, "w") as f:
                f.write("{")
            for argv in (["plan", bad, "--out", d + "/o"], ["run", notjson, "--out", d + "/o"],
                         ["plan", d + "/missing.json", "--out", d + "/o"], ["frobnicate"],
                         ["plan", bad]):
                r = subprocess.run([sys.executable, SWEEP] + argv, capture_output=True, text=True)
                self.assertEqual(r.returncode, 2, argv)
                self.assertEqual(len(r.stderr.strip().split("\n")), 1, r.stderr)
                self.assertTrue(r.stderr.startswith("cosmos_sweep: "), r.stderr)

    def test_help_on_every_command(self):
        for cmd in ([], ["plan"], ["run"], ["submit"], ["status"], ["run-chain"], ["merge"],
                    ["header-to-jsonl"]):
            r = subprocess.run([sys.executable, SWEEP] + cmd + ["--help"], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, cmd)
            self.assertIn("usage:", r.stdout)

    def test_plan_written_and_other_spec_refused(self):
        with tempfile.TemporaryDirectory() as d:
            p = plan(spec())
            sw.write_plan(p, d, "{}")
            with open(os.path.join(d, "chains", "c000", "chain.json")) as f:
                cfg = json.load(f)
            self.assertEqual([g["speed_mps"] for g in cfg["gaits"]], [0.0, 0.1, 0.2])
            self.assertEqual(cfg["gaits"][0]["warm_start"], "none")
            sw.write_plan(p, d, "{}")  # same plan: resumable
            with self.assertRaisesRegex(sw.SpecError, "another sweep"):
                sw.write_plan(plan(spec(name="other")), d, "{}")


class Logic(unittest.TestCase):
    def test_eta(self):
        e = sw.eta_figures(10, 3, 1, t_start=100.0, now=140.0)
        self.assertEqual((e["remaining"], e["eta_s"]), (6, 60.0))
        self.assertIsNone(sw.eta_figures(10, 0, 0, None, 5.0)["eta_s"])
        self.assertIn("4 remaining", sw.fmt_progress(sw.eta_figures(6, 2, 0, 0.0, 10.0)))

    def test_strip_timing(self):
        a = {"gaits": [{"iterations": 3, "solve_time_s": 1.0, "wall_s": 2}], "throughput": {"x": 1}}
        self.assertEqual(sw.strip_timing(a), {"gaits": [{"iterations": 3}]})

    def test_atomic_write_and_log(self):
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "f.json")
            sw.write_atomic(p, "a")
            sw.write_atomic(p, "b")
            with open(p) as f:
                self.assertEqual(f.read(), "b")
            self.assertEqual(os.listdir(d), ["f.json"])
            log = os.path.join(d, "log.jsonl")
            sw.append_log(log, {"event": "gait", "gait": "g"})
            with open(log, "a") as f:
                f.write('{"torn')  # a killed writer's last line
            self.assertEqual(sw.read_log(log), [{"event": "gait", "gait": "g"}])


FAKE_OPT = r"""#!/usr/bin/python3
# A fake offline_opt for the chain runner's warm-start logic only: gait FAIL_GAIT exits 1,
# every other gait "converges"; it records the warm start it was given. evaluate_only: 1.
import json, os, sys
cfg = json.load(open(sys.argv[1])); out = sys.argv[3]
if cfg.get("evaluate_only"): sys.exit(1)
g = cfg["gaits"][0]
ok = g["name"] != os.environ["FAIL_GAIT"]
with open(os.path.join(out, "seen.json"), "w") as f: json.dump(g.get("warm_start_from"), f)
with open(os.path.join(out, "report.json"), "w") as f: json.dump({"gaits": [{"name": g["name"], "converged": ok}]}, f)
if ok:
    open(os.path.join(out, g["name"] + ".json"), "w").write("{}")
sys.exit(0 if ok else 1)
"""


class ChainRunner(unittest.TestCase):
    def test_failed_gait_chain_goes_on_from_last_good_and_resumes(self):
        with tempfile.TemporaryDirectory() as d:
            fake = os.path.join(d, "fake_offline_opt")
            with open(fake, "w") as f:
                f.write(FAKE_OPT)
            os.chmod(fake, 0o755)
            p = plan(spec(axes={"speed_mps": [0.0, 0.1, 0.2, 0.3]}))
            out = os.path.join(d, "out")
            sw.write_plan(p, out, "{}")
            os.environ["FAIL_GAIT"] = "v0.10_s0.0_h0.10_cosmos"
            self.assertEqual(sw.run_chain(out, p, 0, fake), 1)
            gd = os.path.join(out, "chains", "c000", "gaits")
            seen = {n: json.load(open(os.path.join(gd, n, "seen.json"))) for n in os.listdir(gd)}
            first = "gaits/v0.00_s0.0_h0.10_cosmos/v0.00_s0.0_h0.10_cosmos.json"
            self.assertIsNone(seen["v0.00_s0.0_h0.10_cosmos"])
            self.assertEqual(seen["v0.10_s0.0_h0.10_cosmos"], "../" + first.split("/", 1)[1])
            # after the failure: from the last good neighbour (0.00), not from 0.10
            self.assertEqual(seen["v0.20_s0.0_h0.10_cosmos"], "../" + first.split("/", 1)[1])
            log = [r for r in sw.read_log(os.path.join(out, "chains", "c000", "log.jsonl"))
                   if r["event"] == "gait"]
            self.assertEqual([r["status"] for r in log], ["converged", "failed", "converged", "converged"])
            self.assertEqual(log[2]["warm_start_from"], first)
            # resume: nothing is run again
            os.remove(fake)
            self.assertEqual(sw.run_chain(out, p, 0, fake + "_gone"), 1)
            prog = sw.progress(out, p)
            self.assertEqual((prog["done"], prog["failed"], prog["remaining"]), (3, 1, 0))


class HeaderToJsonl(unittest.TestCase):
    def test_same_fields_as_gaitlib_dump(self):
        """gaits.jsonl is made by this conversion, so every gaitlib_dump field is there."""
        dump = json.loads(subprocess.run([os.environ["GAITLIB_DUMP"]], capture_output=True,
                                         text=True, check=True).stdout)
        with open(os.environ["COSMOS_HEADER"]) as f:
            recs = sw.header_to_records(f.read())
        self.assertEqual(len(recs), len(dump["gaits"]))
        for d, r in zip(dump["gaits"], recs):
            for k, v in d.items():
                self.assertEqual(r[k], v, "%s.%s" % (d["name"], k))
            self.assertEqual(len(r["q"]), dump["nphase"])

    def test_scenario_lookup_reads_either(self):
        """tools/scenario/opt_vs_sim.header_lookup on {"gaits": JSONL lines} == on gaitlib_dump."""
        sys.path.insert(0, os.path.join(os.path.dirname(SWEEP), "..", "..", "tools", "scenario"))
        import opt_vs_sim
        dump = json.loads(subprocess.run([os.environ["GAITLIB_DUMP"]], capture_output=True,
                                         text=True, check=True).stdout)
        with open(os.environ["COSMOS_HEADER"]) as f:
            lines = [json.dumps(r) for r in sw.header_to_records(f.read())]
        lib = {"gaits": [json.loads(l) for l in lines]}
        build = os.path.dirname(os.path.dirname(os.environ["GAITLIB_DUMP"]))  # BUILD/gaitlib/
        for v in (0.0, 0.25, 0.7, 1.2):
            a, b = opt_vs_sim.header_lookup(dump, v, build), opt_vs_sim.header_lookup(lib, v, build)
            self.assertEqual(a["mixed"], b["mixed"])
            for k in ("com_x", "q", "tau", "step_time"):
                self.assertTrue((a[k] == b[k]).all(), k)

    def test_gaitlib_dump_reads_the_data_file(self):
        """gaitlib_dump --data gaits.jsonl (lines as the sweep writes them, with the sweep's
        extra fields) prints the same gaits as gaitlib_dump on the compiled-in header."""
        dump = json.loads(subprocess.run([os.environ["GAITLIB_DUMP"]], capture_output=True,
                                         text=True, check=True).stdout)
        with open(os.environ["COSMOS_HEADER"]) as f:
            recs = sw.header_to_records(f.read())
        for r in recs:
            r.update(axes={"speed_mps": r["target_speed"], "variant": "cosmos"}, chain="c000",
                     warm_start_from=None)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "gaits.jsonl")
            with open(path, "w") as f:
                f.write("".join(json.dumps(r, sort_keys=True) + "\n" for r in recs))
            out = subprocess.run([os.environ["GAITLIB_DUMP"], "--data", path],
                                 capture_output=True, text=True, check=True).stdout
            data = json.loads(out)
            self.assertEqual(data["nphase"], dump["nphase"])
            self.assertEqual(data["data_file"], path)
            self.assertEqual(data["gaits"], dump["gaits"])
            # a line cut short, a missing field: exit 4, one stderr line naming the line
            bad = json.dumps(recs[0], sort_keys=True)
            short = dict(recs[0])
            del short["tau"]
            for second in (bad[:-40], json.dumps(short)):
                with open(path, "w") as f:
                    f.write(bad + "\n" + second + "\n")
                r = subprocess.run([os.environ["GAITLIB_DUMP"], "--data", path],
                                   capture_output=True, text=True)
                self.assertEqual(r.returncode, 4)
                self.assertEqual(len(r.stderr.strip().splitlines()), 1)
                self.assertIn("gaits.jsonl:2:", r.stderr)
            r = subprocess.run([os.environ["GAITLIB_DUMP"], "--data", os.path.join(d, "none")],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 4)


if __name__ == "__main__":
    unittest.main(verbosity=1)
