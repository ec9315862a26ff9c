#!/usr/bin/env python3
"""Node-set figures for issue 3, measured in one go (inside a private network
namespace when root): lockstep throughput and per-hop cost, realtime chain
latency, plant wake-up lateness beside a bare clock_nanosleep loop run at the
same time, and the peak RSS of every node.

    python3 bench/nodeset_bench.py [--build build] [--realtime-s 20]
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "tests" / "dds"))
from netns import run_isolated  # noqa: E402
from nodeset import NODES, NodeSet  # noqa: E402

STEPS = 12000
HOPS_PER_STEP = 4  # plant -> noise -> EKF -> controller -> plant


def peak_rss_mb(procs, stop, peaks):
    """Samples VmHWM (peak resident set) of every process until stop is set."""
    while not stop.is_set():
        for name, p in procs.items():
            try:
                text = Path(f"/proc/{p.pid}/status").read_text()
                kb = int(re.search(r"VmHWM:\s+(\d+)", text).group(1))
                peaks[name] = max(peaks.get(name, 0), kb / 1024)
            except (FileNotFoundError, AttributeError, ProcessLookupError):
                pass
        time.sleep(0.2)


def log_line(ns, name, what):
    return next((l.split("] ")[-1] for l in ns.log(name).splitlines() if what in l), "(missing)")


def inner(bin_dir, bench_dir, work, realtime_s):
    peaks = {}
    rt_peaks = {}
    # Lockstep: time from "node set ready" to the plant's end, from its log stamps.
    with NodeSet(bin_dir, work / "lockstep", 60) as ns:
        for n in NODES:
            ns.start_node(n)
        ns.start_node("plant")
        stop = threading.Event()
        sampler = threading.Thread(target=peak_rss_mb, args=(ns.procs, stop, peaks))
        sampler.start()
        assert ns.wait("fcs_plant_node", 120) == 0, ns.log("fcs_plant_node")
        stop.set()
        sampler.join()
        stamps = re.findall(r"\[\d{4}-\d\d-\d\d (\d\d:\d\d:\d\d\.\d+)\].*(node set ready|stopping)", ns.log("fcs_plant_node"))
        t = [sum(float(x) * m for x, m in zip(s.split(":"), (3600, 60, 1))) for s, _ in stamps]
        wall = t[-1] - t[0]
    print(f"lockstep: 60 s simulated in {wall:.2f} s wall = {60 / wall:.1f}x real time; "
          f"{wall / STEPS * 1e6:.0f} us per step, {wall / STEPS / HOPS_PER_STEP * 1e6:.0f} us per hop "
          f"(measured floor: one Fast DDS round trip ~200 us RELIABLE, ~50 us BEST_EFFORT)")
    # Realtime, with the bare loop alongside.
    with NodeSet(bin_dir, work / "realtime", 61, mode="realtime") as ns:
        for n in NODES:
            ns.start_node(n, "--duration", str(realtime_s + 4))
        bare = subprocess.Popen([str(bench_dir / "fcs_bare_sleep_loop"), str(realtime_s)], stdout=subprocess.PIPE,
                                text=True)
        ns.start_node("plant", "--duration", str(realtime_s))
        stop = threading.Event()
        sampler = threading.Thread(target=peak_rss_mb, args=(ns.procs, stop, rt_peaks))
        sampler.start()
        assert ns.wait("fcs_plant_node", realtime_s + 60) == 0, ns.log("fcs_plant_node")
        for n in NODES:
            ns.wait(f"fcs_{n}_node", 30)
        stop.set()
        sampler.join()
        bare_out = bare.communicate(timeout=realtime_s + 30)[0].strip()
        print(f"realtime {realtime_s:.0f} s: chain {log_line(ns, 'fcs_plant_node', 'chain latency')}")
        print(f"realtime: plant executor {log_line(ns, 'fcs_plant_node', 'wake-up lateness')}")
        print(f"realtime: {bare_out}")
    for mode, p in (("lockstep", peaks), ("realtime", rt_peaks)):
        print(f"peak RSS per node, {mode}: " + ", ".join(f"{k} {v:.1f} MB" for k, v in sorted(p.items())))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=str(REPO / "build"))
    ap.add_argument("--realtime-s", type=float, default=20.0)
    ap.add_argument("--inner", default=None)
    a = ap.parse_args()
    build = Path(a.build)
    if a.inner:
        inner(build / "nodes", build / "bench", Path(a.inner), a.realtime_s)
        return 0
    work = Path(tempfile.mkdtemp(prefix="fcs_bench_"))
    return run_isolated([sys.executable, __file__, "--build", str(build), "--realtime-s", str(a.realtime_s),
                         "--inner", str(work)], timeout=a.realtime_s + 300)


if __name__ == "__main__":
    sys.exit(main())
