#!/usr/bin/env python3
"""Process and sensor faults in a realtime run (issue "fault tolerance" item 4).

One realtime paper-scenario run under start_nodeset.sh --respawn --record,
inside a private network namespace (when root), in which the test
  1. kill -9s the EKF: the controller flies degraded on raw measurements, the
     restarted EKF rejoins and the controller returns to nominal;
  2. kill -9s the controller: the plant holds the last command, then ramps to
     trim; the restarted controller takes over again;
  3. kill -9s the noise node: the EKF predicts and goes invalid, the controller
     holds trim; the restarted noise node rejoins, all back to nominal;
  4. switches a 0.5 s dropout of every estimator channel on with fcs_fault:
     hold trim, then nominal.
Nobody else is restarted, the surfaces stay finite and within limits, the
attitude stays bounded, the plant never misses a step (the recording of
fcs/plant/truth has every step), and each restarted node makes the set nominal
again within 1 s of its start. Prints the fault table (docs/fault-tolerance.md).

Times: the failsafes log their changes with "(t = X s)", CLOCK_MONOTONIC in
realtime, the clock of time.monotonic() here.

  python3 tests/dds/test_process_faults.py --bin-dir BUILD/nodes --repo REPO
"""
import argparse
import csv
import json
import math
import os
import re
import shutil
import sys
import subprocess
import tempfile
import time
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "launch_scripts"))
import test_launch_scripts as tls  # noqa: E402
from fcs_harness.netns import run_isolated  # noqa: E402
from nodeset import remove_leaked_shm, shm_files  # noqa: E402
from test_launch_scripts import Script, leftovers, read_pids, start_args, wait_for, wait_running  # noqa: E402
from test_respawn import current, kill_and_wait_new  # noqa: E402
import test_respawn  # noqa: E402

ARGS = None
DOMAIN = 77
DURATION_S = 17
CHANGE = re.compile(r"\] (controller mode|surfaces|estimate): (.+?) -> (.+?) \(t = ([0-9.]+) s\)")
SURFACE_LIMIT_DEG = 25.0


def changes(log_path):
    """[(what, from, to, t_monotonic)] of a node's log (all its incarnations: NAME.log, NAME.log.N)."""
    out = []
    for p in sorted(Path(log_path).parent.glob(Path(log_path).name + "*")):
        for m in CHANGE.finditer(p.read_text(errors="replace")):
            out.append((m.group(1), m.group(2), m.group(3), float(m.group(4))))
    return sorted(out, key=lambda c: c[3])


def first_after(events, t0, what, to_prefix):
    return next((c[3] for c in events if c[3] >= t0 and c[0] == what and c[2].startswith(to_prefix)), None)


