#!/usr/bin/env python3
"""The real-sensor publisher example (examples/sensor_publisher) against the
node set without a plant, in realtime (each run in its own network namespace
when root, on its own domain):
  (a) fcs_reference_node, fcs_noise_node, fcs_ekf_node, fcs_controller_node
      (EKF in) and fcs_record run with --duration; fcs_example_sensor_publisher
      publishes examples/sensor_publisher/sample_flight.csv. What fcs_record got
      on fcs/sensors/clean is the file converted to SI and rad bit for bit
      (rad = deg * (pi / 180), one IEEE multiplication, as Python computes it),
      with the header the example promises (version, seq, step, sample stamp);
      fcs/sensors/measured is the clean sample of an earlier step (noise is off
      before 12 s: delay only); estimates and commands come out, finite;
      fcs_topics sees fcs/sensors/clean at about 200 Hz;
  (b) a bad file (NaN cell, bad header, out-of-range value, a gap in t_s,
      a missing file) makes the publisher exit 2 naming file, line and column,
      before it creates any DDS entity: a listener on fcs/sensors/clean gets nothing."""
import argparse
import csv
import json
import math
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
NODE_NAMES = [f"fcs_{n}_node" for n in NODES]
PUBLISHER = "fcs_example_sensor_publisher"
NODES_DURATION_S = 16.0  # the nodes' --duration: start-up plus the 6 s file, with room to spare
# The example's file columns -> fcs_record's sensors_clean.csv columns, and whether the value is in degrees.
COLUMNS = [("t_s", "t_s", False), ("alpha_deg", "alpha_rad", True), ("beta_deg", "beta_rad", True),
           ("p_dps", "p_radps", True), ("q_dps", "q_radps", True), ("r_dps", "r_radps", True),
           ("phi_deg", "phi_rad", True), ("theta_deg", "theta_rad", True), ("psi_deg", "psi_rad", True),
           ("airspeed_mps", "V_mps", False), ("altitude_m", "h_m", False), ("servo_a_deg", "servo_rad[0]", True),
           ("servo_e_deg", "servo_rad[1]", True), ("servo_r_deg", "servo_rad[2]", True), ("thrust_N", "thrust_N", False)]
HEADER = ",".join(c[0] for c in COLUMNS)
RAD_PER_DEG = math.pi / 180.0


class SensorSet(NodeSet):
    def start_publisher(self, *args):
        log = open(self.run_dir / f"{PUBLISHER}.log", "w")
        self.procs[PUBLISHER] = subprocess.Popen([ARGS.publisher, "--domain", str(self.domain), *args],
                                                 stdout=log, stderr=subprocess.STDOUT)
        return self.procs[PUBLISHER]

    def start_capture(self, key, name, out_path, *args):
        """A tool whose stdout is its result: stdout to out_path, stderr to <key>.log."""
        with open(out_path, "w") as out, open(self.run_dir / f"{key}.log", "w") as log:
            self.procs[key] = subprocess.Popen([str(self.bin_dir / name), "--domain", str(self.domain), *args],
                                               stdout=out, stderr=log)
        return self.procs[key]

    def end_capture(self, key, timeout=1.0):
        """A tool that may wait for more (fcs_echo --count after a lost sample): SIGTERM ends it, exit 0."""
        try:
            self.wait(key, timeout=timeout)
        except subprocess.TimeoutExpired:
            self.procs[key].send_signal(signal.SIGTERM)
        finish(self, key, timeout=10)


