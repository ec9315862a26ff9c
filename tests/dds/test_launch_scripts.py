#!/usr/bin/env python3
"""launch_scripts/start_nodeset.sh and stop_nodeset.sh: a complete lockstep run
with a recording, a failing node and a dying node, an interrupted realtime run
(no process and no shared-memory file left behind), stop_nodeset.sh (and its
guard against reused PIDs), start order independence of the nodes, and bad
arguments.

Each case runs in a private network namespace of its own (netns.run_isolated,
when root) with a domain id of its own; every process is stopped by its PID.

  python3 tests/dds/test_launch_scripts.py --bin-dir BUILD/nodes --repo REPO [unittest args]
"""
import argparse
import csv
import json
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import traceback
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "launch_scripts"))
from fcs_harness.logs import tail  # noqa: E402
from fcs_harness.netns import run_isolated  # noqa: E402
from nodeset import NODES, NodeSet, exe_name, remove_leaked_shm, shm_files, shm_holders  # noqa: E402

ARGS = None
STEPS = 12000
OUR_BINARIES = {"fcs_reference_node", "fcs_noise_node", "fcs_ekf_node", "fcs_controller_node", "fcs_plant_node",
                "fcs_record", "fcs_replay"}
# Domain ids of this run: 9 in a row (one per case), apart from those of
# test_lockstep_matches_sim.py (40..149).
DOMAIN_BASE = 150 + (os.getpid() % 9) * 9
CASES = {  # case: (domain offset, namespace timeout [s])
    "lockstep_record": (0, 300),
    "bad_config": (1, 120),
    "node_dies": (2, 120),
    "interrupt": (3, 120),
    "stop_script": (4, 240),
    "order_reverse": (5, 300),
    "order_shuffled": (6, 300),
    "bad_arguments": (7, 120),
    "realtime_duration": (8, 120),
}


# ------------------------------------------------------------------ process helpers (inner side)

def start_ticks(pid):
    """Field 22 of /proc/PID/stat (start time), None if gone or a zombie."""
    try:
        rest = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except (OSError, IndexError):
        return None
    return None if rest[0] in ("Z", "X") else rest[19]


def read_pids(run_dir):
    """[(pid, name, ticks)] of RUN/nodes.pids."""
    path = Path(run_dir) / "nodes.pids"
    if not path.exists():
        return []
    rows = []
    for line in path.read_text().splitlines():
        f = line.split()
        if len(f) >= 2 and f[0].isdigit():
            rows.append((int(f[0]), f[1], f[2] if len(f) > 2 else None))
    return rows


def same_process(pid, name, ticks):
    t = start_ticks(pid)
    return t is not None and (ticks is None or t == ticks) and exe_name(pid) == name


def leftovers(run_dir, kill=True):
    """Processes of RUN/nodes.pids still running (the same process: name and start time checked).
    Killed (SIGKILL, by PID) when kill, so that a failing case leaves nothing behind."""
    left = [(pid, name) for pid, name, ticks in read_pids(run_dir) if same_process(pid, name, ticks)]
    if kill:
        for pid, name, ticks in read_pids(run_dir):
            if same_process(pid, name, ticks):
                os.kill(pid, signal.SIGKILL)
    return left


def wait_for(predicate, timeout, step=0.1):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(step)
    return predicate()


class Script:
    """start_nodeset.sh in the background, its output in WORK/NAME.out and .err."""

    def __init__(self, work, name, *args, script="start_nodeset.sh"):
        self.work, self.name = Path(work), name
        self.out, self.err = self.work / f"{name}.out", self.work / f"{name}.err"
        argv = ["bash", str(Path(ARGS.repo) / "launch_scripts" / script), *args]
        with open(self.out, "w") as out, open(self.err, "w") as err:
            self.proc = subprocess.Popen(argv, stdout=out, stderr=err, stdin=subprocess.DEVNULL)
        self.t0 = time.monotonic()

    def wait(self, timeout):
        """Exit code, or None after a timeout (the script is then stopped: SIGTERM, then SIGKILL)."""
        try:
            return self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
            return None

    def text(self):
        return self.out.read_text(), self.err.read_text()


