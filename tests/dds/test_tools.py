#!/usr/bin/env python3
"""The DDS tools against a running node set (each run in its own network
namespace when root, on its own domain):
  (a) a late monitor: fcs_echo started after a lockstep run has begun gets
      its --count rows, the same values fcs_record wrote;
  (b) fcs_topics listening during that run sees fcs/sensors/clean with a publisher and a rate;
  (c) the sensor source swap: fcs_replay of that run's sensors_clean.csv, with
      no plant, makes the EKF and the controller compute bit-identical estimates and commands;
  (d) bad input (unknown topic, missing or malformed replay file) exits 2 with a clear message."""
import argparse
import json
import os
import signal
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
from fcs_harness.traces import exact, read_csv  # noqa: E402
from nodeset import NODES, NodeSet  # noqa: E402

ARGS = None
STEPS = 12000  # the paper scenario: 60 s at 200 Hz
NODE_NAMES = [f"fcs_{n}_node" for n in NODES]
X_HAT = [f"x_hat[{i}]" for i in range(5)]  # estimate.csv columns of x_hat
CMD = [f"delta_cmd_rad[{i}]" for i in range(3)]
ECHO_COUNT = 5


def profile_args():
    return ["--profiles-file", ARGS.profiles_file] if ARGS.profiles_file else []


class ToolSet(NodeSet):
    """A NodeSet whose processes all take --profiles-file when the test was given one."""

    def start(self, name, *args):
        return super().start(name, *args, *profile_args())

    def start_capture(self, name, out_path, *args):
        """A tool whose stdout is its result: stdout to out_path, stderr to <name>.log."""
        with open(out_path, "w") as out, open(self.run_dir / f"{name}.log", "w") as log:
            self.procs[name] = subprocess.Popen([str(self.bin_dir / name), "--domain", str(self.domain), *args,
                                                 *profile_args()], stdout=out, stderr=log)
        return self.procs[name]


def finish(ns, names, timeout=30):
    for name in names:
        try:
            rc = ns.wait(name, timeout=timeout)
        except subprocess.TimeoutExpired:
            raise AssertionError(f"{name} still running after {timeout} s (a lockstep run that stalled?):\n"
                                 f"{ns.log(name)[-2000:]}") from None
        assert rc == 0, f"{name} exited {rc}:\n{ns.log(name)}"


def stop_recorder(ns):
    """fcs_record stops by --count only once every topic has that many samples: never in a
    replay set (no fcs/plant/truth), nor when it lost one. Once the nodes are done, SIGTERM
    ends it; the tests then see what it recorded."""
    try:
        ns.wait("fcs_record", timeout=1.0)
    except subprocess.TimeoutExpired:
        ns.procs["fcs_record"].send_signal(signal.SIGTERM)
    finish(ns, ["fcs_record"])


def inner_recorded_run(run_dir, domain):
    """A lockstep run (EKF in) recorded by fcs_record, watched by fcs_topics, and fcs_echo joining once it runs."""
    with ToolSet(ARGS.bin_dir, run_dir, domain) as ns:
        ns.start("fcs_record", "--format", "csv", "--out", str(run_dir / "rec"), "--count", str(STEPS))
        for node in NODES:
            ns.start_node(node, *(["--ekf", "in"] if node == "controller" else []))
        # fcs_topics listens across the start of the run: 4 s from here covers set-up and
        # the first seconds of the ~5 s run. (fcs_echo is the late joiner.)
        ns.start_capture("fcs_topics", run_dir / "topics.json", "--duration", "4", "--json")
        ns.start_node("plant", "--expect", *NODE_NAMES, "fcs_record")
        wait_for_log(ns, "fcs_plant_node", "node set ready", timeout=60)
        time.sleep(0.3)  # well into the run
        ns.start_capture("fcs_echo", run_dir / "echo.csv", "fcs/plant/truth", "--count", str(ECHO_COUNT), "--csv")
        plant_alive = ns.procs["fcs_plant_node"].poll() is None
        finish(ns, ["fcs_echo", "fcs_topics"], timeout=30)
        finish(ns, ["fcs_plant_node"], timeout=90)
        finish(ns, NODE_NAMES)
        stop_recorder(ns)
    (run_dir / "echo_joined_during_run").write_text(f"{plant_alive}\n")