def finish(ns, name, timeout):
    try:
        rc = ns.wait(name, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise AssertionError(f"{name} still running after {timeout} s:\n{ns.log(name)[-2000:]}") from None
    assert rc == 0, f"{name} exited {rc}:\n{ns.log(name)}"


def inner_flight(run_dir, domain):
    """The node set without a plant, in realtime, fed by the example publisher."""
    n = len(sensor_rows(ARGS.csv))
    with SensorSet(ARGS.bin_dir, run_dir, domain, mode="realtime") as ns:
        ns.start("fcs_record", "--format", "csv", "--mode", "realtime", "--duration", str(NODES_DURATION_S + 2),
                 "--out", str(run_dir / "rec"))
        for node in NODES:
            ns.start_node(node, "--duration", str(NODES_DURATION_S), *(["--ekf", "in"] if node == "controller" else []))
        # fcs_echo --csv prints the headers too (header.version, .stamp_ns, .sample_stamp_ns, .seq, .step).
        for topic, key in (("fcs/sensors/clean", "echo_clean"), ("fcs/clock", "echo_clock")):
            ns.start_capture(key, "fcs_echo", run_dir / f"{key}.csv", topic, "--mode", "realtime", "--csv",
                             "--count", str(n))
        # The publisher waits for READY from the four nodes and the recorder, and for three matched
        # readers of fcs/sensors/clean (noise node, recorder, fcs_echo) and one of fcs/clock.
        ns.start_publisher(ARGS.csv, "--expect", ",".join(NODE_NAMES + ["fcs_record"]), "--min-readers", "3",
                           "--wait-timeout", "30")
        wait_for_log(ns, PUBLISHER, "node set ready", timeout=40)
        ns.start_capture("fcs_topics", "fcs_topics", run_dir / "topics.json", "--mode", "realtime", "--duration", "3",
                         "--json")
        finish(ns, PUBLISHER, timeout=40)
        finish(ns, "fcs_topics", timeout=30)
        for key in ("echo_clean", "echo_clock"):
            ns.end_capture(key)
        for name in NODE_NAMES + ["fcs_record"]:
            finish(ns, name, timeout=NODES_DURATION_S + 30)


def inner_bad_input(run_dir, domain):
    """Bad files: exit 2 with FILE:LINE:COL, and nothing on fcs/sensors/clean (no DDS entity was created)."""
    run_dir.mkdir(parents=True, exist_ok=True)
    good = ["0.000,3.66,0,0,0,0,0,3.66,0,22,100,-0.3,-5.3,-0.3,35.3",
            "0.005,3.67,0,0,0,0,0,3.66,0,22,100,-0.3,-5.3,-0.3,35.3"]
    files = {
        "nan_cell.csv": [HEADER, good[0], good[1].replace("3.67", "nan", 1)],
        "bad_header.csv": [HEADER.replace("p_dps", "p_radps"), good[0]],
        "out_of_range.csv": [HEADER, good[0].replace(",22,", ",0,", 1)],
        "time_gap.csv": [HEADER, good[0], good[1].replace("0.005", "0.020", 1)],
    }
    for name, lines in files.items():
        (run_dir / name).write_text("\n".join(lines) + "\n")
    with SensorSet(ARGS.bin_dir, run_dir, domain, mode="realtime") as ns:
        ns.start_capture("fcs_echo", "fcs_echo", run_dir / "echo.csv", "fcs/sensors/clean", "--mode", "realtime",
                         "--csv")
        wait_for_log(ns, "fcs_echo", "] up: ", timeout=20)
        results = {}
        for case in [*files, "missing.csv"]:
            p = subprocess.run([ARGS.publisher, str(run_dir / case), "--domain", str(domain), "--wait-timeout", "2"],
                               capture_output=True, text=True, timeout=30)
            results[case] = {"rc": p.returncode, "stderr": p.stderr + p.stdout}
        time.sleep(0.5)
        ns.end_capture("fcs_echo", timeout=0.1)
    (run_dir / "results.json").write_text(json.dumps(results))


def sensor_rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if line.strip() and not line.startswith("#")))


