#!/usr/bin/env python3
"""Realtime node set (issue 3): 20 s on the 200 Hz executors.

THEN every node steps at 200 Hz within 1 % while the plant runs, stale inputs are counted and
reported on fcs/health, and tracking is within 20 % of the in-process run of
the same 20 s. Timings are printed (chain latency, wake-up lateness), never
asserted. Runs in a private network namespace when root."""
import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from netns import run_isolated  # noqa: E402
from nodeset import NODES, NodeSet  # noqa: E402

ARGS = None
DURATION_S = 20.0
NODE_NAMES = [f"fcs_{n}_node" for n in NODES] + ["fcs_plant_node"]


def fly_realtime(run_dir, domain):
    with NodeSet(ARGS.bin_dir, run_dir, domain, mode="realtime") as ns:
        ns.start("fcs_record", "--mode", "realtime", "--duration", str(DURATION_S + 6), "--out", str(run_dir / "rec"))
        for node in NODES:
            ns.start_node(node, "--duration", str(DURATION_S + 4))
        ns.start_node("plant", "--duration", str(DURATION_S), "--expect", *[f"fcs_{n}_node" for n in NODES],
                      "fcs_record")
        for name in ["fcs_plant_node"] + [f"fcs_{n}_node" for n in NODES] + ["fcs_record"]:
            rc = ns.wait(name, timeout=DURATION_S + 30)
            assert rc == 0, f"{name} exited {rc}:\n{ns.log(name)}"


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


class RealtimeNodeSet(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="fcs_realtime_"))
        cls.run_dir = cls.tmp / "nodeset"
        rc = run_isolated([sys.executable, __file__, "--inner", str(cls.run_dir), str(150 + os.getpid() % 50),
                           "--bin-dir", ARGS.bin_dir, "--fcs-sim", ARGS.fcs_sim], timeout=DURATION_S + 90)
        assert rc == 0, "realtime node set run failed"
        cls.health = read_csv(cls.run_dir / "rec" / "health.csv")
        plant_log = (cls.run_dir / "fcs_plant_node.log").read_text()
        for what in ("wake-up lateness", "chain latency"):
            line = next((l for l in plant_log.splitlines() if what in l), "(missing)")
            print(f"{what}: {line.split('] ')[-1]}")

    @classmethod
    def tearDownClass(cls):
        if not os.environ.get("FCS_KEEP_TEST_DIRS"):
            shutil.rmtree(cls.tmp)

    def reports(self, node):
        rows = [r for r in self.health if r["node"] == node and float(r["steps"]) > 0]
        self.assertGreater(len(rows), 20, f"too few health reports from {node}")
        return rows

    def plant_span(self):
        """Wall-clock span (ns) in which the plant stepped: the other nodes outlive its 20 s, and once
        it stops the controller goes on in hold trim on its watchdog (the failsafe), at 1.5 periods."""
        rows = self.reports("fcs_plant_node")
        moving = [b for a, b in zip(rows, rows[1:]) if b["steps"] != a["steps"]][1:-1]
        return int(moving[0]["sample_stamp_ns"]), int(moving[-1]["sample_stamp_ns"])

    def test_every_node_steps_at_200_hz_within_one_percent(self):
        t0, t1 = self.plant_span()
        for node in NODE_NAMES:
            # Active span only: reports whose step count moved, while the plant ran.
            all_rows = [r for r in self.reports(node) if t0 <= int(r["sample_stamp_ns"]) <= t1]
            rows = [b for a, b in zip(all_rows, all_rows[1:]) if b["steps"] != a["steps"]][1:-1]
            steps = float(rows[-1]["steps"]) - float(rows[0]["steps"])
            seconds = (int(rows[-1]["sample_stamp_ns"]) - int(rows[0]["sample_stamp_ns"])) * 1e-9
            rate = steps / seconds
            print(f"{node}: {rate:.2f} Hz over {seconds:.1f} s")
            self.assertAlmostEqual(rate, 200.0, delta=2.0, msg=node)

    def test_stale_inputs_are_counted_and_reported(self):
        _, t1 = self.plant_span()
        rows = self.reports("fcs_controller_node")
        during = [r for r in rows if int(r["sample_stamp_ns"]) <= t1][-1]
        stale, steps = float(during["stale_inputs"]), float(during["steps"])
        print(f"controller: {stale:.0f} stale inputs in {steps:.0f} steps while the plant ran; "
              f"{float(rows[-1]['stale_inputs']):.0f} at its end")
        self.assertLessEqual(stale, 0.02 * steps)
        # once the plant stopped, the controller flew on its failsafe and said so
        self.assertGreater(float(rows[-1]["stale_inputs"]), stale + 100)

    def test_tracking_is_within_twenty_percent_of_the_in_process_run(self):
        subprocess.run([ARGS.fcs_sim, "run", "--ekf", "in", "--duration", str(DURATION_S), "--out",
                        str(self.tmp / "sim")], check=True, stdout=subprocess.DEVNULL)
        subprocess.run([ARGS.fcs_sim, "metrics", "--ekf-in", str(self.run_dir / "rec"), "--json",
                        str(self.tmp / "rt.json")], check=True, stdout=subprocess.DEVNULL)
        sim = json.loads((self.tmp / "sim" / "metrics.json").read_text())["runs"]["ekf_in"]["tracking_deg"]
        rt = json.loads((self.tmp / "rt.json").read_text())["runs"]["ekf_in"]["tracking_deg"]
        for ch in ("phi", "alpha", "beta"):
            for part in ("pre12", "post12"):
                a, b = rt[ch][part]["rms"], sim[ch][part]["rms"]
                print(f"tracking RMS {ch} {part}: realtime {a:.3f} deg, in-process {b:.3f} deg")
                self.assertLessEqual(abs(a - b), 0.2 * b, f"{ch} {part}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("--fcs-sim", required=True)
    parser.add_argument("--inner", nargs=2, metavar=("RUN_DIR", "DOMAIN"))
    ARGS, rest = parser.parse_known_args()
    if ARGS.inner:
        fly_realtime(Path(ARGS.inner[0]), int(ARGS.inner[1]))
        sys.exit(0)
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
