#!/usr/bin/python3
"""Histograms of the performance harness's latency samples (PNG).

    /usr/bin/python3 bench/plot_histograms.py SAMPLES_DIR OUT_DIR

SAMPLES_DIR holds perf_harness.py's *.txt files (us, one per line). One PNG per
comparison, each with its floor: the node-set hop vs the bare ping-pong, the
chain vs 3 x the bare hop, and every node's wake-up lateness vs the bare
clock_nanosleep loop, for SCHED_FIFO and SCHED_OTHER. Needs Debian's
python3-matplotlib (hence /usr/bin/python3).
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    return [float(x) for x in path.read_text().split()] if path.exists() else []


def plot(out, title, series, xlabel="latency [us]"):
    """series: [(label, values)]; log-scale counts so the tail shows."""
    fig, ax = plt.subplots(figsize=(8, 4.5))
    hi = max((max(v) for _, v in series if v), default=1.0)
    bins = [hi * i / 120 for i in range(121)]
    for label, values in series:
        if not values:
            continue
        v = sorted(values)
        p50, p99 = v[len(v) // 2], v[int(0.99 * (len(v) - 1))]
        ax.hist(values, bins=bins, histtype="step", linewidth=1.4, label=f"{label}: p50 {p50:.0f}, p99 {p99:.0f} us")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("samples")
    ax.set_title(title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print(f"wrote {out}")


def main():
    if len(sys.argv) != 3:
        print("usage: plot_histograms.py SAMPLES_DIR OUT_DIR", file=sys.stderr)
        return 2
    src, out = Path(sys.argv[1]), Path(sys.argv[2])
    if not src.is_dir():
        print(f"plot_histograms.py: {src} is not a directory", file=sys.stderr)
        return 2
    out.mkdir(parents=True, exist_ok=True)
    b2b = load(src / "bare_hop_reliability-reliable_transport-shm_receive-listener.txt")
    bare = load(src / "bare_hop_reliability-reliable_transport-shm_receive-listener_period-us-5000.txt")
    for sched in ("fifo", "other"):
        tag = f"realtime_{sched}"
        name = "SCHED_FIFO" if sched == "fifo" else "SCHED_OTHER"
        plot(out / f"hop_{sched}.png", f"one hop: node set ({name}) vs bare Fast DDS ping-pong",
             [("node set: measured -> EKF -> estimate", load(src / f"{tag}.fcs_hop_probe.hop_us.txt")),
              ("bare ping-pong at 200 Hz, one way", bare), ("bare ping-pong back to back, one way", b2b)])
        plot(out / f"chain_{sched}.png", f"chain: sensor sample -> command at the plant ({name})",
             [("chain", load(src / f"{tag}.fcs_plant_node.chain_us.txt")),
              ("3 x bare hop at 200 Hz", [3 * x for x in bare])])
        nodes = sorted(p.name.split(".")[1] for p in src.glob(f"{tag}.fcs_*_node.lateness_us.txt"))
        plot(out / f"lateness_{sched}.png", f"executor wake-up lateness ({name})",
             [(n, load(src / f"{tag}.{n}.lateness_us.txt")) for n in nodes] +
             [("bare clock_nanosleep loop", load(src / f"{tag}.bare_loop.lateness_us.txt"))])
    return 0


if __name__ == "__main__":
    sys.exit(main())
