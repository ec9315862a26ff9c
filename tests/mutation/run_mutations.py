#!/usr/bin/env python3
"""Mutation check of fcs::core (issue 15, Deliver item 5).

Does the unit and closed-loop suite notice a broken core?  Each entry of MUTATIONS
below is one single-line change to core/src/*.cpp (file, the exact original text, the
replacement).  The script

  1. copies the repository's files (tracked and untracked-but-not-ignored, as they are in
     the work tree) into a scratch directory, SCRATCH/src; the real files are never edited;
  2. configures one scratch build, SCRATCH/build (Release, no benchmarks, no DDS), and
     builds only fcs_core_tests and fcs_closed_loop_tests; the build dir is reused, so
     each mutation costs an incremental compile of one core file and two links;
  3. checks the unmutated suite passes (else it stops: a red baseline kills everything);
  4. applies each mutation alone, rebuilds, runs fcs_core_tests and, if that passes,
     fcs_closed_loop_tests (each with a time limit), restores the file;
  5. prints a table: mutation, file:line, killed / survived / build error, and the first
     failing tests.  Exit code 0 when every mutation was killed or is listed in
     EXPECTED_SURVIVORS with a reason, 1 otherwise, 2 on a setup error.

An original text that is not in its file (or is there more than once, unless `nth`
picks one) is an error naming the mutation: the list is kept in step with the code.

Run (takes ~10-20 minutes on a 2-core machine; not registered in CTest):

    python3 tests/mutation/run_mutations.py                  # all mutations
    python3 tests/mutation/run_mutations.py --only ekf-xhat-ts-1pct,trim-converged-always
    python3 tests/mutation/run_mutations.py --list           # the list, no build
    python3 tests/mutation/run_mutations.py --scratch /tmp/fcs-mut --timeout 120

Results (2026-12-25, 53 mutations):
  * before the tests of issue 15 item 5 (the suite of main at 6267d17): 40 killed, 11 survived, 2 did not
    compile (-Werror: an unused variable; both replaced since by mutations that compile, see below).
    Survivors: ekf-invalid-covariance-stops-growing, actuator-stop-min-max, failsafe-degraded-without-ekf,
    validation-within-lo-strict, validation-sensor-r-unchecked, faults-end-equal-start-accepted,
    faults-channel-bound-off-by-one, rb-psi-dot-times-cos, trim-converged-always, trim-converged-flipped,
    trim-mode-zeta-sign.  The EKF's 1 % Ts f / Phi / G errors were already killed (by
    Ekf.SecondCallPredictsWithPreviousSampleInputsThenUpdates); the false trim convergence was not.
  * after (tests added, none changed): the 11 survivors and the 2 re-written mutations
    (kalman-propagate-drops-Qx, airframe-qhat-drops-half) rerun with --only: 13 killed.  The other 40 were
    killed by tests that are unchanged, so 53 of 53 are killed; EXPECTED_SURVIVORS is empty.

Finding, since fixed: trimLevel had no physical-range check, so far below stall it reported convergence on
a root of the equations that is no flight condition (V = 0.1 m/s: alpha = 5440 rad with -275 N of thrust;
V = 1 m/s: alpha 55 rad, -282 N).  A converged trim is now also a level flight (|alpha| < 90 deg, T >= 0);
Trim.EquationRootsFarBelowStallAreNoTrim and the converged-flag test hold it.

Every build and test run takes /tmp/fcs-heavy.lock (flock, the machine's shared lock for
heavy jobs) and runs under `nice -n 10`; the lock is released between mutations so other
jobs interleave.  Do not wrap the whole script in flock (it takes the lock itself).
"""
from __future__ import annotations

import argparse
import fcntl
import os
import re
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
LOCK = Path("/tmp/fcs-heavy.lock")
TARGETS = ["fcs_core_tests", "fcs_closed_loop_tests"]
BINARIES = ["tests/core/fcs_core_tests", "tests/closed_loop/fcs_closed_loop_tests"]


@dataclass
class Mutation:
    id: str
    file: str         # relative to the repository root
    original: str     # exact text, on one line
    replacement: str
    nth: int = 0      # 0: the original must occur exactly once; k: its k-th occurrence (1-based)


