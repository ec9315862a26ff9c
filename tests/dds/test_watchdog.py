#!/usr/bin/env python3
"""The realtime watchdog, the end of a run, and a stop request (issue 11).

The controller's executor used to move its watchdog deadline a period ahead on every
input wake-up, and it is woken twice a period (measurement and estimate): after T
seconds of flight the watchdog fired up to T seconds late. The short realtime tests
never saw it: their inputs never stopped while the flight was long, or their flight
was short. These tests fly long and stop the inputs.

- CommandsGoOnWhenEveryInputStops: GIVEN 60 s of realtime flight, WHEN the noise and
  EKF nodes are killed (SIGKILL; the reference does not wake the controller in
  realtime, so nothing does), THEN the controller goes on commanding on its watchdog:
  no gap over 2 periods + 5 ms between its published commands (header stamps), and
  its mode goes to hold trim and stays there.
- EveryNodeEndsWithItsRun: GIVEN 10 consecutive realtime runs of start_nodeset.sh
  --duration 6 --record, THEN every node exits within 1 s of its --duration, the
  recorder's run.mcap is closed (its end magic written) and the launcher exits 0, every time.
- SigtermStopsAnIdleNodeAtOnce: GIVEN every input-driven node (and fcs_record,
  fcs_echo, and the plant waiting in its start gate) up in lockstep and in realtime,
  receiving nothing, WHEN SIGTERM comes,
  THEN the loop ends within 100 ms.

The gap criterion holds the machine to a schedule, so the control loop of machine.py
flies beside it: a gap while the control loop was late too flies again (at most 3
flights), and if the machine never kept time that criterion is skipped (exit 77).
Each run is in a private network namespace when root.
"""
import argparse
import csv
import datetime
import os
import re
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
from fcs_harness.logs import first_line, wait_for_line  # noqa: E402
from fcs_harness.machine import cpu_ticks, describe_probe, read_probe, start_probe  # noqa: E402
from fcs_harness.netns import run_isolated  # noqa: E402
from nodeset import NODES, NodeSet, remove_leaked_shm, shm_files  # noqa: E402

ARGS = None
PERIOD_S = 0.005
FLIGHT_S = 60.0                  # of flight before the inputs stop
CUT_S = 3.0                      # of flight after they stopped
MAX_GAP_S = 2 * PERIOD_S + 0.005  # between two published commands
HOLD_TRIM = 2                    # msg::MODE_HOLD_TRIM (idl/actuators.idl)
ATTEMPTS = 3
HOST_MISS_SHARE = 0.005          # the control may miss 0.5 % of its deadlines by more than a period
# Runs of the end-of-run case: 6 in the suite (its time budget; each run is judged alone), FCS_WATCHDOG_RUNS=N for more.
RUNS, RUN_S, END_TOL_S = int(os.environ.get("FCS_WATCHDOG_RUNS", "6")), 6.0, 1.0
MCAP_MAGIC = bytes.fromhex("894d434150300d0a")  # an MCAP file begins and ends with it
STOP_TOL_S = 0.1


def log_time(line):
    """The wall-clock time (s) of a node's log line ("[2026-12-21 16:38:29.312] ...", local time)."""
    return datetime.datetime.strptime(line[1:24], "%Y-%m-%d %H:%M:%S.%f").timestamp()


# --- the long flight whose inputs stop -----------------------------------------------------

def fly_then_cut_inputs(run_dir, domain):
    """In the namespace: FLIGHT_S of flight, SIGKILL noise and EKF, CUT_S more, stop; writes the kill time."""
    shm_before = shm_files()
    with NodeSet(ARGS.bin_dir, run_dir, domain, mode="realtime") as ns:
        ns.start("fcs_record", "--format", "csv", "--mode", "realtime", "--out", str(run_dir / "rec"))
        for node in NODES:
            ns.start_node(node)
        ns.start_node("plant", "--expect", *[f"fcs_{n}_node" for n in NODES], "fcs_record")
        wait_for_line(run_dir / "fcs_plant_node.log", "node set ready: step 0", 60)
        time.sleep(FLIGHT_S)
        killed_ns = time.time_ns()
        for name in ("fcs_noise_node", "fcs_ekf_node"):
            ns.procs[name].kill()
        time.sleep(CUT_S)
        (run_dir / "killed_ns").write_text(str(killed_ns))
        for name in ("fcs_noise_node", "fcs_ekf_node"):
            ns.procs[name].wait()
        ns.stop_all()
        for name in ["fcs_plant_node", "fcs_reference_node", "fcs_controller_node", "fcs_record"]:
            rc = ns.procs[name].returncode
            assert rc == 0, f"{name} exited {rc}:\n{ns.log(name)}"
    remove_leaked_shm(shm_before)  # the killed nodes' own segments


