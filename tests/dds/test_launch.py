#!/usr/bin/env python3
"""fcs_launch: node sets declared in a file, started, supervised by fcs/health, stopped (issue 12).

- CheckRefusesBadSets: GIVEN a bad node-set file (unknown key, missing executable, duplicate
  node, a subscribed topic nobody publishes, two command writers, a bad value, an argument
  with no value), WHEN fcs_launch check or run reads it, THEN it exits 2 naming file:line and
  what is allowed, and nothing is started (no run directory). The shipped sets pass.
- LockstepMatchesSim: GIVEN the shipped sim set with DDS-Security (--secure: every node and the
  launcher with its own identity), WHEN fcs_launch runs it in lockstep with the recorder, THEN
  the recording is bit-identical to fcs_sim and the launcher read every node's health. (The
  plain set, EKF in and out, with faults and with hot standbys, is flown through fcs_launch
  by test_lockstep_matches_sim.py.) A --standby of a node not declared standby is refused.
  The length of a lockstep run is the launcher's option: --duration 2 makes 400 steps of
  every node, not the scenario's 12000.
- Supervision (realtime, each run in its own network namespace):
  - a flight node killed with SIGKILL stops the set: exit 1 naming it and how it died;
  - the recorder (a monitor) killed with SIGKILL does not: the flight goes on to the end
    of --duration, exit 0, the plant's steps all there; under --respawn it is restarted and
    records into RECORD/restart-1/, whose gap.txt names where the first part ends, and the
    plant's stale steps stay within the host's miss budget;
  - SIGINT on an open-ended run stops every node: exit 0;
  - fcs_launch itself killed with SIGKILL: its nodes end within 5 s by themselves and leave
    no /dev/shm segment;
  - the example sensor publisher as the source (set sensor_publisher): it flies a 10 s file
    (--var csv=FILE) with no plant process, and its end ends the run (exit 0);
  - --respawn: the EKF stopped with SIGSTOP (alive, silent) is found by its missing health,
    killed and restarted; the run ends 0 and the controller flew on.
- SixthNode: a set file with fcs_monitor_node added (one entry) flies; the monitor reports the
  EKF lost and back when it is stopped and continued.
"""
import argparse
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

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(REPO / "launch_scripts"))
from fcs_harness.netns import LoopbackNamespace  # noqa: E402
from fcs_harness.traces import exact, read_csv, read_csv_text  # noqa: E402
from nodeset import remove_leaked_shm, shm_files, shm_holders  # noqa: E402
from test_lockstep_matches_sim import CMD_COLUMNS, STEPS, TRUTH_PAIRS  # noqa: E402

ARGS = None
SIM_SET = REPO / "config" / "nodesets" / "sim.yaml"


def launch_exe():
    return str(Path(ARGS.bin_dir) / "fcs_launch")


def pids_of(run_dir):
    """{name: pid} of nodes.pids."""
    out = {}
    path = Path(run_dir) / "nodes.pids"
    for line in path.read_text().splitlines() if path.exists() else []:
        pid, name = line.split()[:2]
        out[name] = int(pid)
    return out


def wait_for(what, predicate, timeout_s):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if predicate():
            return
        time.sleep(0.05)
    raise AssertionError(f"not within {timeout_s} s: {what}")


def alive(pid):
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(") ", 1)[1].split()[0]
        return state != "Z"
    except OSError:
        return False


class LaunchTest(unittest.TestCase):
    def setUp(self):
        self.tmp = Path(tempfile.mkdtemp(prefix="fcs_launch_"))
        self.ns = LoopbackNamespace("fcs_launch_").__enter__()
        self.domain = str(60 + os.getpid() % 40)

    def tearDown(self):
        self.ns.__exit__()
        if not os.environ.get("FCS_KEEP_TEST_DIRS"):
            shutil.rmtree(self.tmp, ignore_errors=True)

    def launch(self, *args, run="run"):
        """Starts fcs_launch run (in the namespace); returns the Popen, output in tmp/launch.log."""
        out = open(self.tmp / f"{run}.out", "w")
        self.addCleanup(out.close)
        argv = [*self.ns.prefix(), launch_exe(), "run", "--domain", self.domain, "--run-dir", str(self.tmp / run),
                *args]
        return subprocess.Popen(argv, stdout=out, stderr=subprocess.STDOUT)

    def output(self, run="run"):
        return (self.tmp / f"{run}.out").read_text()

    def summary_steps(self, node, run="run"):
        m = re.search(rf"fcs_launch: {node}\s+\S+\s+(\d+)", self.output(run))
        self.assertIsNotNone(m, f"no summary line of {node}:\n{self.output(run)}")
        return int(m.group(1))


