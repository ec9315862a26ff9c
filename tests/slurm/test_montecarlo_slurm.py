#!/usr/bin/env python3
"""launch_scripts/montecarlo_slurm.sh against a real Slurm (Debian 12's slurm-wlm 22.05 + munge).

The test starts a one-node cluster of its own, as root, inside a network namespace
of its own (only lo in it: nothing it runs can reach another host):

  munged    its own key (mungekey, mode 0400), socket, PID, seed and log in a temp dir
  slurmctld -D, slurmd -D -N localhost: slurm.conf in the temp dir (SlurmctldHost=
            localhost, NodeName=localhost CPUs=2, one partition, proctrack/linuxproc,
            task/none, no accounting: sacct says "accounting storage is disabled",
            so the script's --wait reads squeue --states=all); SLURM_CONF points
            every client at it

and checks, once sinfo shows the node idle:

  1. --runs 40 --shards 4 --duration 5 --wait exits 0, and the merged summary.json
     and runs.csv are byte for byte those of the one-machine `fcs_sim montecarlo`
     with the same options;
  2. a shard that fails (its output directory DIR/shards/2 is a plain file, so
     fcs_sim cannot write there) makes --wait exit 1 naming shard 2 and its log,
     and no other shard; once the file is gone, --resubmit 2 --wait exits 0 with
     the same bytes as the one-machine campaign;
  3. figures: the throughput (runs/s, wall clock from the script's start to the
     end of its --wait) of a --throughput-runs campaign (default 200) in 2 shards
     against `fcs_sim montecarlo --jobs 2` on this machine; the merged result is
     byte-equal there too.

Every daemon it started is stopped by its PID (and any process left in the
namespace, every one of them started by this test), the namespace is deleted,
also on failure. The temp dir is removed on success and kept (path printed) on
failure.

Exit 77 (ctest SKIP_RETURN_CODE) with the reason when Slurm cannot be started here:
not root, no iproute2, slurm-wlm or munge not installed (launch_scripts/install_deps.sh
installs them), no network namespace, or the daemons do not come up (their logs
printed).

  python3 tests/slurm/test_montecarlo_slurm.py --fcs-sim BUILD/nodes/sim/fcs_sim
      [--script launch_scripts/montecarlo_slurm.sh] [--throughput-runs N] [--keep]
"""
import argparse
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
SKIP = 77


class Skip(Exception):
    pass


class Failure(Exception):
    pass


def log(msg):
    print(f"[slurm test {time.strftime('%H:%M:%S')}] {msg}", flush=True)


def check(cond, msg):
    if not cond:
        raise Failure(msg)


