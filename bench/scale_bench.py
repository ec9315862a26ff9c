#!/usr/bin/env python3
"""Cost per step as the node set grows: N independent vehicles on one machine,
each a full realtime node set (the five nodes) on its own DDS domain
(domain base + i), for each N in a list. Per N it reports the per-vehicle plant
step rate, the plant's wake-up lateness and overruns, the chain latency, the
CPU time per vehicle-step, and whether every vehicle holds 200 Hz; then the
largest N that does. Everything runs in one private network namespace when
root.

    python3 bench/scale_bench.py [--build build] [--n 1 2 4 8] [--seconds 10] [--domain-base 60]
                                 [--json FILE] [--keep DIR]
"""
import argparse
import contextlib
import datetime
import json
import os
import re
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "launch_scripts"))
from fcs_harness.netns import can_isolate, run_isolated  # noqa: E402
from fcs_harness.nodes import NODES, NodeProcesses  # noqa: E402

PLANT = "fcs_plant_node"
OTHERS = [f"fcs_{n}_node" for n in NODES]
BINARIES = [PLANT] + OTHERS
RATE_HZ = 200.0
RATE_TOL = 0.01          # "holds": every plant within 1 % of 200 Hz ...
LATENESS_LIMIT_US = 5000.0  # ... and the worst p99 wake-up lateness below one period
# The other nodes run longer than their plant, so that one started a little
# before it (40 processes start on a loaded machine) still serves its last
# steps; they are stopped by PID as soon as their plant has ended.
OTHERS_MARGIN_S = 4.0
SLACK_S = 60.0           # per N: at most seconds + this, then whatever still runs is killed
POLL_S = 0.2             # CPU sampling and end-of-plant polling period
MAX_DOMAIN = 232         # the nodes' --domain range
CLK_TCK = os.sysconf("SC_CLK_TCK")

STAMP = re.compile(r"^\[(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d+)\]")
STEPS = re.compile(r"stopping after (\d+) steps")
# The plant's end-of-run line: "wake-up lateness (timer): p50 ...".
LATENESS = re.compile(r"wake-up lateness \(timer\): p50 ([\d.]+) us, p99 ([\d.]+) us, max ([\d.]+) us "
                      r"\(n \d+[^)]*\); overruns (\d+)")
CHAIN = re.compile(r"chain latency sensor sample -> command at the plant: p50 ([\d.]+) us, p99 ([\d.]+) us, "
                   r"max ([\d.]+) us")


def proc_stat(pid):
    """(start time, utime + stime) in clock ticks, or None once the PID is gone.

    A zombie (exited, not yet reaped by us) still reports its final CPU time,
    so a read just before poll() reaps it sees the whole run."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except (FileNotFoundError, ProcessLookupError):
        return None
    fields = text[text.rindex(")") + 2:].split()  # the command name may hold spaces
    return int(fields[19]), int(fields[11]) + int(fields[12])  # starttime, utime + stime


class CpuLedger:
    """Last CPU time seen for each started process, keyed by PID and checked
    against its start time, so a reused PID is never counted."""

    def __init__(self):
        self.start, self.ticks = {}, {}

    def add(self, proc):
        stat = proc_stat(proc.pid)
        if stat:
            self.start[proc.pid], self.ticks[proc.pid] = stat

    def sample(self, proc):
        stat = proc_stat(proc.pid)
        if stat and stat[0] == self.start.get(proc.pid):
            self.ticks[proc.pid] = stat[1]

    def seconds(self):
        return sum(self.ticks.values()) / CLK_TCK


def still_ours(pids, starts):
    """Those of pids that are still processes this bench started (same PID and start time)."""
    return sorted(p for p in pids if p in starts and (proc_stat(p) or (None,))[0] == starts[p])


def fcs_pids():
    out = subprocess.run(["pgrep", "-f", "fcs_"], capture_output=True, text=True).stdout
    return {int(x) for x in out.split()}


def stamp_s(line):
    m = STAMP.match(line)
    return datetime.datetime.strptime(m.group(1), "%Y-%m-%d %H:%M:%S.%f").timestamp() if m else None


def parse_plant(log):
    """The plant's figures from its log; missing ones are None."""
    lines = log.splitlines()
    ready = next((stamp_s(l) for l in lines if "node set ready" in l), None)
    end = next((stamp_s(l) for l in lines if "wake-up lateness" in l), None)
    steps = next((int(m.group(1)) for m in map(STEPS.search, lines) if m), None)
    late = next((m for m in map(LATENESS.search, lines) if m), None)
    chain = next((m for m in map(CHAIN.search, lines) if m), None)
    sched = next((l.split("] ")[-1] for l in lines if "SCHED_" in l), "(no scheduling line)")
    v = {"steps": steps, "sched": sched, "run_s": None, "rate_hz": None}
    # Rate over the stepping span only, "node set ready: step 0" to the end of the
    # executor: the start gate's wait (discovery, READY from every node) is part
    # of --duration but steps nothing. Step k is published at deadline k, and the
    # executor ends at deadline K, so the span is K periods.
    if ready is not None and end is not None and steps and end > ready:
        v["run_s"] = end - ready
        v["rate_hz"] = steps / v["run_s"]
    if late:
        v.update(late_p50=float(late[1]), late_p99=float(late[2]), late_max=float(late[3]), overruns=int(late[4]))
    if chain:
        v.update(chain_p50=float(chain[1]), chain_p99=float(chain[2]), chain_max=float(chain[3]))
    return v