def build_dir():
    bin_dir = Path(ARGS.bin_dir).resolve()
    assert bin_dir.name == "nodes", f"--bin-dir must be BUILD/nodes, got {bin_dir}"
    return str(bin_dir.parent)


def start_args(domain, run_dir, *args):
    return ["--build", build_dir(), "--domain", str(domain), "--run-dir", str(run_dir), *args]


def csv_steps(path):
    with open(path) as f:
        return [int(row["header.step"]) for row in csv.DictReader(f)]


def wait_running(script, run_dir, n_nodes, timeout=30):
    """Until the launcher says every node is READY (it reads fcs/health) and its n_nodes
    processes run."""
    def up():
        pids = read_pids(run_dir)
        return (script.proc.poll() is None and "every node READY" in script.err.read_text()
                and sum(same_process(*p) for p in pids) == n_nodes)
    return wait_for(up, timeout)


# ------------------------------------------------------------------ cases (inside the namespace)

def case_lockstep_record(work, domain):
    run_dir, rec = work / "run", work / "rec"
    s = Script(work, "start", *start_args(domain, run_dir, "--mode", "lockstep", "--sensors", "plant", "--ekf", "in",
                                          "--record-format", "csv", "--record", str(rec)))
    rc = s.wait(240)
    out, err = s.text()
    logs = {name: (run_dir / f"{name}.log").read_text() for _, name, _ in read_pids(run_dir)}
    cmd_csv = rec / "actuators_command.csv"
    return {"rc": rc, "out": out, "err": err, "wall_s": time.monotonic() - s.t0,
            "nodes": sorted(logs), "stopped": {n: "stopping after" in t for n, t in logs.items()},
            "plant_steps": re.findall(r"stopping after (\d+) steps", logs.get("fcs_plant_node", "")),
            "cmd_steps": csv_steps(cmd_csv) if cmd_csv.exists() else None,
            "leftovers": leftovers(run_dir)}


def case_realtime_duration(work, domain):
    run_dir, rec = work / "run", work / "rec"
    s = Script(work, "start", *start_args(domain, run_dir, "--mode", "realtime", "--sensors", "plant", "--ekf", "out",
                                          "--duration", "3", "--record-format", "csv", "--record", str(rec)))
    rc = s.wait(60)
    out, err = s.text()
    logs = {name: (run_dir / f"{name}.log").read_text() for _, name, _ in read_pids(run_dir)}
    cmd_csv = rec / "actuators_command.csv"
    return {"rc": rc, "out": out, "err": err, "wall_s": time.monotonic() - s.t0, "nodes": sorted(logs),
            "stopped": {n: "stopping after" in t for n, t in logs.items()},
            "cmd_rows": len(csv_steps(cmd_csv)) if cmd_csv.exists() else None, "leftovers": leftovers(run_dir)}


def case_bad_config(work, domain):
    run_dir, config = work / "run", work / "config"
    shutil.copytree(Path(ARGS.repo) / "config", config)
    yaml = config / "controller.yaml"
    text, n = re.subn(r"(?m)^c1:\s*[0-9.]+", "c1: 1.5", yaml.read_text())
    assert n == 1, "no c1 line in config/controller.yaml"
    yaml.write_text(text)
    s = Script(work, "start", *start_args(domain, run_dir, "--mode", "lockstep", "--sensors", "plant", "--ekf", "in",
                                          "--config", str(config)))
    rc = s.wait(60)
    out, err = s.text()
    m = re.search(r"(fcs_\w+) exited (\d+), see (\S+\.log)", err)
    return {"rc": rc, "out": out, "err": err, "wall_s": time.monotonic() - s.t0,
            "named": m.group(1) if m else None, "named_log": Path(m.group(3)).read_text() if m else "",
            "n_pids": len(read_pids(run_dir)), "leftovers": leftovers(run_dir)}