def inner_replay_run(run_dir, domain, recording):
    """The same node set minus the plant: fcs_replay publishes the recorded clean samples in lockstep."""
    with ToolSet(ARGS.bin_dir, run_dir, domain) as ns:
        ns.start("fcs_record", "--format", "csv", "--out", str(run_dir / "rec"), "--count", str(STEPS))
        for node in NODES:
            ns.start_node(node, *(["--ekf", "in"] if node == "controller" else []))
        # No pause: the replay waits for every node and the recorder to report READY
        # (fcs_record does without a fcs/plant/truth writer).
        ns.start("fcs_replay", str(recording / "sensors_clean.csv"), "--mode", "lockstep",
                 "--expect", *NODE_NAMES, "fcs_record")
        finish(ns, ["fcs_replay"], timeout=90)
        finish(ns, NODE_NAMES)
        stop_recorder(ns)


def inner_bad_input(run_dir, domain):
    """Usage errors; each must exit 2 before any DDS entity exists (the processes run in the namespace anyway)."""
    run_dir.mkdir(parents=True, exist_ok=True)
    good = "header.version,header.stamp_ns,header.sample_stamp_ns,header.seq,header.step,header.strength,t_s," \
           "alpha_rad,beta_rad,p_radps,q_radps,r_radps,phi_rad,theta_rad,psi_rad,V_mps,h_m," \
           "servo_rad[0],servo_rad[1],servo_rad[2],thrust_N"
    row = ",".join(["1", "0", "0", "1", "0", "2"] + ["0.5"] * 15)
    files = {"bad_header.csv": good.replace("p_radps", "p") + "\n" + row + "\n",
             "nan_cell.csv": good + "\n" + row + "\n" + row.replace("0,1,0,2,0.5,0.5", "5000000,2,1,2,0.5,nan", 1) + "\n",
             "text_cell.csv": good + "\n" + row.replace("0.5", "x", 1) + "\n",
             "big_version.csv": good + "\n" + row.replace("1", "70000", 1) + "\n"}
    for name, text in files.items():
        (run_dir / name).write_text(text)
    cases = {"unknown_topic": ["fcs_echo", "fcs/nope"],
             "missing_file": ["fcs_replay", str(run_dir / "missing.csv")],
             **{name: ["fcs_replay", str(run_dir / name)] for name in files}}
    results = {}
    for case, argv in cases.items():
        p = subprocess.run([str(Path(ARGS.bin_dir) / argv[0]), "--domain", str(domain), *argv[1:]],
                           capture_output=True, text=True, timeout=30)
        results[case] = {"rc": p.returncode, "stderr": p.stderr + p.stdout}
    (run_dir / "results.json").write_text(json.dumps(results))


