#!/usr/bin/env python3
"""Lockstep start-up and stalls.

- Start race: the node set and the recorder, started in a random order with
  random gaps while two busy processes load the CPUs, always runs to the end
  with every step of every topic recorded.
- A subscriber that starts after step 0 was published still gets it: the set
  waits at step 0 for the late EKF node, then runs to the end (TRANSIENT_LOCAL
  lockstep readers; with VOLATILE ones the set stalls).
- A missing node or a node that dies mid-run makes the time source fail within
  its --start-timeout / --stall-timeout, naming what it waited for.
- A lockstep node interrupted by SIGTERM before the end exits 128+15, not 0.
Each case runs in its own network namespace (when root) and domain."""
import argparse
import csv
import os
import random
import shutil
import subprocess
import sys
import tempfile
import time
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "launch_scripts"))
from fcs_harness.logs import wait_for_log  # noqa: E402
from fcs_harness.netns import run_isolated  # noqa: E402
from nodeset import NODES, NodeSet, remove_leaked_shm, shm_files  # noqa: E402

ARGS = None
SCENARIO = "roll_step"  # 10 s: 2000 steps
STEPS = 2000
ROUNDS = 10
NODE_NAMES = [f"fcs_{n}_node" for n in NODES]
RECORDED = ["plant_truth", "actuators_command", "estimate", "sensors_clean", "sensors_measured", "reference",
            "controller_status"]


def busy_load(seconds):
    """Two CPU hogs that stop by themselves after `seconds` (and are killed by PID at the end)."""
    code = f"import time\nend = time.monotonic() + {seconds}\nwhile time.monotonic() < end: pass\n"
    return [subprocess.Popen([sys.executable, "-c", code]) for _ in range(2)]


def inner_race(work, domain, seed):
    rng = random.Random(seed)
    hogs = busy_load(ROUNDS * 8)
    try:
        for i in range(ROUNDS):
            run_dir = work / f"round_{i}"
            starts = [("fcs_record", ["--format", "csv", "--mode", "lockstep", "--out", str(run_dir / "rec"), "--count", str(STEPS)])]
            starts += [(n, ["--mode", "lockstep"]) for n in NODE_NAMES]
            starts.append(("fcs_plant_node", ["--mode", "lockstep", "--expect", *NODE_NAMES, "fcs_record"]))
            rng.shuffle(starts)
            with NodeSet(ARGS.bin_dir, run_dir, domain) as ns:
                for name, args in starts:
                    ns.start(name, "--scenario", SCENARIO, *args)
                    time.sleep(rng.uniform(0.0, 0.3))
                for name, _ in starts:
                    rc = ns.wait(name, timeout=60)
                    assert rc == 0, f"round {i} (order {[n for n, _ in starts]}): {name} exited {rc}:\n{ns.log(name)}"
            for topic in RECORDED:
                with open(run_dir / "rec" / f"{topic}.csv") as f:
                    steps = [int(r["header.step"]) for r in csv.DictReader(f)]
                assert steps == list(range(STEPS)), \
                    f"round {i}: {topic} recorded {len(steps)} rows, first {steps[:3]}, not steps 0..{STEPS - 1}"
            print(f"round {i}: order {' '.join(n for n, _ in starts)}: {STEPS} steps, all topics complete",
                  flush=True)
    finally:
        for h in hogs:
            h.kill()
            h.wait()


def inner_late_subscriber(work, domain):
    """The plant starts without waiting for the EKF node and publishes step 0; the EKF node starts 1 s later."""
    with NodeSet(ARGS.bin_dir, work, domain) as ns:
        for n in ("reference", "noise", "controller"):
            ns.start_node(n, "--scenario", SCENARIO)
        ns.start_node("plant", "--scenario", SCENARIO, "--expect", "fcs_reference_node", "--stall-timeout", "5")
        wait_for_log(ns, "fcs_plant_node", "node set ready: step 0")
        time.sleep(1.0)
        ns.start_node("ekf", "--scenario", SCENARIO)
        for name in ["fcs_plant_node", *NODE_NAMES]:
            rc = ns.wait(name, timeout=60)
            assert rc == 0, f"{name} exited {rc}:\n{ns.log(name)}"
        assert "stopping after 2000 steps" in ns.log("fcs_ekf_node"), ns.log("fcs_ekf_node")