def case_node_dies(work, domain):
    """A realtime run with --duration; the EKF node is killed (SIGKILL) after 2 s."""
    run_dir = work / "run"
    shm_before = shm_files()
    s = Script(work, "start", *start_args(domain, run_dir, "--mode", "realtime", "--sensors", "plant", "--ekf", "in",
                                          "--duration", "60"))
    up = wait_running(s, run_dir, 5)
    time.sleep(2)
    victim = [(pid, ticks) for pid, name, ticks in read_pids(run_dir) if name == "fcs_ekf_node"]
    killed = False
    if up and victim and same_process(victim[0][0], "fcs_ekf_node", victim[0][1]):
        os.kill(victim[0][0], signal.SIGKILL)
        killed = True
    t_kill = time.monotonic()
    rc = s.wait(30)
    out, err = s.text()
    result = {"rc": rc, "out": out, "err": err, "up": up, "killed": killed, "react_s": time.monotonic() - t_kill,
              "leftovers": leftovers(run_dir)}
    # The killed node could not remove its shared-memory files.
    result["shm_removed"] = remove_leaked_shm(shm_before)
    return result


def case_interrupt(work, domain):
    """A realtime run without --duration; SIGTERM to the script after 2 s."""
    run_dir = work / "run"
    shm_before = shm_files()
    s = Script(work, "start", *start_args(domain, run_dir, "--mode", "realtime", "--sensors", "plant", "--ekf", "out"))
    up = wait_running(s, run_dir, 5)
    time.sleep(2)
    alive_before = s.proc.poll() is None
    s.proc.send_signal(signal.SIGTERM)
    t_term = time.monotonic()
    rc = s.wait(30)
    stop_s = time.monotonic() - t_term
    out, err = s.text()
    left = leftovers(run_dir)
    new = shm_files() - shm_before
    held = shm_holders()
    return {"rc": rc, "out": out, "err": err, "up": up, "alive_before": alive_before, "stop_s": stop_s,
            "n_pids": len(read_pids(run_dir)), "leftovers": left,
            # new files nobody holds are ours, leaked; new ones held by a live process are someone else's
            "shm_leaked": sorted(new - set(held)), "shm_other": {n: held[n] for n in sorted(new & set(held))},
            "logs_stopped": {n: "stopping after" in (run_dir / f"{n}.log").read_text()
                             for _, n, _ in read_pids(run_dir)}}


def mcap_magic(path):
    """(first 8 bytes, last 8 bytes) of an MCAP file: both the magic once its writer closed it."""
    if not path.exists():
        return None
    data = path.read_bytes()
    return data[:8].hex(), data[-8:].hex()


