#!/usr/bin/env python3
"""Cost per step as the node set grows: N independent vehicles on one machine,
each a full realtime node set (the five nodes) on its own DDS domain
(domain base + i), for each N in a list. Per N it reports the per-vehicle plant
step rate, the plant's wake-up lateness and deadline misses (the executor's
overruns), the chain latency, the CPU time per vehicle-step, and whether every
vehicle holds 200 Hz; then the largest N that does. Beside each N, in the same
run: a bare clock_nanosleep loop (bench/bare_sleep_loop.cpp, SCHED_FIFO 80 as the
executors) runs while the N sets step, and its misses (wake-ups a period or more
late) are the machine's; then the exchange floor (bench/exchange_floor.cpp) runs N
bare exchanges paced at 200 Hz, whose CPU per vehicle-step is the floor of the
set's; the hypervisor's steal (/proc/stat) is reported per N. Everything runs in
one private network namespace when root, every process is ended by PID, and each
N is bounded in time.

    python3 bench/scale_bench.py [--build build] [--n 1 2 4 8 16 24] [--seconds 10] [--domain-base 60]
                                 [--no-floor] [--json FILE] [--keep DIR]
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
from fcs_harness.machine import cpu_ticks  # noqa: E402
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
# The plant's --duration counts from its start, its start gate's wait (discovery, READY
# from every node) included, which grows with the processes on the machine. So each plant
# is stopped by SIGTERM (a realtime node's normal end) --seconds after its step 0, and its
# --duration is only a bound, with this much room for the start per vehicle.
START_S = 5.0
START_S_PER_VEHICLE = 1.0
SLACK_S = 60.0           # per N: at most duration + this, then whatever still runs is killed
POLL_S = 0.2             # CPU sampling and end-of-plant polling period
MAX_DOMAIN = 232         # the nodes' --domain range
CLK_TCK = os.sysconf("SC_CLK_TCK")
PERIOD_US = 1e6 / RATE_HZ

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
    """CPU time seen for each started process over the run, keyed by PID and checked
    against its start time, so a reused PID is never counted: the last value (the
    whole life) and a timeline of (wall time, ticks), from which the CPU over a
    vehicle's stepping window is interpolated (ticks are 1/CLK_TCK s, samples POLL_S
    apart: a few ms per process and window)."""

    def __init__(self):
        self.start, self.ticks, self.timeline = {}, {}, {}

    def add(self, proc):
        stat = proc_stat(proc.pid)
        if stat:
            self.start[proc.pid], self.ticks[proc.pid] = stat
            self.timeline[proc.pid] = [(time.time(), stat[1])]

    def sample(self, proc):
        stat = proc_stat(proc.pid)
        if stat and stat[0] == self.start.get(proc.pid):
            self.ticks[proc.pid] = stat[1]
            self.timeline[proc.pid].append((time.time(), stat[1]))

    def seconds(self, pids=None):
        return sum(t for p, t in self.ticks.items() if pids is None or p in pids) / CLK_TCK

    def window_seconds(self, pids, t0, t1):
        """CPU seconds of these processes between wall times t0 and t1 (linear between samples)."""
        def at(line, t):
            if t <= line[0][0]:
                return line[0][1]
            for (ta, va), (tb, vb) in zip(line, line[1:]):
                if t <= tb:
                    return va + (vb - va) * (t - ta) / (tb - ta) if tb > ta else vb
            return line[-1][1]
        return sum(at(self.timeline[p], t1) - at(self.timeline[p], t0) for p in pids if p in self.timeline) / CLK_TCK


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
    v = {"steps": steps, "sched": sched, "run_s": None, "rate_hz": None, "ready": ready, "end": end}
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


def log_tail(ns, name, lines=3):
    """The last lines of a node's log, for an error message that outlives the run directory."""
    try:
        tail = (ns.run_dir / f"{name}.log").read_text(errors="replace").strip().splitlines()[-lines:]
    except FileNotFoundError:
        return "(no log)"
    return " | ".join(tail) if tail else "(empty)"


def plant_duration(n, seconds):
    return seconds + START_S + START_S_PER_VEHICLE * n


def start_vehicle(ns, duration, ledger):
    for name in OTHERS:
        ledger.add(ns.start(name, "--mode", "realtime", "--duration", str(duration + OTHERS_MARGIN_S)))
    ledger.add(ns.start(PLANT, "--mode", "realtime", "--duration", str(duration), "--expect", *OTHERS))


def plant_ready(ns):
    """Wall time of the plant's "node set ready" line, None before it is in its log."""
    try:
        text = (ns.run_dir / f"{PLANT}.log").read_text()
    except FileNotFoundError:
        return None
    at = text.find("node set ready")
    return stamp_s(text[text.rfind("\n", 0, at) + 1:at]) if at >= 0 else None