def case_faults(work, domain):
    run_dir, rec = work / "run", work / "rec"
    shm_before = shm_files()
    s = Script(work, "start", *start_args(domain, run_dir, "--mode", "realtime", "--sensors", "plant", "--ekf", "in",
                                          "--duration", str(DURATION_S), "--record-format", "csv", "--record", str(rec), "--respawn"))
    r = {"up": wait_running(s, run_dir, 6), "faults": []}
    if r["up"]:
        t_start = time.monotonic()
        for at_s, node in ((2.5, "fcs_ekf_node"), (6.5, "fcs_controller_node"), (10.5, "fcs_noise_node")):
            time.sleep(max(0.0, t_start + at_s - time.monotonic()))
            others = {n: current(run_dir, n) for n in ("fcs_plant_node", "fcs_reference_node", "fcs_ekf_node",
                                                       "fcs_noise_node", "fcs_controller_node") if n != node}
            t_kill = time.monotonic()
            old, new, react_s, new_seen_ns = kill_and_wait_new(run_dir, node, 3.0)
            t_new = t_kill + react_s
            up = wait_for(lambda: "] up: " in (run_dir / f"{node}.log").read_text(), 5, step=0.02)
            r["faults"].append({"fault": f"kill -9 {node}", "node": node, "t_kill": t_kill, "t_new": t_new,
                                "new_seen_ns": new_seen_ns,
                                "new_pid": new, "old_pid": old, "new_up": up,
                                "others_same": all(current(run_dir, n) == p for n, p in others.items())})
        time.sleep(max(0.0, t_start + 14.0 - time.monotonic()))
        t_cmd = time.monotonic()
        fault = subprocess.run([str(Path(ARGS.bin_dir) / "fcs_fault"), "set", "--domain", str(domain), "--slot", "0",
                                "--kind", "dropout", "--channels", "alpha,beta,p,q,r", "--for", "0.5",
                                "--probability", "1"], capture_output=True, text=True, timeout=30)
        r["faults"].append({"fault": "fcs_fault: 0.5 s dropout of alpha beta p q r", "node": None, "t_kill": t_cmd,
                            "t_new": None, "rc": fault.returncode, "stderr": fault.stderr[-2000:]})
    r["rc"] = s.wait(60)
    r["out"], r["err"] = s.text()
    r["controller"] = changes(run_dir / "fcs_controller_node.log")
    r["plant"] = changes(run_dir / "fcs_plant_node.log")
    r["ekf"] = changes(run_dir / "fcs_ekf_node.log")
    r["respawn_log"] = (run_dir / "respawn.log").read_text() if (run_dir / "respawn.log").exists() else ""
    r["noise_log"] = "".join(p.read_text()[-3000:] for p in sorted(run_dir.glob("fcs_noise_node.log*")))
    # The recording: every truth step, surfaces, attitude error against the reference.
    truth, ref, health, health_rows = {}, {}, {}, {}
    if (rec / "plant_truth.csv").exists():
        with open(rec / "plant_truth.csv") as f:
            for row in csv.DictReader(f):
                truth[int(row["header.step"])] = row
        with open(rec / "reference.csv") as f:
            for row in csv.DictReader(f):
                ref[int(row["header.step"])] = row
        with open(rec / "health.csv") as f:
            for row in csv.DictReader(f):
                health[row["node"]] = row  # the last report of each node
                health_rows.setdefault(row["node"], []).append(row)
    steps = sorted(truth)
    r["truth_steps"] = [steps[0], steps[-1], len(steps)] if steps else None
    r["max_surface_deg"] = max((abs(float(t[k])) * 180 / math.pi for t in truth.values()
                                for k in ("servo_rad[0]", "servo_rad[1]", "servo_rad[2]")), default=None)
    r["finite"] = all(math.isfinite(float(v)) for t in truth.values() for k, v in t.items() if k != "writer")
    # Attitude error against the reference, except in the 2 s after a step of the
    # reference (where it is the step, not the fault: the paper's 20 deg roll step).
    settling, last = set(), None
    for k in sorted(ref):
        y = tuple(float(ref[k][c]) for c in ("phi_rad", "alpha_rad", "beta_rad"))
        if last is not None and max(abs(a - b) for a, b in zip(y, last)) > 1e-3:
            settling.update(range(k, k + 400))
        last = y
    errors = {}
    for k, t in truth.items():
        if k in ref and k not in settling:
            e = max(abs(float(t["x[6]"]) - float(ref[k]["phi_rad"])), abs(float(t["alpha_rad"]) - float(ref[k]["alpha_rad"])),
                    abs(float(t["beta_rad"]) - float(ref[k]["beta_rad"])))
            errors[k] = e * 180 / math.pi
    r["errors"] = errors
    # attitude error against the plant's own time: plant health maps wall time to its step
    plant = [(int(h["header.sample_stamp_ns"]), float(h["steps"])) for h in health_rows.get("fcs_plant_node", [])]
    offset = time.monotonic_ns() - time.time_ns()
    r["errors_by_time"] = []
    if len(plant) > 2:
        (w0, s0), (w1, s1) = plant[1], plant[-1]
        rate = (s1 - s0) / ((w1 - w0) * 1e-9)
        r["errors_by_time"] = [((w0 + (k - s0) / rate * 1e9 + offset) * 1e-9, e) for k, e in errors.items()]
    r["health"] = health
    r["health_rows"] = health_rows
    r["leftovers"] = leftovers(run_dir)
    r["shm_removed"] = remove_leaked_shm(shm_before)
    return r


def run_inner(case, work, domain):
    return tls.run_case(globals(), case, work, domain)


