"""The fcs nodes: their names, and starting and stopping their processes, by PID, always."""
import os
import signal
import subprocess
import time
from pathlib import Path

NODES = ("reference", "ekf", "noise", "controller")  # fcs_NAME_node; the plant, which steps the set, aside


def exe_name(pid):
    """The executable name PID runs ("" once it is gone)."""
    try:
        return os.path.basename(Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")[0].decode())
    except (OSError, IndexError):
        return ""


class NodeProcesses:
    """The node processes of one run on one DDS domain, all stopped by PID on exit (SIGTERM,
    then SIGKILL). A whole set is started the way a user starts it, through fcs_launch
    (launch: the set file, the start order, READY from fcs/health, the supervision); start
    starts one process by itself, for a subject that is a single node or an order of starts
    no launcher makes (start-order independence, a node without its peers, a set split
    across hosts, an intruder)."""

    def __init__(self, bin_dir, run_dir, domain, mode="lockstep"):
        self.bin_dir, self.run_dir, self.domain, self.mode = Path(bin_dir), Path(run_dir), domain, mode
        self.procs = {}
        self.run_dir.mkdir(parents=True, exist_ok=True)

    def start(self, name, *args, prefix=()):
        """bin_dir/NAME, output in run_dir/NAME.log. prefix: a command that execs the node, e.g.
        ("ip", "netns", "exec", NS): the PID stays the node's."""
        with open(self.run_dir / f"{name}.log", "w") as log:  # (the node keeps its own copy of the fd)
            self.procs[name] = subprocess.Popen([*prefix, str(self.bin_dir / name), "--domain", str(self.domain),
                                                 *args], stdout=log, stderr=subprocess.STDOUT)
        return self.procs[name]

    def start_node(self, node, *args, prefix=()):
        # (prefix only when given: subclasses override start(name, *args))
        return self.start(f"fcs_{node}_node", "--mode", self.mode, *args, **({"prefix": prefix} if prefix else {}))

    def launch(self, node_set, *args, name="fcs_launch", prefix=()):
        """fcs_launch run --set NODE_SET (a shipped set or a file) on this domain, in this mode; its
        run directory run_dir/NAME (every node's log and PID there), its output run_dir/NAME.log."""
        with open(self.run_dir / f"{name}.log", "w") as log:
            self.procs[name] = subprocess.Popen(
                [*prefix, str(self.bin_dir / "fcs_launch"), "run", "--set", node_set, "--mode", self.mode,
                 "--domain", str(self.domain), "--run-dir", str(self.run_dir / name), *args],
                stdout=log, stderr=subprocess.STDOUT)
        return self.procs[name]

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
