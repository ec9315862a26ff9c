#!/usr/bin/env python3
"""Where a realtime node set's thread wake-ups are: one vehicle at 200 Hz (SCHED_FIFO), and for
each node every thread's context switches and CPU per step over a window of the flight
(/proc/PID/task/TID: status and stat). A thread wake-up is the set's largest cost on this guest
(docs/perf/profile.md); this tells which threads pay it. Reported, never asserted.

    python3 bench/thread_wakeups.py [--bin-dir build/nodes] [--seconds 6]

The executor is the SCHED_FIFO thread (policy 1, the main thread); the others are Fast DDS's
(receive threads, timed events, shared-memory watchdog) and the node's own (health, log,
signals), told apart by their figures only: Fast DDS 2.9 does not name its threads.
Runs in a private network namespace when root (fcs_harness.netns)."""
import argparse
import os
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "launch_scripts"))
from fcs_harness.netns import run_isolated  # noqa: E402
from fcs_harness.nodes import NODES, NodeProcesses  # noqa: E402

CLK_TCK = os.sysconf("SC_CLK_TCK")


def threads(pid):
    """{tid: (policy, context switches, utime + stime ticks)} of every thread of pid."""
    out = {}
    for task in Path(f"/proc/{pid}/task").iterdir():
        try:
            status = (task / "status").read_text().splitlines()
            stat = (task / "stat").read_text()
        except OSError:
            continue  # (a thread that ended meanwhile)
        f = stat[stat.rindex(")") + 2:].split()
        switches = sum(int(line.split()[1]) for line in status
                       if line.startswith(("voluntary_ctxt_switches", "nonvoluntary_ctxt_switches")))
        out[int(task.name)] = (int(f[38]), switches, int(f[11]) + int(f[12]))
    return out


def inner(bin_dir, work, seconds):
    others = [f"fcs_{n}_node" for n in NODES]
    with NodeProcesses(bin_dir, work, 77, mode="realtime") as ns:
        for n in NODES:
            ns.start_node(n, "--duration", str(seconds + 12), "--sched", "fifo")
        ns.start_node("plant", "--duration", str(seconds + 6), "--expect", *others, "--sched", "fifo")
        deadline = time.monotonic() + 60
        while "node set ready" not in ns.log("fcs_plant_node"):
            assert time.monotonic() < deadline, "the set did not become ready"
            time.sleep(0.05)
        time.sleep(3)  # (past the start)
        before = {n: threads(p.pid) for n, p in ns.procs.items()}
        time.sleep(seconds)
        after = {n: threads(p.pid) for n, p in ns.procs.items()}
        steps = seconds * 200
        print(f"per step ({steps} steps at 200 Hz); threads below 0.02 switches per step left out")
        for n in ns.procs:
            rows, total = [], 0.0
            first = min(after[n])
            for tid, (policy, sw, ticks) in sorted(after[n].items()):
                if tid not in before[n]:
                    continue
                d = (sw - before[n][tid][1]) / steps
                cpu = (ticks - before[n][tid][2]) * 1e6 / CLK_TCK / steps
                total += d
                if d > 0.02:
                    rows.append(f"  thread +{tid - first:<3} {'SCHED_FIFO ' if policy == 1 else 'SCHED_OTHER'} "
                                f"{d:5.2f} switches  {cpu:4.0f} us CPU")
            print(f"{n}: {total:.2f} switches per step")
            print("\n".join(rows))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin-dir", default=str(REPO / "build" / "nodes"))
    ap.add_argument("--seconds", type=int, default=6)
    ap.add_argument("--work", default="/tmp/fcs-thread-wakeups")
    ap.add_argument("--inner", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.inner:
        inner(Path(a.bin_dir), Path(a.work), a.seconds)
        return 0
    return run_isolated([sys.executable, __file__, "--inner", "--bin-dir", a.bin_dir, "--seconds", str(a.seconds),
                         "--work", a.work], timeout=180)


if __name__ == "__main__":
    sys.exit(main())
