#!/usr/bin/env python3
"""launch_scripts/start_nodeset.sh --respawn: a realtime run whose EKF node is
killed (SIGKILL) goes on with a new EKF process (within the back-off + 1 s),
logs the restart, names the new process in nodes.pids, and ends with exit 0;
the new EKF reports RUNNING on fcs/health (fcs_record's health.csv). A node
killed again and again uses up FCS_RESPAWN_MAX_ATTEMPTS and the script exits 1
naming it. SIGTERM to the script stops everything, with no restart. --respawn
with lockstep, and bad FCS_RESPAWN_MAX_ATTEMPTS values, are usage errors.

Each case runs in a private network namespace of its own (netns.run_isolated,
when root) with a domain id of its own; every process is stopped by its PID.

  python3 tests/dds/test_respawn.py --bin-dir BUILD/nodes --repo REPO [unittest args]
"""
import argparse
import csv
import json
import os
import shutil
import signal
import sys
import tempfile
import time
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "launch_scripts"))
import test_launch_scripts as tls  # noqa: E402
from fcs_harness.logs import tail  # noqa: E402
from fcs_harness.netns import run_isolated  # noqa: E402
from nodeset import remove_leaked_shm, shm_files  # noqa: E402
from test_launch_scripts import Script, leftovers, read_pids, same_process, start_args, wait_for, wait_running  # noqa: E402

ARGS = None
# Domain ids: apart from the other dds tests (40..230).
DOMAIN_BASE = 231
CASES = {  # case: (domain offset, namespace timeout [s])
    "respawn_ekf": (0, 120),
    "gives_up": (1, 120),
    "interrupt": (1, 120),
    "usage": (0, 60),
}
FIRST_DELAY_S = 0.5
NODE_RUNNING = 2  # fcs::msg::NodeState (idl/health.idl)


def current(run_dir, name):
    """(pid, ticks) of NAME as the run directory has it now: RUN/NAME.pid, checked against nodes.pids."""
    try:
        pid = int((Path(run_dir) / f"{name}.pid").read_text().split()[0])
    except (OSError, ValueError, IndexError):
        return None
    ticks = next((t for p, n, t in read_pids(run_dir) if p == pid and n == name), None)
    return (pid, ticks) if ticks is not None and same_process(pid, name, ticks) else None


def kill_and_wait_new(run_dir, name, timeout):
    """SIGKILLs the NAME of the run directory; returns (old pid, new pid or None, seconds to the new one,
    wall-clock ns when the new one was seen)."""
    old = current(run_dir, name)
    assert old, f"no live {name} in {run_dir}"
    os.kill(old[0], signal.SIGKILL)
    t_kill = time.monotonic()
    new = []

    def replaced():
        c = current(run_dir, name)
        if c and c[0] != old[0]:
            new.append(c[0])
            return True
        return False
    seen = wait_for(replaced, timeout, step=0.02)
    return old[0], new[0] if seen else None, time.monotonic() - t_kill, time.time_ns()


def health_rows(path, node):
    if not path.exists():
        return []
    with open(path) as f:
        return [r for r in csv.DictReader(f) if r["node"] == node]


def case_respawn_ekf(work, domain):
    """Realtime --respawn --duration 10 with a recording; the EKF is killed once."""
    run_dir, rec = work / "run", work / "rec"
    shm_before = shm_files()
    s = Script(work, "start", *start_args(domain, run_dir, "--mode", "realtime", "--sensors", "plant", "--ekf", "in",
                                          "--duration", "10", "--record-format", "csv", "--record", str(rec), "--respawn"))
    up = wait_running(s, run_dir, 6)
    r = {"up": up}
    if up:
        time.sleep(1)  # a second of normal flight before the kill
        r["old"], r["new"], r["react_s"], new_seen_ns = kill_and_wait_new(run_dir, "fcs_ekf_node", FIRST_DELAY_S + 1)
        r["new_up"] = wait_for(lambda: "] up: " in (run_dir / "fcs_ekf_node.log").read_text(), 10)
        r["new_alive_at_end_of_wait"] = r["new"] is not None and current(run_dir, "fcs_ekf_node") is not None
    r["rc"] = s.wait(60)
    r["wall_s"] = time.monotonic() - s.t0
    r["out"], r["err"] = s.text()
    r["pids"] = read_pids(run_dir)
    r["respawn_log"] = (run_dir / "respawn.log").read_text() if (run_dir / "respawn.log").exists() else ""
    r["old_log_kept"] = (run_dir / "fcs_ekf_node.log.1").exists()
    r["new_log"] = (run_dir / "fcs_ekf_node.log").read_text()[-3000:]
    if up and r["new"]:
        rows = health_rows(rec / "health.csv", "fcs_ekf_node")
        after = [x for x in rows if int(x["header.sample_stamp_ns"]) > new_seen_ns]
        r["health_after"] = len(after)
        r["running_after"] = sum(float(x["state"]) == NODE_RUNNING and float(x["steps"]) > 0 for x in after)
        r["max_steps_before"] = max((float(x["steps"]) for x in rows if int(x["header.sample_stamp_ns"]) < new_seen_ns),
                                    default=0)
        r["first_steps_after"] = float(after[0]["steps"]) if after else None
    r["leftovers"] = leftovers(run_dir)
    r["shm_removed"] = remove_leaked_shm(shm_before)  # the killed EKF's segments
    return r