class CheckRefusesBadSets(unittest.TestCase):
    BASE = SIM_SET.read_text()

    def assertRefused(self, text, line, *words):
        """text as a set file: fcs_launch check exits 2 naming the file (and line, when given) and words."""
        tmp = Path(tempfile.mkdtemp(prefix="fcs_launch_check_"))
        try:
            f = tmp / "bad.yaml"
            f.write_text(text)
            r = subprocess.run([launch_exe(), "check", "--set", str(f)], capture_output=True, text=True, timeout=30)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn(f"{f}:{line}:" if line else str(f), r.stderr)
            for w in words:
                self.assertIn(w, r.stderr)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    @staticmethod
    def line_of(text, line, nth=0):
        return [i for i, ln in enumerate(text.splitlines()) if ln == line][nth] + 1

    def test_the_shipped_sets_pass(self):
        for name in ("sim", "replay", "external", "sensor_publisher"):
            r = subprocess.run([launch_exe(), "check", "--set", name], capture_output=True, text=True, timeout=30)
            self.assertEqual(r.returncode, 0, f"{name}: {r.stderr}")

    def test_an_unknown_set_name_is_refused_listing_the_shipped_sets(self):
        r = subprocess.run([launch_exe(), "check", "--set", "simm"], capture_output=True, text=True, timeout=30)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("simm: no shipped node set of this name", r.stderr)
        for name in ("external", "replay", "sensor_publisher", "sim"):
            self.assertIn(name, r.stderr.split("shipped:")[1])

    def test_an_unknown_key_is_named_with_the_allowed_ones(self):
        text = self.BASE.replace("  - name: fcs_ekf_node\n", "  - name: fcs_ekf_node\n    colour: red\n")
        self.assertRefused(text, self.line_of(text, "    colour: red"), "unknown key 'colour'", "allowed: name, exe, args")

    def test_a_missing_executable_is_named(self):
        text = self.BASE.replace("  - name: fcs_ekf_node\n", "  - name: fcs_ekf_node\n    exe: fcs_no_such_node\n")
        self.assertRefused(text, self.line_of(text, "  - name: fcs_ekf_node"), "fcs_no_such_node", "not found")

    def test_a_duplicate_node_is_named_with_its_first_line(self):
        text = self.BASE.replace("  - name: fcs_noise_node\n", "  - name: fcs_ekf_node\n", 1)
        first, second = (self.line_of(text, "  - name: fcs_ekf_node", n) for n in (0, 1))
        self.assertRefused(text, second, "fcs_ekf_node is declared twice", f"first at line {first}")

    def test_a_topic_nobody_publishes_is_named(self):
        text = self.BASE.replace("    publishes: [fcs/estimate]\n", "")
        line = self.line_of(text, "    subscribes: [fcs/sensors/measured, fcs/estimate, fcs/reference]")
        self.assertRefused(text, line, "fcs_controller_node subscribes fcs/estimate, which no node of the set publishes")

    def test_two_command_writers_are_refused(self):
        text = self.BASE.replace("    publishes: [fcs/reference]\n", "    publishes: [fcs/reference, fcs/actuators/command]\n")
        line = self.line_of(text, "    publishes: [fcs/actuators/command, fcs/controller/status]")
        self.assertRefused(text, line, "fcs_controller_node publishes fcs/actuators/command, which fcs_reference_node "
                                       "publishes already", "one writer owns it")

    def test_a_standby_of_a_node_not_declared_standby_is_refused(self):
        with tempfile.TemporaryDirectory() as tmp:
            bad = subprocess.run([launch_exe(), "run", "--set", "sim", "--standby", "fcs_plant_node", "--run-dir",
                                  str(Path(tmp) / "bad")], capture_output=True, text=True, timeout=30)
            self.assertEqual(bad.returncode, 2, bad.stderr)
            self.assertIn("--standby fcs_plant_node: allowed a node the set declares standby: true (fcs_ekf_node, "
                          "fcs_controller_node)", bad.stderr)
            self.assertFalse((Path(tmp) / "bad").exists())

    CONTROLLER = "    args: [--ekf, \"${ekf}\"]\n"

    def with_params(self, params):
        self.assertIn(self.CONTROLLER, self.BASE)
        return self.BASE.replace(self.CONTROLLER, self.CONTROLLER + "    params:\n" + params, 1)

    def test_an_override_out_of_its_range_is_refused_as_the_file_would_be(self):
        text = self.with_params("      controller: {c1: 2.0}\n")
        self.assertRefused(text, self.line_of(text, "    params:"), "fcs_controller_node", "controller.c1=2",
                           "c1: must be in (0, 1), got 2")

    def test_an_override_of_a_key_the_file_has_not_is_refused_naming_the_keys(self):
        text = self.with_params("      controller:\n        filter1: {wn_hz: 6}\n")
        self.assertRefused(text, self.line_of(text, "    params:"), "controller.filter1.wn_hz=6", "wn_radps")

    def test_an_override_of_a_file_the_node_does_not_load_is_refused(self):
        text = self.with_params("      ekf: {qx_factor: 2}\n")
        self.assertRefused(text, self.line_of(text, "    params:"), "ekf.qx_factor=2", "controller")

    def test_an_override_is_checked_with_the_scenario_the_node_is_given(self):
        # GIVEN a valid override on a controller whose args name a scenario, WHEN the set is checked,
        # THEN its files load with that scenario: a missing one is refused as the node would be
        given = self.with_params("      controller: {c1: 0.97}\n")
        args = '    args: [--ekf, "${ekf}", --scenario, %s]\n'
        text = given.replace(self.CONTROLLER, args % "no_such", 1)
        self.assertRefused(text, self.line_of(text, "    params:"), "no_such")
        tmp = Path(tempfile.mkdtemp(prefix="fcs_launch_check_"))
        try:
            f = tmp / "ok.yaml"
            f.write_text(given.replace(self.CONTROLLER, args % "roll_step", 1))
            r = subprocess.run([launch_exe(), "check", "--set", str(f)], capture_output=True, text=True, timeout=30)
            self.assertEqual(r.returncode, 0, r.stderr)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def test_an_override_that_is_no_map_is_refused(self):
        text = self.with_params("      controller: 0.97\n")
        self.assertRefused(text, self.line_of(text, "      controller: 0.97"), "expected a map of the file's keys")

    def test_a_bad_value_is_named_with_what_is_allowed(self):
        text = self.BASE.replace("    role: monitor\n", "    role: observer\n")
        self.assertRefused(text, self.line_of(text, "    role: observer"), "bad role 'observer'",
                           "allowed flight or monitor")
        text = self.BASE.replace("    source: true\n", "    source: true\n    standby: true\n")
        self.assertRefused(text, self.line_of(text, "    standby: true"), "standby: true is for a flight node of fcs's "
                           "that is not the source")
        text = self.BASE.replace("    publishes: [fcs/reference]\n", "    publishes: [fcs/referense]\n")
        self.assertRefused(text, self.line_of(text, "    publishes: [fcs/referense]"), "unknown topic 'fcs/referense'",
                           "allowed: fcs/clock")
        text = self.BASE.replace("    when: view\n", "    when: always\n")
        self.assertRefused(text, self.line_of(text, "    when: always"), "bad when 'always'",
                           "allowed record (started only with --record) or view (started only with --view)")

    def refused_by_run(self, text, *words):
        """text as a set file: fcs_launch run exits 2 naming words, and starts nothing."""
        tmp = Path(tempfile.mkdtemp(prefix="fcs_launch_check_"))
        try:
            f = tmp / "bad.yaml"
            f.write_text(text)
            r = subprocess.run([launch_exe(), "run", "--set", str(f), "--run-dir", str(tmp / "run")],
                               capture_output=True, text=True, timeout=30)
            self.assertEqual(r.returncode, 2, r.stderr)
            for w in words:
                self.assertIn(w, r.stderr)
            self.assertFalse((tmp / "run").exists(), "nothing started")
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def test_vars_that_name_each_other_and_an_unclosed_var_are_refused_naming_the_argument(self):
        # GIVEN a controller argument whose var names a var that names it back, WHEN the set is run,
        # THEN the launcher refuses it naming the node, the argument and the loop; likewise a ${ without }
        self.assertIn(self.CONTROLLER, self.BASE)
        looped = self.BASE.replace(self.CONTROLLER, '    args: [--ekf, "${a}"]\n', 1) + \
            'vars:\n  a: "${b}"\n  b: "x${a}"\n'
        self.refused_by_run(looped, "node fcs_controller_node: argument '${a}': the vars name each other in a loop")
        unclosed = self.BASE.replace(self.CONTROLLER, '    args: [--ekf, "${ekf"]\n', 1)
        self.refused_by_run(unclosed, "node fcs_controller_node: argument '${ekf': ${ without }")

    def test_an_argument_without_a_value_is_refused_before_anything_starts(self):
        tmp = Path(tempfile.mkdtemp(prefix="fcs_launch_check_"))
        try:
            r = subprocess.run([launch_exe(), "run", "--set", "replay", "--run-dir", str(tmp / "run")],
                               capture_output=True, text=True, timeout=30)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn("${replay}", r.stderr)
            self.assertIn("--var replay=VALUE", r.stderr)
            self.assertFalse((tmp / "run").exists(), "nothing started")
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


