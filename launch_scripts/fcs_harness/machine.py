"""What the machine did during a realtime flight: the control loop and the CPU steal.

A shared VM does not always keep a schedule: its hypervisor takes the CPUs away for
milliseconds at a time (steal). A control runs beside a flight: a bare 200 Hz sleep
loop at SCHED_FIFO 90, above every node's executor (80), with nothing else to do, so
that only the machine can make it late. A timing criterion that fails while the
control kept time is the node set's failure; one that fails while the control was
late too says nothing about the set.
"""
import json
import os
import subprocess
import sys
import time
from pathlib import Path

PERIOD_S = 0.005


def host_probe(seconds, out):
    """The control: a 200 Hz absolute-deadline sleep loop at SCHED_FIFO 90 (SCHED_OTHER when not
    permitted), doing nothing else; writes its lateness figures to out as JSON."""
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(90))
        sched = "SCHED_FIFO 90"
    except OSError:
        sched = "SCHED_OTHER (SCHED_FIFO not permitted)"
    n = int(seconds / PERIOD_S)
    late = []
    nxt = time.monotonic()
    for _ in range(n):
        nxt += PERIOD_S
        time.sleep(max(0.0, nxt - time.monotonic()))
        late.append(time.monotonic() - nxt)
    late.sort()
    Path(out).write_text(json.dumps({"n": n, "sched": sched, "p99_us": late[int(0.99 * (n - 1))] * 1e6,
                                     "max_us": late[-1] * 1e6,
                                     "missed": sum(1 for v in late if v > PERIOD_S)}))


def start_probe(seconds, out):
    """Runs host_probe(seconds, out) in a process of its own; wait() it, then read_probe(out)."""
    return subprocess.Popen([sys.executable, __file__, str(seconds), str(out)])


def read_probe(out):
    return json.loads(Path(out).read_text())


def describe_probe(h):
    return (f"control loop ({h['sched']}): {h['missed']} of {h['n']} deadlines missed by more than a period, "
            f"p99 {h['p99_us']:.0f} us, max {h['max_us']:.0f} us")


def cpu_ticks():
    """(steal, idle + iowait, total) CPU ticks of the machine, from /proc/stat."""
    f = [int(x) for x in Path("/proc/stat").read_text().split("\n")[0].split()[1:]]
    return f[7], f[3] + f[4], sum(f)


if __name__ == "__main__":
    host_probe(float(sys.argv[1]), sys.argv[2])