def bare_misses(samples_file, t_start, t0, t1):
    """Misses (wake-ups >= one period late) of the bare loop that started at wall time
    t_start, among its wake-ups between t0 and t1, and how many wake-ups that was."""
    try:
        late = [float(x) for x in Path(samples_file).read_text().split()]
    except FileNotFoundError:
        return None, 0
    i0 = max(0, int((t0 - t_start) * RATE_HZ))
    i1 = min(len(late), int((t1 - t_start) * RATE_HZ))
    window = late[i0:i1]
    return sum(1 for v in window if v >= PERIOD_US), len(window)


def run_n(bin_dir, bench_dir, work, n, seconds, domain_base):
    """One N: the vehicles' plant figures, the CPU ledger of all 5N processes with each
    vehicle's PIDs, the wall time, the bare loop's misses and what went wrong."""
    ledger = CpuLedger()
    errors = []
    duration = plant_duration(n, seconds)
    bare_file = work / f"n{n}" / "bare_loop.lateness_us.txt"
    with contextlib.ExitStack() as stack:
        sets = [stack.enter_context(NodeProcesses(bin_dir, work / f"n{n}" / f"vehicle_{i}", domain_base + i,
                                            mode="realtime")) for i in range(n)]
        t0 = time.monotonic()
        end = t0 + duration + OTHERS_MARGIN_S + SLACK_S
        for ns in sets:
            start_vehicle(ns, duration, ledger)
        procs = [p for ns in sets for p in ns.procs.values()]
        # The bare loop runs from the first plant's step 0 until every plant is done.
        bare, bare_t = None, None
        ready, stopped, released = {}, set(), set()
        while time.monotonic() < end and any(p.returncode is None for p in procs):
            for p in procs:
                if p.returncode is None:
                    ledger.sample(p)  # before poll(): an exited process is still readable as a zombie
                    p.poll()
            now = time.time()
            for i, ns in enumerate(sets):
                if i not in ready and (t := plant_ready(ns)) is not None:
                    ready[i] = t
                if i in ready and i not in stopped and now >= ready[i] + seconds:
                    stopped.add(i)
                    if ns.procs[PLANT].returncode is None:
                        ns.procs[PLANT].send_signal(signal.SIGTERM)  # its steps are done
            if bare is None and ready:
                bare_t = time.time()
                bare = subprocess.Popen([str(bench_dir / "fcs_bare_sleep_loop"), f"{duration:.2f}", "fifo",
                                         str(bare_file)], stdout=subprocess.DEVNULL)
                procs.append(bare)
            if bare is not None and len(released) == n and bare.returncode is None:
                bare.send_signal(signal.SIGTERM)  # it writes what it measured and ends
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
            errors.append(f"{len(late)} processes still running {duration + OTHERS_MARGIN_S + SLACK_S:.0f} s "
                          "after the start: killed")
            for p in late:
                p.kill()
        for ns in sets:
            ns.stop_all()  # reaps the killed ones; a no-op when everything ended by itself
        if bare is not None and bare.poll() is None:
            bare.kill()  # (only past the slack: it was counted as late above)
            bare.wait()
        wall = time.monotonic() - t0
    vehicles = []
    for i, ns in enumerate(sets):
        for name, p in ns.procs.items():
            if p.returncode != 0:
                errors.append(f"vehicle {i}: {name} exited {p.returncode}; its log ends: {log_tail(ns, name)}")
        v = parse_plant(ns.log(PLANT))
        v["pids"] = {p.pid for p in ns.procs.values()}
        if v["ready"] is not None and v["end"] is not None:
            v["cpu_window_s"] = ledger.window_seconds(v["pids"], v["ready"], v["end"])
        vehicles.append(v)
        for key in ("rate_hz", "late_p99", "chain_p99"):
            if vehicles[-1].get(key) is None:
                errors.append(f"vehicle {i}: no {key} in {ns.run_dir / (PLANT + '.log')}")
    bare_row = {"misses": None, "wakeups": 0}
    spans = [(v["ready"], v["end"]) for v in vehicles if v["ready"] is not None and v["end"] is not None]
    if bare is None or not spans:
        errors.append("the bare loop did not run (no plant reached step 0)")
    else:
        # Over the time any vehicle stepped: the same stretch of the machine's life.
        bare_row["misses"], bare_row["wakeups"] = bare_misses(bare_file, bare_t, min(a for a, _ in spans),
                                                              max(b for _, b in spans))
        if bare.returncode != 0:
            errors.append(f"the bare loop exited {bare.returncode}")
    return vehicles, ledger, wall, errors, bare_row


