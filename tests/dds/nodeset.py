"""Start and stop the fcs node processes of a test, by PID, always.

A whole set is started the way a user starts it, through fcs_launch (NodeSet.launch: the
set file, the start order, READY from fcs/health, the supervision); NodeSet.start starts one
process by itself, for the tests whose subject is a single node or an order of starts that
no launcher makes (start-order independence, a node without its peers, a set split across
hosts, an intruder)."""
import os
import signal
import subprocess
import time
from pathlib import Path

NODES = ("reference", "ekf", "noise", "controller")
SHM_PREFIXES = ("fastrtps_", "fast_datasharing_")  # Fast DDS SHM transport and data-sharing files


class NodeSet:
    def __init__(self, bin_dir, run_dir, domain, mode="lockstep"):
        self.bin_dir, self.run_dir, self.domain, self.mode = Path(bin_dir), Path(run_dir), domain, mode
        self.procs = {}
        self.run_dir.mkdir(parents=True, exist_ok=True)

    def start(self, name, *args, prefix=()):
        """prefix: a command that execs the node, e.g. ("ip", "netns", "exec", NS): the PID stays the node's."""
        exe = self.bin_dir / name
        with open(self.run_dir / f"{name}.log", "w") as log:  # (the node keeps its own copy of the fd)
            self.procs[name] = subprocess.Popen([*prefix, str(exe), "--domain", str(self.domain), *args],
                                                stdout=log, stderr=subprocess.STDOUT)
        return self.procs[name]

    def start_node(self, node, *args, prefix=()):
        # (prefix only when given: subclasses override start(name, *args))
        return self.start(f"fcs_{node}_node", "--mode", self.mode, *args, **({"prefix": prefix} if prefix else {}))

    def launch(self, node_set, *args, name="fcs_launch", prefix=()):
        """fcs_launch run --set NODE_SET (a shipped set or a file) with this set's domain and mode,
        its run directory RUN/NAME (every node's log and PID there), output in RUN/NAME.log."""
        exe = self.bin_dir / "fcs_launch"
        with open(self.run_dir / f"{name}.log", "w") as log:
            self.procs[name] = subprocess.Popen(
                [*prefix, str(exe), "run", "--set", node_set, "--mode", self.mode, "--domain", str(self.domain),
                 "--run-dir", str(self.run_dir / name), *args], stdout=log, stderr=subprocess.STDOUT)
        return self.procs[name]

    def launched_log(self, node, name="fcs_launch"):
        """The log of a node that fcs_launch NAME started."""
        return (self.run_dir / name / f"{node}.log").read_text()

    def wait(self, name, timeout):
        return self.procs[name].wait(timeout=timeout)

    def stop_all(self, grace_s=5.0):
        for p in self.procs.values():
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        deadline = time.monotonic() + grace_s
        for p in self.procs.values():
            try:
                p.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()

    def log(self, name):
        return (self.run_dir / f"{name}.log").read_text()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop_all()


def exe_name(pid):
    try:
        return os.path.basename(Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")[0].decode())
    except (OSError, IndexError):
        return ""


def shm_files():
    try:
        return {n for n in os.listdir("/dev/shm") if n.startswith(SHM_PREFIXES)}
    except OSError:
        return set()


def shm_holders():
    """{/dev/shm file name: [(pid, exe)]} of the files live processes map or hold open (root sees every process)."""
    held = {}
    for pid in filter(str.isdigit, os.listdir("/proc")):
        names = set()
        try:
            for line in open(f"/proc/{pid}/maps"):
                i = line.find("/dev/shm/")
                if i >= 0:
                    names.add(line[i + 9:].split()[0])
            for fd in os.listdir(f"/proc/{pid}/fd"):
                target = os.readlink(f"/proc/{pid}/fd/{fd}")
                if target.startswith("/dev/shm/"):
                    names.add(target[9:].split()[0])
        except OSError:
            continue
        for n in names:
            held.setdefault(n, []).append((int(pid), exe_name(pid)))
    return held


def remove_leaked_shm(before):
    """Removes the /dev/shm files that appeared since `before` (a shm_files() set) and
    that no live process holds: those of a node the test killed with SIGKILL, which
    could not remove them itself. Returns their names."""
    leaked = sorted(shm_files() - before - set(shm_holders()))
    for name in leaked:
        try:
            os.unlink(f"/dev/shm/{name}")
        except OSError:
            pass
    return leaked
