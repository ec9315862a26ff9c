#!/usr/bin/env python3
"""fcs_bridge's dashboard in a real browser: Debian's chromium, headless, driven by playwright-core
(npm, installed by `npm ci` from the committed package-lock.json into the build directory; it
never downloads a browser) through tests/dashboard/dashboard.mjs.

The realtime sim set flies as a user starts it with the live view: `fcs_launch run --set sim
--mode realtime --record DIR --record-format csv --view --respawn` (plant, noise, EKF, controller, reference,
fcs_record and fcs_bridge), in a network namespace of its own on its own domain. The page,
loaded from the bridge (http://127.0.0.1:PORT/ inside the namespace):
  - 3 s after the load shows the five flight nodes RUNNING in its node table, and its φ
    readout equals the recording's φ (fcs/plant/truth x[6]) of the very sample it names
    (#phi-readout data-seq and data-stamp-ns: the header of the sample shown) within 0.5°;
  - draws at most 20 times a second at the set's 200 Hz input, and keeps up with the input
    (the figure of docs/live-view.md: window.fcsStats over 5 s);
  - after a SIGKILL of the bridge (fcs_launch --respawn starts it again) says it lost the
    connection, reconnects by itself, and data flows again: newer samples, the nodes RUNNING.
A screenshot goes to the test's directory (docs/img/live_dashboard.png is one of these)."""
import argparse
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "launch_scripts"))
from fcs_harness.logs import tail, wait_for_line  # noqa: E402
from fcs_harness.netns import run_isolated  # noqa: E402
from fcs_harness.nodes import NodeProcesses  # noqa: E402
from fcs_harness.npm import npm_folder  # noqa: E402
from fcs_harness.shm import remove_leaked_shm, shm_files  # noqa: E402

ARGS = None
HERE = Path(__file__).resolve().parent
FLIGHT_NODES = ["fcs_plant_node", "fcs_noise_node", "fcs_ekf_node", "fcs_controller_node", "fcs_reference_node"]
PORT = 8765  # the bridge's default, in the namespace's own loopback: parallel runs do not meet


def driver_dir():
    """playwright-core, installed once per build directory from the committed lock file."""
    return npm_folder(HERE, Path(ARGS.work_dir) / "dashboard_driver", ["dashboard.mjs"])


def inner(run_dir, domain):
    """Inside the namespace: the set with its recorder and its live view, the browser on its page."""
    before = shm_files()
    driver = Path(ARGS.work_dir) / "dashboard_driver"
    report = {}
    with NodeProcesses(ARGS.bin_dir, run_dir, domain, mode="realtime") as ns:
        t_start = time.monotonic()
        ns.launch("sim", "--ekf", "in", "--record", str(run_dir / "rec"), "--record-format", "csv", "--view",
                  "--respawn")
        launch_log = run_dir / "fcs_launch.log"
        try:
            wait_for_line(launch_log, "every node READY", 30)
            report["ready_s"] = time.monotonic() - t_start
            t = time.monotonic()
            p = subprocess.run(["node", str(driver / "dashboard.mjs"), "--url", f"http://127.0.0.1:{PORT}/",
                                "--shot", str(run_dir / "live_dashboard.png"), "--watch-s", "3", "--fps-s", "5",
                                "--shot-after-s", str(ARGS.shot_after_s),
                                "--kill-pidfile", str(run_dir / "fcs_launch" / "fcs_bridge.pid")],
                               cwd=driver, capture_output=True, text=True, timeout=90)
            report["browser_s"] = time.monotonic() - t
            report["driver_rc"] = p.returncode
            report["driver_stderr"] = p.stderr[-4000:]
            report["page"] = json.loads(p.stdout) if p.stdout.strip() else None
        finally:
            ns.procs["fcs_launch"].send_signal(signal.SIGTERM)
            report["launch_rc"] = ns.wait("fcs_launch", timeout=30)
    report["launch_log"] = tail(launch_log.read_text(), 40)
    (run_dir / "report.json").write_text(json.dumps(report, indent=1))
    remove_leaked_shm(before)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