def run_floor(bench_dir, work, n, seconds, domain_base):
    """The exchange floor of N vehicles, paced at 200 Hz for --seconds; its JSON, or an error."""
    out = work / f"n{n}" / "exchange_floor.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    timeout = 60 + seconds + 2 * n
    with open(out, "w") as f, open(work / f"n{n}" / "exchange_floor.log", "w") as log:
        r = subprocess.run([str(bench_dir / "fcs_exchange_floor"), "--mode", "realtime", "--seconds", str(seconds),
                            "--vehicles", str(n), "--domain", str(domain_base), "--timeout", str(timeout), "--json"],
                           stdout=f, stderr=log, timeout=timeout + 30)
    try:
        floor = json.loads(out.read_text())
    except json.JSONDecodeError:
        return None, f"the exchange floor wrote no result (exit {r.returncode}, log {out.parent / 'exchange_floor.log'})"
    if r.returncode != 0 or not floor.get("ok"):
        lines = (out.parent / "exchange_floor.log").read_text(errors="replace").strip().splitlines()
        return floor, f"the exchange floor failed (exit {r.returncode}); its stderr ends: {' | '.join(lines[-3:])}"
    return floor, None


def median(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def extreme(f, xs):
    xs = [x for x in xs if x is not None]
    return f(xs) if xs else None


def summarize(n, vehicles, ledger, wall, errors, cpus, bare, steal_percent, floor):
    def col(key):
        return [v.get(key) for v in vehicles]

    steps = sum(v["steps"] or 0 for v in vehicles)
    rates = col("rate_hz")
    cpu_s = ledger.seconds()
    windows = [v for v in vehicles if v.get("cpu_window_s") is not None and v["run_s"]]
    window_steps = sum(v["steps"] for v in windows)  # (a plant's steps span its ready -> end)
    cpu_window = sum(v["cpu_window_s"] for v in windows)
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
        # Whole lives of the 5N processes (start-up and teardown included) per step ...
        "cpu_us_per_vehicle_step": cpu_s / steps * 1e6 if steps else None,
        # ... and over each vehicle's stepping window only (ready -> end of its plant).
        "cpu_us_per_vehicle_step_window": cpu_window / window_steps * 1e6 if window_steps else None,
        # Share of the machine the 5N processes used over the whole N run (start-up included).
        "cpu_load": cpu_s / (wall * cpus),
        "wall_s": wall,
        "steal_percent": steal_percent,
        "bare_loop_misses": bare["misses"],
        "bare_loop_wakeups": bare["wakeups"],
        "sched": sorted({v["sched"] for v in vehicles}),
        "errors": errors,
    }
    if floor:
        row["floor_cpu_us_per_vehicle_step"] = floor.get("cpu_us_per_step")
        row["floor_cpu_total_us_per_vehicle_step"] = floor.get("cpu_total_us_per_step")
        row["floor_misses"] = floor.get("misses")
        row["floor_ok"] = floor.get("ok")
        w, f = row["cpu_us_per_vehicle_step_window"], row["floor_cpu_us_per_vehicle_step"]
        row["cpu_ratio_to_floor"] = w / f if w and f else None
    row["holds"] = (not errors and all(r is not None and abs(r - RATE_HZ) <= RATE_TOL * RATE_HZ for r in rates)
                    and row["lateness_p99_us_max"] is not None and row["lateness_p99_us_max"] < LATENESS_LIMIT_US)
    return row


def fmt(x, spec):
    return "-" if x is None else format(x, spec)


def print_table(rows, cpus, seconds):
    print(f"\nscale: N vehicles x 5 realtime nodes, about {seconds:g} s of steps each, on {cpus} CPUs "
          f"(lateness/chain in us; 'holds': every plant within 1 % of 200 Hz and worst p99 lateness < 5 ms; "
          f"misses: the plants' overruns; bare: the bare loop's wake-ups >= 5 ms late while the sets stepped; "
          f"CPU window: over the stepping, floor: the exchange floor's at the same N)")
    head = ("N", "run s", "rate min..max Hz", "late p50", "p99 med", "p99 worst", "max", "misses", "bare misses",
            "chain p50", "p99 worst", "CPU us/veh-step", "window", "floor", "ratio", "floor misses", "CPU load",
            "steal", "holds")
    table = [head] + [(
        str(r["n"]), fmt(r["run_s_min"], ".2f"), f"{fmt(r['rate_hz_min'], '.2f')}..{fmt(r['rate_hz_max'], '.2f')}",
        fmt(r["lateness_p50_us_median"], ".1f"), fmt(r["lateness_p99_us_median"], ".1f"),
        fmt(r["lateness_p99_us_max"], ".1f"), fmt(r["lateness_max_us_max"], ".1f"), str(r["overruns_total"]),
        f"{fmt(r['bare_loop_misses'], 'd')}/{r['bare_loop_wakeups']}",
        fmt(r["chain_p50_us_median"], ".1f"), fmt(r["chain_p99_us_max"], ".1f"),
        fmt(r["cpu_us_per_vehicle_step"], ".1f"), fmt(r["cpu_us_per_vehicle_step_window"], ".1f"),
        fmt(r.get("floor_cpu_us_per_vehicle_step"), ".1f"), fmt(r.get("cpu_ratio_to_floor"), ".2f"),
        fmt(r.get("floor_misses"), "d"), f"{r['cpu_load'] * 100:.0f} %", f"{r['steal_percent']:.0f} %",
        "yes" if r["holds"] else "no") for r in rows]
    widths = [max(len(line[i]) for line in table) for i in range(len(head))]
    for line in table:
        print("  ".join(c.rjust(w) for c, w in zip(line, widths)))
    for r in rows:
        for e in r["errors"]:
            print(f"N={r['n']}: {e}")
        print(f"N={r['n']}: plant scheduling: {'; '.join(r['sched'])}")