class Tools(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="fcs_tools_"))
        cls.recorded = cls.tmp / "recorded"
        cls.recorded_rc = cls.inner("recorded", cls.recorded, 150 + os.getpid() % 40)

    @staticmethod
    def inner(kind, run_dir, domain):
        extra = ["--profiles-file", ARGS.profiles_file] if ARGS.profiles_file else []
        return run_isolated([sys.executable, __file__, "--inner", kind, str(run_dir), str(domain),
                             "--bin-dir", ARGS.bin_dir, *extra], timeout=400)

    def setUp(self):
        if self.id().endswith("bad_input"):
            return
        self.assertEqual(self.recorded_rc, 0, "the recorded lockstep run failed (logs in %s)" % self.recorded)

    def test_a_late_echo_gets_its_rows(self):
        self.assertEqual((self.recorded / "echo_joined_during_run").read_text().strip(), "True",
                         "the run ended before fcs_echo started: not a late join")
        echo = read_csv(self.recorded / "echo.csv")
        self.assertEqual(len(echo), ECHO_COUNT)
        steps = [int(r["header.step"]) for r in echo]
        self.assertGreater(steps[0], 0, "fcs_echo should have joined a run already going")
        self.assertEqual(steps, list(range(steps[0], steps[0] + ECHO_COUNT)), "fcs_echo lost samples")
        truth = {int(r["header.step"]): r for r in read_csv(self.recorded / "rec" / "plant_truth.csv")}
        for r in echo:
            k = int(r["header.step"])
            self.assertIn(k, truth, "fcs_record lost the truth sample fcs_echo printed")
            t = truth[k]
            # The same columns, and in each the very text fcs_record wrote (fcs_record adds its writer column).
            self.assertEqual(list(r), [c for c in t if c != "writer"], "fcs_echo --csv and fcs_record: other columns")
            for col in r:
                self.assertEqual(r[col], t[col], f"echo {col} at step {k}: {r[col]} vs {t[col]}")

    def test_b_topics_sees_clean_sensors(self):
        report = json.loads((self.recorded / "topics.json").read_text())
        topics = {t["topic"]: t for t in report["topics"]}
        self.assertEqual(len(topics), 9)
        clean = topics["fcs/sensors/clean"]
        self.assertEqual(clean["type"], "fcs::msg::SensorSample")
        self.assertGreaterEqual(clean["publishers"], 1)
        self.assertGreater(clean["samples"], 0)
        self.assertGreater(clean["rate_hz"], 0.0)
        print(f"\nfcs/sensors/clean: {clean['publishers']} publisher(s), {clean['rate_hz']:.0f} Hz in lockstep")

    def test_c_replay_without_plant_is_bit_identical(self):
        replay = self.tmp / "replay"
        rc = self.inner("replay", replay, 190 + os.getpid() % 40)
        self.assertEqual(rc, 0, f"the replay run failed (logs in {replay})")
        for name, cols in (("sensors_clean.csv", None), ("estimate.csv", X_HAT), ("actuators_command.csv", CMD)):
            a, b = read_csv(self.recorded / "rec" / name), read_csv(replay / "rec" / name)
            # A recorder that falls behind loses samples (KEEP_LAST history): nothing to compare then.
            self.assertEqual((len(a), len(b)), (STEPS, STEPS), f"{name}: rows recorded (recorded run, replay run)")
            for k, (x, y) in enumerate(zip(a, b)):
                self.assertEqual((int(x["header.step"]), int(y["header.step"])), (k, k), f"{name} row {k}")
                # sensors_clean.csv: every field as recorded but the publication time and the writer.
                for col in cols or [c for c in x if c not in ("header.stamp_ns", "writer")]:
                    self.assertTrue(exact(x[col], y[col]), f"{name} {col} differs at step {k}: {x[col]} vs {y[col]}")
        print(f"\nreplay: {STEPS} estimates and commands bit-identical to the recorded run")

    def test_d_bad_input(self):
        run_dir = self.tmp / "bad_input"
        rc = self.inner("bad_input", run_dir, 230)
        self.assertEqual(rc, 0)
        results = json.loads((run_dir / "results.json").read_text())
        for case, r in results.items():
            self.assertEqual(r["rc"], 2, f"{case}: exit {r['rc']}:\n{r['stderr']}")
        self.assertIn("fcs/plant/truth", results["unknown_topic"]["stderr"])  # lists the known topics
        self.assertIn("missing.csv", results["missing_file"]["stderr"])
        self.assertIn("bad_header.csv:1:10 (p_radps)", results["bad_header.csv"]["stderr"])
        self.assertIn("nan_cell.csv:3:8 (alpha_rad)", results["nan_cell.csv"]["stderr"])
        self.assertIn("text_cell.csv:2:7 (t_s)", results["text_cell.csv"]["stderr"])
        self.assertIn("big_version.csv:2:1 (header.version): out of range: '70000'", results["big_version.csv"]["stderr"])


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("--profiles-file", help="Fast DDS XML profiles for every process (default: the config's)")
    parser.add_argument("--inner", nargs=3, metavar=("KIND", "RUN_DIR", "DOMAIN"))
    ARGS, rest = parser.parse_known_args()
    if ARGS.inner:
        kind, run_dir, domain = ARGS.inner[0], Path(ARGS.inner[1]), int(ARGS.inner[2])
        if kind == "recorded":
            inner_recorded_run(run_dir, domain)
        elif kind == "replay":
            inner_replay_run(run_dir, domain, run_dir.parent / "recorded" / "rec")
        else:
            inner_bad_input(run_dir, domain)
        sys.exit(0)
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
