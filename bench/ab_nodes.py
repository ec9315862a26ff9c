#!/usr/bin/env python3
"""Same-run A/B of two builds of the node set: the figures issue 16 judges a change by,
A and B alternated (A B B A ...) so that the machine's drift falls on both alike.

    python3 bench/ab_nodes.py --a DIR_A --b DIR_B [--bench build/bench] [--rounds 3]
                              [--what lockstep realtime] [--seconds 20] [--out DIR] [--perf DIR]

DIR_A and DIR_B hold the fcs_*_node executables (a copy of build/nodes); a profiles.xml
there is passed as --profiles-file (a side's own QoS), else the nodes find their config
as usual. Per run:
  lockstep: the 60 s paper scenario; wall time from "node set ready" to the plant's end, and
            the CPU time of the five processes over the same span (utime + stime, from
            /proc at "node set ready" to their exit) per step;
  realtime: --seconds of 200 Hz flight (SCHED_FIFO), a bare clock_nanosleep loop alongside;
            CPU per vehicle-step, the chain sensor -> command p99 and the plant's timer
            lateness p99 beside the bare loop's.
Every run also gives the machine's CPU steal and load average. Runs in a private network
namespace when root (as bench/perf_harness.py). Figures are reported, never asserted.
"""
import argparse
import json
import os
import re
import signal
import statistics
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "launch_scripts"))
from fcs_harness.machine import cpu_ticks  # noqa: E402
from fcs_harness.netns import run_isolated  # noqa: E402
from fcs_harness.nodes import NODES, NodeProcesses  # noqa: E402

PLANT = "fcs_plant_node"
OTHERS = [f"fcs_{n}_node" for n in NODES]
CLK_TCK = os.sysconf("SC_CLK_TCK")
STAMP = re.compile(r"\[\d{4}-\d\d-\d\d (\d\d:\d\d:\d\d\.\d+)\]")