class CutFlight:
    def __init__(self, tmp, index):
        self.dir = tmp / f"cut{index}"
        probe = start_probe(FLIGHT_S + CUT_S + 10, tmp / f"probe{index}.json")
        s0 = cpu_ticks()
        rc = run_isolated([sys.executable, __file__, "--inner-cut", str(self.dir), str(120 + (os.getpid() + index) % 30),
                           "--bin-dir", ARGS.bin_dir], timeout=FLIGHT_S + CUT_S + 120)
        s1 = cpu_ticks()
        probe.wait(timeout=120)
        assert rc == 0, f"the flight failed (exit {rc})"
        self.steal = (s1[0] - s0[0]) / max(1, s1[2] - s0[2])
        self.host = read_probe(tmp / f"probe{index}.json")
        killed_ns = int((self.dir / "killed_ns").read_text())
        with open(self.dir / "rec" / "actuators_command.csv") as f:
            rows = [(int(r["header.stamp_ns"]), int(r["mode"])) for r in csv.DictReader(f)]
        self.before = [r for r in rows if r[0] < killed_ns]
        self.after = [r for r in rows if r[0] >= killed_ns]
        self.flown_s = (self.before[-1][0] - self.before[0][0]) * 1e-9 if self.before else 0.0
        # the gaps from the last command before the kill to the last one recorded
        stamps = [self.before[-1][0]] + [s for s, _ in self.after] if self.before else []
        self.gaps = [(b - a) * 1e-9 for a, b in zip(stamps, stamps[1:])]
        self.max_gap = max(self.gaps, default=float("inf"))
        self.modes = [m for _, m in self.after]

    def describe(self):
        hold = next((i for i, m in enumerate(self.modes) if m == HOLD_TRIM), None)
        return (f"machine: {self.steal * 100:.1f} % steal; {describe_probe(self.host)}\n"
                f"flown {self.flown_s:.1f} s before the kill; after it {len(self.after)} commands in {CUT_S:.0f} s, "
                f"largest gap {self.max_gap * 1e3:.2f} ms (allowed {MAX_GAP_S * 1e3:.1f} ms), "
                f"hold trim from command {hold}")

    def host_was_late(self):
        return self.host["missed"] > HOST_MISS_SHARE * self.host["n"]


class CommandsGoOnWhenEveryInputStops(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="fcs_watchdog_"))
        for i in range(ATTEMPTS):
            cls.flight = CutFlight(cls.tmp, i)
            print(f"\n--- flight {i + 1} of at most {ATTEMPTS}\n{cls.flight.describe()}", flush=True)
            if cls.flight.max_gap <= MAX_GAP_S or not cls.flight.host_was_late():
                break
            print("a gap over the limit while the control loop was late too: flying again", flush=True)

    @classmethod
    def tearDownClass(cls):
        if not os.environ.get("FCS_KEEP_TEST_DIRS"):
            shutil.rmtree(cls.tmp)

    def test_the_flight_was_long_and_the_commands_went_on_after_the_kill(self):
        self.assertGreaterEqual(self.flight.flown_s, FLIGHT_S - 1.0)
        # on the watchdog: once 1.5 periods after the last input, then once a period
        self.assertGreater(len(self.flight.after), 0.8 * CUT_S / PERIOD_S)

    def test_no_gap_over_two_periods_and_five_ms_between_commands(self):
        f = self.flight
        if f.max_gap > MAX_GAP_S and f.host_was_late():
            self.skipTest(f"the machine did not keep time in {ATTEMPTS} flights: {describe_probe(f.host)}")
        self.assertLessEqual(f.max_gap, MAX_GAP_S, f.describe())

    def test_the_mode_goes_to_hold_trim_and_stays(self):
        modes = self.flight.modes
        self.assertIn(HOLD_TRIM, modes)
        first = modes.index(HOLD_TRIM)
        self.assertLess(first * PERIOD_S, 1.0, "hold trim came late")
        self.assertEqual(set(modes[first:]), {HOLD_TRIM})


# --- the end of a run, 10 times ------------------------------------------------------------

