#!/usr/bin/env python3
"""One command stream per vehicle, and hot standbys (issue 18; writer_arbiter.hpp).

Realtime sets, each in a private network namespace when root:
- SecondControllerJoins: GIVEN a flying set, WHEN a second fcs_controller_node (same
  strength) joins for 5 s, THEN the plant flies the first controller's commands only
  (every step's command in fcs/plant/truth is one the first controller published),
  the plant names the second writer in its log within 1 s of its start and counts its
  samples on fcs/health, and no writer restart is logged.
- StandbyController: GIVEN a set with a standby controller, WHEN the primary is killed
  (SIGKILL), THEN the standby's commands reach the plant within 3 periods of the
  primary's last one, the attitude error around the switch stays within 0.5 deg of a
  run without the kill (RUNS runs); WHEN the primary is stopped (SIGSTOP) the same holds,
  and after SIGCONT the standby keeps command (the policy: non-revertive; RUNS runs).
RUNS: 3 in the suite, FCS_STANDBY_RUNS=N for a longer campaign (each run is one 8 s flight).
- StandbyEkf: the same for the EKF standby: the standby's estimates reach the controller
  within 3 periods of the primary's last, the attitude error stays within 0.5 deg of a run
  without the kill, and the controller is nominal again (a step off nominal, on raw
  measurements, when the machine delays the standby, is counted and printed).
The failover figures (p50 and max), the transient and the standby's CPU are printed.
"""
import argparse
import math
import os
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "launch_scripts"))
from fcs_harness.logs import wait_for_line  # noqa: E402
from fcs_harness.netns import run_isolated  # noqa: E402
from fcs_harness.traces import read_csv  # noqa: E402
from nodeset import NODES, NodeSet, remove_leaked_shm, shm_files  # noqa: E402

ARGS = None
PERIOD_S = 0.005
FLY_S, FAULT_AT_S, AFTER_S = 8.0, 4.0, 3.0   # plant --duration; when the fault comes (after step 0); SIGCONT after 1 s
RUNS = int(os.environ.get("FCS_STANDBY_RUNS", "3"))  # (3: the suite's time budget; the bounds hold per run)
# The failover is judged in periods: the steps (sensor samples) between the primary's last sample and
# the first of the standby's that is used, i.e. the control steps without a fresh sample. Its wall-clock
# time is printed too: 2 periods (10 ms) plus however late the machine ran the standby just then, which
# a busy 2-core CI machine once made 16.3 ms for an EKF standby.
FAILOVER_MAX_STEPS = 3
TRANSIENT_TOL_DEG = 0.5
WINDOW_S = (-0.2, 1.0)                         # around the fault, for the attitude error
END_MARGIN_S = 0.5                             # the end of the flight, left out of "nominal again"


def cpu_s(pid):
    f = Path(f"/proc/{pid}/stat").read_text().rsplit(") ", 1)[1].split()
    return (int(f[11]) + int(f[12])) / os.sysconf("SC_CLK_TCK")