class LockstepMatchesSim(LaunchTest):
    def assertMatchesSim(self):
        subprocess.run([ARGS.fcs_sim, "run", "--ekf", "in", "--out", str(self.tmp / "sim")], check=True,
                       stdout=subprocess.DEVNULL, timeout=300)
        sim = read_csv(self.tmp / "sim" / "trace_ekf_in.csv")
        truth = read_csv(self.tmp / "rec" / "plant_truth.csv")
        recorded = read_csv(self.tmp / "rec" / "actuators_command.csv")
        cmd = [c for c in recorded if c["header.strength"] == "2"]  # the primary's (a standby's are strength 1)
        self.assertEqual((len(sim), len(truth), len(cmd)), (STEPS, STEPS, STEPS))
        for k, (s, t, c) in enumerate(zip(sim, truth, cmd)):
            for a, b in TRUTH_PAIRS:
                self.assertTrue(exact(s[a], t[b]), f"truth {a} differs at step {k}")
            for a, b in CMD_COLUMNS:
                self.assertTrue(exact(s[a], c[b]), f"{a} differs at step {k}")
        return recorded

    def test_the_length_of_a_lockstep_run_is_the_launchers_option(self):
        # --duration 2: 400 steps of 5 ms instead of the scenario's 60 s, for every node of the set.
        p = self.launch("--set", "sim", "--mode", "lockstep", "--ekf", "in", "--duration", "2")
        self.assertEqual(p.wait(timeout=120), 0, self.output())
        for node in ("fcs_plant_node", "fcs_noise_node", "fcs_ekf_node", "fcs_controller_node", "fcs_reference_node"):
            self.assertIn("stopping after 400 steps", (self.tmp / "run" / f"{node}.log").read_text(), node)
            self.assertRegex(self.output(), rf"fcs_launch: {node} .* exited 0")

    def test_a_parameter_override_in_the_set_file_reaches_its_node_alone(self):
        # GIVEN sim.yaml with params: controller: {c1: 0.9} on the controller, WHEN it flies 2 s in
        # lockstep beside the shipped set, THEN its commands differ from the same first sample on.
        mine = self.tmp / "my_set.yaml"
        mine.write_text(SIM_SET.read_text().replace('    args: [--ekf, "${ekf}"]\n', '    args: [--ekf, "${ekf}"]\n'
                                                    '    params:\n      controller: {c1: 0.9}\n', 1))
        for run, set_file in (("shipped", "sim"), ("mine", str(mine))):
            p = self.launch("--set", set_file, "--mode", "lockstep", "--duration", "2", "--record-format", "csv", "--record",
                            str(self.tmp / f"rec_{run}"), run=run)
            self.assertEqual(p.wait(timeout=120), 0, self.output(run))
        self.assertIn("--param controller.c1=0.9", (self.tmp / "mine" / "commands.txt").read_text())
        self.assertEqual((self.tmp / "mine" / "commands.txt").read_text().count("--param"), 1, "the controller's alone")
        cmd = {run: [c["delta_cmd_rad[0]"] for c in read_csv(self.tmp / f"rec_{run}" / "actuators_command.csv")]
               for run in ("shipped", "mine")}
        self.assertEqual(len(cmd["shipped"]), 400)
        self.assertNotEqual(cmd["shipped"], cmd["mine"], "c1 changed the commands")
        # (its publication time and its writer's GUID aside, which differ from run to run)
        clean = {run: {c: v for c, v in read_csv(self.tmp / f"rec_{run}" / "sensors_clean.csv")[0].items()
                       if c not in ("header.stamp_ns", "writer")} for run in ("shipped", "mine")}
        self.assertEqual(clean["shipped"], clean["mine"], "the same first sample")

    def test_a_secure_lockstep_run_is_bit_identical_and_the_launcher_reads_health_securely(self):
        sec = self.tmp / "sec"
        subprocess.run([str(REPO / "launch_scripts" / "make_security.sh"), "--build", str(Path(ARGS.bin_dir).parent),
                        str(sec)], check=True, capture_output=True, timeout=120)
        p = self.launch("--set", "sim", "--mode", "lockstep", "--ekf", "in", "--record-format", "csv", "--record", str(self.tmp / "rec"),
                        "--secure", str(sec))
        self.assertEqual(p.wait(timeout=300), 0, self.output())
        self.assertMatchesSim()
        self.assertIn("every node READY (fcs/health)", self.output())  # (the launcher's identity: fcs_launch)
        self.assertIn(f"--secure {sec}", (self.tmp / "run" / "commands.txt").read_text())
        self.assertEqual(self.summary_steps("fcs_plant_node"), STEPS)