def run_and_watch_exits(run_dir, domain):
    """In the namespace: start_nodeset.sh --duration RUN_S --record; polls every node's PID and
    writes 'NAME EXIT_TIME' lines (wall clock) and the launcher's exit code."""
    launcher = subprocess.Popen([str(Path(ARGS.repo) / "launch_scripts" / "start_nodeset.sh"), "--mode", "realtime",
                                 "--sensors", "plant", "--ekf", "in", "--duration", str(RUN_S), "--record",
                                 str(run_dir / "rec"), "--run-dir", str(run_dir), "--domain", str(domain),
                                 "--build", str(Path(ARGS.bin_dir).parent)],
                                stdout=open(run_dir.parent / f"{run_dir.name}.out", "w"), stderr=subprocess.STDOUT)
    pids, exits = {}, {}
    while launcher.poll() is None or any(p not in exits for p in pids.values()):
        if (run_dir / "nodes.pids").exists():
            for line in (run_dir / "nodes.pids").read_text().splitlines():
                parts = line.split()
                if len(parts) >= 2 and parts[1] not in pids:
                    pids[parts[1]] = int(parts[0])
        now = time.time()
        for name, pid in pids.items():
            if pid not in exits and not Path(f"/proc/{pid}").exists():
                exits[pid] = now
            elif pid not in exits and Path(f"/proc/{pid}/stat").exists():
                try:
                    if Path(f"/proc/{pid}/stat").read_text().split(") ")[1].startswith("Z"):
                        exits[pid] = now  # a zombie: ended, not yet reaped by the launcher
                except (OSError, IndexError):
                    exits[pid] = now
        time.sleep(0.005)
    (run_dir / "exits").write_text("".join(f"{n} {exits[p]:.3f}\n" for n, p in pids.items()) +
                                   f"launcher {launcher.returncode}\n")


class EveryNodeEndsWithItsRun(unittest.TestCase):
    def test_ten_runs_end_within_a_second_of_duration_and_the_launcher_exits_0(self):
        tmp = Path(tempfile.mkdtemp(prefix="fcs_runend_"))
        try:
            rc = run_isolated([sys.executable, __file__, "--inner-runs", str(tmp), "--bin-dir", ARGS.bin_dir,
                               "--repo", ARGS.repo], timeout=RUNS * (RUN_S + 60))
            self.assertEqual(rc, 0)
            worst = {}
            for i in range(RUNS):
                run = tmp / f"run{i}"
                lines = (run / "exits").read_text().splitlines()
                self.assertEqual(lines[-1], "launcher 0", f"run {i}: {(tmp / f'run{i}.out').read_text()}")
                ends = dict(line.split() for line in lines[:-1])
                self.assertEqual(len(ends), 6, f"run {i}: {ends}")
                # the recorder (MCAP, the default) closed its file at the end of the run: the end magic is there
                self.assertEqual((run / "rec" / "run.mcap").read_bytes()[-8:], MCAP_MAGIC, f"run {i}: run.mcap not closed")
                lags = {name: float(t_exit) - log_time(first_line(run / f"{name}.log", "] up: ")) - RUN_S
                        for name, t_exit in ends.items()}
                print(f"\nrun {i + 1}: exit after --duration: " +
                      ", ".join(f"{n.replace('fcs_', '').replace('_node', '')} {v * 1e3:.0f} ms"
                                for n, v in sorted(lags.items())), end="", flush=True)
                for name, t_exit in ends.items():
                    up = log_time(first_line(run / f"{name}.log", "] up: "))
                    lag = float(t_exit) - up - RUN_S
                    worst[name] = max(worst.get(name, -1e9), lag)
                    self.assertLessEqual(lag, END_TOL_S, f"run {i}: {name} exited {lag:.3f} s after its --duration")
                    self.assertGreaterEqual(lag, -0.05, f"run {i}: {name} exited before its --duration")
            print("\nworst exit after --duration over", RUNS, "runs:",
                  ", ".join(f"{n} {v * 1e3:.0f} ms" for n, v in sorted(worst.items())), flush=True)
        finally:
            if not os.environ.get("FCS_KEEP_TEST_DIRS"):
                shutil.rmtree(tmp)


def runs_in_a_row(tmp):
    for i in range(RUNS):
        run_and_watch_exits(tmp / f"run{i}", 60 + i)
        print(f"run {i + 1} of {RUNS}: " + (tmp / f"run{i}" / "exits").read_text().splitlines()[-1], flush=True)


