#!/usr/bin/env python3
"""The architecture's main invariant (DESIGN.md): the node set in lockstep
gives bit-identical actuator commands and truth to fcs_sim for the same config
and seed, EKF in and EKF out, and with sensor faults (dropouts, spikes): the
validation and failsafes run on sample time in both, so a fault run is
deterministic too; and with a hot standby of the controller and the EKF beside
them, whose samples the plant and the controller never use while the primaries
live (writer_arbiter.hpp). The set is started as a user starts it, fcs_launch run
--set sim (config/nodesets/sim.yaml). Each run stays in its own network namespace."""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "launch_scripts"))
from fcs_harness.netns import run_isolated  # noqa: E402
from fcs_harness.traces import exact, read_csv  # noqa: E402
from nodeset import NODES, NodeSet  # noqa: E402

ARGS = None
STEPS = 12000

# (fcs_sim's trace column, fcs_record's: the IDL field names, docs/recording.md)
TRUTH_PAIRS = [("true_phi_rad", "x[6]"), ("true_theta_rad", "x[7]"), ("true_psi_rad", "x[8]"),
               ("true_alpha_rad", "alpha_rad"), ("true_beta_rad", "beta_rad"), ("true_p_radps", "x[9]"),
               ("true_q_radps", "x[10]"), ("true_r_radps", "x[11]"), ("true_V_mps", "V_mps"),
               ("surf_da_rad", "surface_rad[0]"), ("surf_de_rad", "surface_rad[1]"), ("surf_dr_rad", "surface_rad[2]")]
CMD_COLUMNS = [("cmd_da_rad", "delta_cmd_rad[0]"), ("cmd_de_rad", "delta_cmd_rad[1]"), ("cmd_dr_rad", "delta_cmd_rad[2]")]


# Faults for the fault run (noise.yaml): short dropout bursts, a 0.5 s loss of every
# estimator channel (hold trim, then nominal), and rate spikes for the NIS gate.
FAULTS = """faults:
  - {kind: dropout, channels: [alpha, beta, p, q, r], start_s: 20, end_s: 25, probability: 0.05, burst_samples: 3}
  - {kind: dropout, channels: [alpha, beta, p, q, r], start_s: 30, end_s: 30.5, probability: 1, burst_samples: 1}
  - {kind: spike, channels: [p, q], start_s: 35, end_s: 45, probability: 0.02, magnitude: 30}
"""


# Faults the FDI isolates (failsafe.yaml fdi, docs/fault-tolerance.md): q stuck, an alpha
# bias step and a beta drift, each returning after the fault; the isolation changes the
# EKF's updates and the controller's mode, so lockstep must follow it bit for bit.
FDI_FAULTS = """faults:
  - {kind: stuck, channels: [q], start_s: 30, end_s: 33}
  - {kind: bias, channels: [alpha], start_s: 36, end_s: 40, magnitude: 2}
  - {kind: drift, channels: [beta], start_s: 44, end_s: 50, magnitude: 1}
"""


STANDBYS = ("ekf", "controller")


def fly_lockstep(run_dir, ekf, domain, config=None, standby=False):
    """Inside the namespace: the set sim through fcs_launch (its recorder, the four nodes, their
    standbys, then the plant); returns the launcher's wall time."""
    extra = [*(["--config", config] if config else []),
             *(["--standby", ",".join(f"fcs_{n}_node" for n in STANDBYS)] if standby else [])]
    with NodeSet(ARGS.bin_dir, run_dir, domain) as ns:
        t0 = time.monotonic()
        ns.launch("sim", "--ekf", ekf, "--record-format", "csv", "--record", str(run_dir / "rec"), *extra)
        rc = ns.wait("fcs_launch", timeout=180)
        wall = time.monotonic() - t0
        assert rc == 0, f"fcs_launch exited {rc}:\n{ns.log('fcs_launch')}"
    (run_dir / "wall_s").write_text(f"{wall:.3f}\n")