def fly(run_dir, domain, standby=(), fault=None, target="controller", intruder=False):
    """In the namespace: a realtime set (+ standbys); fault: kill or stop of the primary `target`
    FAULT_AT_S after step 0 (stop: SIGCONT 1 s later); intruder: a second controller for 5 s.
    Writes fault_ns (CLOCK_REALTIME of the fault) and cpu (CPU seconds of each controller)."""
    shm_before = shm_files()
    with NodeSet(ARGS.bin_dir, run_dir, domain, mode="realtime") as ns:
        ns.start("fcs_record", "--format", "csv", "--mode", "realtime", "--out", str(run_dir / "rec"))
        for node in NODES:
            ns.start_node(node, "--duration", str(FLY_S + 30))
        expect = [f"fcs_{n}_node" for n in NODES] + ["fcs_record"]
        for node in standby:
            name = f"fcs_{node}_node"
            with open(run_dir / f"{name}_standby.log", "w") as log:
                ns.procs[f"{name}_standby"] = subprocess.Popen(
                    [str(Path(ARGS.bin_dir) / name), "--standby", "--mode", "realtime", "--domain", str(domain),
                     "--duration", str(FLY_S + 30)], stdout=log, stderr=subprocess.STDOUT)
            expect.append(f"{name}_standby")
        ns.start_node("plant", "--duration", str(FLY_S), "--expect", *expect)
        wait_for_line(run_dir / "fcs_plant_node.log", "node set ready: step 0", 60)
        time.sleep(FAULT_AT_S)
        victim = ns.procs[f"fcs_{target}_node"]
        (run_dir / "fault_ns").write_text(str(time.time_ns()))
        if fault == "kill":
            victim.kill()
        elif fault == "stop":
            victim.send_signal(signal.SIGSTOP)
            time.sleep(1.0)
            (run_dir / "cont_ns").write_text(str(time.time_ns()))
            victim.send_signal(signal.SIGCONT)
        if intruder:
            with open(run_dir / "intruder.log", "w") as log:
                ns.procs["intruder"] = subprocess.Popen(
                    [str(Path(ARGS.bin_dir) / "fcs_controller_node"), "--mode", "realtime", "--domain", str(domain),
                     "--duration", "5"], stdout=log, stderr=subprocess.STDOUT)
            (run_dir / "intruder_ns").write_text(str(time.time_ns()))
        cpu = {n: cpu_s(p.pid) for n, p in ns.procs.items() if "controller" in n and p.poll() is None}
        (run_dir / "cpu").write_text("".join(f"{n} {v:.3f} {time.monotonic():.3f}\n" for n, v in cpu.items()))
        assert ns.wait("fcs_plant_node", timeout=FLY_S + 60) == 0, ns.log("fcs_plant_node")
        time.sleep(0.5)
        ns.stop_all()
    remove_leaked_shm(shm_before)  # the killed node's own segments


def flight(tmp, name, **kw):
    run_dir = tmp / name
    rc = run_isolated([sys.executable, __file__, "--inner", str(run_dir), str(30 + (os.getpid() + len(name) * 7 +
                                                                                    hash(name) % 50) % 90),
                       "--bin-dir", ARGS.bin_dir, "--kw", repr(kw)], timeout=FLY_S + 120)
    assert rc == 0, f"flight {name} failed (exit {rc})"
    return run_dir


class Flown:
    """What a recorded flight says: which writer each flown command came from, the attitude error."""

    def __init__(self, run_dir):
        self.dir = run_dir
        self.cmd = read_csv(run_dir / "rec" / "actuators_command.csv")
        self.truth = read_csv(run_dir / "rec" / "plant_truth.csv")
        self.ref = {int(r["header.step"]): r for r in read_csv(run_dir / "rec" / "reference.csv")}
        self.est = read_csv(run_dir / "rec" / "estimate.csv")
        self.fault_ns = int((run_dir / "fault_ns").read_text())
        self.writer_of = {int(c["header.stamp_ns"]): c["writer"] for c in self.cmd}  # a command's stamp -> its writer
        self.values = {c["delta_cmd_rad[0]"] for c in self.cmd}
        self.writers = {c["writer"]: c["header.strength"] for c in self.cmd}

    def flown(self):
        """[(truth row, writer or None, command stamp)] for every step after the first: the command the
        plant flew on, by its header stamp (fcs/plant/truth delta_cmd_stamp_ns)."""
        out = []
        for t in self.truth[1:]:
            s = int(t["delta_cmd_stamp_ns"])
            if s:  # (0: no command had come yet)
                out.append((t, self.writer_of.get(s), s))
        return out

    def failover(self, primary, standby):
        """(steps, seconds): the first flown standby command against the primary's last command before
        it, in the steps they were computed for and in their header stamps (wall clock)."""
        flown = self.flown()
        first = next((s for _, w, s in flown if w == standby and s > self.fault_ns - int(1e9)), None)
        if first is None:
            after = [w for _, w, s in flown if s > self.fault_ns]
            raise AssertionError(f"{self.dir.name}: the plant never flew the standby's commands after the fault: "
                                 f"{len(after)} steps flown after it, {after.count(primary)} of them the primary's, "
                                 f"{after.count(None)} of commands the recorder did not see; the standby published "
                                 f"{sum(1 for c in self.cmd if c['writer'] == standby)} commands")
        last = max(int(c["header.stamp_ns"]) for c in self.cmd if c["writer"] == primary and int(c["header.stamp_ns"]) < first)
        step = {int(c["header.stamp_ns"]): int(c["header.step"]) for c in self.cmd}
        return step[first] - step[last], (first - last) * 1e-9

    def attitude_error_deg(self, t_from_fault):
        """Max |phi, alpha, beta - reference| (deg) over the steps whose truth was sent in the window."""
        worst = 0.0
        for t in self.truth:
            k = int(t["header.step"])
            if k not in self.ref:
                continue
            # (the truth's sample stamp is sim time; the command stamps are wall clock: use the step time
            # relative to the fault's step, found from the commands)
            worst = max(worst, *(abs(float(t[a]) - float(self.ref[k][b])) for a, b in
                                 (("x[6]", "phi_rad"), ("alpha_rad", "alpha_rad"), ("beta_rad", "beta_rad")))) \
                if t_from_fault(k) else worst
        return math.degrees(worst)

    def fault_step(self):
        """The plant step whose command was published last before the fault."""
        before = [int(c["header.step"]) for c in self.cmd if int(c["header.stamp_ns"]) <= self.fault_ns]
        return max(before)


