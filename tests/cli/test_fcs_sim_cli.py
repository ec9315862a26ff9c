#!/usr/bin/env python3
"""End-to-end tests of fcs_sim: what a user sees on the command line."""
import argparse
import csv
import json
import math
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

ARGS = None


def fcs_sim(*args, check=True):
    proc = subprocess.run([ARGS.fcs_sim, *args], capture_output=True, text=True, timeout=120)
    if check and proc.returncode != 0:
        raise AssertionError(f"fcs_sim {' '.join(args)} exited {proc.returncode}: {proc.stderr}")
    return proc


class RunCommand(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="fcs_cli_"))
        cls.out = cls.tmp / "run"
        cls.proc = fcs_sim("run", "--scenario", "paper", "--ekf", "both", "--duration", "14",
                           "--seed", "3", "--out", str(cls.out), "--config", ARGS.config)
        cls.metrics = json.loads((cls.out / "metrics.json").read_text())

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_prints_a_metrics_table_with_both_runs(self):
        self.assertIn("EKF in", self.proc.stdout)
        self.assertIn("EKF out", self.proc.stdout)
        self.assertIn("tracking RMS t>=12 s, beta [deg]", self.proc.stdout)

    def test_metrics_json_has_every_documented_key(self):
        m = self.metrics
        for key in ("scenario", "seed", "wall_s", "runs"):
            self.assertIn(key, m)
        self.assertEqual(m["scenario"], "paper")
        self.assertEqual(m["seed"], 3)
        self.assertEqual(set(m["runs"]), {"ekf_in", "ekf_out"})
        for run in m["runs"].values():
            for ch in ("phi", "alpha", "beta"):
                for part in ("pre12", "post12"):
                    stats = run["tracking_deg"][ch][part]
                    self.assertTrue(math.isfinite(stats["mean_abs"]) and math.isfinite(stats["rms"]))
            self.assertGreaterEqual(len(run["steps"]), 1)
            for step in run["steps"]:
                self.assertEqual(set(step) >= {"channel", "t", "window_s", "rise_s", "settle2_s", "overshoot_pct",
                                               "iae_deg_s", "rate_limited_s", "settle2_before_next_step_s",
                                               "overshoot_before_next_step_pct"}, True)
                self.assertIn(step["channel"], ("phi", "alpha", "beta"))
                self.assertTrue(step["settle2_s"] is None or step["settle2_s"] >= 0)
            for st in ("alpha", "beta", "p", "q", "r"):
                est = run["estimation_rms_post12"][st]
                self.assertGreater(est["raw"], 0.0)
                self.assertGreater(est["ekf"], 0.0)
            self.assertEqual(set(run["surface_std_post12_deg"]), {"da", "de", "dr"})
            self.assertLessEqual(run["max_abs_surface_deg"], 25.0 + 1e-9)
            self.assertIs(run["finite"], True)

    def test_writes_one_lossless_trace_per_run(self):
        for name in ("trace_ekf_in.csv", "trace_ekf_out.csv"):
            with open(self.out / name) as f:
                rows = list(csv.DictReader(f))
            self.assertEqual(len(rows), 14 * 200)
            for col in ("t_s", "yr_phi_rad", "yc_phi_rad", "true_beta_rad", "meas_beta_rad", "est_beta_rad",
                        "cmd_da_rad", "surf_da_rad"):
                self.assertIn(col, rows[0])
            # %.17g: a double survives the text round trip.
            self.assertEqual(float(rows[-1]["t_s"]), 2799 * 0.005)

    def test_same_seed_reproduces_the_trace_byte_for_byte(self):
        again = self.tmp / "again"
        fcs_sim("run", "--ekf", "in", "--duration", "14", "--seed", "3", "--out", str(again), "--config", ARGS.config)
        self.assertEqual((again / "trace_ekf_in.csv").read_bytes(), (self.out / "trace_ekf_in.csv").read_bytes())