class LockstepMatchesSim(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="fcs_lockstep_"))
        subprocess.run([ARGS.fcs_sim, "run", "--ekf", "both", "--out", str(cls.tmp / "sim")], check=True,
                       stdout=subprocess.DEVNULL)
        cls.faults = cls.config_with(FAULTS, "faults")
        cls.fdi_faults = cls.config_with(FDI_FAULTS, "fdi_faults")

    @classmethod
    def config_with(cls, faults, name):
        """A copy of config/ whose noise.yaml has these faults, and fcs_sim's EKF-in run of it
        (in sim_NAME); returns the copy's directory."""
        config = cls.tmp / f"config_{name}"
        shutil.copytree(Path(__file__).resolve().parents[2] / "config", config)
        noise = config / "noise.yaml"
        noise.write_text(noise.read_text().replace("faults: []\n", faults))
        subprocess.run([ARGS.fcs_sim, "run", "--ekf", "in", "--config", str(config), "--out",
                        str(cls.tmp / f"sim_{name}")], check=True, stdout=subprocess.DEVNULL)
        return config

    @classmethod
    def tearDownClass(cls):
        if not os.environ.get("FCS_KEEP_TEST_DIRS"):
            shutil.rmtree(cls.tmp)

    def check(self, ekf, domain, faults=False, standby=False, fdi_faults=False):
        run_dir = self.tmp / (f"nodeset_{ekf}{'_faults' if faults else ''}{'_fdi_faults' if fdi_faults else ''}"
                              f"{'_standby' if standby else ''}")
        config = self.faults if faults else self.fdi_faults if fdi_faults else None
        rc = run_isolated([sys.executable, __file__, "--inner", str(run_dir), ekf, str(domain), "--bin-dir",
                           ARGS.bin_dir, "--fcs-sim", ARGS.fcs_sim, *(["--config", str(config)] if config else []),
                           *(["--standby"] if standby else [])],
                          timeout=300)
        self.assertEqual(rc, 0, "node set run failed")
        # fcs_launch knew every node READY from fcs/health, and its summary has every step.
        launched = (run_dir / "fcs_launch.log").read_text()
        self.assertIn("every node READY (fcs/health)", launched)
        nodes = [f"fcs_{n}_node" for n in (*NODES, "plant")] + ([f"fcs_{n}_node_standby" for n in STANDBYS]
                                                                 if standby else [])
        for node in nodes:
            m = re.search(rf"fcs_launch: {node}\s+\S+\s+(\d+) .* exited 0", launched)
            self.assertIsNotNone(m, f"no summary line of {node} that exited 0:\n{launched}")
            if not node.endswith("_standby"):  # (nothing waits for a standby in lockstep)
                self.assertEqual(int(m.group(1)), STEPS, node)
        self.assertTrue((run_dir / "fcs_launch" / "result").read_text().startswith("0 "))
        sim_dir = "sim_faults" if faults else "sim_fdi_faults" if fdi_faults else "sim"
        sim = read_csv(self.tmp / sim_dir / f"trace_ekf_{ekf}.csv")
        truth = read_csv(run_dir / "rec" / "plant_truth.csv")
        every_cmd = read_csv(run_dir / "rec" / "actuators_command.csv")
        cmd = [c for c in every_cmd if c["header.strength"] == "2"]  # the primary's (the recorder keeps every writer's)
        self.assertEqual(len({c["writer"] for c in cmd}), 1, "one primary command writer")
        self.assertEqual((len(sim), len(truth), len(cmd)), (STEPS, STEPS, STEPS))
        for k, (s, t, c) in enumerate(zip(sim, truth, cmd)):
            self.assertEqual((int(t["header.step"]), int(c["header.step"])), (k, k))
            for a, b in TRUTH_PAIRS:
                self.assertTrue(exact(s[a], t[b]), f"truth {a} differs at step {k}: {s[a]} vs {t[b]}")
            for a, b in CMD_COLUMNS:
                self.assertTrue(exact(s[a], c[b]), f"{a} differs at step {k}: {s[a]} vs {c[b]}")
        # The plant flew step k on the primary's command k-1, never on another writer's.
        for k in range(1, STEPS):
            flown = [truth[k][f"delta_cmd_rad[{i}]"] for i in range(3)]
            self.assertEqual([float(v).hex() for v in flown], [float(cmd[k - 1][c]).hex() for _, c in CMD_COLUMNS],
                             f"the plant's command at step {k}")
        if fdi_faults:
            # The estimate's isolated channels and the controller's mode, step for step as fcs_sim's.
            est = read_csv(run_dir / "rec" / "estimate.csv")
            status = read_csv(run_dir / "rec" / "controller_status.csv")
            self.assertEqual((len(est), len(status)), (STEPS, STEPS))
            isolated = [int(s["fdi_isolated"]) for s in sim]
            self.assertEqual([int(e["isolated"]) for e in est], isolated)
            self.assertEqual([int(float(c["mode"])) for c in status], [int(s["mode"]) for s in sim])
            self.assertEqual({isolated[k] for k in range(STEPS)} >= {0, 1 << 0, 1 << 1, 1 << 3}, True,
                             "q, alpha and beta were each isolated")
            health = read_csv(run_dir / "rec" / "health.csv")
            details = {h["detail"] for h in health if h["node"] == "fcs_controller_node"}
            self.assertIn("isolated: q stuck", details)
        if standby:
            standby_rows = [c for c in every_cmd if c["header.strength"] == "1"]
            self.assertGreater(len(standby_rows), STEPS // 2, "the standby controller commanded along")
            health = read_csv(run_dir / "rec" / "health.csv")
            for node in ("fcs_plant_node", "fcs_controller_node"):  # they saw the standbys' samples, used none
                self.assertGreater(max(int(float(h["foreign_samples"])) for h in health if h["node"] == node), 0, node)
        print(f"EKF {ekf}{' + standbys' if standby else ''}: {STEPS} steps bit-identical, "
              f"lockstep wall {(run_dir / 'wall_s').read_text().strip()} s")

    def test_ekf_in_is_bit_identical(self):
        self.check("in", 40 + os.getpid() % 50)

    def test_ekf_out_is_bit_identical(self):
        self.check("out", 100 + os.getpid() % 50)

    def test_with_sensor_faults_is_bit_identical(self):
        self.check("in", 160 + os.getpid() % 50, faults=True)

    def test_with_channels_the_fdi_isolates_is_bit_identical(self):
        self.check("in", 20 + os.getpid() % 20, fdi_faults=True)

    def test_with_a_standby_controller_and_ekf_is_bit_identical(self):
        self.check("in", 210 + os.getpid() % 20, standby=True)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("--fcs-sim", required=True)
    parser.add_argument("--inner", nargs=3, metavar=("RUN_DIR", "EKF", "DOMAIN"))
    parser.add_argument("--config", help="config directory of the run (--inner)")
    parser.add_argument("--standby", action="store_true", help="with standbys of the EKF and controller (--inner)")
    ARGS, rest = parser.parse_known_args()
    if ARGS.inner:
        fly_lockstep(Path(ARGS.inner[0]), ARGS.inner[1], int(ARGS.inner[2]), ARGS.config, ARGS.standby)
        sys.exit(0)
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