def case_gives_up(work, domain):
    """FCS_RESPAWN_MAX_ATTEMPTS=2: the EKF is killed, its replacement too, and the second replacement too."""
    run_dir = work / "run"
    shm_before = shm_files()
    os.environ["FCS_RESPAWN_MAX_ATTEMPTS"] = "2"
    s = Script(work, "start", *start_args(domain, run_dir, "--mode", "realtime", "--sensors", "plant", "--ekf", "in",
                                          "--duration", "60", "--respawn"))
    up = wait_running(s, run_dir, 5)
    r = {"up": up, "kills": []}
    if up:
        delay = FIRST_DELAY_S
        for _ in range(2):
            old, new, react, _ = kill_and_wait_new(run_dir, "fcs_ekf_node", delay + 1)
            r["kills"].append({"old": old, "new": new, "react_s": react, "delay_s": delay})
            if new is None:
                break
            delay *= 2
        if all(k["new"] for k in r["kills"]):
            victim = current(run_dir, "fcs_ekf_node")
            if victim:
                os.kill(victim[0], signal.SIGKILL)
                r["last"] = victim[0]
    t = time.monotonic()
    r["rc"] = s.wait(30)
    r["end_s"] = time.monotonic() - t
    r["out"], r["err"] = s.text()
    r["leftovers"] = leftovers(run_dir)
    r["shm_removed"] = remove_leaked_shm(shm_before)
    return r


def case_interrupt(work, domain):
    """An open-ended realtime --respawn run: the EKF killed and replaced; killed again, and SIGTERM to
    the script during the back-off (1 s) of its second restart."""
    run_dir = work / "run"
    shm_before = shm_files()
    s = Script(work, "start", *start_args(domain, run_dir, "--mode", "realtime", "--sensors", "plant", "--ekf", "out",
                                          "--respawn"))
    up = wait_running(s, run_dir, 5)
    r = {"up": up}
    if up:
        r["old"], r["new"], _, _ = kill_and_wait_new(run_dir, "fcs_ekf_node", FIRST_DELAY_S + 1)
        r["new_up"] = wait_for(lambda: "] up: " in (run_dir / "fcs_ekf_node.log").read_text(), 10)
        victim = current(run_dir, "fcs_ekf_node")
        if r["new"] and r["new_up"] and victim:
            os.kill(victim[0], signal.SIGKILL)
            r["second"] = victim[0]
            # the script has seen the death and waits out the back-off
            r["second_seen"] = wait_for(lambda: "restart 2 of 5 in 1 s" in s.err.read_text(), 5, step=0.02)
        s.proc.send_signal(signal.SIGTERM)
    t = time.monotonic()
    r["rc"] = s.wait(30)
    r["stop_s"] = time.monotonic() - t
    r["out"], r["err"] = s.text()
    r["stopped"] = {n: "stopping after" in (run_dir / f"{n}.log").read_text() for _, n, _ in read_pids(run_dir)}
    r["leftovers"] = leftovers(run_dir)
    r["shm_removed"] = remove_leaked_shm(shm_before)
    return r