M = Mutation
# Grouped by file so consecutive mutations of one file cost one compile each.
MUTATIONS: list[Mutation] = [
    # --- ekf.cpp: the two named ones of issue 15 first (1 % scale error in Ts f, Phi, G) ---
    M("ekf-xhat-ts-1pct", "core/src/ekf.cpp", "out_.x_hat += Ts * model_.f(out_.x_hat, u, k);",
      "out_.x_hat += 1.01 * Ts * model_.f(out_.x_hat, u, k);"),
    M("ekf-phi-ts-1pct", "core/src/ekf.cpp", "Mat5::Identity() + jac.F * Ts;", "Mat5::Identity() + 1.01 * jac.F * Ts;"),
    M("ekf-g-ts-1pct", "core/src/ekf.cpp", "jac.Gu.bottomRows<3>() * Ts;", "jac.Gu.bottomRows<3>() * 1.01 * Ts;"),
    M("ekf-known-phi-theta-swapped", "core/src/ekf.cpp", "prev_.euler()[0], prev_.euler()[1]",
      "prev_.euler()[1], prev_.euler()[0]"),
    M("ekf-qx-1pct", "core/src/ekf.cpp", "Qx_ = config.qx_factor * R_;", "Qx_ = 1.01 * config.qx_factor * R_;"),
    M("ekf-reset-after-off-by-one", "core/src/ekf.cpp", "outliers_in_row_ >= config_.nis_reset_after",
      "outliers_in_row_ > config_.nis_reset_after"),
    M("ekf-predict-horizon-one-sample-short", "core/src/ekf.cpp",
      "out_.since_update_s <= config_.max_predict_s + 1e-9", "out_.since_update_s < config_.max_predict_s - 1e-9"),
    M("ekf-invalid-covariance-stops-growing", "core/src/ekf.cpp", "P_ += Qx_;", "P_ += 0.0 * Qx_;"),
    # --- kalman.cpp ---
    M("kalman-gain-not-transposed", "core/src/kalman.cpp", "S_llt.solve(P_prior).transpose();", "S_llt.solve(P_prior);"),
    M("kalman-joseph-drops-KRK", "core/src/kalman.cpp", "I_K.transpose() + K * R * K.transpose())",
      "I_K.transpose())"),
    M("kalman-innovation-sign", "core/src/kalman.cpp", "u.innovation = y - x_prior;", "u.innovation = x_prior - y;"),
    M("kalman-propagate-drops-Qx", "core/src/kalman.cpp", "G * Qu * G.transpose() + Qx;", "G * Qu * G.transpose() + 0.0 * Qx;"),
    # --- attitude_model.cpp ---
    M("model-f-gravity-sa-sth-sign", "core/src/attitude_model.cpp", "m * g * (ca * cphi * cth + sa * sth)",
      "m * g * (ca * cphi * cth - sa * sth)", nth=1),
    M("model-f-beta-r-sign", "core/src/attitude_model.cpp", "dx[xf::kBeta] = omega.x() * sa - omega.z() * ca",
      "dx[xf::kBeta] = omega.x() * sa + omega.z() * ca"),
    M("model-jac-dalpha-dq-1pct", "core/src/attitude_model.cpp", "D(0, 3) += 1.0;", "D(0, 3) += 1.01;"),
    M("model-jac-CDde-wrong-column", "core/src/attitude_model.cpp", "dCD(6) += s.CD * a.CDde",
      "dCD(5) += s.CD * a.CDde"),
    M("model-jac-gyro-term-sign", "core/src/attitude_model.cpp",
      "dOmega.middleCols<3>(2) -= crossMatrix(omega) * J - crossMatrix(J * omega);",
      "dOmega.middleCols<3>(2) -= crossMatrix(omega) * J + crossMatrix(J * omega);"),
    M("model-f1-drops-cos-beta", "core/src/attitude_model.cpp", "return {0.0, Fz_w / (m * V * cb), Fy_w / (m * V)};",
      "return {0.0, Fz_w / (m * V), Fy_w / (m * V)};"),
    M("model-g1-sign", "core/src/attitude_model.cpp", "-std::cos(alpha) * tb, 1.0,", "std::cos(alpha) * tb, 1.0,"),
    # --- dtibs_controller.cpp ---
    M("dtibs-zeta1-residual-sign", "core/src/dtibs_controller.cpp", "- g1Ts_prev_ * (x2 - x2c_raw_prev_);",
      "+ g1Ts_prev_ * (x2 - x2c_raw_prev_);"),
    M("dtibs-du-drops-coupling", "core/src/dtibs_controller.cpp",
      "* Ts - g1Ts.transpose() * z1 - out_.zeta2)", "* Ts - out_.zeta2)"),
    M("dtibs-fil-sign", "core/src/dtibs_controller.cpp", "config_.fil_alpha * (fil_in - fil_state_)",
      "config_.fil_alpha * (fil_in + fil_state_)"),
    M("dtibs-clamp-low-side-sign", "core/src/dtibs_controller.cpp", "(v[i] < -limit[i] ? -limit[i] : v[i])",
      "(v[i] < -limit[i] ? limit[i] : v[i])"),
    M("dtibs-x2dot-sign", "core/src/dtibs_controller.cpp", "Vec3((x2 - x2_prev_) / Ts)", "Vec3((x2_prev_ - x2) / Ts)"),
    # --- command_filter.cpp ---
    M("cmdfilter-rate-gain-1pct", "core/src/command_filter.cpp", "wn / (2.0 * zeta) * (u_sat[i] - z[i])",
      "wn / (2.02 * zeta) * (u_sat[i] - z[i])"),
    M("cmdfilter-reset-unsaturated", "core/src/command_filter.cpp",
      "x_ = value.cwiseMax(-config_.magnitude_limit).cwiseMin(config_.magnitude_limit);", "x_ = value;"),
    # --- actuator.cpp ---
    M("actuator-damping-1pct", "core/src/actuator.cpp", "- 2.0 * c.zeta * c.wn_radps * v;",
      "- 2.02 * c.zeta * c.wn_radps * v;"),
    M("actuator-stop-min-max", "core/src/actuator.cpp", "dv[3 + i] = std::min(dv[3 + i], 0.0);",
      "dv[3 + i] = std::max(dv[3 + i], 0.0);"),
    M("actuator-no-rate-limit", "core/src/actuator.cpp", "out[i] = std::clamp(v, -c.rate_limit_radps, c.rate_limit_radps);",
      "out[i] = v;"),
    # --- failsafe.cpp ---
    M("failsafe-command-age-strict", "core/src/failsafe.cpp", "if (age <= failsafe_.command_max_age_s + kTimeEps)",
      "if (age < failsafe_.command_max_age_s - kTimeEps)"),
    M("failsafe-ramp-direction", "core/src/failsafe.cpp", "(trim_ - out_.delta_cmd).cwiseMax(-step)",
      "(out_.delta_cmd - trim_).cwiseMax(-step)"),
    M("failsafe-recover-flip", "core/src/failsafe.cpp", "if (in.now_s - since + kTimeEps < failsafe_.recover_s)",
      "if (in.now_s - since + kTimeEps > failsafe_.recover_s)"),
    M("failsafe-degraded-without-ekf", "core/src/failsafe.cpp", "if (ekf_in_ && !estimate_good)", "if (!estimate_good)"),
    # --- validation.cpp ---
    M("validation-within-lo-strict", "core/src/validation.cpp", "return v >= lo && v <= hi;", "return v > lo && v <= hi;"),
    M("validation-duplicate-seq-missed", "core/src/validation.cpp", "if (any_ && h.seq <= last_.seq)",
      "if (any_ && h.seq < last_.seq)"),
    M("validation-restart-stamp-equal", "core/src/validation.cpp", "if (h.stamp_ns <= last_.stamp_ns)",
      "if (h.stamp_ns < last_.stamp_ns)"),
    M("validation-sensor-r-unchecked", "core/src/validation.cpp", "for (int i : {ch::kP, ch::kQ, ch::kR})",
      "for (int i : {ch::kP, ch::kQ})"),
    # --- sensor_faults.cpp ---
    M("faults-end-equal-start-accepted", "core/src/sensor_faults.cpp", "!(f.end_s > f.start_s)", "!(f.end_s >= f.start_s)"),
    M("faults-channel-bound-off-by-one", "core/src/sensor_faults.cpp", "(f.channels >> channel_count) != 0",
      "(f.channels >> (channel_count + 1)) != 0"),
    # --- rigid_body.cpp ---
    M("rb-theta-dot-r-sign", "core/src/rigid_body.cpp", "dx[rb::kTheta] = q * cphi - r * sphi;",
      "dx[rb::kTheta] = q * cphi + r * sphi;"),
    M("rb-psi-dot-times-cos", "core/src/rigid_body.cpp", "dx[rb::kPsi] = (q * sphi + r * cphi) / cth;",
      "dx[rb::kPsi] = (q * sphi + r * cphi) * cth;"),
    M("rb-position-transposed-dcm", "core/src/rigid_body.cpp", "dx.segment<3>(rb::kPn) = C_nb * v_B;",
      "dx.segment<3>(rb::kPn) = C_nb.transpose() * v_B;"),
    M("rb-beta-disturbance-axis", "core/src/rigid_body.cpp", "air.V_mps * C_bw.col(1);", "air.V_mps * C_bw.col(2);"),
    # --- airframe.cpp ---
    M("airframe-qhat-drops-half", "core/src/airframe.cpp", "const double q_hat = omega_B.y() * c / (2.0 * V);",
      "const double q_hat = omega_B.y() * c / V;"),
    M("airframe-CDda-uses-rudder", "core/src/airframe.cpp", "a.CDda * std::abs(da)", "a.CDda * std::abs(dr)"),
    M("airframe-ref-point-moment-sign", "core/src/airframe.cpp", "w.M_B = M_ref + r_ref.cross(w.F_B);",
      "w.M_B = M_ref - r_ref.cross(w.F_B);"),
    # --- trim.cpp: the named one of issue 15 (trim falsely reports convergence) and neighbours ---
    M("trim-converged-always", "core/src/trim.cpp",
      "result.converged = result.residual < 1e-9 && std::abs(z[0]) < 0.5 * kPi && z[2] >= 0.0;",
      "result.converged = true;"),
    M("trim-converged-flipped", "core/src/trim.cpp", "result.converged = result.residual < 1e-9 &&",
      "result.converged = result.residual > 1e-9 &&"),
    M("trim-level-flight-check-dropped", "core/src/trim.cpp",
      "result.converged = result.residual < 1e-9 && std::abs(z[0]) < 0.5 * kPi && z[2] >= 0.0;",
      "result.converged = result.residual < 1e-9;"),
    M("trim-loose-tolerance", "core/src/trim.cpp", "if (result.residual < 1e-12) break;", "if (result.residual < 1e-3) break;"),
    M("trim-plant-state-bias-sign", "core/src/trim.cpp", "trim.surface_rad - Vec3::Constant(actuator.bias_rad);",
      "trim.surface_rad + Vec3::Constant(actuator.bias_rad);"),
    M("trim-linearize-B-half-step", "core/src/trim.cpp", "lin.B.col(j) = (f(trim.x, dp) - f(trim.x, dm)) / (2.0 * h);",
      "lin.B.col(j) = (f(trim.x, dp) - f(trim.x, dm)) / h;"),
    M("trim-mode-zeta-sign", "core/src/trim.cpp", "m.zeta = m.wn > 0.0 ? -m.re / m.wn : 0.0;",
      "m.zeta = m.wn > 0.0 ? m.re / m.wn : 0.0;"),
    M("trim-spiral-is-fastest-real-root", "core/src/trim.cpp", "m.spiral = makeMode(real_roots.back());",
      "m.spiral = makeMode(real_roots.front());"),
]