def case_stop_script(work, domain):
    """stop_nodeset.sh RUN on an open-ended realtime run; and its PID-reuse guard."""
    run_dir = work / "run"
    s = Script(work, "start", *start_args(domain, run_dir, "--mode", "realtime", "--sensors", "plant", "--ekf", "in",
                                          "--record", str(work / "rec")))  # (the set's default format: MCAP)
    up = wait_running(s, run_dir, 6)
    time.sleep(1)
    stop = Script(work, "stop", str(run_dir), script="stop_nodeset.sh")
    stop_rc = stop.wait(30)
    rc = s.wait(20)
    stop_out, stop_err = stop.text()
    out, err = s.text()
    result = {"rc": rc, "out": out, "err": err, "up": up, "stop_rc": stop_rc, "stop_out": stop_out,
              "stop_err": stop_err, "leftovers": leftovers(run_dir), "nodes": [n for _, n, _ in read_pids(run_dir)],
              "recorded": sorted(p.name for p in (work / "rec").iterdir()) if (work / "rec").is_dir() else [],
              "mcap_magic": mcap_magic(work / "rec" / "run.mcap")}
    # The launcher gone (SIGKILL): stop_nodeset.sh signals the nodes itself.
    run2 = work / "run2"
    s2 = Script(work, "start2", *start_args(domain, run2, "--mode", "realtime", "--sensors", "plant", "--ekf", "out"))
    result["up2"] = wait_running(s2, run2, 5)
    time.sleep(1)
    s2.proc.kill()
    s2.proc.wait()
    stop2 = Script(work, "stop2", str(run2), script="stop_nodeset.sh")
    result["stop2_rc"] = stop2.wait(30)
    result["stop2_out"] = stop2.text()[0]
    result["leftovers2"] = leftovers(run2)
    result["logs2_stopped"] = {n: "stopping after" in (run2 / f"{n}.log").read_text() for _, n, _ in read_pids(run2)}
    # A stale run directory whose PID now belongs to another process (here a
    # sleep this test started) under a node's name: stop_nodeset.sh must leave it alone.
    stale = work / "stale"
    stale.mkdir()
    sleeper = subprocess.Popen(["sleep", "30"])
    try:
        (stale / "nodes.pids").write_text(f"{sleeper.pid} fcs_ekf_node\n")
        guard = Script(work, "stop_stale", str(stale), script="stop_nodeset.sh")
        result["guard_rc"] = guard.wait(30)
        result["guard_out"] = guard.text()[0]
        result["sleeper_alive"] = sleeper.poll() is None
    finally:
        sleeper.kill()
        sleeper.wait()
    return result


def fly_in_order(work, domain, order):
    """Starts the lockstep node set by hand in this order, 0.3 s apart; all must end with exit 0."""
    rec = work / "rec"
    with NodeSet(ARGS.bin_dir, work / "run", domain) as ns:
        for name in order:
            if name == "record":
                ns.start("fcs_record", "--format", "csv", "--out", str(rec), "--count", str(STEPS))
            elif name == "plant":
                ns.start_node("plant", "--expect", *[f"fcs_{n}_node" for n in NODES], "fcs_record")
            else:
                ns.start_node(name, *(["--ekf", "in"] if name == "controller" else []))
            time.sleep(0.3)
        rcs = {}
        for name in ["fcs_plant_node", "fcs_record"] + [f"fcs_{n}_node" for n in NODES]:
            try:
                rcs[name] = ns.wait(name, timeout=120 if name == "fcs_plant_node" else 10)
            except subprocess.TimeoutExpired:
                rcs[name] = None
        logs = {name: ns.log(name) for name in rcs}
    cmd_csv = rec / "actuators_command.csv"
    rec_rows = {f.stem: len(csv_steps(f)) for f in sorted(rec.glob("*.csv")) if f.stem != "health"}
    return {"order": order, "rcs": rcs, "rec_rows": rec_rows,
            "steps": {n: re.findall(r"stopping after (\d+) steps", t) for n, t in logs.items()},
            "cmd_steps": csv_steps(cmd_csv) if cmd_csv.exists() else None,
            "plant_log_tail": logs["fcs_plant_node"][-2000:]}


NORMAL_ORDER = ["reference", "noise", "ekf", "controller", "record", "plant"]


def case_order_reverse(work, domain):
    return fly_in_order(work, domain, NORMAL_ORDER[::-1])


def case_order_shuffled(work, domain):
    rng = random.Random(os.getpid())
    order = NORMAL_ORDER[:]
    while order in (NORMAL_ORDER, NORMAL_ORDER[::-1]):
        rng.shuffle(order)
    return fly_in_order(work, domain, order)