class Supervision(LaunchTest):
    REALTIME = ("--set", "sim", "--mode", "realtime")

    def test_a_killed_flight_node_stops_the_set_naming_it(self):
        p = self.launch(*self.REALTIME, "--duration", "30")
        wait_for("every node READY", lambda: "every node READY" in self.output(), 30)
        os.kill(pids_of(self.tmp / "run")["fcs_ekf_node"], signal.SIGKILL)
        self.assertEqual(p.wait(timeout=30), 1, self.output())
        self.assertIn("fcs_ekf_node was killed by SIGKILL (exit 137), see", self.output())
        self.assertEqual([n for n, pid in pids_of(self.tmp / "run").items() if alive(pid)], [], "every node stopped")

    def test_a_killed_recorder_never_stops_the_flight(self):
        p = self.launch(*self.REALTIME, "--duration", "8", "--record-format", "csv", "--record", str(self.tmp / "rec"))
        wait_for("every node READY", lambda: "every node READY" in self.output(), 30)
        time.sleep(2.0)
        os.kill(pids_of(self.tmp / "run")["fcs_record"], signal.SIGKILL)
        self.assertEqual(p.wait(timeout=60), 0, self.output())
        self.assertIn("monitor fcs_record was killed by SIGKILL (exit 137): the flight goes on", self.output())
        self.assertNotIn("fcs_bridge", (self.tmp / "run" / "commands.txt").read_text(), "the live view without --view")
        # 8 s at 200 Hz, from step 0 (which waits for every node's READY)
        self.assertGreater(self.summary_steps("fcs_plant_node"), 0.95 * 8 * 200)
        self.assertGreater(self.summary_steps("fcs_controller_node"), 0.95 * 8 * 200)

    def test_a_recorder_killed_under_respawn_is_restarted_into_a_new_part_that_names_the_gap(self):
        rec = self.tmp / "rec"
        p = self.launch(*self.REALTIME, "--duration", "10", "--respawn", "--record-format", "csv", "--record", str(rec))
        wait_for("every node READY", lambda: "every node READY" in self.output(), 30)
        time.sleep(3.0)
        os.kill(pids_of(self.tmp / "run")["fcs_record"], signal.SIGKILL)
        self.assertEqual(p.wait(timeout=60), 0, self.output())
        out = self.output()
        self.assertRegex(out, r"respawn: fcs_record \(pid \d+\) was killed by SIGKILL \(exit 137\); restart 1 of 5")
        self.assertIn("restarted: fcs_record 1x", out)
        # The new recorder wrote a part of its own, and gap.txt says where the first one ends.
        gap = (rec / "restart-1" / "gap.txt").read_text()
        last = int(re.search(r"plant_truth\.csv (-?\d+)", gap).group(1))
        first = int(read_csv(rec / "restart-1" / "plant_truth.csv")[0]["header.step"])
        complete = (rec / "plant_truth.csv").read_text().split("\n")[:-1]  # (a row cut by the kill has no newline)
        self.assertEqual(last, int(read_csv_text(complete)[-1]["header.step"]), gap)
        self.assertGreater(first, last, "the new part begins after the old one")
        # The flight went on through the gap: the plant's steps on a stale command (its
        # fcs/health stale_inputs, recorded by the new recorder at the end) stay within the
        # host's miss budget of any realtime run here (0.5 % of the steps, test_realtime.py:
        # a run without a kill has a few), where a stopped flight would count hundreds.
        plant = [h for h in read_csv(rec / "restart-1" / "health.csv") if h["node"] == "fcs_plant_node"]
        stale, steps = float(plant[-1]["stale_inputs"]), float(plant[-1]["steps"])
        self.assertLessEqual(stale, 0.005 * steps, f"the plant went without a fresh command {stale:.0f} times")
        self.assertGreater(self.summary_steps("fcs_controller_node"), 0.95 * 10 * 200 - 200)
        print(f"\nrecorder killed at 3 s: part 1 ends at step {last}, restart-1 begins at {first} "
              f"({(first - last) * 5} ms gap in the recording); the plant's stale steps: {stale:.0f} of {steps:.0f}", flush=True)

    def test_sigint_stops_an_open_ended_run_cleanly(self):
        p = self.launch(*self.REALTIME)
        wait_for("every node READY", lambda: "every node READY" in self.output(), 30)
        time.sleep(1.0)
        p.send_signal(signal.SIGINT)
        self.assertEqual(p.wait(timeout=30), 0, self.output())
        self.assertIn("stopped on SIGINT: every node exited 0", self.output())

    def test_a_killed_launcher_leaves_no_node_and_no_segment(self):
        shm_before = shm_files()
        p = self.launch(*self.REALTIME)
        wait_for("every node READY", lambda: "every node READY" in self.output(), 30)
        nodes = pids_of(self.tmp / "run")
        self.assertEqual(len(nodes), 5)
        p.kill()
        p.wait()
        wait_for(f"every node of {nodes} gone", lambda: not any(alive(pid) for pid in nodes.values()), 5)
        # (the launcher's own participant is UDP only: it has no segment to leave)
        left = sorted(shm_files() - shm_before - set(shm_holders()))
        remove_leaked_shm(shm_before)
        self.assertEqual(left, [], "no /dev/shm segment left")

    def test_the_example_sensor_publisher_flies_10_s_of_its_file_with_no_plant(self):
        # The example's 6 s file, held at its last row to 10 s (2000 rows at 200 Hz): a sensor set that freezes.
        lines = (REPO / "examples" / "sensor_publisher" / "sample_flight.csv").read_text().splitlines()
        rows = [line for line in lines if line and not line.startswith("#")][1:]
        last = rows[-1].split(",")
        for k in range(len(rows), 2000):
            rows.append(",".join([f"{k * 0.005:.3f}", *last[1:]]))
        flight = self.tmp / "flight_10s.csv"
        flight.write_text("\n".join([*(line for line in lines if line.startswith("#")), lines[len(
            [x for x in lines if x.startswith("#")])], *rows]) + "\n")
        p = self.launch("--set", "sensor_publisher", "--mode", "realtime", "--record-format", "csv", "--record", str(self.tmp / "rec"),
                        "--var", f"csv={flight}")
        self.assertEqual(p.wait(timeout=90), 0, self.output())
        self.assertIn("fcs_sensor_publisher (the source) ended: the run is over", self.output())
        self.assertNotIn("fcs_plant_node", (self.tmp / "run" / "commands.txt").read_text())
        cmd = read_csv(self.tmp / "rec" / "actuators_command.csv")
        self.assertGreater(len(cmd), 0.95 * 2000, "the controller flew the 10 s file (2000 rows at 200 Hz)")
        modes = [c["mode"] for c in cmd]
        self.assertIn("0", modes[900:1150], "nominal through the file's own rows")
        # The rows held from 6 s freeze every channel mid-flight (rates without the attitude they drive): the
        # FDI isolates what the kinematics contradict, and the controller says so (MODE_DEGRADED_SENSOR).
        self.assertIn("3", modes[1300:], "the frozen rows isolated by the FDI")

    def test_respawn_replaces_a_hung_node_found_by_its_missing_health(self):
        p = self.launch(*self.REALTIME, "--duration", "14", "--respawn", "--health-timeout", "1",
                        "--record-format", "csv", "--record", str(self.tmp / "rec"))
        wait_for("every node READY", lambda: "every node READY" in self.output(), 30)
        time.sleep(2.0)
        ekf = pids_of(self.tmp / "run")["fcs_ekf_node"]
        os.kill(ekf, signal.SIGSTOP)
        t0 = time.monotonic()
        wait_for("the EKF restarted", lambda: pids_of(self.tmp / "run").get("fcs_ekf_node", ekf) != ekf, 10)
        replaced = time.monotonic() - t0
        self.assertEqual(p.wait(timeout=60), 0, self.output())
        out = self.output()
        self.assertRegex(out, r"respawn: fcs_ekf_node \(pid \d+\) hung \(no fcs/health for [0-9.]+ s\), was killed by SIGKILL")
        self.assertIn("restarted: fcs_ekf_node 1x", out)
        modes = [c["mode"] for c in read_csv(self.tmp / "rec" / "actuators_command.csv")]
        self.assertIn("0", modes[-100:], "the controller is nominal again at the end")
        self.assertTrue(any(m != "0" for m in modes), "it flew degraded while the EKF was away")
        print(f"\nhung EKF replaced {replaced:.2f} s after SIGSTOP (--health-timeout 1 s + back-off 0.5 s)", flush=True)