class Cluster:
    """munged + slurmctld + slurmd in a network namespace of their own."""

    def __init__(self, tmp: Path):
        self.tmp = tmp
        self.ns = f"fcs_slurm_{os.getpid()}"
        self.ns_made = False
        self.procs = {}  # name -> Popen
        self.env = dict(os.environ, SLURM_CONF=str(tmp / "slurm.conf"))

    # -- running things inside the namespace
    def cmd(self, argv):
        return ["ip", "netns", "exec", self.ns, *argv]

    def run(self, argv, timeout=60, check_rc=True, **kw):
        r = subprocess.run(self.cmd(argv), env=self.env, capture_output=True, text=True, timeout=timeout, **kw)
        if check_rc and r.returncode != 0:
            raise Failure(f"{' '.join(argv)} exited {r.returncode}:\n{r.stdout}{r.stderr}")
        return r

    def start(self, name, argv):
        out = open(self.tmp / "log" / f"{name}.out", "w")
        # `ip netns exec` execs the command: the PID is the daemon's own.
        p = subprocess.Popen(self.cmd(argv), env=self.env, stdout=out, stderr=subprocess.STDOUT,
                             cwd=self.tmp, start_new_session=True)
        out.close()
        self.procs[name] = p
        log(f"started {name} (PID {p.pid})")
        return p

    def logs(self):
        text = ""
        for f in sorted((self.tmp / "log").glob("*")):
            if f.is_file() and f.suffix in (".out", ".log"):
                lines = f.read_text(errors="replace").splitlines()[-15:]
                text += f"--- {f} (last lines)\n" + "\n".join(lines) + "\n"
        return text

    # -- setup
    def setup(self):
        t = self.tmp
        for d in ("munge", "state", "spool", "log"):
            (t / d).mkdir(mode=0o700)
        key = t / "munge" / "munge.key"
        if shutil.which("mungekey"):
            subprocess.run(["mungekey", "--create", "--keyfile", str(key)], check=True, capture_output=True)
        else:
            key.write_bytes(os.urandom(128))
        key.chmod(0o400)
        r = subprocess.run(["ip", "netns", "add", self.ns], capture_output=True, text=True)
        if r.returncode != 0:
            raise Skip(f"cannot make a network namespace (ip netns add {self.ns}): {r.stderr.strip()}")
        self.ns_made = True
        # 127.0.0.2 on lo too: Slurm resolves "localhost" with getaddrinfo(AF_INET, AI_ADDRCONFIG),
        # and glibc answers that only when an IPv4 address other than 127.0.0.1 is configured
        # (a namespace with only lo gets "Name or service not known"). It stays on lo.
        subprocess.run(self.cmd(["sh", "-c", "ip link set lo up && ip addr add 127.0.0.2/32 dev lo"]), check=True)
        (t / "slurm.conf").write_text(self.slurm_conf())
        (t / "cgroup.conf").write_text(self.cgroup_conf())

    def slurm_conf(self):
        t = self.tmp
        return f"""# A one-node cluster for tests/slurm/test_montecarlo_slurm.py (localhost only).
ClusterName=fcstest
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={t}/munge/munge.socket
SlurmctldPort=6817
SlurmdPort=6818
StateSaveLocation={t}/state
SlurmdSpoolDir={t}/spool
SlurmctldPidFile={t}/slurmctld.pid
SlurmdPidFile={t}/slurmd.pid
SlurmctldLogFile={t}/log/slurmctld.log
SlurmdLogFile={t}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
# A record of every ended job, for a look afterwards; sacct -c reads it, but Slurm 22.05's
# filetxt reader knows no array fields (it lists array tasks by their raw job ids).
JobCompType=jobcomp/filetxt
JobCompLoc={t}/log/jobcomp.txt
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
SlurmdTimeout=60
NodeName=localhost CPUs=2 State=UNKNOWN
PartitionName=fcstest Nodes=localhost Default=YES MaxTime=INFINITE State=UP
"""

    def cgroup_conf(self):
        # slurmd 22.05 loads a cgroup plugin even with proctrack/linuxproc and task/none; its
        # "autodetect" fails where /sys/fs/cgroup is a tmpfs holding v1 hierarchies without the
        # mount it looks for (gVisor), so name the version that is mounted.
        fstype = ""
        with open("/proc/mounts") as f:
            for line in f:
                parts = line.split()
                if len(parts) >= 3 and parts[1] == "/sys/fs/cgroup":
                    fstype = parts[2]
        if fstype == "cgroup2":
            return "CgroupPlugin=cgroup/v2\nIgnoreSystemd=yes\n"
        return "CgroupPlugin=cgroup/v1\n"

    def start_all(self):
        t = self.tmp
        sock = t / "munge" / "munge.socket"
        self.start("munged", ["munged", "--foreground", "--force", f"--key-file={t}/munge/munge.key",
                              f"--socket={sock}", f"--pid-file={t}/munge/munged.pid",
                              f"--log-file={t}/log/munged.log", f"--seed-file={t}/munge/munged.seed"])
        self.wait_for("munged", lambda: sock.exists() and subprocess.run(
            f"munge -n -S {sock} | unmunge -S {sock}", shell=True, capture_output=True).returncode == 0, 15)
        self.start("slurmctld", ["slurmctld", "-D", "-f", str(t / "slurm.conf")])
        self.wait_for("slurmctld", lambda: self.run(["scontrol", "ping"], timeout=20, check_rc=False)
                      .stdout.find("UP") >= 0, 30)
        self.start("slurmd", ["slurmd", "-D", "-f", str(t / "slurm.conf"), "-N", "localhost"])
        self.wait_for("slurmd (node idle in sinfo)", lambda: self.run(
            ["sinfo", "-h", "-n", "localhost", "-o", "%t"], timeout=20, check_rc=False).stdout.strip() == "idle", 30)

    def wait_for(self, what, pred, timeout):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            for name, p in self.procs.items():
                if p.poll() is not None:
                    raise Skip(f"{name} exited {p.returncode} at start: Slurm cannot run here\n{self.logs()}")
            try:
                if pred():
                    log(f"{what} up")
                    return
            except subprocess.TimeoutExpired:
                pass
            time.sleep(0.3)
        raise Skip(f"{what} not up within {timeout} s: Slurm cannot run here\n{self.logs()}")

    # -- teardown: every process this test started, by PID
    def stop(self):
        if "slurmctld" in self.procs and self.procs["slurmctld"].poll() is None:
            # Jobs still running (a failed test) end first: slurmstepd is not slurmd's child.
            self.run(["scancel", "--full", "--user", "root"], timeout=20, check_rc=False)
            end = time.monotonic() + 10
            while time.monotonic() < end:
                r = self.run(["squeue", "-h", "-t", "running,completing", "-o", "%i"], timeout=20, check_rc=False)
                if r.returncode != 0 or not r.stdout.strip():
                    break
                time.sleep(0.5)
        for name in ("slurmd", "slurmctld", "munged"):
            p = self.procs.get(name)
            if p is None or p.poll() is not None:
                continue
            p.send_signal(signal.SIGTERM)
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                log(f"{name} (PID {p.pid}) ignored SIGTERM for 10 s: SIGKILL")
                p.kill()
                p.wait(5)
            log(f"stopped {name} (PID {p.pid}, exit {p.returncode})")
        if self.ns_made:
            # Whatever is left in the namespace was started by this test (job steps).
            r = subprocess.run(["ip", "netns", "pids", self.ns], capture_output=True, text=True)
            for pid in r.stdout.split():
                log(f"process {pid} left in the namespace: SIGKILL")
                try:
                    os.kill(int(pid), signal.SIGKILL)
                except ProcessLookupError:
                    pass
            subprocess.run(["ip", "netns", "delete", self.ns], check=False)
            log(f"deleted namespace {self.ns}")