USAGE = [  # (arguments, environment, words the message must hold)
    (["--mode", "lockstep", "--sensors", "plant", "--ekf", "in", "--respawn"], {}, ["--respawn", "realtime", "lockstep"]),
    (["--mode", "realtime", "--sensors", "plant", "--ekf", "in", "--respawn=yes"], {}, ["--respawn", "no value"]),
    (["--mode", "realtime", "--sensors", "plant", "--ekf", "in", "--respawn"], {"FCS_RESPAWN_MAX_ATTEMPTS": "0"},
     ["FCS_RESPAWN_MAX_ATTEMPTS", "'0'", "1 to 100"]),
    (["--mode", "realtime", "--sensors", "plant", "--ekf", "in", "--respawn"], {"FCS_RESPAWN_MAX_ATTEMPTS": "many"},
     ["FCS_RESPAWN_MAX_ATTEMPTS", "many"]),
]


def case_usage(work, domain):
    results = []
    for i, (args, env, words) in enumerate(USAGE):
        os.environ.pop("FCS_RESPAWN_MAX_ATTEMPTS", None)
        os.environ.update(env)
        run_dir = work / f"run{i}"
        s = Script(work, f"start{i}", "--build", tls.build_dir(), "--domain", str(domain), *args,
                   "--run-dir", str(run_dir))
        rc = s.wait(10)
        results.append({"args": args, "env": env, "words": words, "rc": rc, "err": s.text()[1],
                        "started": run_dir.exists()})
    help_text = Script(work, "help", "--help")
    results.append({"help_rc": help_text.wait(10), "help": help_text.text()[0]})
    return {"results": results}


def run_inner(case, work, domain):
    return tls.run_case(globals(), case, work, domain)