def start_vehicle(ns, seconds, ledger):
    for name in OTHERS:
        ledger.add(ns.start(name, "--mode", "realtime", "--duration", str(seconds + OTHERS_MARGIN_S)))
    ledger.add(ns.start(PLANT, "--mode", "realtime", "--duration", str(seconds), "--expect", *OTHERS))


def run_n(bin_dir, work, n, seconds, domain_base):
    """One N: the vehicles' plant figures, the CPU ledger of all 5N processes,
    the wall time and what went wrong."""
    ledger = CpuLedger()
    errors = []
    with contextlib.ExitStack() as stack:
        sets = [stack.enter_context(NodeProcesses(bin_dir, work / f"n{n}" / f"vehicle_{i}", domain_base + i,
                                            mode="realtime")) for i in range(n)]
        t0 = time.monotonic()
        end = t0 + seconds + SLACK_S
        for ns in sets:
            start_vehicle(ns, seconds, ledger)
        procs = [p for ns in sets for p in ns.procs.values()]
        released = set()
        while time.monotonic() < end and any(p.returncode is None for p in procs):
            for p in procs:
                if p.returncode is None:
                    ledger.sample(p)  # before poll(): an exited process is still readable as a zombie
                    p.poll()
            for i, ns in enumerate(sets):
                if i not in released and ns.procs[PLANT].returncode is not None:
                    # The vehicle's run is over: stop its other nodes now, by PID, so the
                    # CPU counted is that of the run, not of idle watchdog wake-ups after it.
                    for p in ns.procs.values():
                        if p.returncode is None:
                            p.send_signal(signal.SIGTERM)
                    released.add(i)
            time.sleep(POLL_S)
        late = [p for p in procs if p.returncode is None]
        if late:
            errors.append(f"{len(late)} processes still running {seconds + SLACK_S:.0f} s after the start: killed")
            for p in late:
                p.kill()
        for ns in sets:
            ns.stop_all()  # reaps the killed ones; a no-op when everything ended by itself
        wall = time.monotonic() - t0
    vehicles = []
    for i, ns in enumerate(sets):
        for name, p in ns.procs.items():
            if p.returncode != 0:
                errors.append(f"vehicle {i}: {name} exited {p.returncode} (log {ns.run_dir / (name + '.log')})")
        vehicles.append(parse_plant(ns.log(PLANT)))
        for key in ("rate_hz", "late_p99", "chain_p99"):
            if vehicles[-1].get(key) is None:
                errors.append(f"vehicle {i}: no {key} in {ns.run_dir / (PLANT + '.log')}")
    return vehicles, ledger, wall, errors