def window(step0):
    lo, hi = step0 + int(WINDOW_S[0] / PERIOD_S), step0 + int(WINDOW_S[1] / PERIOD_S)
    return lambda k: lo <= k <= hi


def primary_and_standby(f, strength_key="header.strength", rows=None):
    rows = rows if rows is not None else f.cmd
    p = {r["writer"] for r in rows if r[strength_key] == "2"}
    s = {r["writer"] for r in rows if r[strength_key] == "1"}
    assert len(p) == 1 and len(s) == 1, f"writers: {p} {s}"
    return p.pop(), s.pop()


class SecondControllerJoins(unittest.TestCase):
    def test_the_plant_keeps_following_the_first_controller(self):
        tmp = Path(tempfile.mkdtemp(prefix="fcs_second_"))
        try:
            f = Flown(flight(tmp, "intruder", intruder=True))
            intruder_ns = int((f.dir / "intruder_ns").read_text())
            writers = {c["writer"] for c in f.cmd}
            self.assertEqual(len(writers), 2, "the second controller published")
            first = next(c["writer"] for c in f.cmd)
            second = (writers - {first}).pop()
            second_rows = [c for c in f.cmd if c["writer"] == second]
            self.assertGreater(len(second_rows), 500)
            flown = f.flown()
            sources = {w for _, w, _ in flown}
            self.assertEqual(sources, {first}, "every step flew a command of the first controller")
            log = (f.dir / "fcs_plant_node.log").read_text()
            self.assertNotIn("a writer restarted", log)
            line = next(ln for ln in log.splitlines() if "a second writer" in ln)
            self.assertIn(second, line)
            self.assertIn(first, line)
            import datetime
            at = datetime.datetime.strptime(line[1:24], "%Y-%m-%d %H:%M:%S.%f").timestamp()
            first_sample = min(int(c["header.stamp_ns"]) for c in second_rows) * 1e-9
            print(f"\nsecond writer reported {(at - first_sample) * 1e3:.0f} ms after its first sample "
                  f"({(at - intruder_ns * 1e-9) * 1e3:.0f} ms after its start); {len(second_rows)} of its samples "
                  f"recorded, none flown", flush=True)
            self.assertLess(at - first_sample, 1.0)
            health = [h for h in read_csv(f.dir / "rec" / "health.csv") if h["node"] == "fcs_plant_node"]
            self.assertGreater(int(float(health[-1]["foreign_samples"])), 0)
        finally:
            if not os.environ.get("FCS_KEEP_TEST_DIRS"):
                shutil.rmtree(tmp)