def inner_missing_node(work, domain):
    """No controller: the plant gives up after --start-timeout 3 s and names it."""
    with NodeSet(ARGS.bin_dir, work, domain) as ns:
        for n in ("reference", "noise", "ekf"):
            ns.start_node(n, "--scenario", SCENARIO)
        ns.start_node("plant", "--scenario", SCENARIO, "--expect", *NODE_NAMES, "--start-timeout", "3")
        rc = ns.wait("fcs_plant_node", timeout=30)
        log = ns.log("fcs_plant_node")
        assert rc == 1, f"plant exited {rc}, expected 1:\n{log}"
        assert "lockstep stalled" in log and "READY from fcs_controller_node" in log and "--start-timeout" in log, log


def inner_dying_node(work, domain):
    """The controller is killed mid-run: the plant fails within --stall-timeout 2 s, naming the command it waits for."""
    shm_before = shm_files()
    try:
        dying_node_run(work, domain)
    finally:
        remove_leaked_shm(shm_before)  # the killed controller's own segment


def dying_node_run(work, domain):
    with NodeSet(ARGS.bin_dir, work, domain) as ns:
        for n in NODES:
            ns.start_node(n)  # the paper scenario: 60 s, long enough to kill the controller mid-run
        ns.start_node("plant", "--expect", *NODE_NAMES, "--stall-timeout", "2")
        wait_for_log(ns, "fcs_plant_node", "node set ready")
        time.sleep(0.3)
        ns.procs["fcs_controller_node"].kill()
        ns.procs["fcs_controller_node"].wait()
        t0 = time.monotonic()
        rc = ns.wait("fcs_plant_node", timeout=30)
        waited = time.monotonic() - t0
        log = ns.log("fcs_plant_node")
        assert rc == 1, f"plant exited {rc}, expected 1:\n{log}"
        assert "lockstep stalled" in log and "waiting for the command of step" in log and "--stall-timeout" in log, log
        assert waited < 10, f"the plant took {waited:.1f} s to notice (stall timeout 2 s)"


def inner_interrupted(work, domain):
    """SIGTERM to the EKF node mid-run: it stops cleanly but exits 143 (interrupted), not 0."""
    with NodeSet(ARGS.bin_dir, work, domain) as ns:
        for n in NODES:
            ns.start_node(n)
        ns.start_node("plant", "--expect", *NODE_NAMES)
        wait_for_log(ns, "fcs_plant_node", "node set ready")
        time.sleep(0.3)
        ns.procs["fcs_ekf_node"].terminate()
        rc = ns.wait("fcs_ekf_node", timeout=10)
        log = ns.log("fcs_ekf_node")
        assert rc == 143, f"interrupted EKF node exited {rc}, expected 143:\n{log}"
        assert "interrupted by signal 15" in log, log


INNER = {"race": inner_race, "late_subscriber": inner_late_subscriber, "missing_node": inner_missing_node, "dying_node": inner_dying_node,
         "interrupted": inner_interrupted}


class LockstepStart(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="fcs_lockstep_start_"))

    @classmethod
    def tearDownClass(cls):
        if not os.environ.get("FCS_KEEP_TEST_DIRS"):
            shutil.rmtree(cls.tmp)

    def run_case(self, case, domain, *extra, timeout=300):
        rc = run_isolated([sys.executable, __file__, "--bin-dir", ARGS.bin_dir, "--inner", case,
                           str(self.tmp / case), str(domain), *extra], timeout=timeout)
        self.assertEqual(rc, 0, f"case {case} failed (logs in {self.tmp / case}, kept with FCS_KEEP_TEST_DIRS=1)")

    def test_any_start_order_under_load_runs_every_step(self):
        seed = int(os.environ.get("FCS_TEST_SEED", time.time_ns() % 100000))
        print(f"start-race seed {seed} (FCS_TEST_SEED to repeat)")
        self.run_case("race", 150 + os.getpid() % 20, "--seed", str(seed), timeout=600)

    def test_subscriber_started_after_step_0_still_gets_it(self):
        self.run_case("late_subscriber", 130 + os.getpid() % 20)

    def test_missing_node_fails_the_source_naming_it(self):
        self.run_case("missing_node", 171 + os.getpid() % 20)

    def test_dying_node_stalls_the_source_which_fails(self):
        self.run_case("dying_node", 192 + os.getpid() % 20)

    def test_interrupted_lockstep_node_exits_143(self):
        self.run_case("interrupted", 213 + os.getpid() % 19)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("--inner", nargs=3, metavar=("CASE", "RUN_DIR", "DOMAIN"))
    parser.add_argument("--seed", type=int, default=1)
    ARGS, rest = parser.parse_known_args()
    if ARGS.inner:
        case, run_dir, domain = ARGS.inner
        run_dir = Path(run_dir)
        run_dir.mkdir(parents=True, exist_ok=True)
        if case == "race":
            inner_race(run_dir, int(domain), ARGS.seed)
        else:
            INNER[case](run_dir, int(domain))
        sys.exit(0)
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