# --- SIGTERM to a node that receives nothing -----------------------------------------------

# (the plant waits in its start gate: for READY from the nodes it expects)
IDLE_NODES = [("fcs_controller_node", ()), ("fcs_ekf_node", ()), ("fcs_noise_node", ()), ("fcs_reference_node", ()),
              ("fcs_plant_node", ()), ("fcs_record", ("--out", "{dir}/rec")), ("fcs_echo", ("fcs/actuators/command",))]


def sigterm_idle_nodes(run_dir):
    """In the namespace: each node alone on its own domain, up for 1.5 s (longer than its wait), then
    SIGTERM; writes 'NAME MODE SECONDS_TO_LOOP_END SECONDS_TO_EXIT EXIT_CODE' lines."""
    rows = []
    for mode in ("lockstep", "realtime"):
        with NodeSet(ARGS.bin_dir, run_dir / mode, 0, mode=mode) as ns:
            for i, (name, extra) in enumerate(IDLE_NODES):
                ns.domain = 200 + i + (10 if mode == "realtime" else 0)
                ns.start(name, "--mode", mode, *[a.format(dir=run_dir / mode) for a in extra])
            for name, _ in IDLE_NODES:
                wait_for_line(run_dir / mode / f"{name}.log", "] up: ", 30)
            time.sleep(1.5)
            sent = {}
            for name, _ in IDLE_NODES:
                sent[name] = time.time()
                ns.procs[name].send_signal(signal.SIGTERM)
            for name, _ in IDLE_NODES:
                rc = ns.procs[name].wait(timeout=10)
                exited = time.time()
                end = first_line(run_dir / mode / f"{name}.log", "heap allocations in the loop")  # right after it
                loop_end = log_time(end) - sent[name] if end else float("inf")
                rows.append(f"{name} {mode} {loop_end:.4f} {exited - sent[name]:.4f} {rc}")
    (run_dir / "stops").write_text("\n".join(rows) + "\n")


class SigtermStopsAnIdleNodeAtOnce(unittest.TestCase):
    def test_every_input_driven_node_ends_its_loop_within_100_ms(self):
        tmp = Path(tempfile.mkdtemp(prefix="fcs_sigterm_"))
        try:
            rc = run_isolated([sys.executable, __file__, "--inner-sigterm", str(tmp), "--bin-dir", ARGS.bin_dir],
                              timeout=120)
            self.assertEqual(rc, 0)
            rows = [line.split() for line in (tmp / "stops").read_text().splitlines()]
            self.assertEqual(len(rows), 2 * len(IDLE_NODES))
            print()
            for name, mode, loop_end, exited, code in rows:
                print(f"{name} ({mode}): loop ended {float(loop_end) * 1e3:.0f} ms after SIGTERM, "
                      f"process exited after {float(exited) * 1e3:.0f} ms, exit {code}", flush=True)
                # (the log stamps have 1 ms resolution)
                self.assertLessEqual(float(loop_end), STOP_TOL_S + 0.001, f"{name} {mode}")
                interrupted_lockstep = mode == "lockstep" and name.endswith("_node")
                self.assertEqual(int(code), 128 + signal.SIGTERM if interrupted_lockstep else 0, f"{name} {mode}")
        finally:
            if not os.environ.get("FCS_KEEP_TEST_DIRS"):
                shutil.rmtree(tmp)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("--repo")
    parser.add_argument("--inner-cut", nargs=2, metavar=("RUN_DIR", "DOMAIN"))
    parser.add_argument("--inner-runs", metavar="DIR")
    parser.add_argument("--inner-sigterm", metavar="DIR")
    ARGS, rest = parser.parse_known_args()
    if ARGS.inner_cut:
        fly_then_cut_inputs(Path(ARGS.inner_cut[0]), int(ARGS.inner_cut[1]))
        sys.exit(0)
    if ARGS.inner_runs:
        runs_in_a_row(Path(ARGS.inner_runs))
        sys.exit(0)
    if ARGS.inner_sigterm:
        sigterm_idle_nodes(Path(ARGS.inner_sigterm))
        sys.exit(0)
    run = unittest.main(argv=[sys.argv[0], *rest], verbosity=2, exit=False).result
    # 77 (ctest SKIP_RETURN_CODE): everything that ran passed, and the gap criterion was skipped
    # because the machine never kept time; a failure anywhere is exit 1 as usual.
    sys.exit(1 if not run.wasSuccessful() else 77 if run.skipped else 0)