class TrimAndLinearize(unittest.TestCase):
    def test_a_preset_and_a_param_change_the_flight_and_the_param_wins(self):
        # GIVEN the fast_roll preset, then a --param setting its filter 1 back to the default 8 rad/s
        def roll_settle(name, *overrides):
            out = Path(tempfile.mkdtemp(prefix="fcs_cli_preset_")) / name
            try:
                fcs_sim("run", "--ekf", "in", "--duration", "8", *overrides, "--out", str(out), "--config", ARGS.config)
                return json.loads((out / "metrics.json").read_text())["runs"]["ekf_in"]["steps"][0]["settle2_s"]
            finally:
                shutil.rmtree(out.parent)
        plain = roll_settle("plain")
        fast = roll_settle("fast", "--preset", "fast_roll")
        back = roll_settle("back", "--preset", "fast_roll", "--param", "controller.filter1.wn_radps=8")
        # THEN the preset settles the roll step faster, and the later --param changes it again
        self.assertLess(fast, plain)
        self.assertNotEqual(back, fast)

    def test_trim_prints_the_documented_json(self):
        j = json.loads(fcs_sim("trim", "--speed", "22", "--config", ARGS.config).stdout)
        for key in ("V", "alpha_deg", "de_deg", "T_N"):
            self.assertIn(key, j["trim"])
        self.assertAlmostEqual(j["trim"]["V"], 22.0)
        self.assertLess(j["trim"]["residual"], 1e-9)

    def test_uncertainty_changes_the_trim(self):
        nominal = json.loads(fcs_sim("trim", "--speed", "22", "--uncertainty", "0", "--config", ARGS.config).stdout)
        actual = json.loads(fcs_sim("trim", "--speed", "22", "--config", ARGS.config).stdout)
        # 30 % more lift slope -> less incidence needed for the same lift.
        self.assertLess(actual["trim"]["alpha_deg"], nominal["trim"]["alpha_deg"])

    def test_linearize_sorts_stable_modes(self):
        j = json.loads(fcs_sim("linearize", "--speed", "22", "--uncertainty", "0", "--config", ARGS.config).stdout)
        modes = j["modes"]
        self.assertEqual(set(modes), {"short_period", "phugoid", "roll", "dutch_roll", "spiral"})
        for name in ("short_period", "phugoid", "dutch_roll"):
            self.assertGreater(modes[name]["im"], 0.0, name)
            self.assertLess(modes[name]["re"], 0.0, name)
        self.assertLess(modes["roll"]["re"], modes["spiral"]["re"])
        self.assertGreater(modes["short_period"]["wn"], modes["phugoid"]["wn"])
        self.assertEqual((len(j["A"]), len(j["A"][0]), len(j["B"][0])), (12, 12, 3))


class BadInput(unittest.TestCase):
    def setUp(self):
        self.tmp = Path(tempfile.mkdtemp(prefix="fcs_badcfg_"))
        self.cfg = self.tmp / "config"
        shutil.copytree(ARGS.config, self.cfg)

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def run_with_config(self):
        return fcs_sim("run", "--duration", "1", "--out", str(self.tmp / "out"), "--config", str(self.cfg),
                       check=False)

    def test_out_of_range_value_exits_2_naming_file_and_key(self):
        path = self.cfg / "controller.yaml"
        text = path.read_text()
        self.assertIn("c1: 0.98", text)
        path.write_text(text.replace("c1: 0.98", "c1: 1.5", 1))
        proc = self.run_with_config()
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertIn("controller.yaml", proc.stderr)
        self.assertIn("c1", proc.stderr)
        self.assertFalse((self.tmp / "out" / "metrics.json").exists(), "a bad config must produce no results")

    def test_missing_key_exits_2_naming_the_key(self):
        path = self.cfg / "actuators.yaml"
        lines = [l for l in path.read_text().splitlines() if not l.startswith("zeta:")]
        path.write_text("\n".join(lines) + "\n")
        proc = self.run_with_config()
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertIn("actuators.yaml", proc.stderr)
        self.assertIn("zeta", proc.stderr)

    def test_malformed_yaml_exits_2(self):
        (self.cfg / "ekf.yaml").write_text("qx_factor: [unclosed\n")
        proc = self.run_with_config()
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertIn("ekf.yaml", proc.stderr)

    def test_bad_command_line_exits_2(self):
        proc = fcs_sim("run", "--ekf", "sideways", "--out", str(self.tmp / "o"), check=False)
        self.assertEqual(proc.returncode, 2)
        self.assertIn("--ekf", proc.stderr)

    def test_bad_param_or_preset_exits_2_naming_it(self):
        proc = fcs_sim("run", "--param", "controller.c1=2", "--duration", "1", "--out", str(self.tmp / "o"),
                       "--config", str(self.cfg), check=False)
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertIn("--param controller.c1=2", proc.stderr)
        self.assertIn("must be in (0, 1)", proc.stderr)
        (self.cfg / "presets" / "bad.yaml").write_text("description: x\nparams: [controller.c2=7]\n")
        proc = fcs_sim("run", "--preset", "bad", "--duration", "1", "--out", str(self.tmp / "o"),
                       "--config", str(self.cfg), check=False)
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertIn("bad.yaml: params[0]", proc.stderr)
        self.assertFalse((self.tmp / "o" / "metrics.json").exists(), "a bad override must produce no results")

    def test_unknown_scenario_exits_2_and_lists_the_known_ones(self):
        proc = fcs_sim("run", "--scenario", "loop_the_loop", "--out", str(self.tmp / "o"), "--config", str(self.cfg),
                       check=False)
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertIn("paper", proc.stderr)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--fcs-sim", required=True)
    parser.add_argument("--config", required=True)
    ARGS, rest = parser.parse_known_args()
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
