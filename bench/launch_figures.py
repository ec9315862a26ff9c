#!/usr/bin/env python3
"""The launcher's own figures (docs/node-sets.md): time from `fcs_launch run` to every node
READY on fcs/health, lockstep and realtime (median of --repeats), as fcs_launch itself
reports it; and fcs_launch's own CPU time and peak RSS (VmHWM) during a realtime run of
--seconds, read from /proc just before it ends. Everything runs in one private network
namespace when root.

    python3 bench/launch_figures.py [--build build] [--repeats 5] [--seconds 20] [--json FILE]
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "launch_scripts"))
from fcs_harness.netns import LoopbackNamespace  # noqa: E402

READY = re.compile(r"every node READY \(fcs/health\) ([\d.]+) s after the start")
CLK_TCK = os.sysconf("SC_CLK_TCK")


def launch(ns, build, run_dir, *args):
    argv = [*ns.prefix(), str(build / "nodes" / "fcs_launch"), "run", "--set", "sim", "--run-dir", str(run_dir), *args]
    return subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def ready_seconds(ns, build, work, mode, i):
    duration = ["--duration", "1"] if mode == "lockstep" else ["--duration", "2"]
    p = launch(ns, build, work / f"{mode}-{i}", "--mode", mode, *duration)
    out, _ = p.communicate(timeout=120)
    if p.returncode != 0:
        sys.exit(f"launch_figures: {mode} run {i} exited {p.returncode}:\n{out[-2000:]}")
    m = READY.search(out)
    if not m:
        sys.exit(f"launch_figures: {mode} run {i}: no READY line in the launcher's output:\n{out[-2000:]}")
    return float(m.group(1))


def launcher_pid(ns_pid):
    """fcs_launch's PID: ns_pid itself, or its child when `ip netns exec` forks."""
    for pid in [ns_pid, *map(int, Path(f"/proc/{ns_pid}/task/{ns_pid}/children").read_text().split())]:
        if Path(f"/proc/{pid}/exe").resolve().name == "fcs_launch":
            return pid
    sys.exit("launch_figures: fcs_launch not found under the namespace's process")


def own_usage(ns, build, work, seconds):
    """(CPU seconds, wall seconds, VmHWM in KiB) of fcs_launch itself during a realtime run."""
    p = launch(ns, build, work / "usage", "--mode", "realtime", "--duration", str(seconds))
    t0 = time.monotonic()
    time.sleep(0.5)
    pid = launcher_pid(p.pid)
    cpu = wall = hwm = None
    while p.poll() is None and time.monotonic() - t0 < seconds - 0.5:
        time.sleep(0.2)
    try:  # just before the nodes' end: the launcher's own ticks, not its children's
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        cpu = (int(fields[11]) + int(fields[12])) / CLK_TCK
        wall = time.monotonic() - t0
        hwm = int(re.search(r"VmHWM:\s+(\d+) kB", Path(f"/proc/{pid}/status").read_text()).group(1))
    except (OSError, AttributeError):
        pass
    out, _ = p.communicate(timeout=120)
    if p.returncode != 0 or cpu is None:
        sys.exit(f"launch_figures: the usage run exited {p.returncode}:\n{out[-2000:]}")
    return cpu, wall, hwm


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", type=Path, default=REPO / "build")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--json", type=Path)
    a = ap.parse_args()
    build = a.build.resolve()
    result = {}
    with tempfile.TemporaryDirectory(prefix="fcs-launch-figures-") as tmp, LoopbackNamespace("fcs_bench_") as ns:
        work = Path(tmp)
        for mode in ("lockstep", "realtime"):
            times = [ready_seconds(ns, build, work, mode, i) for i in range(a.repeats)]
            result[f"ready_{mode}_s"] = {"median": statistics.median(times), "min": min(times), "max": max(times)}
        cpu, wall, hwm = own_usage(ns, build, work, a.seconds)
        result["launcher_cpu_s"], result["launcher_wall_s"], result["launcher_vmhwm_kib"] = cpu, wall, hwm
    print("| figure | value |\n|---|---|")
    for mode in ("lockstep", "realtime"):
        r = result[f"ready_{mode}_s"]
        print(f"| `fcs_launch run` to every node READY, {mode}, median of {a.repeats} | "
              f"{r['median']:.3f} s ({r['min']:.3f}–{r['max']:.3f}) |")
    print(f"| fcs_launch's own CPU during a {a.seconds:g} s realtime run | {result['launcher_cpu_s']:.2f} s over "
          f"{result['launcher_wall_s']:.1f} s wall, {100 * result['launcher_cpu_s'] / result['launcher_wall_s']:.1f} % "
          f"of a core |")
    print(f"| fcs_launch's peak RSS (VmHWM) | {result['launcher_vmhwm_kib'] / 1024:.1f} MiB |")
    if a.json:
        a.json.write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
