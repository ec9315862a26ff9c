#!/usr/bin/env python3
"""Realtime node set (issue 3): 20 s on the 200 Hz executors.

THEN every node steps at 200 Hz within 1 % while the plant runs, stale inputs are counted and
reported on fcs/health, and tracking is within 20 % of the in-process run of
the same 20 s. Timings are printed (chain latency, wake-up lateness), never
asserted. Runs in a private network namespace when root.

A peer stalls mid-run, as a process on a loaded machine does: the noise node is stopped
(SIGSTOP) for STALL_S six times from 13 s and continued. Its measurements then come after the
EKF's and the controller's watchdogs computed their steps; a step computed twice (an
incremental controller stepped twice in one period doubles its increment) kicked the rudder
and left beta post12 at 0.144-0.157 deg against 0.112 in-process (CI, 2026-12-25). So every
criterion holds through the stalls, and the controller answers each step once, in order.

These criteria hold the machine to a schedule, and a shared VM does not always
keep one: its hypervisor takes the CPUs away for milliseconds at a time (steal).
So a control runs beside each flight (machine.py): a bare 200 Hz sleep loop at
SCHED_FIFO 90, above every node's executor (80), with nothing else to do, so that
only the machine can make it late. A flight is judged when the criteria all hold, or when
the control kept time (it missed at most HOST_MISS_SHARE of its deadlines by more
than a period, half the 1 % rate budget): then a miss is the node set's. A flight
whose control missed more is flown again, up to ATTEMPTS flights; if the machine
never gave one clean flight, the timing criteria are skipped (exit 77, which ctest
reports as "Skipped"),
saying how late the control was (seen here: a do-nothing loop missing 1.4-3 % of
its deadlines at 11-14 % steal, while the set lost 2-3 % of its steps). What does
not depend on timing is asserted on every flight. Every flight prints its figures
and the machine's steal during it."""
import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "launch_scripts"))
from fcs_harness.machine import cpu_ticks, describe_probe, read_probe, start_probe  # noqa: E402
from fcs_harness.netns import run_isolated  # noqa: E402
from fcs_harness.traces import read_csv  # noqa: E402
from nodeset import NODES, NodeSet  # noqa: E402

ARGS = None
DURATION_S = 20.0
ATTEMPTS = 3
NODE_NAMES = [f"fcs_{n}_node" for n in NODES] + ["fcs_plant_node"]
RATE_HZ, RATE_TOL_HZ = 200.0, 2.0   # 200 Hz +- 1 %
STALE_SHARE = 0.02                   # at most 2 % of the controller's steps on a stale input
TRACKING_TOL = 0.2                   # tracking RMS within 20 % of the in-process run
PERIOD_S = 0.005
HOST_MISS_SHARE = 0.005              # the control may miss 0.5 % of its deadlines by more than a period
STALL_FROM_S, STALL_EVERY_S, STALLS, STALL_S = 13.0, 0.5, 6, 0.012  # the noise node stopped 2-3 periods


def fly_realtime(run_dir, domain):
    with NodeSet(ARGS.bin_dir, run_dir, domain, mode="realtime") as ns:
        ns.start("fcs_record", "--format", "csv", "--mode", "realtime", "--duration", str(DURATION_S + 6), "--out", str(run_dir / "rec"))
        for node in NODES:
            ns.start_node(node, "--duration", str(DURATION_S + 4))
        ns.start_node("plant", "--duration", str(DURATION_S), "--expect", *[f"fcs_{n}_node" for n in NODES],
                      "fcs_record")
        stall(ns.procs["fcs_noise_node"].pid)
        for name in ["fcs_plant_node"] + [f"fcs_{n}_node" for n in NODES] + ["fcs_record"]:
            rc = ns.wait(name, timeout=DURATION_S + 30)
            assert rc == 0, f"{name} exited {rc}:\n{ns.log(name)}"


def stall(pid):
    """Stops and continues the process STALLS times, STALL_S each, from STALL_FROM_S after the plant
    started (the plant waits for its --expect list first, within a second here)."""
    time.sleep(STALL_FROM_S)
    for _ in range(STALLS):
        os.kill(pid, signal.SIGSTOP)
        time.sleep(STALL_S)
        os.kill(pid, signal.SIGCONT)
        time.sleep(STALL_EVERY_S)


def reports(health, node):
    return [r for r in health if r["node"] == node and float(r["steps"]) > 0]