class StandbyController(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="fcs_standby_"))
        cls.reference = Flown(flight(cls.tmp, "no_fault", standby=("controller",)))

    @classmethod
    def tearDownClass(cls):
        if not os.environ.get("FCS_KEEP_TEST_DIRS"):
            shutil.rmtree(cls.tmp)

    def runs(self, fault):
        failovers, steps, transients = [], [], []
        for i in range(RUNS):
            f = Flown(flight(self.tmp, f"{fault}{i}", standby=("controller",), fault=fault))
            primary, standby = primary_and_standby(f)
            n, s = f.failover(primary, standby)
            steps.append(n)
            failovers.append(s)
            step0 = f.fault_step()
            err = f.attitude_error_deg(window(step0))
            ref = self.reference.attitude_error_deg(window(step0))
            transients.append(err - ref)
            self.assertLessEqual(steps[-1], FAILOVER_MAX_STEPS, f"run {i}: failover {n} periods ({s * 1e3:.1f} ms)")
            self.assertLessEqual(err - ref, TRANSIENT_TOL_DEG, f"run {i}: attitude error {err:.3f} vs {ref:.3f} deg")
            unknown = sum(1 for _, w, _ in f.flown() if w is None)
            self.assertEqual(unknown, 0, f"run {i}: steps flown on a command the recorder did not see")
            ramped = sum(1 for t, _, _ in f.flown() if t["delta_cmd_rad[0]"] not in f.values)
            self.assertEqual(ramped, 0, f"run {i}: steps flown on the plant's failsafe (ramp to trim)")
            if fault == "stop":
                # non-revertive: the standby keeps command after SIGCONT; the primary is the standby now
                cont_ns = int((f.dir / "cont_ns").read_text())
                after = [w for _, w, s in f.flown() if s > cont_ns]
                self.assertGreater(len(after), 100, f"run {i}")
                self.assertEqual(set(after), {standby}, f"run {i}: command moved after SIGCONT")
                last = max(int(c["header.stamp_ns"]) for c in f.cmd if c["writer"] == primary)
                self.assertGreater(last, cont_ns, f"run {i}: the resumed primary published again")
        print(f"\n{fault}: failover {max(steps)} periods at most ({steps}); p50 {statistics.median(failovers) * 1e3:.1f} ms, "
              f"max {max(failovers) * 1e3:.1f} ms over {RUNS} runs; attitude error around the switch minus the unfaulted run's: "
              f"p50 {statistics.median(transients):+.3f} deg, max {max(transients):+.3f} deg", flush=True)
        return f

    def test_kill_9_of_the_primary_fails_over_within_three_periods(self):
        self.runs("kill")

    def test_sigstop_of_the_primary_fails_over_and_sigcont_takes_it_back(self):
        self.runs("stop")

    def test_a_warm_standby_costs_what_the_primary_costs(self):
        cpu = dict(line.split()[:2] for line in (self.reference.dir / "cpu").read_text().splitlines())
        p, s = float(cpu["fcs_controller_node"]), float(cpu["fcs_controller_node_standby"])
        print(f"\nCPU after {FAULT_AT_S:.0f} s of flight: primary {p:.2f} s, standby {s:.2f} s", flush=True)
        self.assertGreater(s, 0.3 * p, "the standby computes every step")


