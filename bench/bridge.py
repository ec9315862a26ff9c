#!/usr/bin/env python3
"""fcs_bridge's cost to a realtime set (docs/live-view.md, "Measured"): realtime flights of the
set (plant, noise, EKF in, controller, reference), each in a network namespace of its own:
  latency   the bridge with --latency-dir and one client subscribed to every channel
            (bench/bridge_client.mjs: FoxgloveClient over ws, counting only): DDS arrival to
            WebSocket send, p50/p99
  cpu       the bridge's CPU (user + system from /proc/PID/stat) over equal windows with 0, 1
            and 5 such clients
  stalled   the plant's chain latency (sensor sample -> command) in three flights: without a
            bridge, with a bridge and no client, with a bridge that has one stalled client
            (handshake, subscribe to all, never read)
A measurement, not a test: nothing is asserted. The npm clients come from the build's
tests/bridge install (run ctest -R bridge_live once first).
  bench/bridge.py --bin-dir build/nodes --clients build/tests/bridge/bridge_clients [--json FILE]"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "launch_scripts"))
sys.path.insert(0, str(HERE.parent / "tests" / "bridge"))
import ws_raw  # noqa: E402
from fcs_harness.logs import wait_for_log  # noqa: E402
from fcs_harness.netns import run_isolated  # noqa: E402
from fcs_harness.nodes import NODES, NodeProcesses  # noqa: E402

PORT = 8765
WINDOW_S = 6.0
TICK_S = os.sysconf("SC_CLK_TCK")


def cpu_s(pid):
    f = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(f[11]) + int(f[12])) / TICK_S  # utime, stime


def fly(ns, flight_s, bridge_args=None):
    """Starts the set (and a bridge when bridge_args is not None); returns the bridge's pid or None."""
    pid = None
    if bridge_args is not None:
        ns.start("fcs_bridge", "--mode", "realtime", "--sched", "other", "--port", str(PORT),
                 "--duration", str(flight_s + 8), *bridge_args)
        wait_for_log(ns, "fcs_bridge", "serving http://", timeout=30)
        pid = ns.procs["fcs_bridge"].pid
    for node in NODES:
        ns.start_node(node, "--duration", str(flight_s + 4), *(["--ekf", "in"] if node == "controller" else []))
    ns.start_node("plant", "--duration", str(flight_s), "--expect", *[f"fcs_{n}_node" for n in NODES])
    wait_for_log(ns, "fcs_plant_node", "node set ready", timeout=60)
    return pid


def finish(ns, flight_s):
    for name in ["fcs_plant_node", *[f"fcs_{n}_node" for n in NODES], "fcs_bridge"]:
        if name in ns.procs:
            ns.wait(name, timeout=flight_s + 40)


def chain_latency(ns):
    line = next(l for l in ns.log("fcs_plant_node").splitlines() if "chain latency" in l)
    return line.split(": ", 1)[1] if ": " in line else line


def clients(clients_dir, n, seconds):
    return [subprocess.Popen(["node", str(clients_dir / "bridge_client.mjs"), f"ws://127.0.0.1:{PORT}/", str(seconds)],
                             stdout=subprocess.PIPE, text=True) for _ in range(n)]


def inner(kind, run_dir, domain, bin_dir, clients_dir):
    result = {}
    if kind == "latency":
        flight_s = WINDOW_S + 6
        with NodeProcesses(bin_dir, run_dir, domain, mode="realtime") as ns:
            fly(ns, flight_s, ["--latency-dir", str(run_dir / "lat")])
            c = clients(clients_dir, 1, WINDOW_S)
            result["messages"] = json.loads(c[0].communicate(timeout=60)[0])["messages"]
            finish(ns, flight_s)
            result["summary"] = next(l.split(": ", 1)[1] for l in ns.log("fcs_bridge").splitlines()
                                     if "DDS arrival to WebSocket send" in l)
            us = sorted(float(x) for x in (run_dir / "lat" / "fcs_bridge.send_us.txt").read_text().split())
            result.update(n=len(us), p50_us=us[len(us) // 2], p99_us=us[int(0.99 * (len(us) - 1))], max_us=us[-1])
    elif kind == "cpu":
        flight_s = 3 * WINDOW_S + 8
        with NodeProcesses(bin_dir, run_dir, domain, mode="realtime") as ns:
            pid = fly(ns, flight_s, [])
            for n in (0, 1, 5):
                c = clients(clients_dir, n, WINDOW_S + 1)
                time.sleep(1.0)  # connected and subscribed
                a, t0 = cpu_s(pid), time.monotonic()
                time.sleep(WINDOW_S - 1.0)
                b, t1 = cpu_s(pid), time.monotonic()
                counts = [json.loads(p.communicate(timeout=60)[0])["messages"] for p in c]
                result[f"clients_{n}"] = {"cpu_percent": 100 * (b - a) / (t1 - t0), "messages": counts}
            finish(ns, flight_s)
    else:  # stalled: the same flight three times
        flight_s = 2 * WINDOW_S
        for variant in ("without", "bridge", "stalled"):
            with_bridge, stalled = variant != "without", variant == "stalled"
            d = run_dir / variant
            with NodeProcesses(bin_dir, d, domain, mode="realtime") as ns:
                if with_bridge:
                    ns.start("fcs_bridge", "--mode", "realtime", "--sched", "other", "--port", str(PORT),
                             "--duration", str(flight_s + 8))
                    wait_for_log(ns, "fcs_bridge", "serving http://", timeout=30)
                if stalled:
                    s, status, _, _ = ws_raw.handshake(PORT, rcvbuf=4096)
                    ws_raw.send_json(s, {"op": "subscribe",
                                         "subscriptions": [{"id": i, "channelId": i} for i in range(1, 11)]})
                fly(ns, flight_s)
                finish(ns, flight_s)
                result[variant] = chain_latency(ns)
                if stalled:
                    result["dropped"] = next(l.split("] ")[-1] for l in ns.log("fcs_bridge").splitlines()
                                             if "dropped for slow clients" in l)
                    s.close()
    (run_dir / "result.json").write_text(json.dumps(result))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--bin-dir", required=True)
    p.add_argument("--clients", required=True, help="a directory with node_modules of tests/bridge/package.json")
    p.add_argument("--json")
    p.add_argument("--inner", nargs=3)
    a = p.parse_args()
    if a.inner:
        inner(a.inner[0], Path(a.inner[1]), int(a.inner[2]), a.bin_dir, Path(a.clients))
        return
    clients_dir = Path(a.clients).resolve()
    shutil.copy(HERE / "bridge_client.mjs", clients_dir / "bridge_client.mjs")
    tmp = Path(tempfile.mkdtemp(prefix="fcs_bench_bridge_"))
    out = {}
    for i, kind in enumerate(("latency", "cpu", "stalled")):
        d = tmp / kind
        d.mkdir()
        rc = run_isolated([sys.executable, __file__, "--bin-dir", str(Path(a.bin_dir).resolve()), "--clients",
                           str(clients_dir), "--inner", kind, str(d), str(200 + i + os.getpid() % 20)], timeout=600)
        if rc != 0:
            sys.exit(f"{kind}: exit {rc} (logs in {d})")
        out[kind] = json.loads((d / "result.json").read_text())
        print(kind, json.dumps(out[kind]))
    if a.json:
        Path(a.json).write_text(json.dumps(out, indent=1))
    shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
