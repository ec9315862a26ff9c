#!/usr/bin/python3
"""The paper's figures, as PNG, from an fcs_sim run directory
(trace_ekf_in.csv and trace_ekf_out.csv, as `fcs_sim run --ekf both --out DIR`
writes them), or the histograms of a Monte Carlo campaign (runs.csv, as
`fcs_sim montecarlo --out DIR` writes it). Called by launch_scripts/plot.sh;
needs Debian's python3-matplotlib (hence /usr/bin/python3).

    /usr/bin/python3 launch_scripts/plot_run.py RUN_DIR [OUT_DIR]

Figures (degrees, time in s):
  attitude_tracking.png  phi, alpha, beta: truth with the command y_c and the reference y_r, EKF in vs out
  ekf_estimates.png      alpha beta p q r: truth, measurement, EKF estimate (EKF-in run)
  beta_error.png         beta - beta_r, EKF in vs out
  surfaces.png           aileron, elevator, rudder deflections, EKF in vs out
or, for a campaign:
  montecarlo.png         histograms of every metric over the runs, EKF in vs out, with the targets
"""
import csv
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

DEG = 180.0 / math.pi
COLUMNS = ("t_s", "yr_phi_rad", "yc_phi_rad", "true_phi_rad", "true_alpha_rad", "true_beta_rad", "meas_alpha_rad",
           "est_alpha_rad", "surf_da_rad")


def load(path):
    """Columns of a trace CSV as lists of floats; exits 2 naming the file if it is not a trace."""
    try:
        with open(path) as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"cannot read {path}: {e.strerror}")
    if not rows or any(c not in rows[0] for c in COLUMNS):
        missing = [c for c in COLUMNS if not rows or c not in rows[0]]
        fail(f"{path} is not an fcs_sim trace (missing columns: {', '.join(missing)})")
    try:
        return {k: [float(r[k]) for r in rows] for k in rows[0]}
    except (TypeError, ValueError):
        fail(f"{path}: a cell is not a number")


def fail(message):
    """Bad input: the message on stderr, exit 2."""
    print(f"plot_run.py: {message}", file=sys.stderr)
    sys.exit(2)


def deg(values):
    return [v * DEG for v in values]


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")


def attitude_tracking(tin, tout, out):
    fig, axes = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    for ax, ch in zip(axes, ("phi", "alpha", "beta")):
        ax.plot(tin["t_s"], deg(tin[f"yr_{ch}_rad"]), "k:", lw=1, label=f"{ch}_r (reference)")
        ax.plot(tin["t_s"], deg(tin[f"yc_{ch}_rad"]), "k--", lw=1, label=f"{ch}_c (filtered command)")
        ax.plot(tin["t_s"], deg(tin[f"true_{ch}_rad"]), lw=1.2, label=f"{ch}, EKF in")
        ax.plot(tout["t_s"], deg(tout[f"true_{ch}_rad"]), lw=1.0, alpha=0.8, label=f"{ch}, EKF out")
        ax.set_ylabel(f"{ch} [deg]")
        ax.legend(fontsize=7, loc="upper right")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("attitude tracking: EKF in vs EKF out")
    save(fig, out / "attitude_tracking.png")


def ekf_estimates(tin, out):
    fig, axes = plt.subplots(5, 1, figsize=(10, 11), sharex=True)
    for ax, (ch, unit) in zip(axes, (("alpha", "deg"), ("beta", "deg"), ("p", "deg/s"), ("q", "deg/s"),
                                    ("r", "deg/s"))):
        suffix = "rad" if unit == "deg" else "radps"
        ax.plot(tin["t_s"], deg(tin[f"meas_{ch}_{suffix}"]), lw=0.5, alpha=0.5, label="measurement")
        ax.plot(tin["t_s"], deg(tin[f"est_{ch}_{suffix}"]), lw=1.0, label="EKF estimate")
        ax.plot(tin["t_s"], deg(tin[f"true_{ch}_{suffix}"]), "k", lw=0.8, label="truth")
        ax.set_ylabel(f"{ch} [{unit}]")
        ax.legend(fontsize=7, loc="upper right")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("EKF estimates vs measurements vs truth (EKF in)")
    save(fig, out / "ekf_estimates.png")