def inner(bin_dir, bench_dir, work, ns_list, seconds, domain_base, json_path, with_floor):
    # A SIGTERM to this process unwinds the NodeProcesses, which stop their nodes by PID.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(128 + signal.SIGTERM))
    t_start = time.monotonic()
    cpus = os.cpu_count()
    load = os.getloadavg()
    before = fcs_pids() - {os.getpid(), os.getppid()}  # a --keep path may hold "fcs_" too
    if before:
        print(f"note: {len(before)} processes matching 'pgrep -f fcs_' (not started here) are running; "
              "they share the CPUs")
    print(f"load average at the start: {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}", flush=True)
    rows, started = [], {}
    for n in ns_list:
        steal0, _, total0 = cpu_ticks()
        vehicles, ledger, wall, errors, bare = run_n(bin_dir, bench_dir, work, n, seconds, domain_base)
        steal1, _, total1 = cpu_ticks()
        started.update(ledger.start)
        floor = None
        if with_floor:
            floor, err = run_floor(bench_dir, work, n, seconds, domain_base)
            if err:
                errors.append(err)
        steal = 100.0 * (steal1 - steal0) / max(total1 - total0, 1)
        rows.append(summarize(n, vehicles, ledger, wall, errors, cpus, bare, steal, floor))
        print(f"N={n}: done in {wall:.1f} s (steal {steal:.0f} %)", flush=True)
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
                                               "load_average": load, "rows": rows, "largest_n_holding": largest},
                                              indent=2) + "\n")
    # What went wrong at an N is that N's result (it does not hold), not a failure of the bench;
    # a process left behind is.
    return 1 if left else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build", default=str(REPO / "build"), help="build directory (binaries in BUILD/nodes)")
    ap.add_argument("--n", type=int, nargs="+", default=[1, 2, 4, 8, 16, 24], help="vehicle counts")
    ap.add_argument("--seconds", type=float, default=10.0, help="realtime steps per N [s] (about)")
    ap.add_argument("--no-floor", action="store_true", help="skip the exchange floor at each N")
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
    bin_dir, bench_dir = Path(a.build).resolve() / "nodes", Path(a.build).resolve() / "bench"
    needed = [bin_dir / name for name in BINARIES] + [bench_dir / "fcs_bare_sleep_loop"]
    needed += [] if a.no_floor else [bench_dir / "fcs_exchange_floor"]
    for exe in needed:
        if not os.access(exe, os.X_OK):
            print(f"scale_bench: missing binary: {exe} (build the project, or pass --build DIR)", file=sys.stderr)
            return 2
    json_path = str(Path(a.json).resolve()) if a.json else None
    if a.inner:
        return inner(bin_dir, bench_dir, Path(a.inner), a.n, a.seconds, a.domain_base, json_path, not a.no_floor)
    if not can_isolate():
        print("note: no private network namespace (needs root and ip): relying on the local-only default profile")
    if a.keep:
        work = Path(a.keep).resolve()
        work.mkdir(parents=True, exist_ok=True)
    else:
        work = Path(tempfile.mkdtemp(prefix="scale_bench_"))
    argv = [sys.executable, str(Path(__file__).resolve()), "--build", str(Path(a.build).resolve()),
            "--n", *map(str, a.n), "--seconds", str(a.seconds), "--domain-base", str(a.domain_base),
            "--inner", str(work)] + (["--json", json_path] if json_path else []) + (["--no-floor"] if a.no_floor else [])
    try:
        # A backstop only: the inner run bounds every N itself, and every node has --duration.
        return run_isolated(argv, timeout=sum(2 * plant_duration(n, a.seconds) + OTHERS_MARGIN_S + SLACK_S + 60 + 2 * n
                                              for n in a.n) + 60)
    finally:
        if not a.keep:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