def plant_span(health):
    """Wall-clock span (ns) in which the plant stepped: the other nodes outlive its 20 s, and once
    it stops the controller goes on in hold trim on its watchdog (the failsafe), at 1.5 periods."""
    rows = reports(health, "fcs_plant_node")
    moving = [b for a, b in zip(rows, rows[1:]) if b["steps"] != a["steps"]][1:-1]
    return int(moving[0]["header.sample_stamp_ns"]), int(moving[-1]["header.sample_stamp_ns"])


def node_rate(health, node, t0, t1):
    """(steps per second, seconds) from the health reports whose step count moved within [t0, t1]."""
    in_span = [r for r in reports(health, node) if t0 <= int(r["header.sample_stamp_ns"]) <= t1]
    rows = [b for a, b in zip(in_span, in_span[1:]) if b["steps"] != a["steps"]][1:-1]
    steps = float(rows[-1]["steps"]) - float(rows[0]["steps"])
    seconds = (int(rows[-1]["header.sample_stamp_ns"]) - int(rows[0]["header.sample_stamp_ns"])) * 1e-9
    return steps / seconds, seconds


class Flight:
    """One realtime flight and every figure the criteria look at."""

    def __init__(self, tmp, index, sim_tracking):
        self.dir = tmp / f"flight{index}"
        s0 = cpu_ticks()
        probe = start_probe(DURATION_S + 8, tmp / f"probe{index}.json")
        rc = run_isolated([sys.executable, __file__, "--inner", str(self.dir), str(150 + (os.getpid() + index) % 50),
                           "--bin-dir", ARGS.bin_dir, "--fcs-sim", ARGS.fcs_sim], timeout=DURATION_S + 90)
        s1 = cpu_ticks()
        probe.wait(timeout=60)
        assert rc == 0, "realtime node set run failed"
        self.host = read_probe(tmp / f"probe{index}.json")
        total = max(1, s1[2] - s0[2])
        self.steal = (s1[0] - s0[0]) / total
        self.busy = 1.0 - (s1[1] - s0[1]) / total
        self.health = read_csv(self.dir / "rec" / "health.csv")
        self.span = plant_span(self.health)
        self.rates = {n: node_rate(self.health, n, *self.span) for n in NODE_NAMES}
        ctl = reports(self.health, "fcs_controller_node")
        during = [r for r in ctl if int(r["header.sample_stamp_ns"]) <= self.span[1]][-1]
        self.stale, self.ctl_steps = float(during["stale_inputs"]), float(during["steps"])
        self.stale_at_end = float(ctl[-1]["stale_inputs"])
        self.command_steps = [int(r["header.step"]) for r in read_csv(self.dir / "rec" / "actuators_command.csv")]
        subprocess.run([ARGS.fcs_sim, "metrics", "--ekf-in", str(self.dir / "rec"), "--json",
                        str(self.dir / "rt.json")], check=True, stdout=subprocess.DEVNULL)
        rt = json.loads((self.dir / "rt.json").read_text())["runs"]["ekf_in"]["tracking_deg"]
        self.tracking = {(ch, part): (rt[ch][part]["rms"], sim_tracking[ch][part]["rms"])
                         for ch in ("phi", "alpha", "beta") for part in ("pre12", "post12")}
        plant_log = (self.dir / "fcs_plant_node.log").read_text().splitlines()
        self.log_lines = {what: next((l.split("] ")[-1] for l in plant_log if what in l), "(missing)")
                          for what in ("SCHED_", "wake-up lateness", "chain latency")}

    def failures(self):
        """The criteria this flight missed (empty: all held)."""
        out = [f"{n} at {r:.2f} Hz" for n, (r, _) in self.rates.items() if abs(r - RATE_HZ) > RATE_TOL_HZ]
        if self.stale > STALE_SHARE * self.ctl_steps:
            out.append(f"{self.stale:.0f} stale controller inputs in {self.ctl_steps:.0f} steps")
        out += [f"tracking {ch} {part} {a:.3f} vs {b:.3f} deg" for (ch, part), (a, b) in self.tracking.items()
                if abs(a - b) > TRACKING_TOL * b]
        return out

    def host_was_late(self):
        return self.host["missed"] > HOST_MISS_SHARE * self.host["n"]

    def describe(self):
        lines = [f"machine during the flight: {self.steal * 100:.1f} % steal, {self.busy * 100:.0f} % busy; "
                 f"{describe_probe(self.host)}"]
        lines += [f"{what}: {line}" for what, line in self.log_lines.items()]
        lines += [f"{n}: {r:.2f} Hz over {sec:.1f} s" for n, (r, sec) in self.rates.items()]
        lines.append(f"controller: {self.stale:.0f} stale inputs in {self.ctl_steps:.0f} steps while the plant ran; "
                     f"{self.stale_at_end:.0f} at its end")
        lines += [f"tracking RMS {ch} {part}: realtime {a:.3f} deg, in-process {b:.3f} deg"
                  for (ch, part), (a, b) in self.tracking.items()]
        return "\n".join(lines)


