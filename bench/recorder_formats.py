#!/usr/bin/env python3
"""The recorder's cost by format: one 60 s lockstep paper run (12,000 steps, EKF in) per
format, each in a network namespace of its own, fcs_record writing MCAP (zstd, lz4, no
compression) or CSV. Prints per format: the recording's size, the recorder's CPU time (user +
system, from wait4) per recorded sample, and the lockstep speed (steps per wall second, from
the plant's 'node set ready' to its exit). A measurement, not a test: nothing is asserted.
  bench/recorder_formats.py --bin-dir build/nodes [--repeat N] [--json FILE]"""
import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "launch_scripts"))
from fcs_harness.logs import wait_for_log  # noqa: E402
from fcs_harness.netns import run_isolated  # noqa: E402
from fcs_harness.nodes import NODES, NodeProcesses  # noqa: E402

STEPS = 12000
FORMATS = {"mcap-zstd": ["--format", "mcap", "--compression", "zstd"],
           "mcap-lz4": ["--format", "mcap", "--compression", "lz4"],
           "mcap-none": ["--format", "mcap", "--compression", "none"],
           "csv": ["--format", "csv"]}


def inner(bin_dir, run_dir, domain, recorder_args):
    """Inside the namespace: the run; writes run_dir/result.json."""
    names = [f"fcs_{n}_node" for n in NODES]
    with NodeProcesses(bin_dir, run_dir, domain) as ns:
        rec = ns.start("fcs_record", "--mode", "lockstep", "--out", str(run_dir / "rec"), "--count", str(STEPS),
                       *recorder_args)
        for node in NODES:
            ns.start_node(node, *(["--ekf", "in"] if node == "controller" else []))
        plant = ns.start_node("plant", "--expect", *names, "fcs_record")
        wait_for_log(ns, "fcs_plant_node", "node set ready", timeout=60)
        t0 = time.monotonic()
        plant.wait(timeout=600)
        wall_s = time.monotonic() - t0
        _, status, usage = os.wait4(rec.pid, 0)
        rec.returncode = os.waitstatus_to_exitcode(status)
        for name in names:
            ns.wait(name, timeout=60)
    files = [f for f in (run_dir / "rec").rglob("*") if f.is_file()]
    result = {"bytes": sum(f.stat().st_size for f in files), "files": len(files), "wall_s": wall_s,
              "steps_per_s": STEPS / wall_s, "recorder_cpu_s": usage.ru_utime + usage.ru_stime,
              "recorder_rc": rec.returncode, "recorder_max_rss_kB": usage.ru_maxrss}
    (run_dir / "result.json").write_text(json.dumps(result))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--json")
    parser.add_argument("--inner", nargs=4, metavar=("RUN_DIR", "DOMAIN", "FORMAT", "X"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.inner:
        inner(args.bin_dir, Path(args.inner[0]), int(args.inner[1]), FORMATS[args.inner[2]])
        return
    tmp = Path(tempfile.mkdtemp(prefix="fcs_recorder_formats_"))
    results = {}
    for i in range(args.repeat):
        for n, fmt in enumerate(FORMATS):
            run_dir = tmp / f"{fmt}-{i}"
            rc = run_isolated([sys.executable, __file__, "--bin-dir", args.bin_dir, "--inner", str(run_dir),
                               str(60 + n), fmt, "x"], timeout=900)
            if rc != 0:
                sys.exit(f"{fmt}: the run failed (logs in {run_dir})")
            results.setdefault(fmt, []).append(json.loads((run_dir / "result.json").read_text()))
    # Samples recorded: the step-rate topics (7 x STEPS) plus health (a few hundred).
    samples = 7 * STEPS
    print(f"{'format':<10} {'size [MB]':>10} {'files':>6} {'recorder CPU [us/sample]':>25} {'lockstep [steps/s]':>19}")
    for fmt, rs in results.items():
        for r in rs:
            print(f"{fmt:<10} {r['bytes'] / 1e6:>10.2f} {r['files']:>6} {1e6 * r['recorder_cpu_s'] / samples:>25.1f} "
                  f"{r['steps_per_s']:>19.0f}")
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2))
    print(f"(runs in {tmp})")


if __name__ == "__main__":
    main()