class ProcessFaults(unittest.TestCase):
    def test_killed_nodes_rejoin_and_the_set_keeps_flying(self):
        tmp = Path(tempfile.mkdtemp(prefix="fcs_faults_"))
        try:
            work = tmp / "faults"
            work.mkdir()
            rc = run_isolated([sys.executable, os.path.abspath(__file__), "--inner", "faults", str(work), str(DOMAIN),
                               "--bin-dir", ARGS.bin_dir, "--repo", ARGS.repo], timeout=180)
            self.assertEqual(rc, 0)
            r = json.loads((work / "result.json").read_text())
            self.assertNotIn("error", r, r.get("error"))
            self.check(r)
        except BaseException:
            print(f"\nrun directory kept in {tmp}")
            raise
        else:
            shutil.rmtree(tmp, ignore_errors=True)

    def check(self, r):
        self.assertTrue(r["up"], r.get("err", "")[-3000:])
        self.assertEqual(r["rc"], 0, f"start_nodeset.sh failed:\n{r['out'][-2000:]}\n{r['err'][-2000:]}")
        self.assertEqual(r["leftovers"], [])
        ctrl, plant = r["controller"], r["plant"]
        rows = []
        for f in r["faults"]:
            t0, node = f["t_kill"], f["node"]
            end = {"fcs_ekf_node": "controller mode", "fcs_noise_node": "controller mode",
                   "fcs_controller_node": "surfaces", None: "controller mode"}[node]
            if node:
                self.assertIsNotNone(f["new_pid"], f"{node} was not restarted:\n{r['respawn_log']}")
                self.assertTrue(f["new_up"], f"the new {node} did not come up")
                self.assertTrue(f["others_same"], f"killing {node} restarted another node:\n{r['respawn_log']}")
            else:
                self.assertEqual(f["rc"], 0, f"fcs_fault failed: {f['stderr']}")
            events = ctrl if end == "controller mode" else plant
            detect_to = {"fcs_ekf_node": "degraded", "fcs_noise_node": "hold trim", None: "hold trim",
                         "fcs_controller_node": "holding"}[node]
            t_detect = first_after(events, t0, end, detect_to)
            self.assertIsNotNone(t_detect, f"{f['fault']}: no '{detect_to}' after it: {events}")
            back = "nominal" if end == "controller mode" else "commanded"
            t_back = first_after(events, t_detect, end, back)
            self.assertIsNotNone(t_back, f"{f['fault']}: never back to {back}: {events}")
            rejoin = None
            if node:
                # the restarted node rejoins (steps: its health report shows steps) within 1 s of its start
                seen = [int(h["header.sample_stamp_ns"]) for h in r["health_rows"].get(node, [])
                        if int(h["header.sample_stamp_ns"]) > f["new_seen_ns"] and float(h["steps"]) > 0]
                self.assertTrue(seen, f"{f['fault']}: the new process never reported steps")
                rejoin = (seen[0] - f["new_seen_ns"]) * 1e-9
                self.assertLess(rejoin, 1.0, f"{f['fault']}: rejoined {rejoin:.3f} s after its start")
            modes = sorted({c[2] for c in events if t0 <= c[3] <= t_back})
            worst = max((e for k, e in r["errors_by_time"] if t0 <= k <= t_back + 1.0), default=0.0)
            rows.append((f["fault"], " / ".join(modes), t_detect - t0, t_back - t0,
                         None if node is None else t_back - f["t_new"], rejoin, worst))
        # nothing lost, nothing wild
        first, last, n = r["truth_steps"]
        self.assertEqual(n, last - first + 1, "the recording of fcs/plant/truth has gaps")
        self.assertTrue(r["finite"])
        self.assertLessEqual(r["max_surface_deg"], SURFACE_LIMIT_DEG + 1e-9)
        worst = max(r["errors"].values())
        self.assertLess(worst, 10.0, "attitude error beyond 10 deg")
        print("\n| fault | modes passed | detect | back to nominal after the fault | ... after the restart | "
              "restarted node rejoined | worst attitude error |")
        print("|---|---|---|---|---|---|---|")
        for name, modes, d, b, rs, rj, w in rows:
            print(f"| {name} | {modes} | {d * 1e3:.0f} ms | {b:.2f} s | {'-' if rs is None else f'{rs:.2f} s'} | "
                  f"{'-' if rj is None else f'{rj:.2f} s'} | {w:.2f} deg |")
        print(f"worst attitude error vs reference over the run (outside the 2 s after a reference step): {worst:.2f} deg; truth steps {first}..{last}, none missing")
        for node, h in sorted(r["health"].items()):
            print(f"  {node}: rejected {h['rejected_samples']}, stale {h['stale_inputs']}, steps {h['steps']}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin-dir", required=True)
    ap.add_argument("--repo", required=True)
    ap.add_argument("--inner", nargs=3, metavar=("CASE", "WORK", "DOMAIN"))
    ARGS, rest = ap.parse_known_args()
    tls.ARGS = test_respawn.ARGS = ARGS
    if ARGS.inner:
        sys.exit(run_inner(ARGS.inner[0], ARGS.inner[1], int(ARGS.inner[2])))
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