class RealtimeNodeSet(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="fcs_realtime_"))
        subprocess.run([ARGS.fcs_sim, "run", "--ekf", "in", "--duration", str(DURATION_S), "--out",
                        str(cls.tmp / "sim")], check=True, stdout=subprocess.DEVNULL)
        sim = json.loads((cls.tmp / "sim" / "metrics.json").read_text())["runs"]["ekf_in"]["tracking_deg"]
        cls.clean_flight = False
        for i in range(ATTEMPTS):
            cls.flight = Flight(cls.tmp, i, sim)
            missed = cls.flight.failures()
            print(f"\n--- flight {i + 1} of at most {ATTEMPTS}\n{cls.flight.describe()}")
            cls.clean_flight = not cls.flight.host_was_late()
            if not missed or cls.clean_flight:
                break  # judged: every criterion held, or the machine kept time and a miss is ours
            print(f"flight {i + 1} missed: {'; '.join(missed)}; the control loop was late too: flying again")

    def require_a_machine_that_kept_time(self):
        if self.flight.failures() and not self.clean_flight:
            h = self.flight.host
            self.skipTest(f"the machine did not keep time in {ATTEMPTS} flights (last: the control loop missed "
                          f"{h['missed']} of {h['n']} deadlines by more than {PERIOD_S * 1e3:.0f} ms, "
                          f"{self.flight.steal * 100:.0f} % steal)")

    @classmethod
    def tearDownClass(cls):
        if not os.environ.get("FCS_KEEP_TEST_DIRS"):
            shutil.rmtree(cls.tmp)

    def test_every_node_steps_at_200_hz_within_one_percent(self):
        self.require_a_machine_that_kept_time()
        for node, (rate, _) in self.flight.rates.items():
            self.assertAlmostEqual(rate, RATE_HZ, delta=RATE_TOL_HZ, msg=node)

    def test_stale_inputs_stay_within_two_percent_while_the_plant_runs(self):
        self.require_a_machine_that_kept_time()
        self.assertLessEqual(self.flight.stale, STALE_SHARE * self.flight.ctl_steps)

    def test_every_node_reports_and_the_controller_counts_its_failsafe_steps(self):
        f = self.flight
        for node in NODE_NAMES:
            self.assertGreater(len(reports(f.health, node)), 20, f"too few health reports from {node}")
        # once the plant stopped, the controller flew on its failsafe (hold trim) and said so
        self.assertGreater(f.stale_at_end, f.stale + 100)

    def test_the_controller_answers_every_step_once_and_in_order(self):
        steps = self.flight.command_steps
        self.assertGreater(len(steps), 3900)
        twice = [(a, b) for a, b in zip(steps, steps[1:]) if b <= a]
        self.assertEqual(twice, [], "commands whose step was computed before")

    def test_tracking_is_within_twenty_percent_of_the_in_process_run(self):
        self.require_a_machine_that_kept_time()
        for (ch, part), (a, b) in self.flight.tracking.items():
            self.assertLessEqual(abs(a - b), TRACKING_TOL * b, f"{ch} {part}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("--fcs-sim", required=True)
    parser.add_argument("--inner", nargs=2, metavar=("RUN_DIR", "DOMAIN"))
    ARGS, rest = parser.parse_known_args()
    if ARGS.inner:
        fly_realtime(Path(ARGS.inner[0]), int(ARGS.inner[1]))
        sys.exit(0)
    run = unittest.main(argv=[sys.argv[0], *rest], verbosity=2, exit=False).result
    # 77 (ctest SKIP_RETURN_CODE): everything that ran passed, and the timing criteria were
    # skipped because the machine never kept time; a failure anywhere is exit 1 as usual.
    sys.exit(1 if not run.wasSuccessful() else 77 if run.skipped else 0)