BAD_ARGUMENTS = [  # (arguments, words the message must hold)
    (["--mode", "lockstep", "--sensors", "plant", "--ekf", "in", "--bogus"], ["--bogus", "--mode", "--sensors", "--view"]),
    (["--mode", "fast", "--sensors", "plant", "--ekf", "in"], ["fast", "lockstep", "realtime"]),
    (["--mode", "lockstep", "--sensors", "replay:", "--ekf", "in"], ["replay:FILE", "FILE"]),
    (["--mode", "lockstep", "--sensors", "replay:/nonexistent/rec.csv", "--ekf", "in"], ["/nonexistent/rec.csv"]),
    (["--mode", "lockstep", "--sensors", "camera", "--ekf", "in"], ["camera", "plant", "replay:FILE", "external"]),
    (["--mode", "realtime", "--sensors", "plant", "--ekf", "in", "--duration", "abc"], ["abc", "--duration"]),
    (["--mode", "realtime", "--sensors", "plant", "--ekf", "in", "--duration"], ["--duration"]),
    (["--mode", "lockstep", "--sensors", "plant", "--ekf", "maybe"], ["maybe", "in", "out"]),
    (["--sensors", "plant", "--ekf", "in"], ["--mode", "lockstep", "realtime"]),
    (["--mode", "lockstep", "--sensors", "plant", "--ekf", "in", "--domain", "999"], ["999", "--domain"]),
    (["--mode", "lockstep", "--sensors", "plant", "--ekf", "in", "stray"], ["stray"]),
    (["--mode", "realtime", "--sensors", "plant", "--ekf", "in", "--view=yes"], ["--view takes no value"]),
]


def case_bad_arguments(work, domain):
    results = []
    cases = [(["--build", build_dir(), "--domain", str(domain), *a], words) for a, words in BAD_ARGUMENTS]
    empty = work / "empty_build"
    (empty / "nodes").mkdir(parents=True)
    cases.append((["--build", str(empty), "--mode", "lockstep", "--sensors", "plant", "--ekf", "in"],
                  ["missing", "fcs_launch", "launch_scripts/build.sh"]))
    for i, (args, words) in enumerate(cases):
        run_dir = work / f"run{i}"
        s = Script(work, f"start{i}", *args, "--run-dir", str(run_dir))
        rc = s.wait(5)
        out, err = s.text()
        results.append({"args": args, "words": words, "rc": rc, "err": err, "started": run_dir.exists()})
    stop = Script(work, "stop_bad", "--bogus", script="stop_nodeset.sh")
    results.append({"args": ["stop_nodeset.sh", "--bogus"], "words": ["--bogus"], "rc": stop.wait(5),
                    "err": stop.text()[1], "started": False})
    stop = Script(work, "stop_missing", str(work / "no_such_run"), script="stop_nodeset.sh")
    results.append({"args": ["stop_nodeset.sh", "no_such_run"], "words": ["no_such_run"], "rc": stop.wait(5),
                    "err": stop.text()[1], "started": False})
    return {"results": results}


def run_case(cases, case, work, domain):
    """Runs cases[f"case_{case}"](work, domain) inside the namespace; its result (or the error) goes to
    WORK/result.json for the outer test. cases: the calling module's globals()."""
    work = Path(work)
    try:
        result = cases[f"case_{case}"](work, domain)
    except Exception:  # noqa: BLE001 -- reported to the outer test
        result = {"error": traceback.format_exc()}
    (work / "result.json").write_text(json.dumps(result, indent=1))
    return 0


def run_inner(case, work, domain):
    return run_case(globals(), case, work, domain)


# ------------------------------------------------------------------ the tests (outside)

def missing_ranges(steps):
    """The steps 0..STEPS-1 absent from steps, as "a-b" ranges."""
    missing = sorted(set(range(STEPS)) - set(steps))
    ranges, start = [], None
    for i, k in enumerate(missing):
        if start is None:
            start = k
        if i + 1 == len(missing) or missing[i + 1] != k + 1:
            ranges.append(f"{start}-{k}" if k > start else str(k))
            start = None
    return ", ".join(ranges) or "none"


