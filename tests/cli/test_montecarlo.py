#!/usr/bin/env python3
"""fcs_sim montecarlo: the same campaign gives the same runs whatever --jobs,
every draw lies in the configured ranges, the summary covers every metric, and
a bad campaign file exits 2 naming the file and the key."""
import argparse
import csv
import json
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

ARGS = None
METRICS = ("rms_post_phi_deg", "rms_post_alpha_deg", "rms_post_beta_deg", "roll_settle_s", "roll_overshoot_pct",
           "max_surface_deg")


def campaign(tmp, seed, jobs, *extra):
    out = tmp / f"mc_s{seed}_j{jobs}"
    r = subprocess.run([ARGS.fcs_sim, "montecarlo", "--runs", "6", "--jobs", str(jobs), "--seed", str(seed),
                        "--duration", "8", "--ekf", "both", "--out", str(out), "--no-progress", *extra],
                       capture_output=True, text=True, timeout=300)
    return r, out


class MonteCarlo(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="fcs_mc_"))
        cls.r1, cls.out1 = campaign(cls.tmp, 7, 1)
        cls.r2, cls.out2 = campaign(cls.tmp, 7, 2)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_runs_do_not_depend_on_the_number_of_jobs(self):
        self.assertEqual(self.r1.returncode, 0, self.r1.stderr)
        self.assertEqual(self.r2.returncode, 0, self.r2.stderr)
        self.assertEqual((self.out1 / "runs.csv").read_text(), (self.out2 / "runs.csv").read_text())

    def test_every_run_and_feed_has_a_row_with_draws_in_range(self):
        with open(self.out1 / "runs.csv") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(sorted((int(r["run"]), r["feed"]) for r in rows),
                         sorted((i, f) for i in range(6) for f in ("ekf_in", "ekf_out")))
        for r in rows:
            for g in ("CL", "CD", "CY", "Cl", "Cm", "Cn"):
                self.assertLessEqual(abs(float(r[f"F_{g}"])), 0.3 + 1e-9)
            self.assertLessEqual(abs(float(r["actuator_bias_deg"])), 0.5 + 1e-9)
            self.assertTrue(19.0 <= float(r["trim_speed_mps"]) <= 25.0)
            for c in ("phi", "alpha", "beta"):
                self.assertTrue(0.0 <= float(r[f"d1_{c}_radps"]) <= 0.05)
        self.assertGreater(len({r["noise_seed"] for r in rows}), 1, "every run has a noise seed of its own")

    def test_another_seed_draws_other_runs(self):
        r, out = campaign(self.tmp, 8, 2)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotEqual((out / "runs.csv").read_text(), (self.out1 / "runs.csv").read_text())

    def test_summary_has_every_metric_and_the_shares(self):
        s = json.loads((self.out1 / "summary.json").read_text())
        for feed in ("ekf_in", "ekf_out"):
            self.assertTrue(0.0 <= s[feed]["stable_share"] <= 1.0)
            self.assertTrue(0.0 <= s[feed]["within_targets_share"] <= s[feed]["stable_share"])
            for m in METRICS:
                self.assertIn("p95", s[feed][m])
                self.assertIn("target", s[feed][m])
        self.assertIn("EKF in: 6 runs", self.r1.stdout)
        self.assertIn("EKF out: 6 runs", self.r1.stdout)

    def test_a_bad_campaign_file_is_refused_naming_file_and_key(self):
        cases = {"min_above_max.yaml": ("uncertainty_F: {min: 0.3, max: -0.3}\nactuator_bias_deg: {min: 0, max: 0}\n"
                                        "disturbance_radps: {min: 0, max: 0}\ntrim_speed_mps: {min: 22, max: 22}\n",
                                        "uncertainty_F"),
                 "unknown_key.yaml": ("uncertainty_F: {min: 0, max: 0}\nactuator_bias_deg: {min: 0, max: 0}\n"
                                      "disturbance_radps: {min: 0, max: 0}\ntrim_speed_mps: {min: 22, max: 22}\n"
                                      "wind: {min: 0, max: 1}\n", "wind"),
                 "not_a_number.yaml": ("uncertainty_F: {min: x, max: 0}\nactuator_bias_deg: {min: 0, max: 0}\n"
                                       "disturbance_radps: {min: 0, max: 0}\ntrim_speed_mps: {min: 22, max: 22}\n",
                                       "uncertainty_F.min"),
                 "missing_key.yaml": ("uncertainty_F: {min: 0, max: 0}\n", "actuator_bias_deg"),
                 "out_of_range.yaml": ("uncertainty_F: {min: 0, max: 0}\nactuator_bias_deg: {min: 0, max: 0}\n"
                                       "disturbance_radps: {min: 0, max: 0}\ntrim_speed_mps: {min: 2, max: 22}\n",
                                       "trim_speed_mps.min")}
        for name, (text, key) in cases.items():
            path = self.tmp / name
            path.write_text(text)
            r, out = campaign(self.tmp, 1, 1, "--campaign", str(path))
            self.assertEqual(r.returncode, 2, f"{name}: {r.stderr}")
            self.assertIn(str(path), r.stderr, name)
            self.assertIn(key, r.stderr, name)
            self.assertFalse((out / "runs.csv").exists(), f"{name}: nothing may be written")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--fcs-sim", required=True)
    ARGS, rest = parser.parse_known_args()
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