class SensorPublisher(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="fcs_sensor_publisher_"))

    @staticmethod
    def inner(kind, run_dir, domain, timeout):
        return run_isolated([sys.executable, __file__, "--inner", kind, str(run_dir), str(domain),
                             "--bin-dir", ARGS.bin_dir, "--publisher", ARGS.publisher, "--csv", ARGS.csv],
                            timeout=timeout)

    def test_a_flight_from_the_sample_file(self):
        run_dir = self.tmp / "flight"
        rc = self.inner("flight", run_dir, 10 + os.getpid() % 25, timeout=NODES_DURATION_S + 120)
        self.assertEqual(rc, 0, f"the realtime run failed (logs in {run_dir})")
        source = sensor_rows(ARGS.csv)
        n = len(source)
        log = (run_dir / f"{PUBLISHER}.log").read_text()
        self.assertIn(f"end of file: published {n} of {n} rows", log)
        print("\n" + next(l for l in log.splitlines() if "published" in l))

        # fcs/sensors/clean: every row, converted bit for bit, header as promised.
        clean = read_csv(run_dir / "rec" / "sensors_clean.csv")
        self.assertEqual(len(clean), n, "fcs_record's sensors_clean.csv: one row per file row")
        for k, (src, rec) in enumerate(zip(source, clean)):
            self.assertEqual(int(rec["header.step"]), k, f"step of row {k}")
            t = float(src["t_s"])
            self.assertEqual(int(rec["header.sample_stamp_ns"]), int(t * 1e9 + 0.5), f"sample_stamp_ns of row {k}")
            for file_col, rec_col, degrees in COLUMNS:
                want = float(src[file_col]) * RAD_PER_DEG if degrees else float(src[file_col])
                self.assertTrue(exact(rec[rec_col], want),
                                f"row {k} {file_col} {src[file_col]} -> {rec_col} {rec[rec_col]}, expected {want!r}")
        print(f"fcs/sensors/clean: {n} rows equal to the file converted to SI/rad, bit for bit")

        # The headers, as fcs_echo printed them: version, seq from 1, step = row index, sample
        # stamp from t_s, stamp_ns (CLOCK_REALTIME) 5 ms apart on average. fcs_echo may miss the
        # first samples (a VOLATILE reader that matched the writer a moment after the writer matched it).
        for key, version in (("echo_clean", 1), ("echo_clock", 1)):  # SENSOR_SAMPLE_VERSION, SIM_TICK_VERSION
            echo = read_csv(run_dir / f"{key}.csv")
            self.assertGreaterEqual(len(echo), 0.95 * n, f"{key}: {len(echo)} samples for {n} rows")
            for e in echo:
                k = int(e["header.step"])
                self.assertEqual((int(e["header.version"]), int(e["header.seq"])), (version, k + 1), f"{key} step {k}")
                self.assertTrue(exact(e["t_s"], source[k]["t_s"]), f"{key} step {k}: t_s {e['t_s']}")
                self.assertEqual(int(e["header.sample_stamp_ns"]), int(float(source[k]["t_s"]) * 1e9 + 0.5), f"{key} step {k}")
            steps = [int(e["header.step"]) for e in echo]
            self.assertEqual(steps, sorted(steps), f"{key}: steps out of order")
            stamps = [int(e["header.stamp_ns"]) for e in echo]
            period_ms = (stamps[-1] - stamps[0]) / (steps[-1] - steps[0]) * 1e-6
            self.assertTrue(4.5 < period_ms < 5.5, f"{key}: stamp_ns {period_ms:.3f} ms apart on average")
            print(f"{key}: {len(echo)} headers as promised, stamp_ns {period_ms:.4f} ms apart on average")

        by_t = {r["t_s"]: r for r in clean}
        measured = read_csv(run_dir / "rec" / "sensors_measured.csv")
        self.assertGreaterEqual(len(measured), 0.95 * n, "fcs/sensors/measured: too few samples")
        for m in measured:
            k = int(m["header.step"])
            self.assertIn(m["t_s"], by_t, f"measured step {k}: t_s {m['t_s']} is no clean sample's")
            src = by_t[m["t_s"]]
            self.assertLess(int(src["header.step"]), max(k, 1), f"measured step {k} is not delayed")
            for _, col, _ in COLUMNS:
                self.assertTrue(exact(m[col], src[col]), f"measured step {k} {col}: {m[col]} vs clean {src[col]}")
        print(f"fcs/sensors/measured: {len(measured)} samples, each an earlier clean sample (delay, no noise before 12 s)")

        est = read_csv(run_dir / "rec" / "estimate.csv")
        cmd = read_csv(run_dir / "rec" / "actuators_command.csv")
        # After the file's last row the set keeps flying on its failsafes: the EKF predicts (updated 0),
        # the controller holds trim once the last measurement is 50 ms old (10 steps).
        est_after = [r for r in est if int(r["header.step"]) >= n]
        cmd_after = [r for r in cmd if int(r["header.step"]) >= n]
        self.assertTrue(all(r["updated"] == "0" for r in est_after), "an estimate after the end used a measurement")
        self.assertTrue(all(int(r["header.step"]) < n + 11 or float(r["mode"]) != 0 for r in cmd_after),
                        "a nominal command long after the measurements stopped")
        est = [r for r in est if int(r["header.step"]) < n]
        cmd = [r for r in cmd if int(r["header.step"]) < n]
        for name, got, cols in (("estimate", est, [*(f"x_hat[{i}]" for i in range(5)), "P_diag[0]", "nis"]),
                                ("actuators_command", cmd, [f"delta_cmd_rad[{i}]" for i in range(3)])):
            self.assertGreaterEqual(len(got), 0.95 * n, f"{name}: {len(got)} samples for {n} rows")
            for r in got:
                self.assertTrue(0 <= int(r["header.step"]) < n, f"{name}: step {r['header.step']} is no row of the file")
                for c in cols:
                    self.assertTrue(math.isfinite(float(r[c])), f"{name} step {r['header.step']} {c} = {r[c]}")
        self.assertTrue(all(r["valid"] == "1" for r in est), "an estimate is not valid")
        worst_alpha = max(abs(float(e["x_hat[0]"]) - float(clean[int(e["header.step"])]["alpha_rad"])) for e in est)
        worst_cmd = max(abs(float(r[f"delta_cmd_rad[{i}]"])) for r in cmd for i in range(3))
        self.assertLess(worst_cmd, math.radians(30), "a surface command beyond 30 deg")
        print(f"estimates: {len(est)}, |alpha_hat - alpha| <= {math.degrees(worst_alpha):.3f} deg; "
              f"commands: {len(cmd)}, |cmd| <= {math.degrees(worst_cmd):.2f} deg, all finite")

        topics = {t["topic"]: t for t in json.loads((run_dir / "topics.json").read_text())["topics"]}
        c = topics["fcs/sensors/clean"]
        self.assertEqual(c["type"], "fcs::msg::SensorSample")
        self.assertGreaterEqual(c["publishers"], 1)
        self.assertTrue(150 < c["rate_hz"] < 250, f"fcs/sensors/clean at {c['rate_hz']} Hz")
        print(f"fcs_topics: fcs/sensors/clean {c['publishers']} publisher(s), {c['rate_hz']:.1f} Hz; "
              f"fcs/clock {topics['fcs/clock']['rate_hz']:.1f} Hz")

    def test_b_bad_file_exits_2_before_publishing(self):
        run_dir = self.tmp / "bad_input"
        rc = self.inner("bad_input", run_dir, 36, timeout=120)
        self.assertEqual(rc, 0, f"the bad-input run failed (logs in {run_dir})")
        results = json.loads((run_dir / "results.json").read_text())
        for case, r in results.items():
            self.assertEqual(r["rc"], 2, f"{case}: exit {r['rc']}:\n{r['stderr']}")
            self.assertNotIn("waiting for READY", r["stderr"], f"{case}: it got as far as DDS")
        expect = {"nan_cell.csv": "nan_cell.csv:3:2 (alpha_deg): not a finite number: 'nan'",
                  "bad_header.csv": "bad_header.csv:1:4 (p_dps): bad header: expected 'p_dps', found 'p_radps'",
                  "out_of_range.csv": "out_of_range.csv:2:10 (airspeed_mps): out of range: 0 m/s",
                  "time_gap.csv": "time_gap.csv:3:1 (t_s): t_s 0.020 is 20 ms after",
                  "missing.csv": "missing.csv: cannot open"}
        for case, text in expect.items():
            self.assertIn(text, results[case]["stderr"])
            print(f"\n{case}: {results[case]['stderr'].splitlines()[0]}", end="")
        echo = (run_dir / "echo.csv").read_text().splitlines()
        self.assertLessEqual(len(echo), 1, f"fcs/sensors/clean got samples from a bad file:\n{echo[:3]}")
        print()


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True, help="<build>/nodes")
    parser.add_argument("--publisher", required=True, help="<build>/examples/sensor_publisher/" + PUBLISHER)
    parser.add_argument("--csv", default=str(Path(__file__).resolve().parents[2] / "examples" / "sensor_publisher" /
                                             "sample_flight.csv"))
    parser.add_argument("--inner", nargs=3, metavar=("KIND", "RUN_DIR", "DOMAIN"))
    ARGS, rest = parser.parse_known_args()
    if ARGS.inner:
        kind, run_dir, domain = ARGS.inner[0], Path(ARGS.inner[1]), int(ARGS.inner[2])
        if kind == "flight":
            inner_flight(run_dir, domain)
        else:
            inner_bad_input(run_dir, domain)
        sys.exit(0)
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