# Mutations that survive on purpose, with the reason (equivalent or unobservable).
EXPECTED_SURVIVORS: dict[str, str] = {}


def locate(m: Mutation) -> tuple[int, int]:
    """(offset, line) of the mutated occurrence in the repository's file; raises on a mismatch."""
    path = REPO / m.file
    if not path.is_file():
        raise SystemExit(f"mutation {m.id}: no file {m.file}")
    if "\n" in m.original or "\n" in m.replacement:
        raise SystemExit(f"mutation {m.id}: original and replacement must be single-line")
    text = path.read_text()
    offsets = [mt.start() for mt in re.finditer(re.escape(m.original), text)]
    if not offsets:
        raise SystemExit(f"mutation {m.id}: original text not found in {m.file}: {m.original!r}")
    if m.nth == 0 and len(offsets) != 1:
        raise SystemExit(f"mutation {m.id}: original text occurs {len(offsets)} times in {m.file}; set nth")
    if m.nth > len(offsets):
        raise SystemExit(f"mutation {m.id}: nth={m.nth} but the text occurs {len(offsets)} times in {m.file}")
    off = offsets[(m.nth or 1) - 1]
    return off, text.count("\n", 0, off) + 1


def repo_files() -> list[str]:
    out = subprocess.run(["git", "-C", str(REPO), "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                         check=True, capture_output=True).stdout.decode()
    return [f for f in out.split("\0") if f and (REPO / f).is_file()]


def sync_scratch(src: Path) -> None:
    """Copies the work tree's files into src, rewriting only files whose bytes differ (keeps mtimes for ninja)."""
    for rel in repo_files():
        s, d = REPO / rel, src / rel
        data = s.read_bytes()
        if d.is_file() and d.read_bytes() == data:
            continue
        d.parent.mkdir(parents=True, exist_ok=True)
        d.write_bytes(data)
        shutil.copymode(s, d)


class HeavyLock:
    def __enter__(self):
        self.f = open(LOCK, "a")
        fcntl.flock(self.f, fcntl.LOCK_EX)
        return self

    def __exit__(self, *exc):
        fcntl.flock(self.f, fcntl.LOCK_UN)
        self.f.close()


def run(cmd: list[str], timeout: float | None = None, cwd: Path | None = None) -> tuple[int, str]:
    try:
        p = subprocess.run(["nice", "-n", "10", *cmd], cwd=cwd, capture_output=True, text=True, timeout=timeout)
        return p.returncode, p.stdout + p.stderr
    except subprocess.TimeoutExpired as e:
        out = (e.stdout or b"").decode(errors="replace") if isinstance(e.stdout, bytes) else (e.stdout or "")
        return -9999, out


def build(build_dir: Path, jobs: int) -> tuple[bool, str]:
    rc, out = run(["cmake", "--build", str(build_dir), "-j", str(jobs), "--target", *TARGETS])
    return rc == 0, out


def run_tests(build_dir: Path, timeout: float) -> tuple[str, list[str], float]:
    """('passed' | 'failed' | 'timeout' | 'crashed', failing tests, seconds) of the suite, core binary first."""
    t0 = time.monotonic()
    for b in BINARIES:
        rc, out = run([str(build_dir / b), "--gtest_brief=1"], timeout=timeout)
        if rc == 0:
            continue
        name = Path(b).name
        if rc == -9999:
            return "timeout", [f"{name} (over {timeout:.0f} s)"], time.monotonic() - t0
        failed = sorted(set(re.findall(r"^\[  FAILED  \] ([A-Za-z0-9_/.]+)", out, re.M)))
        if not failed:
            return "crashed", [f"{name} (exit {rc})"], time.monotonic() - t0
        return "failed", failed, time.monotonic() - t0
    return "passed", [], time.monotonic() - t0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scratch", type=Path, default=Path(f"/tmp/fcs-mutation-{os.getuid()}"))
    ap.add_argument("--only", default="", help="comma-separated mutation ids")
    ap.add_argument("--timeout", type=float, default=180.0, help="seconds per test binary run")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--list", action="store_true", help="print the mutations and exit")
    args = ap.parse_args()

    ids = [m.id for m in MUTATIONS]
    dup = {i for i in ids if ids.count(i) > 1}
    if dup:
        raise SystemExit(f"duplicate mutation ids: {sorted(dup)}")
    chosen = MUTATIONS
    if args.only:
        wanted = [w.strip() for w in args.only.split(",") if w.strip()]
        unknown = [w for w in wanted if w not in ids]
        if unknown:
            raise SystemExit(f"unknown mutation ids: {unknown}")
        chosen = [m for m in MUTATIONS if m.id in wanted]
    where = {m.id: locate(m) for m in chosen}  # every original checked before anything is built
    if args.list:
        for m in chosen:
            print(f"{m.id:40s} {m.file}:{where[m.id][1]}  {m.original!r} -> {m.replacement!r}")
        return 0

    src, build_dir = args.scratch / "src", args.scratch / "build"
    src.mkdir(parents=True, exist_ok=True)
    sync_scratch(src)
    with HeavyLock():
        if not (build_dir / "build.ninja").exists():
            rc, out = run(["cmake", "-S", str(src), "-B", str(build_dir), "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                           "-DFCS_BUILD_BENCH=OFF", "-DFCS_BUILD_DDS=OFF"])
            if rc != 0:
                print(out)
                raise SystemExit(2)
        ok, out = build(build_dir, args.jobs)
        if not ok:
            print(out[-4000:])
            print("baseline build failed", file=sys.stderr)
            return 2
        verdict, failed, secs = run_tests(build_dir, args.timeout)
    if verdict != "passed":
        print(f"baseline suite is not green ({verdict}: {failed}); nothing to measure", file=sys.stderr)
        return 2
    print(f"baseline: suite passes in {secs:.1f} s; {len(chosen)} mutations", flush=True)

    rows = []
    for i, m in enumerate(chosen, 1):
        path = src / m.file
        original_text = (REPO / m.file).read_text()
        off, line = where[m.id]
        mutated = original_text[:off] + m.replacement + original_text[off + len(m.original):]
        t0 = time.monotonic()
        try:
            path.write_text(mutated)
            with HeavyLock():
                ok, out = build(build_dir, args.jobs)
                if ok:
                    verdict, failed, _ = run_tests(build_dir, args.timeout)
                else:
                    verdict, failed = "build error", [out.strip().splitlines()[-1] if out.strip() else ""]
        finally:
            path.write_text(original_text)
        status = {"failed": "killed", "timeout": "killed", "crashed": "killed", "passed": "SURVIVED"}.get(verdict, verdict)
        if status == "SURVIVED" and m.id in EXPECTED_SURVIVORS:
            status = "survived (expected)"
        rows.append((m, line, status, verdict, failed))
        by = ", ".join(failed[:3]) + (f" (+{len(failed) - 3})" if len(failed) > 3 else "")
        print(f"[{i}/{len(chosen)}] {m.id}: {status} {by} ({time.monotonic() - t0:.0f} s)", flush=True)

    # restore the scratch build to the unmutated code, so the next run starts incremental and clean
    with HeavyLock():
        build(build_dir, args.jobs)

    print()
    print("| # | mutation | file:line | result | by |")
    print("|---|---|---|---|---|")
    for i, (m, line, status, verdict, failed) in enumerate(rows, 1):
        by = ", ".join(failed[:3]) + (f" (+{len(failed) - 3} more)" if len(failed) > 3 else "")
        if verdict in ("timeout", "crashed"):
            by = f"{verdict}: {by}"
        if status.startswith("survived"):
            by = EXPECTED_SURVIVORS[m.id]
        print(f"| {i} | {m.id} | {m.file.removeprefix('core/src/')}:{line} | {status} | {by} |")
    killed = sum(r[2] == "killed" for r in rows)
    survivors = [r[0].id for r in rows if r[2] == "SURVIVED"]
    expected = [r[0].id for r in rows if r[2] == "survived (expected)"]
    errors = [r[0].id for r in rows if r[2] == "build error"]
    print(f"\n{len(rows)} mutations: {killed} killed, {len(survivors)} survived unexpectedly, "
          f"{len(expected)} survived as expected (equivalent/unobservable), {len(errors)} build errors")
    if survivors:
        print("survivors: " + ", ".join(survivors))
    if errors:
        print("build errors: " + ", ".join(errors))
    return 0 if not survivors and not errors else 1


if __name__ == "__main__":
    sys.exit(main())