def beta_error(tin, tout, out):
    fig, ax = plt.subplots(figsize=(10, 3.5))
    for trace, label in ((tin, "EKF in"), (tout, "EKF out")):
        ax.plot(trace["t_s"], [(b - r) * DEG for b, r in zip(trace["true_beta_rad"], trace["yr_beta_rad"])], lw=1,
                label=label)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("beta - beta_r [deg]")
    ax.set_title("sideslip tracking error")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    save(fig, out / "beta_error.png")


def surfaces(tin, tout, out):
    fig, axes = plt.subplots(3, 1, figsize=(10, 7), sharex=True)
    for ax, (s, name) in zip(axes, (("da", "aileron"), ("de", "elevator"), ("dr", "rudder"))):
        ax.plot(tin["t_s"], deg(tin[f"surf_{s}_rad"]), lw=1, label="EKF in")
        ax.plot(tout["t_s"], deg(tout[f"surf_{s}_rad"]), lw=1, alpha=0.8, label="EKF out")
        ax.set_ylabel(f"{name} [deg]")
        ax.legend(fontsize=7, loc="upper right")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("surface deflections")
    save(fig, out / "surfaces.png")


MC_METRICS = (("rms_post_phi_deg", "tracking RMS phi, t >= 12 s [deg]", 0.5),
              ("rms_post_alpha_deg", "tracking RMS alpha, t >= 12 s [deg]", 0.6),
              ("rms_post_beta_deg", "tracking RMS beta, t >= 12 s [deg]", 0.6),
              ("roll_settle_s", "first roll step: 2 % settling [s]", 1.0),
              ("roll_overshoot_pct", "first roll step: overshoot [%]", 5.0),
              ("max_surface_deg", "max |surface| [deg]", 25.0))


def montecarlo(run, out):
    with open(run / "runs.csv") as f:
        rows = list(csv.DictReader(f))
    if not rows or any(m not in rows[0] for m, _, _ in MC_METRICS) or "feed" not in rows[0]:
        fail(f"{run / 'runs.csv'} is not an fcs_sim montecarlo table")
    fig, axes = plt.subplots(2, 3, figsize=(13, 7))
    for ax, (key, title, target) in zip(axes.flat, MC_METRICS):
        for feed, label in (("ekf_in", "EKF in"), ("ekf_out", "EKF out")):
            values = [float(r[key]) for r in rows if r["feed"] == feed and math.isfinite(float(r[key]))]
            if values:
                ax.hist(values, bins=40, histtype="step", linewidth=1.4, label=f"{label} ({len(values)})")
        ax.axvline(target, color="k", linestyle="--", linewidth=1, label=f"target {target:g}")
        ax.set_title(title, fontsize=9)
        ax.set_ylabel("runs")
        ax.legend(fontsize=7)
    runs = len({r["run"] for r in rows})
    fig.suptitle(f"Monte Carlo: {runs} runs (config/montecarlo.yaml ranges)")
    save(fig, out / "montecarlo.png")


def main():
    if len(sys.argv) not in (2, 3):
        print("usage: plot_run.py RUN_DIR [OUT_DIR]  (RUN_DIR: written by fcs_sim run --ekf both or fcs_sim montecarlo)",
              file=sys.stderr)
        return 2
    run = Path(sys.argv[1])
    out = Path(sys.argv[2]) if len(sys.argv) == 3 else run / "plots"
    if (run / "runs.csv").is_file():
        out.mkdir(parents=True, exist_ok=True)
        montecarlo(run, out)
        return 0
    missing = [n for n in ("trace_ekf_in.csv", "trace_ekf_out.csv") if not (run / n).is_file()]
    if missing:
        print(f"plot_run.py: {run} has no {' and no '.join(missing)} (run fcs_sim run --ekf both --out {run})",
              file=sys.stderr)
        return 2
    tin, tout = load(run / "trace_ekf_in.csv"), load(run / "trace_ekf_out.csv")
    out.mkdir(parents=True, exist_ok=True)
    attitude_tracking(tin, tout, out)
    ekf_estimates(tin, out)
    beta_error(tin, tout, out)
    surfaces(tin, tout, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