class Respawn(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="fcs_respawn_"))
        cls.keep = bool(os.environ.get("FCS_KEEP_TEST_DIRS"))

    def tearDown(self):
        result = getattr(self._outcome, "result", None)
        if result is None or any(t is self for t, _ in result.failures + result.errors):
            type(self).keep = True

    @classmethod
    def tearDownClass(cls):
        if cls.keep:
            print(f"\nrun directories kept in {cls.tmp}")
        else:
            shutil.rmtree(cls.tmp, ignore_errors=True)

    def inner(self, case):
        offset, timeout = CASES[case]
        work = self.tmp / case
        work.mkdir()
        rc = run_isolated([sys.executable, os.path.abspath(__file__), "--inner", case, str(work),
                           str(DOMAIN_BASE + offset), "--bin-dir", ARGS.bin_dir, "--repo", ARGS.repo], timeout=timeout)
        self.assertEqual(rc, 0, f"{case}: the namespace run failed")
        result = json.loads((work / "result.json").read_text())
        self.assertNotIn("error", result, result.get("error"))
        return result

    def test_a_killed_ekf_is_restarted(self):
        r = self.inner("respawn_ekf")
        self.assertTrue(r["up"], f"the node set did not come up:\n{tail(r['err'])}")
        self.assertIsNotNone(r["new"], f"no new fcs_ekf_node within {FIRST_DELAY_S + 1} s of the kill:\n"
                                       f"{tail(r['out'])}\n{tail(r['err'])}")
        self.assertNotEqual(r["new"], r["old"])
        self.assertLessEqual(r["react_s"], FIRST_DELAY_S + 1)
        self.assertTrue(r["new_up"], f"the new EKF never logged 'up:':\n{r['new_log']}")
        self.assertTrue(r["new_alive_at_end_of_wait"], "the new EKF died again")
        line = (rf"respawn: fcs_ekf_node \(pid {r['old']}\) was killed by SIGKILL \(exit 137\); "
                rf"restart 1 of 5 in 0\.5 s")
        self.assertRegex(r["err"], line)
        self.assertRegex(r["respawn_log"], line)
        self.assertIn(f"respawned fcs_ekf_node: pid {r['new']} replaces pid {r['old']}", r["out"])
        self.assertTrue(r["old_log_kept"], "the killed EKF's log was not kept as fcs_ekf_node.log.1")
        self.assertEqual(r["rc"], 0, f"start_nodeset.sh failed:\n{tail(r['out'])}\n{tail(r['err'])}")
        self.assertIn("restarted: fcs_ekf_node 1x", r["out"])
        ekf_pids = [p for p, n, _ in r["pids"] if n == "fcs_ekf_node"]
        self.assertEqual(ekf_pids, [r["new"]], "nodes.pids does not name the new EKF (only)")
        self.assertIn("stopping after", r["new_log"], "the new EKF did not end with the run")
        # The new process publishes fcs/health: RUNNING, its step count started over.
        self.assertGreater(r["running_after"], 5, f"{r['health_after']} EKF health reports after the restart, "
                                                   f"{r['running_after']} RUNNING with steps")
        self.assertLess(r["first_steps_after"], r["max_steps_before"], "the step count did not start over")
        self.assertLess(r["wall_s"], 40)
        self.assertEqual(r["leftovers"], [], f"processes of nodes.pids still running:\n{tail(r['err'])}")
        print(f"\nEKF SIGKILLed: new pid after {r['react_s']:.2f} s, {r['running_after']} RUNNING health reports "
              f"from it; run exit 0 after {r['wall_s']:.1f} s; removed the killed node's SHM files "
              f"{r['shm_removed']}")

    def test_b_a_node_that_keeps_dying_is_given_up(self):
        r = self.inner("gives_up")
        self.assertTrue(r["up"], f"the node set did not come up:\n{tail(r['err'])}")
        self.assertEqual(len(r["kills"]), 2)
        for i, k in enumerate(r["kills"]):
            self.assertIsNotNone(k["new"], f"kill {i + 1}: no new EKF within {k['delay_s'] + 1} s:\n{tail(r['err'])}")
            self.assertLessEqual(k["react_s"], k["delay_s"] + 1)
        self.assertIn("restart 1 of 2 in 0.5 s", r["err"])
        self.assertIn("restart 2 of 2 in 1 s", r["err"])
        self.assertEqual(r["rc"], 1, f"expected exit 1:\n{tail(r['out'])}\n{tail(r['err'])}")
        self.assertRegex(r["err"], rf"fcs_ekf_node \(pid {r['last']}\) was killed by SIGKILL \(exit 137\) again: "
                                   rf"gave up after 2 restart\(s\) in a row")
        self.assertNotIn("restart 3", r["err"])
        self.assertLess(r["end_s"], 15)
        self.assertEqual(r["leftovers"], [], f"processes of nodes.pids still running:\n{tail(r['err'])}")
        print(f"\nEKF killed 3 times with FCS_RESPAWN_MAX_ATTEMPTS=2: exit 1 after {r['end_s']:.1f} s, naming it")

    def test_c_sigterm_stops_without_respawn(self):
        r = self.inner("interrupt")
        self.assertTrue(r["up"] and r["new"] and r["new_up"], f"no restarted EKF:\n{tail(r['err'])}")
        self.assertTrue(r.get("second_seen"), f"the second death was not seen:\n{tail(r['err'])}")
        self.assertEqual(r["rc"], 0, f"expected exit 0 (open-ended run stopped cleanly):\n{tail(r['err'])}")
        self.assertIn(f"respawn: fcs_ekf_node (died as pid {r['second']}) was waiting for restart 2: not restarted",
                      r["err"])
        self.assertEqual(r["out"].count("respawned "), 1, "restarted after SIGTERM")
        # every node stopped on the SIGTERM, but the EKF: killed and never restarted
        self.assertEqual(r["stopped"], {"fcs_reference_node": True, "fcs_noise_node": True, "fcs_ekf_node": False,
                                        "fcs_controller_node": True, "fcs_plant_node": True})
        self.assertLess(r["stop_s"], 10)
        self.assertEqual(r["leftovers"], [], f"processes of nodes.pids still running:\n{tail(r['err'])}")

    def test_d_usage_errors(self):
        results = self.inner("usage")["results"]
        for x in results[:-1]:
            with self.subTest(args=x["args"], env=x["env"]):
                self.assertEqual(x["rc"], 2, x["err"])
                self.assertFalse(x["started"], "a run directory was created for bad arguments")
                for w in x["words"]:
                    self.assertIn(w, x["err"])
        self.assertEqual(results[-1]["help_rc"], 0)
        for w in ("--respawn", "FCS_RESPAWN_MAX_ATTEMPTS", "8 s", "10 s", "respawn.log"):
            self.assertIn(w, results[-1]["help"])


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("--repo", required=True)
    parser.add_argument("--inner", nargs=3, metavar=("CASE", "WORK", "DOMAIN"))
    ARGS, rest = parser.parse_known_args()
    tls.ARGS = ARGS
    if ARGS.inner:
        sys.exit(run_inner(ARGS.inner[0], ARGS.inner[1], int(ARGS.inner[2])))
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