def median(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def extreme(f, xs):
    xs = [x for x in xs if x is not None]
    return f(xs) if xs else None


def summarize(n, vehicles, cpu_s, wall, errors, cpus):
    def col(key):
        return [v.get(key) for v in vehicles]

    steps = sum(v["steps"] or 0 for v in vehicles)
    rates = col("rate_hz")
    row = {
        "n": n,
        "run_s_min": extreme(min, col("run_s")),
        "plant_steps_total": steps,
        "rate_hz_min": extreme(min, rates),
        "rate_hz_max": extreme(max, rates),
        "lateness_p50_us_median": median(col("late_p50")),
        "lateness_p99_us_median": median(col("late_p99")),
        "lateness_p99_us_max": extreme(max, col("late_p99")),
        "lateness_max_us_max": extreme(max, col("late_max")),
        "overruns_total": sum(v.get("overruns") or 0 for v in vehicles),
        "chain_p50_us_median": median(col("chain_p50")),
        "chain_p99_us_median": median(col("chain_p99")),
        "chain_p99_us_max": extreme(max, col("chain_p99")),
        "cpu_s_total": cpu_s,
        "cpu_us_per_vehicle_step": cpu_s / steps * 1e6 if steps else None,
        # Share of the machine the 5N processes used over the whole N run (start-up included).
        "cpu_load": cpu_s / (wall * cpus),
        "wall_s": wall,
        "sched": sorted({v["sched"] for v in vehicles}),
        "errors": errors,
    }
    row["holds"] = (not errors and all(r is not None and abs(r - RATE_HZ) <= RATE_TOL * RATE_HZ for r in rates)
                    and row["lateness_p99_us_max"] is not None and row["lateness_p99_us_max"] < LATENESS_LIMIT_US)
    return row


def fmt(x, spec):
    return "-" if x is None else format(x, spec)


def print_table(rows, cpus, seconds):
    print(f"\nscale: N vehicles x 5 realtime nodes, {seconds:g} s each, on {cpus} CPUs "
          f"(lateness/chain in us; 'holds': every plant within 1 % of 200 Hz and worst p99 lateness < 5 ms)")
    head = ("N", "run s", "rate min..max Hz", "late p50", "p99 med", "p99 worst", "max", "overruns",
            "chain p50", "p99 med", "p99 worst", "CPU us/veh-step", "CPU load", "holds")
    table = [head] + [(
        str(r["n"]), fmt(r["run_s_min"], ".2f"), f"{fmt(r['rate_hz_min'], '.2f')}..{fmt(r['rate_hz_max'], '.2f')}",
        fmt(r["lateness_p50_us_median"], ".1f"), fmt(r["lateness_p99_us_median"], ".1f"),
        fmt(r["lateness_p99_us_max"], ".1f"), fmt(r["lateness_max_us_max"], ".1f"), str(r["overruns_total"]),
        fmt(r["chain_p50_us_median"], ".1f"), fmt(r["chain_p99_us_median"], ".1f"),
        fmt(r["chain_p99_us_max"], ".1f"), fmt(r["cpu_us_per_vehicle_step"], ".1f"),
        f"{r['cpu_load'] * 100:.0f} %", "yes" if r["holds"] else "no") for r in rows]
    widths = [max(len(line[i]) for line in table) for i in range(len(head))]
    for line in table:
        print("  ".join(c.rjust(w) for c, w in zip(line, widths)))
    for r in rows:
        for e in r["errors"]:
            print(f"N={r['n']}: {e}")
        print(f"N={r['n']}: plant scheduling: {'; '.join(r['sched'])}")


def inner(bin_dir, work, ns_list, seconds, domain_base, json_path):
    # A SIGTERM to this process unwinds the NodeProcesses, which stop their nodes by PID.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(128 + signal.SIGTERM))
    t_start = time.monotonic()
    cpus = os.cpu_count()
    before = fcs_pids() - {os.getpid(), os.getppid()}  # a --keep path may hold "fcs_" too
    if before:
        print(f"note: {len(before)} processes matching 'pgrep -f fcs_' (not started here) are running; "
              "they share the CPUs")
    rows, started = [], {}
    for n in ns_list:
        vehicles, ledger, wall, errors = run_n(bin_dir, work, n, seconds, domain_base)
        started.update(ledger.start)
        rows.append(summarize(n, vehicles, ledger.seconds(), wall, errors, cpus))
        print(f"N={n}: done in {wall:.1f} s", flush=True)
    left = still_ours(fcs_pids(), started)
    holding = [r["n"] for r in rows if r["holds"]]
    largest = max(holding) if holding else None
    print_table(rows, cpus, seconds)
    print(f"largest N holding 200 Hz: {largest if largest is not None else 'none'}")
    # Near the limit a smaller N can miss by a hair while a larger one passes: say so.
    missed = [r["n"] for r in rows if largest is not None and r["n"] < largest and not r["holds"]]
    if missed:
        print(f"note: smaller N that did not hold: {' '.join(map(str, missed))}")
    print(f"processes left behind: {left if left else 'none'} (pgrep -f fcs_, only the {len(started)} started here)")
    print(f"whole run: {time.monotonic() - t_start:.1f} s")
    if json_path:
        Path(json_path).write_text(json.dumps({"cpus": cpus, "seconds": seconds, "domain_base": domain_base,
                                               "rows": rows, "largest_n_holding": largest}, indent=2) + "\n")
    return 1 if left or any(r["errors"] for r in rows) else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build", default=str(REPO / "build"), help="build directory (binaries in BUILD/nodes)")
    ap.add_argument("--n", type=int, nargs="+", default=[1, 2, 4, 8], help="vehicle counts")
    ap.add_argument("--seconds", type=float, default=10.0, help="realtime run per N [s]")
    ap.add_argument("--domain-base", type=int, default=60, help="vehicle i uses DDS domain base + i")
    ap.add_argument("--json", default=None, help="also write the results here")
    ap.add_argument("--keep", default=None, help="keep the node logs in this directory")
    ap.add_argument("--inner", default=None, help=argparse.SUPPRESS)
    a = ap.parse_args()
    if min(a.n) < 1:
        ap.error("--n: every count must be at least 1")
    if a.seconds <= 0:
        ap.error("--seconds must be positive")
    if a.domain_base < 0 or a.domain_base + max(a.n) - 1 > MAX_DOMAIN:
        ap.error(f"--domain-base {a.domain_base} with N up to {max(a.n)}: domains must lie in 0..{MAX_DOMAIN}")
    bin_dir = Path(a.build) / "nodes"
    for name in BINARIES:
        if not os.access(bin_dir / name, os.X_OK):
            print(f"scale_bench: missing binary: {bin_dir / name} (build the project, or pass --build DIR)",
                  file=sys.stderr)
            return 2
    json_path = str(Path(a.json).resolve()) if a.json else None
    if a.inner:
        return inner(bin_dir, Path(a.inner), a.n, a.seconds, a.domain_base, json_path)
    if not can_isolate():
        print("note: no private network namespace (needs root and ip): relying on the local-only default profile")
    if a.keep:
        work = Path(a.keep).resolve()
        work.mkdir(parents=True, exist_ok=True)
    else:
        work = Path(tempfile.mkdtemp(prefix="scale_bench_"))
    argv = [sys.executable, str(Path(__file__).resolve()), "--build", str(Path(a.build).resolve()),
            "--n", *map(str, a.n), "--seconds", str(a.seconds), "--domain-base", str(a.domain_base),
            "--inner", str(work)] + (["--json", json_path] if json_path else [])
    try:
        # A backstop only: the inner run bounds every N itself, and every node has --duration.
        return run_isolated(argv, timeout=len(a.n) * (a.seconds + SLACK_S + 15) + 60)
    finally:
        if not a.keep:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