class StandbyEkf(unittest.TestCase):
    def test_kill_9_of_the_primary_ekf_fails_over_within_three_periods(self):
        tmp = Path(tempfile.mkdtemp(prefix="fcs_standby_ekf_"))
        try:
            reference = Flown(flight(tmp, "no_fault", standby=("ekf",)))
            failovers, steps, transients, degraded = [], [], [], []
            for i in range(RUNS):
                f = Flown(flight(tmp, f"ekf{i}", standby=("ekf",), fault="kill", target="ekf"))
                primary, standby = primary_and_standby(f, rows=f.est)
                # (stamp, step) of the primary's last estimate and of the standby's first after the primary's
                # lease (1.5 periods): the first the controller takes
                last = max((int(e["header.stamp_ns"]), int(e["header.step"])) for e in f.est if e["writer"] == primary)
                first = min((int(e["header.stamp_ns"]), int(e["header.step"])) for e in f.est if e["writer"] == standby and
                            int(e["header.stamp_ns"]) > last[0] + int(1.5 * PERIOD_S * 1e9))
                failovers.append((first[0] - last[0]) * 1e-9)
                steps.append(first[1] - last[1])
                step0 = f.fault_step()
                transients.append(f.attitude_error_deg(window(step0)) - reference.attitude_error_deg(window(step0)))
                # The controller's commands from the kill to 0.5 s before the plant's last recorded step: at the
                # end of the flight its inputs stop and it holds trim on its watchdog, here about 10 steps after
                # the last recorded truth; once in CI a hold-trim command came before it ("not nominal again")
                last_step = max(int(t["header.step"]) for t in f.truth)
                after = [c for c in f.cmd if int(c["header.stamp_ns"]) > f.fault_ns and
                         int(c["header.step"]) <= last_step - int(END_MARGIN_S / PERIOD_S)]
                degraded.append(sum(1 for c in after if c["mode"] != "0"))  # the failsafe on raw measurements
                self.assertIn("fcs/estimate: writer", (f.dir / "fcs_controller_node.log").read_text())
                self.assertLessEqual(steps[-1], FAILOVER_MAX_STEPS,
                                     f"run {i}: failover {steps[-1]} periods ({failovers[-1] * 1e3:.1f} ms)")
                self.assertLessEqual(transients[-1], TRANSIENT_TOL_DEG, f"run {i}")
                self.assertEqual(after[-1]["mode"], "0", f"run {i}: the controller did not return to nominal")
            print(f"\nEKF kill: the standby's estimates from {max(steps)} periods at most ({steps}) after the "
                  f"primary's last; {statistics.median(failovers) * 1e3:.1f} ms (p50), "
                  f"{max(failovers) * 1e3:.1f} ms (max) after the primary's last, over {RUNS} runs; attitude error "
                  f"around the switch minus the unfaulted run's: max {max(transients):+.3f} deg; controller steps "
                  f"off nominal after the kill: {degraded}", flush=True)
        finally:
            if not os.environ.get("FCS_KEEP_TEST_DIRS"):
                shutil.rmtree(tmp)


class LauncherStartsStandbys(unittest.TestCase):
    """start_nodeset.sh --standby controller,ekf: a lockstep run with both standbys ends 0; a bad list exits 2."""

    def test_a_lockstep_run_with_both_standbys_ends_0(self):
        tmp = Path(tempfile.mkdtemp(prefix="fcs_standby_launch_"))
        try:
            script = str(Path(ARGS.repo) / "launch_scripts" / "start_nodeset.sh")
            build = str(Path(ARGS.bin_dir).parent)
            rc = run_isolated([script, "--mode", "lockstep", "--sensors", "plant", "--ekf", "in", "--standby",
                               "controller,ekf", "--record-format", "csv", "--record", str(tmp / "rec"), "--run-dir", str(tmp / "run"),
                               "--domain", str(20 + os.getpid() % 10), "--build", build], timeout=300)
            self.assertEqual(rc, 0, (tmp / "run" / "launcher.log").read_text())
            for name in ("fcs_controller_node_standby", "fcs_ekf_node_standby"):
                self.assertIn("stopping after", (tmp / "run" / f"{name}.log").read_text(), name)
                self.assertIn("--standby", (tmp / "run" / "commands.txt").read_text())
            strengths = {c["header.strength"] for c in read_csv(tmp / "rec" / "actuators_command.csv")}
            self.assertEqual(strengths, {"1", "2"})
            self.assertIn("standby writer", (tmp / "run" / "fcs_plant_node.log").read_text())
            self.assertIn("standby writer", (tmp / "run" / "fcs_controller_node.log").read_text())  # fcs/estimate
            bad = subprocess.run([script, "--mode", "lockstep", "--sensors", "plant", "--ekf", "in", "--standby",
                                  "plant", "--build", build], capture_output=True, text=True, timeout=30)
            self.assertEqual(bad.returncode, 2)
            self.assertIn("bad --standby 'plant': allowed controller, ekf or controller,ekf", bad.stderr)
        finally:
            if not os.environ.get("FCS_KEEP_TEST_DIRS"):
                shutil.rmtree(tmp)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("--repo", default=str(Path(__file__).resolve().parents[2]))
    parser.add_argument("--inner", nargs=2, metavar=("RUN_DIR", "DOMAIN"))
    parser.add_argument("--kw", default="{}")
    ARGS, rest = parser.parse_known_args()
    if ARGS.inner:
        import ast
        fly(Path(ARGS.inner[0]), int(ARGS.inner[1]), **ast.literal_eval(ARGS.kw))
        sys.exit(0)
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
