#!/usr/bin/env python3
"""The performance harness: every figure of the node set beside its floor,
measured in the same run on the same machine (bench/run_all.sh drives it).

    python3 bench/perf_harness.py --build build --out DIR [--quick]

Writes DIR/perf.json and DIR/samples/*.txt (latencies in us, one per line, for
bench/plot_histograms.py). The DDS parts run inside a private network
namespace when root. Timings are reported, never asserted: --quick only
shortens every run (the test suite uses it to check that each figure comes out).
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "launch_scripts"))
from fcs_harness.machine import cpu_ticks  # noqa: E402
from fcs_harness.netns import run_isolated  # noqa: E402
from fcs_harness.nodes import NODES, NodeProcesses  # noqa: E402

NODE_NAMES = [f"fcs_{n}_node" for n in NODES] + ["fcs_plant_node"]
PAPER_STEPS = 12000
RATE_HZ = 200.0  # the set's step rate (config/plant.yaml Ts_s = 0.005)
HOPS_PER_STEP = 4  # plant -> noise -> EKF -> controller -> plant


# ------------------------------------------------------------------ helpers
def percentiles(values):
    """p50/p90/p99/p99.9/max of a list of numbers (nearest rank), and n."""
    v = sorted(values)
    if not v:
        return {"n": 0}
    at = lambda q: v[min(len(v) - 1, int(q * (len(v) - 1)))]  # noqa: E731
    return {"n": len(v), "p50": at(0.5), "p90": at(0.9), "p99": at(0.99), "p999": at(0.999), "max": v[-1]}


def read_samples(path):
    return [float(x) for x in Path(path).read_text().split()] if Path(path).exists() else []


def peak_rss_mb(procs, stop, peaks):
    """Samples VmHWM (peak resident set) of every process until stop is set."""
    while not stop.is_set():
        for name, p in list(procs.items()):
            try:
                kb = int(re.search(r"VmHWM:\s+(\d+)", Path(f"/proc/{p.pid}/status").read_text()).group(1))
                peaks[name] = max(peaks.get(name, 0.0), kb / 1024)
            except (FileNotFoundError, AttributeError, ProcessLookupError):
                pass
        time.sleep(0.2)


def allocations(ns, name):
    """(this node's, inside Fast DDS, iterations) from the node's end-of-run log line."""
    m = re.search(r"heap allocations in the loop .*?: (\d+) of this node's, (\d+) inside Fast DDS .*?in (\d+) iterations",
                  ns.log(name))
    return tuple(int(x) for x in m.groups()) if m else None


# ------------------------------------------------------------------ inner parts (in the namespace)
def core_figures(bench_dir, quick):
    args = [str(bench_dir / "fcs_core_bench"), "--benchmark_format=json"]
    args += (["--benchmark_min_time=0.01"] if quick else
             ["--benchmark_repetitions=5", "--benchmark_report_aggregates_only=true"])
    out = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
    med = {}
    for b in out["benchmarks"]:
        name = b.get("run_name", b["name"]).split("/")[0]
        if quick or b.get("aggregate_name") == "median":
            scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}[b["time_unit"]]
            med[name] = b["cpu_time"] * scale  # us
    parts = sum(med[k] for k in ("BM_PlantStep", "BM_NoiseStep", "BM_EkfStep", "BM_ControllerStep"))
    return {"closed_loop_step_us": med["BM_ClosedLoopStep"], "components_sum_us": parts,
            "paper_both_runs_ms": med["BM_PaperScenarioBothRuns"] / 1e3,
            "paper_both_runs_floor_ms": 2 * PAPER_STEPS * med["BM_ClosedLoopStep"] / 1e3}


def pingpong(bench_dir, domain, samples, work, variant):
    name = "_".join(f"{k}-{v}" for k, v in variant.items())
    out_file = work / "samples" / f"bare_hop_{name}.txt"
    args = [str(bench_dir / "fcs_dds_pingpong"), "--samples", str(samples), "--domain", str(domain), "--json",
            "--samples-out", str(out_file)]
    for k, v in variant.items():
        args += [f"--{k}", str(v)]
    r = subprocess.run(args, capture_output=True, text=True, timeout=300)
    if r.returncode != 0:
        raise RuntimeError(f"fcs_dds_pingpong {variant} failed: {r.stderr.strip()}")
    figures = percentiles(read_samples(out_file))
    figures.update(variant)
    return figures


def exchange_floor(bench_dir, work, domain, *args, mode="lockstep"):
    """bench/fcs_exchange_floor: one bare Fast DDS process per node of config/nodesets/sim.yaml,
    exchanging per step what the set exchanges and doing nothing else; its JSON figures."""
    r = subprocess.run([str(bench_dir / "fcs_exchange_floor"), "--mode", mode, "--domain", str(domain), "--json",
                        *map(str, args)], capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        raise RuntimeError(f"fcs_exchange_floor --mode {mode} failed: {r.stderr.strip()}")
    (work / f"exchange_floor_{mode}.json").write_text(r.stdout)
    return json.loads(r.stdout)


def lockstep_run(bin_dir, work, domain):
    peaks = {}
    with NodeProcesses(bin_dir, work / "lockstep", domain) as ns:
        for n in NODES:
            ns.start_node(n)
        ns.start_node("plant", "--expect", *[f"fcs_{n}_node" for n in NODES])
        stop = threading.Event()
        sampler = threading.Thread(target=peak_rss_mb, args=(ns.procs, stop, peaks))
        sampler.start()
        rc = ns.wait("fcs_plant_node", 300)
        stop.set()
        sampler.join()
        assert rc == 0, ns.log("fcs_plant_node")
        for name in NODE_NAMES[:-1]:
            assert ns.wait(name, 30) == 0, ns.log(name)
        # Wall time from "node set ready" to the plant's end, from its log stamps.
        stamps = re.findall(r"\[\d{4}-\d\d-\d\d (\d\d:\d\d:\d\d\.\d+)\].*(node set ready|stopping after)",
                            ns.log("fcs_plant_node"))
        t = [sum(float(x) * m for x, m in zip(s.split(":"), (3600, 60, 1))) for s, _ in stamps]
        allocs = {name: allocations(ns, name) for name in NODE_NAMES}
    return {"wall_s": t[-1] - t[0], "rss_mb": peaks, "allocations": allocs}


def realtime_run(bin_dir, bench_dir, work, domain, seconds, sched, publish="inline"):
    """The node set in realtime with the hop probe and a bare clock_nanosleep loop alongside."""
    tag = f"realtime_{sched}" + ("_publish_thread" if publish == "thread" else "")
    lat_dir = work / tag / "latency"
    lat_dir.mkdir(parents=True, exist_ok=True)
    peaks = {}
    with NodeProcesses(bin_dir, work / tag, domain, mode="realtime") as ns:
        common = ["--sched", sched, "--latency-dir", str(lat_dir), "--publish", publish]
        for n in NODES:
            ns.start_node(n, "--duration", str(seconds + 4), *common)
        probe = subprocess.Popen([str(bench_dir / "fcs_hop_probe"), "--mode", "realtime", "--domain", str(domain),
                                  "--duration", str(seconds + 2), *common],
                                 stdout=open(work / tag / "fcs_hop_probe.log", "w"), stderr=subprocess.STDOUT)
        ns.procs["fcs_hop_probe"] = probe
        bare = subprocess.Popen([str(bench_dir / "fcs_bare_sleep_loop"), str(seconds), sched,
                                 str(lat_dir / "bare_loop.lateness_us.txt")], stdout=subprocess.PIPE, text=True)
        ns.start_node("plant", "--duration", str(seconds), "--expect", *[f"fcs_{n}_node" for n in NODES], *common)
        stop = threading.Event()
        sampler = threading.Thread(target=peak_rss_mb, args=(ns.procs, stop, peaks))
        sampler.start()
        rc = ns.wait("fcs_plant_node", seconds + 90)
        for name in NODE_NAMES[:-1] + ["fcs_hop_probe"]:
            ns.wait(name, 30)
        stop.set()
        sampler.join()
        bare.communicate(timeout=seconds + 30)
        assert rc == 0, ns.log("fcs_plant_node")
        sched_lines = {name: next((l.split("] ")[-1] for l in ns.log(name).splitlines()
                                   if "SCHED" in l or "mlockall" in l), "") for name in NODE_NAMES}
        overruns = {name: int(m.group(1)) for name in NODE_NAMES
                    if (m := re.search(r"overruns (\d+)", ns.log(name)))}
        allocs = {name: allocations(ns, name) for name in NODE_NAMES}
    dest = work / "samples"
    for f in lat_dir.glob("*.txt"):
        shutil.copy(f, dest / f"{tag}.{f.name}")
    lateness = {name: percentiles(read_samples(lat_dir / f"{name}.lateness_us.txt")) for name in NODE_NAMES}
    return {"sched": sched, "publish": publish, "seconds": seconds, "scheduling": sched_lines, "overruns": overruns,
            "lateness_us": lateness,
            "bare_loop_lateness_us": percentiles(read_samples(lat_dir / "bare_loop.lateness_us.txt")),
            "chain_us": percentiles(read_samples(lat_dir / "fcs_plant_node.chain_us.txt")),
            "hop_us": percentiles(read_samples(lat_dir / "fcs_hop_probe.hop_us.txt")),
            "rss_mb": peaks, "allocations": allocs}


def inner(build, work, quick):
    bin_dir, bench_dir = build / "nodes", build / "bench"
    (work / "samples").mkdir(parents=True, exist_ok=True)
    samples = 500 if quick else 5000
    rt_s = 4 if quick else 20
    result = {"machine": {"cpus": os.cpu_count(), "kernel": os.uname().release}, "quick": quick}
    print("core benchmarks ...", flush=True)
    result["core"] = core_figures(bench_dir, quick)
    print("bare Fast DDS ping-pong ...", flush=True)
    # The first is the floor of the realtime hop: paced at the node set's 200 Hz, so both
    # processes sleep between samples as the nodes do. The others run back to back.
    variants = [{"reliability": "reliable", "transport": "shm", "receive": "listener", "period-us": 5000},
                {"reliability": "reliable", "transport": "shm", "receive": "listener"},
                {"reliability": "best_effort", "transport": "shm", "receive": "listener"},
                {"reliability": "reliable", "transport": "udp", "receive": "listener"},
                {"reliability": "reliable", "transport": "shm", "receive": "waitset"},
                {"reliability": "reliable", "transport": "shm", "receive": "listener", "depth": 1}]
    result["bare_hop_us"] = [pingpong(bench_dir, 70 + i, samples if i else max(samples // 5, 200), work, v)
                             for i, v in enumerate(variants)]
    print("exchange floor: bare processes exchanging what the set exchanges, lockstep and paced ...", flush=True)
    result["exchange_floor"] = {"lockstep": exchange_floor(bench_dir, work, 84, "--steps", 2000 if quick else PAPER_STEPS),
                                "realtime": exchange_floor(bench_dir, work, 85, "--seconds", rt_s, mode="realtime")}
    print("lockstep paper scenario through the node set ...", flush=True)
    result["lockstep"] = lockstep_run(bin_dir, work, 80)
    for sched in ("fifo", "other"):
        print(f"realtime {rt_s} s, --sched {sched} ...", flush=True)
        result[f"realtime_{sched}"] = realtime_run(bin_dir, bench_dir, work, 81 if sched == "fifo" else 82, rt_s,
                                                   sched)
    print(f"realtime {rt_s} s, --sched fifo --publish thread ...", flush=True)
    result["realtime_fifo_publish_thread"] = realtime_run(bin_dir, bench_dir, work, 83, rt_s, "fifo", "thread")
    (work / "inner.json").write_text(json.dumps(result, indent=1))


# ------------------------------------------------------------------ figures (outside)
def ratio(a, b):
    return a / b if b else float("nan")


def summarize(r):
    """The table rows: (group, figure, value, floor, ratio, target) from the raw results."""
    rows = []
    c = r["core"]
    rows.append(("core", "closed-loop step (RK4 plant + noise + EKF + controller), CPU median",
                 f"{c['closed_loop_step_us']:.2f} us", f"{c['components_sum_us']:.2f} us (sum of the components)",
                 ratio(c["closed_loop_step_us"], c["components_sum_us"]), ""))
    rows.append(("core", "60 s paper scenario, EKF in + EKF out (2 x 12000 steps)", f"{c['paper_both_runs_ms']:.1f} ms",
                 f"{c['paper_both_runs_floor_ms']:.1f} ms (24000 x one step)",
                 ratio(c["paper_both_runs_ms"], c["paper_both_runs_floor_ms"]), ""))
    bare = r["bare_hop_us"][0]  # paced at 200 Hz
    b2b = bare_variant(r)       # back to back
    rows += floor_rows(r, bare, b2b)
    for key, tag in (("realtime_fifo", "SCHED_FIFO"), ("realtime_other", "SCHED_OTHER"),
                     ("realtime_fifo_publish_thread", "SCHED_FIFO, --publish thread")):
        rt = r[key]
        hop = rt["hop_us"]
        for q in ("p50", "p99", "p999", "max"):
            rows.append((f"DDS hop ({tag})", f"measured -> EKF -> estimate, {q}", f"{hop.get(q, float('nan')):.1f} us",
                         f"{bare[q]:.1f} us (bare ping-pong at 200 Hz, one way; back to back {b2b[q]:.1f})",
                         ratio(hop.get(q, 0), bare[q]), "<= 1.5x (p50)" if q == "p50" else ""))
        ch = rt["chain_us"]
        for q in ("p50", "p99", "max"):
            rows.append((f"chain ({tag})", f"sensor sample -> command at the plant, {q}",
                         f"{ch.get(q, float('nan')):.1f} us", f"{3 * bare[q]:.1f} us (3 x bare hop at 200 Hz)",
                         ratio(ch.get(q, 0), 3 * bare[q]), "p99 <= 2000 us" if q == "p99" else ""))
        bl = rt["bare_loop_lateness_us"]
        for name in NODE_NAMES:
            lt = rt["lateness_us"][name]
            kind = "timer" if name == "fcs_plant_node" else "input wake"
            rows.append((f"executor ({tag})", f"{name} {kind} lateness p50 / p99 / max",
                         f"{lt.get('p50', 0):.1f} / {lt.get('p99', 0):.1f} / {lt.get('max', 0):.1f} us",
                         f"{bl['p50']:.1f} / {bl['p99']:.1f} / {bl['max']:.1f} us (bare loop)",
                         ratio(lt.get("p99", 0), bl["p99"]), "p99 <= 1.3x" if name == "fcs_plant_node" else ""))
    ls = r["lockstep"]
    speed = 60.0 / ls["wall_s"]
    # Lockstep runs back to back: its floor is the back-to-back bare hop.
    floor_wall = PAPER_STEPS * HOPS_PER_STEP * b2b["p50"] * 1e-6
    rows.append(("lockstep", "paper scenario through the node set, simulated s per wall s", f"{speed:.1f}x",
                 f"{60.0 / floor_wall:.1f}x (4 back-to-back bare hops per step)", ratio(floor_wall, ls["wall_s"]),
                 ">= 15x"))
    xf = r["exchange_floor"]["lockstep"]
    per_step = ls["wall_s"] / PAPER_STEPS * 1e6
    rows.append(("lockstep", "paper scenario: wall per lockstep step", f"{per_step:.1f} us",
                 f"{xf['wall_us_per_step']:.1f} us (exchange floor, lockstep)", ratio(xf["wall_us_per_step"], per_step),
                 ">= 0.8x (throughput, floor / set)"))
    per_hop = ls["wall_s"] / PAPER_STEPS / HOPS_PER_STEP * 1e6
    rows.append(("lockstep", "wall time per hop", f"{per_hop:.1f} us", f"{b2b['p50']:.1f} us (back-to-back bare hop p50)",
                 ratio(per_hop, b2b["p50"]), ""))
    for key, how in (("lockstep", "lockstep, inline writes"), ("realtime_fifo", "realtime, inline writes"),
                     ("realtime_fifo_publish_thread", "realtime, --publish thread")):
        for name in NODE_NAMES:
            a = r[key]["allocations"].get(name)
            if a:
                rows.append(("memory", f"{name} heap allocations per loop iteration ({how}): own / inside Fast DDS",
                             f"{a[0] / max(a[2], 1):.2f} / {a[1] / max(a[2], 1):.2f}", "0", float("nan"),
                             "0 on the loop thread"))
    for name in NODE_NAMES:
        rss = max(ls["rss_mb"].get(name, 0), r["realtime_fifo"]["rss_mb"].get(name, 0))
        rows.append(("memory", f"{name} peak RSS", f"{rss:.1f} MB", "", float("nan"), "<= 40 MB"))
    rows += scale_rows(r)
    return rows


def floor_rows(r, paced, b2b):
    """The floors, each measured in this run: the exchange floor (lockstep and paced), the bare hop and the bare loop."""
    rows = []
    for mode, how in (("lockstep", "lockstep, back to back"), ("realtime", "paced at 200 Hz")):
        xf = r["exchange_floor"][mode]
        rows.append(("floors", f"exchange floor ({how}): {xf['processes']} processes, {xf['deliveries_per_step']} "
                     "deliveries per step + health at 10 Hz: CPU per step (stepping window / whole lives)",
                     f"{xf['cpu_us_per_step']:.1f} / {xf['cpu_total_us_per_step']:.1f} us", "", float("nan"), ""))
        if mode == "lockstep":
            rows.append(("floors", f"exchange floor ({how}): wall per lockstep step", f"{xf['wall_us_per_step']:.1f} us",
                         "", float("nan"), ""))
        else:
            rows.append(("floors", f"exchange floor ({how}): deadline misses of its 200 Hz source",
                         f"{xf['misses']} of {xf['steps']}", "", float("nan"), ""))
    rows.append(("floors", "bare hop, one way p50 (back to back / paced at 200 Hz)",
                 f"{b2b['p50']:.1f} / {paced['p50']:.1f} us", "", float("nan"), ""))
    bl = r["realtime_fifo"]["bare_loop_lateness_us"]
    rows.append(("floors", "bare clock_nanosleep loop at 200 Hz (SCHED_FIFO) lateness p50 / p99 / max",
                 f"{bl['p50']:.1f} / {bl['p99']:.1f} / {bl['max']:.1f} us", "", float("nan"), ""))
    return rows


def scale_rows(r):
    rows = []
    s = r.get("scale", {})
    for row in s.get("rows", []):
        n = row["n"]
        rows.append(("scale", f"N = {n}: CPU per vehicle-step over the stepping (whole lives "
                     f"{row.get('cpu_us_per_vehicle_step') or float('nan'):.0f} us)",
                     f"{row.get('cpu_us_per_vehicle_step_window') or float('nan'):.0f} us",
                     f"{row.get('floor_cpu_us_per_vehicle_step') or float('nan'):.0f} us (exchange floor, N = {n}, paced)",
                     row.get("cpu_ratio_to_floor") or float("nan"), "<= 1.5x"))
        rows.append(("scale", f"N = {n}: plant rate min / worst p99 lateness / deadline misses (steal "
                     f"{row.get('steal_percent', float('nan')):.0f} %)",
                     f"{row.get('rate_hz_min') or float('nan'):.1f} Hz / {row.get('lateness_p99_us_max') or float('nan'):.0f} us"
                     f" / {row.get('overruns_total')}",
                     f"bare loop misses {row.get('bare_loop_misses')} of {row.get('bare_loop_wakeups')}; "
                     f"exchange floor misses {row.get('floor_misses')}", float("nan"),
                     "holds" if row.get("holds") else "does not hold"))
    if s:
        rows.append(("scale", "largest N holding 200 Hz (every plant within 1 %, p99 lateness < 1 period)",
                     str(s.get("largest_n_holding")), "", float("nan"), ">= 16 on 2 vCPUs"))
    return rows


def print_table(rows):
    w = max(len(r[1]) for r in rows)
    group = None
    for g, fig, val, floor, rat, target in rows:
        if g != group:
            print(f"\n[{g}]")
            group = g
        rtxt = f"{rat:.2f}x" if rat == rat else ""
        print(f"  {fig:<{w}}  {val:>24}  floor {floor:<42} {rtxt:>7}  {target}")


def bare_variant(r, **want):
    """The back-to-back bare hop with these options (default: reliable, shm, listener, profile depth)."""
    base = {"reliability": "reliable", "transport": "shm", "receive": "listener"}
    base.update(want)
    for v in r["bare_hop_us"]:
        if (all(str(v.get(k)) == str(x) for k, x in base.items()) and ("depth" in want) == ("depth" in v)
                and "period-us" not in v):
            return v
    raise KeyError(want)


def write_markdown(r, rows, path):
    """docs/PERFORMANCE.md: the table, the histograms, and the QoS choices with the figures that decided them."""
    rel, be = bare_variant(r), bare_variant(r, reliability="best_effort")
    paced = r["bare_hop_us"][0]
    udp, ws, d1 = bare_variant(r, transport="udp"), bare_variant(r, receive="waitset"), bare_variant(r, depth=1)
    ls = r["lockstep"]
    per_hop = ls["wall_s"] / PAPER_STEPS / HOPS_PER_STEP * 1e6
    inl, thr = r["realtime_fifo"], r["realtime_fifo_publish_thread"]
    thr_allocs = sum(a[0] + a[1] for a in thr["allocations"].values() if a)
    ekf_alloc = ls["allocations"].get("fcs_ekf_node") or (0, 0, 1)
    plant_alloc = ls["allocations"].get("fcs_plant_node") or (0, 0, 1)
    own_allocs = sum(a[0] for a in ls["allocations"].values() if a)
    q = lambda v: f"p50 {v['p50']:.0f} us, p99 {v['p99']:.0f} us, p99.9 {v['p999']:.0f} us, max {v['max']:.0f} us"  # noqa: E731
    lines = [
        "# Performance of the fcs node set",
        "",
        "Generated by `bench/run_all.sh` (`bench/perf_harness.py`); every figure is beside its floor, measured in",
        f"the same run on the same machine ({r['machine']['cpus']} CPUs, Linux {r['machine']['kernel']}, a shared VM:",
        f"the hypervisor took {r['machine'].get('steal_percent', float('nan')):.0f} % of the CPU time during the DDS runs,",
        "and the tails are the VM's). Medians and ratios are what to compare; no test asserts a timing.",
        "",
        "| group | figure | value | floor (same run) | ratio | target |",
        "|---|---|---|---|---|---|",
    ]
    for row in rows:
        g, fig, val, floor, rat, target = row
        lines.append(f"| {g} | {fig} | {val} | {floor} | {f'{rat:.2f}x' if rat == rat else ''} | {target} |")
    lines += [
        "",
        "Histograms (log counts): `docs/perf/hop_fifo.png`, `chain_fifo.png`, `lateness_fifo.png` and the",
        "`_other` (SCHED_OTHER) ones.",
        "",
        "Where the CPU goes, one node per role, and the same-run A/B of each QoS or code change tried",
        "against it (`bench/ab_nodes.py`): `docs/perf/profile.md`.",
        "",
        "![hop](perf/hop_fifo.png)",
        "![chain](perf/chain_fifo.png)",
        "![lateness](perf/lateness_fifo.png)",
        "",
        *floors_markdown(r),
        *scale_markdown(r),
        "## What is measured, and how",
        "",
        "- **Bare hop** (`bench/fcs_dds_pingpong`): two processes, our `SensorSample` type and our XML profiles,",
        "  one sample in flight; one way = round trip / 2. Back to back (the floor of lockstep, and of the QoS",
        f"  comparisons below) it is {q(rel)}; paced at 200 Hz like the node set, so both sides sleep between",
        f"  samples and wake from idle, it is {q(paced)}: the floor of the realtime hop and chain.",
        "  The node-set hop can come out below the paced floor: its executors run SCHED_FIFO and its",
        "  processes are kept awake by the other 200 Hz topics, so they pay the wake-up from idle less often",
        "  than the two ping-pong processes; the back-to-back figure is the hard floor.",
        "- **Node-set hop** (`bench/fcs_hop_probe`): a subscriber of both `fcs/sensors/measured` and `fcs/estimate`",
        "  in the running set; arrival of estimate k minus arrival of measurement k: one delivery plus the EKF",
        "  node's wake-up, step and write.",
        "- **Chain**: the plant stamps clean sample k when it publishes it and records when command k arrives",
        "  (three hops: plant -> noise -> EKF -> controller -> plant, the noise and EKF steps included).",
        "- **Executor lateness**: the plant's timer wake-up minus its absolute deadline; for the input-driven",
        "  nodes, wake-up minus the arrival of the driving input. The bare `clock_nanosleep` loop runs at the same",
        "  time with the same scheduling.",
        "- **Allocations**: the node runtime replaces the global `operator new` with a per-thread counter",
        "  (`nodes/runtime/src/alloc_count.cpp`); the executor counts what each loop iteration allocates after",
        "  200 warm-up iterations, and tells the node's own allocations from those inside Fast DDS calls.",
        "- **Scale**: N complete node sets, one DDS domain each, realtime, on this machine (`bench/scale_bench.py`).",
        "",
        "## QoS and transport choices, and the figures that decided them",
        "",
        f"- **RELIABLE on every topic.** Bare hop RELIABLE: {q(rel)}; BEST_EFFORT: {q(be)}. In lockstep a lost",
        "  sample stalls the whole set, so lockstep must be reliable; in realtime the difference per hop is",
        f"  {rel['p50'] - be['p50']:+.0f} us at p50 and {rel['p99'] - be['p99']:+.0f} us at p99, small against the 5 ms",
        "  period, and one QoS for both modes keeps the bit-identical lockstep and the realtime set on the same",
        "  code path. Monitoring topics could be BEST_EFFORT without harm; they are not, for the recorder's sake.",
        f"- **Listener + latest-value box, not a WaitSet.** Listener: {q(rel)}; WaitSet: {q(ws)}. The listener",
        "  hands each sample to a wait-free box and wakes the executor; a WaitSet would put the DDS wait on the",
        "  executor thread itself, which must never block on DDS. In lockstep the flight nodes step on the",
        "  listener thread that stored the step's last input (no executor wake-up per hop: docs/perf/profile.md).",
        f"- **Shared memory (plus UDP on 127.0.0.1 for tools).** SHM: {q(rel)}; UDPv4 only: {q(udp)}. Data-sharing",
        "  stays off (a late joiner stalled unrelated data-sharing readers, see config/dds/profiles.xml).",
        f"- **History KEEP_LAST 1000.** Depth 1000: {q(rel)}; depth 1: {q(d1)}. The depth is memory, allocated",
        "  up front (`historyMemoryPolicy PREALLOCATED`); it lets a recorder lag 5 s, and lockstep readers use it",
        "  as TRANSIENT_LOCAL history so a late subscriber still gets step 0. Once full (after 1000 samples) it",
        "  made Fast DDS 2.9 send a heartbeat with every sample, and every reader an ACKNACK back: the writers",
        "  turn the piggyback off (`disable_heartbeat_piggyback`; docs/perf/profile.md).",
        f"- **Publishing inline on the stepping thread (the default).** Lockstep costs {per_hop:.0f} us per hop against a bare",
        f"  hop of {rel['p50']:.0f} us; a publisher thread would add one more thread wake-up per hop. The price:",
        "  Fast DDS 2.9's `DataWriter::write` allocates inside: "
        f"{ekf_alloc[1] / max(ekf_alloc[2], 1):.0f} per sample in the EKF node (one RELIABLE writer),",
        f"  {plant_alloc[1] / max(plant_alloc[2], 1):.0f} per step in the plant (three writers): `std::function`"
        " captures in `StatefulWriter::unsent_change_added_to_history`",
        "  and the shared-memory send path. The nodes' own code allocates "
        f"{own_allocs} times in all their loops after warm-up.",
        "  `--publish thread` (realtime) moves the writes to a publisher thread per topic: the loop thread",
        f"  then allocates {thr_allocs} times in all nodes, but the chain is {q(thr['chain_us'])} against",
        f"  {q(inl['chain_us'])} inline, and the hop {thr['hop_us']['p50']:.0f} us against {inl['hop_us']['p50']:.0f} us",
        "  at p50. Inline stays the default; the thread is there for a deployment that must keep the",
        "  control thread free of any allocation.",
        "",
    ]
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text("\n".join(lines))


def floors_markdown(r):
    lx, rx = r["exchange_floor"]["lockstep"], r["exchange_floor"]["realtime"]
    topics = ", ".join(f"`{t['topic']}` ({t['type'].split('::')[-1]}, {t['serialized_bytes']} B, "
                       f"{t['readers']} reader{'s' if t['readers'] != 1 else ''})" for t in lx["topics"])
    return [
        "## Floors",
        "",
        "Each measured in the same run as the figures above (`bench/run_all.sh`).",
        "",
        "- **Exchange floor** (`bench/fcs_exchange_floor`): one bare Fast DDS process per node of",
        f"  `{Path(lx['set']).name}`, exchanging per step exactly what the set exchanges and doing no work: the",
        "  topics, who publishes and who reads them, come from the set file (read by the launcher's own loader),",
        "  the types from the topic table (`topic_names.hpp`, default-constructed samples of the generated IDL",
        "  types, so the same serialized sizes), the QoS from `config/dds/profiles.xml`; a node writes step k once",
        "  it has step k of each input published in the set (the data dependencies plant -> noise -> EKF ->",
        "  controller -> plant, clock -> reference -> controller), from the DDS listener thread, and every node",
        f"  writes `fcs/health` at 10 Hz, read by the source as its start gate does. Per step: {topics}.",
        f"  Lockstep ({lx['steps']} steps): wall {lx['wall_us_per_step']:.1f} us per step, CPU (sum of the"
        f" {lx['processes']} processes, every thread) {lx['cpu_us_per_step']:.1f} us per step over the stepping,"
        f" {lx['cpu_total_us_per_step']:.1f} us over their whole lives.",
        f"  Paced at 200 Hz ({rx['steps']} steps, the source on SCHED_FIFO absolute deadlines): CPU"
        f" {rx['cpu_us_per_step']:.1f} us per step over the stepping ({rx['cpu_total_us_per_step']:.1f} us over"
        f" the whole lives), {rx['misses']} deadline misses.",
        "- **Bare hop** (`bench/fcs_dds_pingpong`), back to back and paced at 200 Hz, and the **bare",
        "  clock_nanosleep loop** (`bench/fcs_bare_sleep_loop`): below.",
        "",
    ]


def scale_markdown(r):
    s = r.get("scale")
    if not s:
        return []
    f = lambda x, spec: "-" if x is None else format(x, spec)  # noqa: E731
    lines = [
        "## Scaling: N vehicles",
        "",
        f"`bench/scale_bench.py`: N complete realtime node sets, one DDS domain each, about {s['seconds']:g} s of steps",
        f"per N, on {s['cpus']} CPUs (load average at the start {s['load_average'][0]:.2f}). Beside each N, in the same run:",
        "a bare `clock_nanosleep` loop (SCHED_FIFO 80, as the executors) while the sets step, and the exchange floor",
        "of N vehicles paced at 200 Hz. Misses: the plants' overruns (a step that ended past the next deadline),",
        "the bare loop's wake-ups a period or more late. CPU per vehicle-step: sum of the 5N processes' user+sys",
        "(/proc) over each vehicle's stepping window, over its steps; 'whole' is over the processes' whole lives",
        "(start-up and teardown included). Holds: every plant within 1 % of 200 Hz and its p99 lateness below a",
        "period. Steal: the hypervisor's share of the machine during that N.",
        "",
        "| N | plant rate min..max (Hz) | p99 lateness worst (us) | plant misses | bare-loop misses | chain p99 worst (us) "
        "| CPU us/vehicle-step | whole | exchange floor | ratio | floor misses | steal | holds |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for row in s["rows"]:
        lines.append(
            f"| {row['n']} | {f(row['rate_hz_min'], '.1f')}..{f(row['rate_hz_max'], '.1f')} "
            f"| {f(row['lateness_p99_us_max'], '.0f')} | {row['overruns_total']} "
            f"| {f(row['bare_loop_misses'], 'd')} of {row['bare_loop_wakeups']} | {f(row['chain_p99_us_max'], '.0f')} "
            f"| {f(row['cpu_us_per_vehicle_step_window'], '.0f')} | {f(row['cpu_us_per_vehicle_step'], '.0f')} "
            f"| {f(row.get('floor_cpu_us_per_vehicle_step'), '.0f')}{'' if row.get('floor_ok', True) else ' (failed run)'} "
            f"| {f(row.get('cpu_ratio_to_floor'), '.2f')}x "
            f"| {f(row.get('floor_misses'), 'd')} | {row['steal_percent']:.0f} % | {'yes' if row['holds'] else 'no'} |")
    lines += ["", f"Largest N holding 200 Hz: **{s['largest_n_holding']}**.", ""]
    # What the CPU alone allows: N vehicles at 200 Hz leave cpus / (200 N) of CPU per vehicle-step.
    for row in s["rows"]:
        if row["n"] >= 16 and row.get("floor_cpu_us_per_vehicle_step") and row.get("cpu_us_per_vehicle_step_window"):
            lines += [f"CPU budget at N = {row['n']}: {s['cpus']} CPUs / ({RATE_HZ:.0f} Hz x {row['n']}) = "
                      f"{s['cpus'] / (RATE_HZ * row['n']) * 1e6:.0f} us per vehicle-step; the set took "
                      f"{row['cpu_us_per_vehicle_step_window']:.0f} us, the bare exchange alone (exchange floor) "
                      f"{row['floor_cpu_us_per_vehicle_step']:.0f} us.", ""]
    errs = [f"N = {row['n']}: {e}" for row in s["rows"] for e in row["errors"]]
    if errs:
        lines += ["What went wrong at some N (that N does not hold):", ""] + [f"- {e}" for e in errs] + [""]
    return lines


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=str(REPO / "build"))
    ap.add_argument("--out", required=True)
    ap.add_argument("--quick", action="store_true", help="short runs: checks that every figure comes out")
    ap.add_argument("--inner", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--scale-n", nargs="+", type=int, default=None, help="vehicle counts (default 1 2 4 8 16 24; quick 1 2)")
    ap.add_argument("--docs", default=None, help="also write this markdown file (docs/PERFORMANCE.md)")
    a = ap.parse_args()
    build, out = Path(a.build).resolve(), Path(a.out).resolve()
    if a.inner:
        inner(build, out, a.quick)
        return 0
    for exe in ("bench/fcs_core_bench", "bench/fcs_dds_pingpong", "bench/fcs_hop_probe", "bench/fcs_bare_sleep_loop",
                "bench/fcs_exchange_floor",
                *[f"nodes/{n}" for n in NODE_NAMES]):
        if not (build / exe).exists():
            print(f"perf_harness: missing {build / exe} (build with launch_scripts/build.sh)", file=sys.stderr)
            return 2
    out.mkdir(parents=True, exist_ok=True)
    argv = [sys.executable, __file__, "--build", str(build), "--out", str(out), "--inner"] + (["--quick"] if a.quick else [])
    # On a VM the hypervisor's steal explains runs that come out slow: the table says how much there was.
    steal0, _, total0 = cpu_ticks()
    if run_isolated(argv, timeout=1800) != 0:
        print("perf_harness: the measurement run failed (see above)", file=sys.stderr)
        return 1
    result = json.loads((out / "inner.json").read_text())
    steal1, _, total1 = cpu_ticks()
    result["machine"]["steal_percent"] = 100.0 * (steal1 - steal0) / max(total1 - total0, 1)
    scale_n = a.scale_n or ([1, 2] if a.quick else [1, 2, 4, 8, 16, 24])
    print(f"scale: N = {' '.join(map(str, scale_n))} vehicles ...", flush=True)
    scale_json = out / "scale.json"
    rc = subprocess.run([sys.executable, str(REPO / "bench" / "scale_bench.py"), "--build", str(build), "--n",
                         *map(str, scale_n), "--seconds", "3" if a.quick else "10", "--json", str(scale_json)],
                        timeout=3600).returncode
    if rc != 0:
        print("perf_harness: scale_bench.py failed", file=sys.stderr)
        return 1
    result["scale"] = json.loads(scale_json.read_text())
    result["rows"] = [dict(zip(("group", "figure", "value", "floor", "ratio", "target"),
                               (*r[:4], r[4] if r[4] == r[4] else None, r[5]))) for r in summarize(result)]
    (out / "perf.json").write_text(json.dumps(result, indent=1))
    print_table(summarize(result))
    print(f"\nCPU steal by the hypervisor during the DDS runs: {result['machine']['steal_percent']:.0f} %")
    if a.docs:
        write_markdown(result, summarize(result), a.docs)
        print(f"wrote {a.docs}")
    print(f"\nperf.json and samples in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
