#!/usr/bin/env python3
"""The performance harness runs (--quick) and produces every figure it promises:
finite core, hop, chain, lateness, lockstep, allocation, RSS and scale figures,
the exchange floor's (which exchanges every sample of every step), every sample
file the histograms need, and the histograms themselves when matplotlib is there.
No timing is asserted: these machines are noisy."""
import argparse
import json
import math
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
ARGS = None
NODES = ["fcs_reference_node", "fcs_ekf_node", "fcs_noise_node", "fcs_controller_node", "fcs_plant_node"]


def finite(x):
    return isinstance(x, (int, float)) and math.isfinite(x)


class PerfHarness(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.out = Path(tempfile.mkdtemp(prefix="fcs_perf_quick_"))
        cls.rc = subprocess.run([sys.executable, str(REPO / "bench" / "perf_harness.py"), "--build", ARGS.build,
                                 "--out", str(cls.out), "--quick", "--docs", str(cls.out / "PERFORMANCE.md")],
                                timeout=540).returncode
        cls.result = json.loads((cls.out / "perf.json").read_text()) if cls.rc == 0 else {}

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.out, ignore_errors=True)

    def test_harness_exits_0(self):
        self.assertEqual(self.rc, 0)

    def test_core_figures_are_finite(self):
        c = self.result["core"]
        for k in ("closed_loop_step_us", "components_sum_us", "paper_both_runs_ms", "paper_both_runs_floor_ms"):
            self.assertTrue(finite(c[k]) and c[k] > 0, k)

    def test_every_bare_hop_variant_has_percentiles(self):
        self.assertEqual(len(self.result["bare_hop_us"]), 6)
        for v in self.result["bare_hop_us"]:
            self.assertGreater(v["n"], 0, v)
            self.assertTrue(all(finite(v[q]) for q in ("p50", "p99", "p999", "max")), v)

    def test_realtime_figures_exist_for_both_schedulers_and_the_publisher_thread(self):
        for key in ("realtime_fifo", "realtime_other", "realtime_fifo_publish_thread"):
            rt = self.result[key]
            sched = key
            for what in ("hop_us", "chain_us", "bare_loop_lateness_us"):
                self.assertGreater(rt[what]["n"], 0, f"{sched} {what}")
            for node in NODES:
                self.assertGreater(rt["lateness_us"][node]["n"], 0, f"{sched} lateness of {node}")
                self.assertIsNotNone(rt["allocations"][node], f"{sched} allocations of {node}")

    def test_publisher_thread_leaves_the_loop_thread_allocation_free(self):
        # Not a timing: a count. With --publish thread no Fast DDS call is made on the loop thread.
        for node in NODES:
            own, in_dds, iterations = self.result["realtime_fifo_publish_thread"]["allocations"][node]
            self.assertGreater(iterations, 0, node)
            self.assertEqual((own, in_dds), (0, 0), f"{node} allocated on its loop thread")

    def test_lockstep_memory_and_scale_figures(self):
        ls = self.result["lockstep"]
        self.assertTrue(finite(ls["wall_s"]) and ls["wall_s"] > 0)
        for node in NODES:
            own, in_dds, iterations = ls["allocations"][node]
            self.assertGreater(iterations, 0, node)
            self.assertEqual(own, 0, f"{node}'s own code allocated in its lockstep loop")
            self.assertGreater(ls["rss_mb"][node], 0, node)
        rows = self.result["scale"]["rows"]
        self.assertEqual([r["n"] for r in rows], [1, 2])
        for r in rows:
            self.assertEqual(r["errors"], [], r)
            for k in ("rate_hz_min", "cpu_us_per_vehicle_step", "cpu_us_per_vehicle_step_window",
                      "floor_cpu_us_per_vehicle_step", "cpu_ratio_to_floor", "steal_percent"):
                self.assertTrue(finite(r[k]), f"N={r['n']} {k}: {r.get(k)}")
            # The bare loop ran beside the sets, and the floor of the same N came out.
            self.assertGreater(r["bare_loop_wakeups"], 0, r)
            self.assertIsNotNone(r["bare_loop_misses"], r)
            self.assertTrue(r["floor_ok"], r)
            self.assertIsNotNone(r["floor_misses"], r)

    def test_exchange_floor_exchanges_every_sample_of_every_step(self):
        # Counts, not timings: every node of the set wrote each of its topics once per step and took
        # each input published in the set once per step, and health went out beside.
        for mode in ("lockstep", "realtime"):
            xf = self.result["exchange_floor"][mode]
            self.assertTrue(xf["ok"], mode)
            self.assertEqual(xf["processes"], len(NODES), mode)
            self.assertEqual(sorted(n["node"] for n in xf["nodes"]), sorted(NODES), mode)
            published = {t["topic"] for t in xf["topics"]}
            self.assertEqual(xf["deliveries_per_step"], sum(t["readers"] for t in xf["topics"]), mode)
            for n in xf["nodes"]:
                self.assertEqual((n["rc"], n["steps"]), (0, xf["steps"]), f"{mode} {n['node']}")
                for topic, count in n["outputs"].items():
                    if topic == "fcs/health":
                        self.assertGreater(count, 0, f"{mode} {n['node']} health")
                    else:
                        self.assertEqual(count, xf["steps"], f"{mode} {n['node']} wrote {topic}")
                for topic, count in n["taken"].items():
                    if topic in published:
                        self.assertEqual(count, xf["steps"], f"{mode} {n['node']} took {topic}")
            for k in ("wall_us_per_step", "cpu_us_per_step", "cpu_total_us_per_step"):
                self.assertTrue(finite(xf[k]) and xf[k] > 0, f"{mode} {k}")

    def test_table_and_markdown_are_written(self):
        self.assertGreater(len(self.result["rows"]), 30)
        md = (self.out / "PERFORMANCE.md").read_text()
        for heading in ("| group | figure |", "## Floors", "## Scaling: N vehicles", "## QoS and transport choices",
                        "RELIABLE", "Listener", "KEEP_LAST"):
            self.assertIn(heading, md)

    def test_histograms_are_drawn(self):
        if subprocess.run(["/usr/bin/python3", "-c", "import matplotlib"], capture_output=True).returncode != 0:
            self.skipTest("python3-matplotlib is not installed (launch_scripts/install_deps.sh installs it)")
        plots = self.out / "plots"
        subprocess.run(["/usr/bin/python3", str(REPO / "bench" / "plot_histograms.py"), str(self.out / "samples"),
                        str(plots)], check=True, timeout=120)
        for name in ("hop", "chain", "lateness"):
            for sched in ("fifo", "other"):
                png = plots / f"{name}_{sched}.png"
                self.assertTrue(png.exists() and png.stat().st_size > 1000, png)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", required=True)
    ARGS, rest = parser.parse_known_args()
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