class SixthNode(LaunchTest):
    """A node added the way docs/adding-a-node.md says: its main.cpp, one word in the CMake foreach, one entry
    in a node-set file. GIVEN sim.yaml plus an fcs_monitor_node entry, WHEN the EKF is stopped (SIGSTOP) for
    1.5 s mid-flight and continued, THEN the launcher started the monitor like any node (READY, its summary
    line, exit 0), and the monitor logged the EKF lost and back, and the controller's mode changes."""

    def test_a_set_with_the_monitor_node_flies_and_the_monitor_sees_the_ekf_lost_and_back(self):
        text = SIM_SET.read_text().replace("  # The sensor source: started last", "  - name: fcs_monitor_node\n"
                                           "    role: monitor\n    subscribes: [fcs/health, fcs/actuators/command]\n"
                                           "  # The sensor source: started last")
        set_file = self.tmp / "sim_monitored.yaml"
        set_file.write_text(text)
        p = self.launch("--set", str(set_file), "--mode", "realtime", "--duration", "8")
        wait_for("every node READY", lambda: "every node READY" in self.output(), 30)
        time.sleep(2.0)
        ekf = pids_of(self.tmp / "run")["fcs_ekf_node"]
        os.kill(ekf, signal.SIGSTOP)
        time.sleep(1.5)
        os.kill(ekf, signal.SIGCONT)
        self.assertEqual(p.wait(timeout=60), 0, self.output())
        self.assertRegex(self.output(), r"fcs_launch: fcs_monitor_node .* exited 0")
        log = (self.tmp / "run" / "fcs_monitor_node.log").read_text()
        self.assertIn("lost: fcs_ekf_node (no fcs/health for", log)
        self.assertIn("back: fcs_ekf_node", log)
        self.assertIn("controller mode NOMINAL -> DEGRADED_RAW", log)
        self.assertIn("controller mode DEGRADED_RAW -> NOMINAL", log)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin-dir", required=True)
    ap.add_argument("--fcs-sim", required=True)
    ARGS, rest = ap.parse_known_args()
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
