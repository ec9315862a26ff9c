"""Waiting for what a process writes to its log."""
import time
from pathlib import Path


def first_line(path, what):
    """The first line of the file that holds `what`, or None."""
    for line in Path(path).read_text().splitlines():
        if what in line:
            return line
    return None


def wait_for_line(path, what, timeout_s):
    """Polls the file (every 10 ms) until a line holds `what`; returns time.monotonic() then.
    Raises AssertionError, with the file, after timeout_s."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if Path(path).exists() and first_line(path, what):
            return time.monotonic()
        time.sleep(0.01)
    raise AssertionError(f"no '{what}' in {path} within {timeout_s} s:\n"
                         f"{Path(path).read_text() if Path(path).exists() else '(no log)'}")


def wait_for_log(nodes, name, text, timeout=30):
    """Until process NAME of nodes (a NodeSet or NodeProcesses) has logged text; fails at once
    when it exits first, so a node that died is not waited for."""
    deadline = time.monotonic() + timeout
    while text not in nodes.log(name):
        assert nodes.procs[name].poll() is None, f"{name} exited:\n{nodes.log(name)}"
        assert time.monotonic() < deadline, f"no '{text}' from {name}:\n{nodes.log(name)}"
        time.sleep(0.05)


def tail(text, n=25):
    """The last n lines of text."""
    return "\n".join(text.splitlines()[-n:])
