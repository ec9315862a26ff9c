#!/usr/bin/env python3
"""fcs_sim montecarlo: the same campaign gives the same runs whatever --jobs,
every draw lies in the configured ranges, the summary covers every metric, and
a bad campaign file exits 2 naming the file and the key. Sharded campaigns
(--shard I/N, then merge) give the one-machine campaign's files byte for byte,
and merge refuses shards of another campaign, missing and duplicate runs."""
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
           "max_surface_deg", "roll_iae_deg_s", "roll_settle_before_next_step_s")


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


# The sharded campaign: 10 runs in 4 shards hold runs 0..1, 2..4, 5..6 and 7..9.
# 14 s reaches past the noise switch-on at 12 s, so the tracking RMS is not all zeros.
SHARDED = ("--runs", "10", "--seed", "5", "--duration", "14", "--ekf", "both", "--no-progress")


def fcs_sim(*args):
    return subprocess.run([ARGS.fcs_sim, *args], capture_output=True, text=True, timeout=300)


class ShardedCampaign(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="fcs_mc_shards_"))
        cls.whole = fcs_sim("montecarlo", *SHARDED, "--jobs", "2", "--out", str(cls.tmp / "whole"))
        cls.shards = [fcs_sim("montecarlo", *SHARDED, "--jobs", "1", "--shard", f"{i}/4", "--out",
                              str(cls.tmp / f"s{i}")) for i in range(4)]
        cls.dirs = [str(cls.tmp / f"s{i}") for i in range(4)]

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def setUp(self):
        self.assertEqual(self.whole.returncode, 0, self.whole.stderr)
        for r in self.shards:
            self.assertEqual(r.returncode, 0, r.stderr)

    def merge(self, name, *dirs):
        out = self.tmp / name
        return fcs_sim("montecarlo", "merge", str(out), *dirs), out

    def test_a_shard_flies_only_its_block_of_runs_and_says_so(self):
        """GIVEN a 10-run campaign split in 4 shards
        WHEN shard 1/4 is flown
        THEN its runs.csv holds runs 2..4 with both feeds, rows identical to the one-machine campaign's,
        its shard.json names the campaign hash, the shard and the runs it holds, and its table says shard 1/4."""
        shard = self.tmp / "s1"
        meta = json.loads((shard / "shard.json").read_text())
        self.assertEqual((meta["shard"], meta["shards"], meta["first_run"], meta["run_count"]), (1, 4, 2, 3))
        self.assertEqual(meta["campaign"]["runs"], 10)
        self.assertRegex(meta["campaign_hash"], r"^sha256:[0-9a-f]{64}$")
        whole_summary = json.loads((self.tmp / "whole" / "summary.json").read_text())
        self.assertEqual(meta["campaign_hash"], whole_summary["campaign_hash"])
        whole_rows = (self.tmp / "whole" / "runs.csv").read_text().splitlines()
        shard_rows = (shard / "runs.csv").read_text().splitlines()
        self.assertEqual(shard_rows[0], whole_rows[0], "same header")
        self.assertEqual(shard_rows[1:], whole_rows[1 + 2 * 2:1 + 5 * 2], "runs 2..4, each with ekf_in and ekf_out")
        self.assertIn("shard 1/4", self.shards[1].stdout)
        self.assertIn("EKF in: 3 runs", self.shards[1].stdout)
        self.assertFalse((shard / "summary.json").exists(), "a shard's summary is not the campaign's")

    def test_merging_four_shards_gives_the_one_machine_campaign_byte_for_byte(self):
        """GIVEN the 4 shards of a campaign, each flown with another --jobs than the one-machine campaign
        WHEN they are merged, in any order
        THEN OUT/summary.json and OUT/runs.csv are byte for byte the one-machine campaign's, and so is the table."""
        r, out = self.merge("merged", self.dirs[2], self.dirs[0], self.dirs[3], self.dirs[1])
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in ("summary.json", "runs.csv"):
            self.assertEqual((out / name).read_bytes(), (self.tmp / "whole" / name).read_bytes(), name)
        table = self.whole.stdout[:self.whole.stdout.rindex("\n\n")]
        self.assertIn(table, r.stdout)
        self.assertEqual(sorted(p.name for p in out.iterdir()), ["runs.csv", "summary.json"], "no temporary file left")

    def test_a_shard_of_another_campaign_is_refused_naming_it_and_both_hashes(self):
        """GIVEN shards 0, 2, 3 of the campaign and shard 1 of the same campaign with another seed
        WHEN they are merged
        THEN merge exits 2 naming the other campaign's shard directory and both campaign hashes, and writes nothing."""
        other = self.tmp / "other_seed"
        args = list(SHARDED)
        args[args.index("--seed") + 1] = "6"
        r = fcs_sim("montecarlo", *args, "--shard", "1/4", "--out", str(other))
        self.assertEqual(r.returncode, 0, r.stderr)
        r, out = self.merge("merged_other", self.dirs[0], str(other), self.dirs[2], self.dirs[3])
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn(str(other), r.stderr)
        for d in (self.dirs[0], str(other)):
            self.assertIn(json.loads((Path(d) / "shard.json").read_text())["campaign_hash"], r.stderr)
        self.assertIn("seed", r.stderr)
        self.assertFalse(out.exists())

    def test_a_missing_shard_is_refused_naming_the_missing_runs_and_the_shard(self):
        """GIVEN shards 0, 1 and 3 of 4
        WHEN they are merged
        THEN merge exits 2 naming runs 5..6 and shard 2/4, which should hold them, and writes nothing."""
        r, out = self.merge("merged_missing", self.dirs[0], self.dirs[1], self.dirs[3])
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("5..6", r.stderr)
        self.assertIn("shard 2/4", r.stderr)
        self.assertFalse(out.exists())

    def test_a_duplicate_shard_is_refused_naming_the_run_and_both_directories(self):
        """GIVEN the 4 shards and a copy of shard 1 in another directory
        WHEN all 5 are merged
        THEN merge exits 2 naming run 2 and both directories that hold it, and writes nothing."""
        copy = self.tmp / "s1_copy"
        shutil.copytree(self.dirs[1], copy, dirs_exist_ok=True)
        r, out = self.merge("merged_duplicate", *self.dirs, str(copy))
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("run 2 ", r.stderr)
        self.assertIn(self.dirs[1] + " ", r.stderr)
        self.assertIn(str(copy), r.stderr)
        self.assertFalse(out.exists())

    def test_bad_shard_values_exit_2_naming_the_value_and_what_is_allowed(self):
        """GIVEN --runs 10
        WHEN --shard is not I/N with 0 <= I < N <= 10
        THEN fcs_sim exits 2 naming the value and the allowed range, before flying or writing anything."""
        for value, allowed in (("4/4", "0..3"), ("0/11", "1..10"), ("1/0", "1..10"), ("-1/4", "0 <= I < N"),
                               ("abc", "I/N"), ("1/4x", "I/N"), ("", "I/N")):
            out = self.tmp / "bad_shard"
            r = fcs_sim("montecarlo", *SHARDED, "--shard", value, "--out", str(out))
            self.assertEqual(r.returncode, 2, f"--shard {value!r}: {r.stderr}")
            self.assertIn(f"--shard '{value}'", r.stderr)
            self.assertIn(allowed, r.stderr, value)
            self.assertFalse(out.exists(), value)

    def test_an_out_that_cannot_be_a_directory_fails_before_any_run_flies(self):
        """GIVEN --out naming a plain file (a batch task given a bad path)
        WHEN a shard is started
        THEN fcs_sim exits 2 naming the path, having flown nothing (no table printed)."""
        blocker = self.tmp / "a_file"
        blocker.write_text("")
        r = fcs_sim("montecarlo", *SHARDED, "--shard", "0/4", "--out", str(blocker))
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn(f"--out {blocker}", r.stderr)
        self.assertNotIn("EKF in:", r.stdout)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--fcs-sim", required=True)
    ARGS, rest = parser.parse_known_args()
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
