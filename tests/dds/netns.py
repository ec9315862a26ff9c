"""Run a command inside a private network namespace (loopback only) when root.

Nothing the node set sends can then leave the machine, whatever the XML
profile says. Without root, the command runs as is and relies on the
local-only default profile (shared memory + UDPv4 on 127.0.0.1).
"""
import os
import shutil
import subprocess
import uuid


def run_isolated(argv, timeout):
    if os.geteuid() != 0 or shutil.which("ip") is None:
        return subprocess.run(argv, timeout=timeout).returncode
    name = "fcs_test_" + uuid.uuid4().hex[:8]
    subprocess.run(["ip", "netns", "add", name], check=True)
    try:
        setup = "ip link set lo up; ip link set lo multicast on; ip route replace 224.0.0.0/4 dev lo"
        subprocess.run(["ip", "netns", "exec", name, "sh", "-c", setup], check=True)
        return subprocess.run(["ip", "netns", "exec", name, *argv], timeout=timeout).returncode
    finally:
        subprocess.run(["ip", "netns", "delete", name], check=False)