class Dashboard(unittest.TestCase):
    def test_live_view_in_chromium(self):
        t0 = time.monotonic()
        driver_dir()
        run_dir = Path(ARGS.work_dir) / "run_dashboard"  # kept after the test (logs, recording, screenshot)
        shutil.rmtree(run_dir, ignore_errors=True)
        run_dir.mkdir(parents=True)
        domain = 150 + os.getpid() % 80  # its own domain: shared memory crosses network namespaces
        rc = run_isolated([sys.executable, __file__, "--inner", str(run_dir), str(domain), "--bin-dir", ARGS.bin_dir,
                           "--work-dir", ARGS.work_dir, "--shot-after-s", str(ARGS.shot_after_s)], timeout=150)
        self.assertEqual(rc, 0, f"the run failed (logs in {run_dir})")
        report = json.loads((run_dir / "report.json").read_text())
        page = report["page"]
        self.assertIsNotNone(page, f"no report from the browser driver:\n{report['driver_stderr']}")
        self.assertEqual(report["driver_rc"], 0, report["driver_stderr"])
        self.assertEqual(page["errors"], [], "errors in the page or the driver")
        self.assertEqual(report["launch_rc"], 0, f"fcs_launch did not stop cleanly:\n{report['launch_log']}")
        self.assertIn("respawned fcs_bridge", report["launch_log"], "the killed bridge was not started again")
        self.assertEqual(page["http_status"], 200)
        self.assertTrue(page["dygraph_loaded"], "dygraphs did not load from the bridge's /js/")

        # 3 s after the load: the five flight nodes RUNNING.
        watch = page["at_watch"]
        self.assertGreaterEqual(watch["since_load_ms"], 3000)
        for node in FLIGHT_NODES:
            self.assertEqual(watch["nodes"].get(node), "RUNNING", f"{node} in the page's node table: {watch['nodes']}")

        # Its φ readout against the recording of the same run: the sample the page names.
        phi = watch["phi"]
        truth = {int(r["header.seq"]): r for r in read_csv(run_dir / "rec" / "plant_truth.csv")}
        seq = int(phi["seq"])
        self.assertIn(seq, truth, f"the page shows φ of truth sample seq {seq}, which the recording does not hold")
        row = truth[seq]
        self.assertEqual(phi["stampNs"], row["header.stamp_ns"], "the page's sample time is not the recording's")
        recorded_deg = float(row["x[6]"]) * 180 / 3.141592653589793
        self.assertLess(abs(float(phi["text"]) - recorded_deg), 0.5,
                        f"φ on the page {phi['text']}° vs {recorded_deg:.3f}° recorded (seq {seq})")
        # ...and it was the live φ, not the first sample: the set flew on while the page watched.
        newest = max(truth)
        self.assertGreater(seq, 200, "the readout shows a sample from the start of the flight")
        self.assertGreater(newest, seq)
        # Again after the frame-rate window, some 9 s into the flight: past the +20° roll step at 5 s,
        # so a readout stuck near 0 cannot pass.
        later = page["restart"]["before"]["phi"]
        row = truth[int(later["seq"])]
        self.assertEqual(later["stampNs"], row["header.stamp_ns"])
        later_deg = float(row["x[6]"]) * 180 / 3.141592653589793
        self.assertLess(abs(float(later["text"]) - later_deg), 0.5,
                        f"φ on the page {later['text']}° vs {later_deg:.3f}° recorded")
        self.assertGreater(abs(later_deg), 5.0, "no roll step in the flight by then?")
        self.assertGreater(int(later["seq"]), seq)

        # The frame rate at 200 Hz input.
        fps = page["fps"]
        self.assertGreaterEqual(fps["seconds"], 5.0)
        self.assertLessEqual(fps["draws_per_s"], 20.5, "drawn more than 20 times a second")
        self.assertGreater(fps["draws_per_s"], 4.0, "the page draws too rarely to look live (even on a loaded machine)")
        self.assertGreater(fps["truth_per_s"], 180.0, "the page lost fcs/plant/truth samples (200 Hz in)")

        # The bridge killed and started again: the page noticed, reconnected, and data flows.
        restart = page["restart"]
        self.assertEqual(restart["down"]["conn"], "reconnecting", restart["down"]["connText"])
        self.assertLessEqual(restart["down"]["stats"]["connects"], 1)
        self.assertEqual(restart["after"]["conn"], "open")
        self.assertEqual(restart["after"]["stats"]["connects"], 2)
        self.assertGreater(int(restart["after"]["phi"]["seq"]), int(restart["before"]["phi"]["seq"]))
        events = restart["after"]["events"]  # (newest first)
        self.assertTrue(any("(connection 2)" in e for e in events), f"no reconnect in the event list: {events}")
        self.assertTrue(any("connection closed" in e for e in events), f"no lost connection in the events: {events}")
        for node in FLIGHT_NODES:
            self.assertEqual(restart["after"]["nodes"].get(node), "RUNNING", restart["after"]["nodes"])
        wall = time.monotonic() - t0
        print(f"\nset READY after {report['ready_s']:.1f} s; browser part {report['browser_s']:.1f} s; "
              f"φ {phi['text']}° = recorded {recorded_deg:.3f}° (seq {seq}), "
              f"later {later['text']}° = {later_deg:.3f}°; "
              f"{fps['draws_per_s']:.1f} draws/s (mean {fps['draw_ms_mean']:.1f} ms, max {fps['draw_ms_max']:.1f} ms) "
              f"at {fps['messages_per_s']:.0f} msg/s in ({fps['truth_per_s']:.0f}/s of fcs/plant/truth), "
              f"requestAnimationFrame {fps['raf_per_s']:.0f}/s; "
              f"reconnected {page['reopened_ms']} ms after the kill; {wall:.1f} s in all")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("--work-dir", required=True, help="where npm installs the driver (the build directory)")
    parser.add_argument("--shot-after-s", type=float, default=0.0,
                        help="the screenshot this long after the 3 s check (docs/img: a fuller window)")
    parser.add_argument("--inner", nargs=2, metavar=("RUN_DIR", "DOMAIN"))
    ARGS, rest = parser.parse_known_args()
    ARGS.work_dir = str(Path(ARGS.work_dir).resolve())
    if ARGS.inner:
        inner(Path(ARGS.inner[0]), int(ARGS.inner[1]))
        sys.exit(0)
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