def read(p: Path) -> bytes:
    check(p.is_file(), f"{p} was not written")
    return p.read_bytes()


def same_campaign(got: Path, ref: Path, what):
    for name in ("summary.json", "runs.csv"):
        a, b = read(got / name), read(ref / name)
        check(a == b, f"{what}: {got / name} ({len(a)} bytes) differs from the one-machine {ref / name} ({len(b)} bytes)")
    log(f"{what}: summary.json and runs.csv byte-equal to the one-machine campaign")


def job_breakdown(cluster, out: Path):
    """Queue wait, shard run, dependency-to-merge wait and merge run from the jobs' times."""
    import json
    from datetime import datetime
    subs = json.loads((out / "slurm.json").read_text())["submissions"]
    ids = ",".join(s["job_id"] for s in subs)
    r = cluster.run(["squeue", "-h", "-r", "-t", "all", "-j", ids, "-o", "%i|%V|%S|%e"], check_rc=False)
    t = {}
    for line in r.stdout.split():
        ref, *times = line.split("|")
        try:
            t[ref] = [datetime.fromisoformat(x).timestamp() for x in times]
        except ValueError:
            return f"(no times: {r.stdout.strip()})"
    merge = subs[-1]["job_id"]
    shards = [v for k, v in t.items() if k != merge]
    if merge not in t or not shards:
        return f"(no times: {r.stdout.strip()})"
    submit = min(v[0] for v in shards)
    first_start, last_end = min(v[1] for v in shards), max(v[2] for v in shards)
    m = t[merge]
    return (f"submit to first shard start {first_start - submit:.0f} s, shards running "
            f"{last_end - first_start:.0f} s, last shard end to merge start {m[1] - last_end:.0f} s, "
            f"merge {m[2] - m[1]:.0f} s")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--fcs-sim", required=True, type=Path)
    ap.add_argument("--script", type=Path, default=REPO / "launch_scripts" / "montecarlo_slurm.sh")
    ap.add_argument("--throughput-runs", type=int, default=200)
    ap.add_argument("--keep", action="store_true", help="keep the temp dir")
    args = ap.parse_args()
    fcs_sim, script = args.fcs_sim.resolve(), args.script.resolve()
    # build dir: the script runs BUILD/nodes/sim/fcs_sim
    build = fcs_sim.parent.parent.parent

    missing = [b for b in ("slurmctld", "slurmd", "sbatch", "squeue", "sinfo", "scontrol", "scancel",
                           "munged", "munge", "unmunge") if shutil.which(b) is None]
    if os.geteuid() != 0:
        print("SKIP: the test starts munged, slurmctld and slurmd in a network namespace of its own: needs root")
        return SKIP
    if shutil.which("ip") is None:
        print("SKIP: no ip (iproute2) for the test's network namespace")
        return SKIP
    if missing:
        print(f"SKIP: not installed: {' '.join(missing)} (Debian packages slurm-wlm and munge: "
              "launch_scripts/install_deps.sh installs them)")
        return SKIP

    tmp = Path(tempfile.mkdtemp(prefix="fcs_slurm_"))
    cluster = Cluster(tmp)
    ok = skipped = False
    t_start = time.monotonic()

    def on_signal(sig, _frame):
        raise Failure(f"signal {sig}")

    signal.signal(signal.SIGTERM, on_signal)
    try:
        check(fcs_sim.is_file(), f"no fcs_sim at {fcs_sim}")
        check("--shard" in subprocess.run([str(fcs_sim), "montecarlo", "--help"], capture_output=True,
                                          text=True).stdout, f"{fcs_sim} has no montecarlo --shard")
        cluster.setup()
        cluster.start_all()
        log(f"cluster up in {time.monotonic() - t_start:.1f} s")

        def fcs_local(out: Path, runs, extra):
            cmd = [str(fcs_sim), "montecarlo", "--runs", str(runs), "--jobs", "2", "--no-progress", "--out", str(out), *extra]
            t0 = time.monotonic()
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
            check(r.returncode == 0, f"{' '.join(cmd)} exited {r.returncode}:\n{r.stdout}{r.stderr}")
            return time.monotonic() - t0

        def script_run(argv, timeout=300):
            cmd = [str(script), *argv, "--poll", "1"]
            t0 = time.monotonic()
            r = cluster.run(cmd, timeout=timeout, check_rc=False)
            dt = time.monotonic() - t0
            print(f"$ {' '.join(cmd)}   (exit {r.returncode}, {dt:.1f} s)\n{r.stdout}{r.stderr}", flush=True)
            return r, dt

        # 1. four shards == one machine
        opts = ["--seed", "7", "--duration", "5"]
        fcs_local(tmp / "ref40", 40, opts)
        c1 = tmp / "c1"
        r, _ = script_run(["--runs", "40", "--shards", "4", "--out", str(c1), "--build", str(build), *opts, "--wait"])
        check(r.returncode == 0, f"--wait exited {r.returncode}, wanted 0")
        check((c1 / "slurm.json").is_file(), "no slurm.json")
        check(len(list((c1 / "logs").glob("shard-*.log"))) == 4, f"not 4 shard logs in {c1 / 'logs'}")
        same_campaign(c1, tmp / "ref40", "4 shards on Slurm")

        # 2. a failed shard, named; resubmitted alone
        c2 = tmp / "c2"
        (c2 / "shards").mkdir(parents=True)
        (c2 / "shards" / "2").write_text("a file where shard 2's output directory goes: shard 2 fails\n")
        r, _ = script_run(["--runs", "40", "--shards", "4", "--out", str(c2), "--build", str(build), *opts, "--wait"])
        check(r.returncode == 1, f"--wait with a failing shard exited {r.returncode}, wanted 1")
        logs2 = list((c2 / "logs").glob("shard-2.*.log"))
        check(len(logs2) == 1, f"no log of shard 2 in {c2 / 'logs'}")
        check("shard 2 failed" in r.stderr and str(logs2[0]) in r.stderr,
              f"--wait did not name shard 2 and its log {logs2[0]}")
        for i in (0, 1, 3):
            check(f"shard {i} failed" not in r.stderr, f"--wait named shard {i} as failed")
        check(not (c2 / "summary.json").exists(), "a summary.json although shard 2 failed")
        (c2 / "shards" / "2").unlink()
        r, _ = script_run(["--resubmit", "2", "--out", str(c2), "--wait"])
        check(r.returncode == 0, f"--resubmit 2 --wait exited {r.returncode}, wanted 0")
        same_campaign(c2, tmp / "ref40", "4 shards, shard 2 resubmitted")
        # bad arguments: exit 2, naming the argument
        r, _ = script_run(["--resubmit", "9", "--out", str(c2)])
        check(r.returncode == 2 and "--resubmit" in r.stderr, f"--resubmit 9 of 4 shards: exit {r.returncode}, wanted 2")
        r, _ = script_run(["--runs", "40", "--shards", "0", "--out", str(tmp / "c3"), "--build", str(build)])
        check(r.returncode == 2 and "--shards" in r.stderr, f"--shards 0: exit {r.returncode}, wanted 2")
        r, _ = script_run(["--runs", "40", "--shards", "4", "--out", str(c1), "--build", str(build)])
        check(r.returncode == 2 and "slurm.json" in r.stderr, f"--out of a submitted campaign: exit {r.returncode}, wanted 2")

        # 3. figures: 2 shards on the local Slurm vs --jobs 2 on this machine
        n = args.throughput_runs
        topts = ["--seed", "11"]
        t_local = fcs_local(tmp / "ref_tp", n, topts)
        c4 = tmp / "c4"
        r, t_slurm = script_run(["--runs", str(n), "--shards", "2", "--out", str(c4), "--build", str(build), *topts, "--wait"])
        check(r.returncode == 0, f"the throughput campaign exited {r.returncode}")
        same_campaign(c4, tmp / "ref_tp", f"{n} runs in 2 shards")
        breakdown = job_breakdown(cluster, c4)
        print(f"FIGURES: {n}-run campaign (scenario's duration, seed 11): "
              f"fcs_sim montecarlo --jobs 2: {t_local:.1f} s = {n / t_local:.1f} runs/s; "
              f"local Slurm, 2 shards x 1 CPU (submit to merged, --wait --poll 1): {t_slurm:.1f} s = "
              f"{n / t_slurm:.1f} runs/s; the engine's overhead {t_slurm - t_local:+.1f} s "
              f"({(t_slurm / t_local - 1) * 100:+.0f} %)", flush=True)
        print(f"FIGURES: where the Slurm time went (the controller's times, whole seconds): {breakdown}", flush=True)
        ok = True
    except Skip as e:
        print(f"SKIP: {e}", flush=True)
        skipped = True
    except Failure as e:
        print(f"FAIL: {e}", flush=True)
        print(cluster.logs(), flush=True)
    finally:
        cluster.stop()
        if (ok or skipped) and not args.keep:
            shutil.rmtree(tmp, ignore_errors=True)
        else:
            log(f"kept {tmp}")
        log(f"total {time.monotonic() - t_start:.1f} s")
    return SKIP if skipped else 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