class LaunchScripts(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="fcs_launch_"))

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

    def assertNoLeftovers(self, r):
        self.assertEqual(r["leftovers"], [], f"processes of nodes.pids still running:\n{tail(r.get('err', ''))}")

    def test_a_lockstep_run_with_recording(self):
        r = self.inner("lockstep_record")
        self.assertEqual(r["rc"], 0, f"start_nodeset.sh failed:\n{tail(r['out'])}\n{tail(r['err'])}")
        self.assertEqual(r["nodes"], sorted(["fcs_reference_node", "fcs_noise_node", "fcs_ekf_node",
                                             "fcs_controller_node", "fcs_record", "fcs_plant_node"]))
        self.assertTrue(all(r["stopped"].values()), f"logs without 'stopping after': {r['stopped']}")
        self.assertEqual(r["plant_steps"], [str(STEPS)])
        self.assertIsNotNone(r["cmd_steps"], "no actuators_command.csv in the recording")
        self.assertEqual(r["cmd_steps"], list(range(STEPS)), f"command rows are not steps 0..{STEPS - 1}: "
                         f"{len(r['cmd_steps'])} rows, missing {missing_ranges(r['cmd_steps'])}")
        self.assertNoLeftovers(r)
        print(f"\nlockstep run via start_nodeset.sh: {STEPS} command rows, {r['wall_s']:.1f} s")

    def test_a_realtime_run_with_duration(self):
        r = self.inner("realtime_duration")
        self.assertEqual(r["rc"], 0, f"start_nodeset.sh failed:\n{tail(r['out'])}\n{tail(r['err'])}")
        self.assertEqual(len(r["nodes"]), 6)
        self.assertTrue(all(r["stopped"].values()), f"logs without 'stopping after': {r['stopped']}")
        self.assertGreater(r["cmd_rows"] or 0, 100, "hardly any command recorded in 3 s at 200 Hz")
        self.assertLess(r["wall_s"], 30)
        self.assertNoLeftovers(r)
        print(f"\nrealtime --duration 3: exit 0 after {r['wall_s']:.1f} s, {r['cmd_rows']} command rows")

    def test_b_failing_node_is_named(self):
        r = self.inner("bad_config")
        self.assertIsNotNone(r["rc"], "start_nodeset.sh did not end")
        self.assertNotEqual(r["rc"], 0)
        self.assertIsNotNone(r["named"], f"no 'NODE exited N, see LOG' in:\n{r['err']}")
        self.assertIn(r["named"], OUR_BINARIES)
        self.assertIn("c1", r["named_log"], "the named node's log does not tell about c1")
        # every node rejects the config (each loads all of config/); the plant may not even be started
        self.assertGreaterEqual(r["n_pids"], 4)
        self.assertNoLeftovers(r)
        self.assertLess(r["wall_s"], 30)
        print(f"\nbad config: exit {r['rc']} in {r['wall_s']:.1f} s: {r['err'].splitlines()[0]}")

    def test_b_dying_node_is_named(self):
        r = self.inner("node_dies")
        self.assertTrue(r["up"] and r["killed"], f"the node set did not come up:\n{tail(r['out'])}\n{tail(r['err'])}")
        self.assertIsNotNone(r["rc"], "start_nodeset.sh did not end after a node died")
        self.assertNotEqual(r["rc"], 0)
        self.assertRegex(r["err"], r"fcs_ekf_node was killed by SIGKILL.*see \S+/fcs_ekf_node\.log")
        self.assertLess(r["react_s"], 15)
        self.assertNoLeftovers(r)
        print(f"\nkilled EKF: exit {r['rc']} after {r['react_s']:.1f} s: {r['err'].splitlines()[0]}"
              f"\n(removed {len(r['shm_removed'])} /dev/shm files the killed node left: {r['shm_removed']})")

    def test_c_sigterm_stops_everything(self):
        r = self.inner("interrupt")
        self.assertTrue(r["up"] and r["alive_before"], f"did not come up:\n{tail(r['out'])}\n{tail(r['err'])}")
        self.assertIsNotNone(r["rc"], "start_nodeset.sh did not end after SIGTERM")
        self.assertEqual(r["rc"], 0, f"an open-ended realtime run stopped by SIGTERM:\n{tail(r['err'])}")
        self.assertEqual(r["n_pids"], 5)
        self.assertNoLeftovers(r)
        self.assertTrue(all(r["logs_stopped"].values()), f"logs without 'stopping after': {r['logs_stopped']}")
        self.assertEqual(r["shm_leaked"], [], "new /dev/shm files left behind")
        self.assertLess(r["stop_s"], 10)
        note = f" (new files held by other live processes, not ours: {r['shm_other']})" if r["shm_other"] else ""
        print(f"\nSIGTERM: stopped in {r['stop_s']:.1f} s, no process, no new /dev/shm file{note}")

    def test_c_stop_nodeset_script(self):
        r = self.inner("stop_script")
        self.assertTrue(r["up"], f"did not come up:\n{tail(r['out'])}\n{tail(r['err'])}")
        self.assertEqual(r["stop_rc"], 0, f"stop_nodeset.sh:\n{r['stop_out']}\n{r['stop_err']}")
        for name in r["nodes"]:
            self.assertRegex(r["stop_out"], rf"stopped\s+{name}\s")
        self.assertEqual(r["rc"], 0, f"start_nodeset.sh after stop_nodeset.sh:\n{tail(r['err'])}")
        self.assertNoLeftovers(r)
        # --record without --record-format: the set's recorder writes one complete MCAP file, no CSV.
        self.assertEqual(r["recorded"], ["run.mcap"], "the default recording")
        magic = "894d434150300d0a"
        self.assertEqual(r["mcap_magic"], [magic, magic], "run.mcap not closed (no end magic)")
        self.assertTrue(r["up2"])
        self.assertEqual(r["stop2_rc"], 0, r["stop2_out"])
        self.assertEqual(r["leftovers2"], [])
        self.assertEqual(len(r["logs2_stopped"]), 5)
        self.assertTrue(all(r["logs2_stopped"].values()), f"logs without 'stopping after': {r['logs2_stopped']}")
        self.assertTrue(r["sleeper_alive"], f"stop_nodeset.sh killed a reused PID:\n{r['guard_out']}")
        self.assertEqual(r["guard_rc"], 0)
        self.assertIn("left alone", r["guard_out"])

    def check_order(self, case):
        r = self.inner(case)
        msg = f"order {r['order']}, rows recorded {r['rec_rows']}:\n{r['plant_log_tail']}"
        self.assertEqual(r["rcs"], {n: 0 for n in r["rcs"]}, msg)
        self.assertEqual(r["steps"]["fcs_plant_node"], [str(STEPS)], msg)
        for n in NODES:
            self.assertEqual(r["steps"][f"fcs_{n}_node"], [str(STEPS)], msg)
        self.assertEqual(r["cmd_steps"], list(range(STEPS)), f"missing {missing_ranges(r['cmd_steps'] or [])}; {msg}")
        print(f"\nstart order {' '.join(r['order'])}: {STEPS} steps, every node exit 0")

    def test_d_reverse_start_order(self):
        self.check_order("order_reverse")

    def test_d_shuffled_start_order(self):
        self.check_order("order_shuffled")

    def test_e_bad_arguments(self):
        r = self.inner("bad_arguments")
        for case in r["results"]:
            with self.subTest(args=case["args"]):
                self.assertEqual(case["rc"], 2, case["err"])
                for w in case["words"]:
                    self.assertIn(w, case["err"])
                self.assertFalse(case["started"], "a run directory was created")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True, help="BUILD/nodes")
    parser.add_argument("--repo", default=str(Path(__file__).resolve().parents[2]), help="the source tree")
    parser.add_argument("--inner", nargs=3, metavar=("CASE", "WORK", "DOMAIN"))
    ARGS, rest = parser.parse_known_args()
    ARGS.bin_dir = os.path.abspath(ARGS.bin_dir)
    ARGS.repo = os.path.abspath(ARGS.repo)
    if ARGS.inner:
        sys.exit(run_inner(ARGS.inner[0], ARGS.inner[1], int(ARGS.inner[2])))
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