def ticks(pid):
    """utime + stime of pid in clock ticks (None once it is gone)."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except (FileNotFoundError, ProcessLookupError):
        return None
    f = text[text.rindex(")") + 2:].split()
    return int(f[11]) + int(f[12])


def stamp_s(line):
    m = STAMP.search(line)
    return sum(float(x) * k for x, k in zip(m.group(1).split(":"), (3600, 60, 1))) if m else None


def pct(values, q):
    v = sorted(values)
    return v[min(len(v) - 1, int(q * (len(v) - 1)))] if v else float("nan")


def profile(procs, perf_dir, tag, seconds):
    """perf stat (software events: what a VM counts) and perf record (DWARF call graphs) of
    each node for `seconds`, started now; the perf processes, to be waited for."""
    perf_dir.mkdir(parents=True, exist_ok=True)
    out = []
    for name, p in procs.items():
        stem = perf_dir / f"{tag}.{name}"
        out.append(subprocess.Popen(["perf", "stat", "-e", "task-clock,context-switches,cpu-migrations,page-faults",
                                     "-p", str(p.pid), "-o", f"{stem}.stat", "--", "sleep", str(seconds)],
                                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        out.append(subprocess.Popen(["perf", "record", "-q", "-F", "499", "--call-graph", "dwarf,8192", "-p",
                                     str(p.pid), "-o", f"{stem}.data", "--", "sleep", str(seconds)],
                                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    return out


def fly(bin_dir, bench_dir, work, domain, what, seconds, perf_dir=None, tag=""):
    """One run; its figures (and, with perf_dir, each node's profile over 10 s of it)."""
    steal0, _, total0 = cpu_ticks()
    lat_dir = work / "latency"
    lat_dir.mkdir(parents=True, exist_ok=True)
    rt = what == "realtime"
    extra = ["--sched", "fifo", "--latency-dir", str(lat_dir)] if rt else []
    if (bin_dir / "profiles.xml").exists():  # a side's own QoS profiles, when it has them
        extra += ["--profiles-file", str(bin_dir / "profiles.xml")]
    bare = None
    with NodeProcesses(bin_dir, work, domain, mode=what) as ns:
        for n in NODES:
            ns.start_node(n, *(["--duration", str(seconds + 4)] if rt else []), *extra)
        if rt:
            bare = subprocess.Popen([str(bench_dir / "fcs_bare_sleep_loop"), str(seconds), "fifo",
                                     str(lat_dir / "bare_loop.txt")], stdout=subprocess.DEVNULL)
        ns.start_node("plant", *(["--duration", str(seconds)] if rt else []), "--expect", *OTHERS, *extra)
        procs = dict(ns.procs)
        at_ready = None
        perfs, t_ready_mono = [], 0.0
        last = {}
        deadline = time.monotonic() + (seconds + 90 if rt else 300)
        while time.monotonic() < deadline and any(p.poll() is None for p in procs.values()):
            for name, p in procs.items():
                t = ticks(p.pid)
                if t is not None:
                    last[name] = t
            if at_ready is None and "node set ready" in ns.log(PLANT):
                at_ready = dict(last)
                t_ready_mono = time.monotonic()
            if perf_dir and at_ready is not None and not perfs and time.monotonic() > t_ready_mono + (2 if rt else 0.2):
                perfs = profile({n: p for n, p in procs.items() if p.poll() is None}, perf_dir, tag, 10)
            if rt and procs[PLANT].poll() is not None:
                # The flight is over: stop the others now (by PID), so that their idle watchdog
                # wake-ups after it are not counted (bench/scale_bench.py does the same).
                for p in procs.values():
                    if p.poll() is None:
                        p.send_signal(signal.SIGTERM)
            time.sleep(0.05)
        rcs = {name: p.wait(timeout=60) for name, p in procs.items()}
        for p in perfs:
            p.wait(timeout=120)
    if bare:
        bare.wait(timeout=60)
    steal1, _, total1 = cpu_ticks()
    log = ns.log(PLANT)
    assert rcs[PLANT] == 0 and at_ready, f"{work}: plant exit {rcs[PLANT]}\n{log[-2000:]}"
    steps = int(re.search(r"stopping after (\d+) steps", log).group(1)) if re.search(r"stopping after (\d+) steps",
                                                                                      log) else None
    lines = log.splitlines()
    t_ready = next(stamp_s(l) for l in lines if "node set ready" in l)
    end_key = "wake-up lateness" if rt else "stopping after"
    t_end = next(stamp_s(l) for l in lines if end_key in l)
    cpu_s = sum(last[n] - at_ready.get(n, 0) for n in last) / CLK_TCK
    r = {"wall_s": t_end - t_ready, "steps": steps, "cpu_us_per_step": 1e6 * cpu_s / steps if steps else None,
         "steal_pct": 100.0 * (steal1 - steal0) / max(total1 - total0, 1), "load1": os.getloadavg()[0],
         "exit": rcs}
    if rt:
        read = lambda f: [float(x) for x in (lat_dir / f).read_text().split()] if (lat_dir / f).exists() else []  # noqa
        chain, late, bl = read(f"{PLANT}.chain_us.txt"), read(f"{PLANT}.lateness_us.txt"), read("bare_loop.txt")
        r.update(chain_p50_us=pct(chain, 0.5), chain_p99_us=pct(chain, 0.99), late_p99_us=pct(late, 0.99),
                 bare_p99_us=pct(bl, 0.99))
        r["late_ratio"] = r["late_p99_us"] / r["bare_p99_us"] if r["bare_p99_us"] else float("nan")
    else:
        r["speed_x"] = 60.0 / r["wall_s"]
    return r


def bare_hop_p50_us(bench_dir, work, domain, profiles):
    """One way, back to back: the floor of a lockstep hop (fcs_dds_pingpong, as perf_harness.py's)."""
    f = work / f"bare_hop_{domain}.txt"
    args = [str(bench_dir / "fcs_dds_pingpong"), "--samples", "5000", "--domain", str(domain), "--samples-out", str(f)]
    subprocess.run(args + (["--profiles-file", str(profiles)] if profiles else []), check=True,
                   capture_output=True, timeout=300)
    return pct([float(x) for x in f.read_text().split()], 0.5)


def inner(a):
    out = Path(a.out)
    results = {"A": [], "B": []}
    if a.floor:  # before and after the runs; with each side's profiles when it has its own
        results["floor"] = [{side: bare_hop_p50_us(Path(a.bench), out, a.domain + 5,
                                                   p if (p := Path(d) / "profiles.xml").exists() else None)
                             for side, d in (("A", a.a), ("B", a.b))}]
    order = []
    for i in range(a.rounds):
        order += ["A", "B"] if i % 2 == 0 else ["B", "A"]
    domain = a.domain
    for what in a.what:
        for j, side in enumerate(order):
            bin_dir = Path(a.a if side == "A" else a.b)
            print(f"{what} run {j + 1}/{len(order)}: {side} ({bin_dir})", flush=True)
            perf_dir = Path(a.perf) if a.perf and j < 2 else None  # the first A and B runs
            r = fly(bin_dir, Path(a.bench), out / f"{what}_{j}_{side}", domain + j % 2, what, a.seconds, perf_dir,
                    f"{what}_{side}")
            r["what"] = what
            results[side].append(r)
            print("  " + json.dumps({k: (round(v, 2) if isinstance(v, float) else v) for k, v in r.items()
                                      if k != "exit"}), flush=True)
    if a.floor:
        results["floor"].append({side: bare_hop_p50_us(Path(a.bench), out, a.domain + 5,
                                                       p if (p := Path(d) / "profiles.xml").exists() else None)
                                 for side, d in (("A", a.a), ("B", a.b))})
    (out / "ab.json").write_text(json.dumps(results, indent=1))


def report(results):
    if "floor" in results:
        for side in "AB":
            hops = [f[side] for f in results["floor"]]
            floor_x = 60.0 / (12000 * 4 * statistics.median(hops) * 1e-6)
            speeds = [r["speed_x"] for r in results[side] if r["what"] == "lockstep"]
            ratio = f", lockstep / floor {statistics.median(speeds) / floor_x:.2f}x" if speeds else ""
            print(f"{side}: bare back-to-back hop p50 {' / '.join(f'{h:.1f}' for h in hops)} us: 4 hops per step "
                  f"allow {floor_x:.1f}x{ratio}")
    keys = {"lockstep": ["speed_x", "wall_s", "cpu_us_per_step", "steal_pct", "load1"],
            "realtime": ["cpu_us_per_step", "chain_p50_us", "chain_p99_us", "late_p99_us", "bare_p99_us",
                         "late_ratio", "steal_pct", "load1"]}
    for what, ks in keys.items():
        runs = {s: [r for r in results[s] if r["what"] == what] for s in "AB"}
        if not runs["A"]:
            continue
        print(f"\n[{what}] median (all runs) over {len(runs['A'])} A and {len(runs['B'])} B runs")
        for k in ks:
            va = [r[k] for r in runs["A"] if r.get(k) is not None]
            vb = [r[k] for r in runs["B"] if r.get(k) is not None]
            ma, mb = statistics.median(va), statistics.median(vb)
            print(f"  {k:<16} A {ma:10.2f}  B {mb:10.2f}  B/A {mb / ma if ma else float('nan'):5.2f}   "
                  f"A {' '.join(f'{x:.1f}' for x in va)} | B {' '.join(f'{x:.1f}' for x in vb)}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--a", required=True)
    ap.add_argument("--b", required=True)
    ap.add_argument("--bench", default=str(REPO / "build" / "bench"))
    ap.add_argument("--rounds", type=int, default=3, help="A and B runs each, per kind")
    ap.add_argument("--what", nargs="+", default=["lockstep", "realtime"], choices=["lockstep", "realtime"])
    ap.add_argument("--seconds", type=float, default=20.0, help="realtime run length")
    ap.add_argument("--domain", type=int, default=90)
    ap.add_argument("--floor", action="store_true", help="also the bare back-to-back hop (fcs_dds_pingpong), "
                                                         "before and after the runs, with each side's profiles")
    ap.add_argument("--out", default="/tmp/fcs-ab")
    ap.add_argument("--perf", default=None, help="profile every node (perf stat + record, 10 s) in the first A and B "
                                                 "run of each kind into this directory")
    ap.add_argument("--inner", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.inner:
        inner(a)
        return 0
    Path(a.out).mkdir(parents=True, exist_ok=True)
    argv = [sys.executable, __file__, "--inner", *sys.argv[1:]]
    if run_isolated(argv, timeout=3600) != 0:
        print("ab_nodes: the runs failed (see above)", file=sys.stderr)
        return 1
    report(json.loads((Path(a.out) / "ab.json").read_text()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
