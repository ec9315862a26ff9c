"""Start and stop the fcs node processes of a test, by PID, always."""
import signal
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "launch_scripts"))
# The free helpers moved to fcs_harness (bench/ uses them too); importable from here as before.
from fcs_harness.nodes import NODES, exe_name  # noqa: E402
from fcs_harness.shm import SHM_PREFIXES, remove_leaked_shm, shm_files, shm_holders  # noqa: E402

__all__ = ["NodeSet", "NODES", "SHM_PREFIXES", "exe_name", "remove_leaked_shm", "shm_files", "shm_holders"]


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
