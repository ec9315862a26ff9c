"""Private network namespaces: what runs inside can send nothing beyond the machine,
whatever its XML profile says. They need root and iproute2; without them a command runs
on the host as is and relies on the local-only default profile (shared memory + UDPv4 on
127.0.0.1).
"""
import os
import shutil
import subprocess
import uuid
from pathlib import Path

# Loopback only, multicast routed to it: Fast DDS's default discovery (SPDP multicast) works
# inside, and no other interface exists to leave by (launch_scripts/private_netns.sh does the same).
LOOPBACK_SETUP = "ip link set lo up; ip link set lo multicast on; ip route replace 224.0.0.0/4 dev lo"


def can_isolate():
    """Whether network namespaces can be made here (root and iproute2)."""
    return os.geteuid() == 0 and shutil.which("ip") is not None


def ip(*args, ns=None, check=True):
    """`ip ARGS`, inside namespace NS when given; output captured."""
    argv = ["ip", *(["netns", "exec", ns, "ip"] if ns else []), *args]
    return subprocess.run(argv, check=check, capture_output=True, text=True, timeout=20)


def add_namespace(name):
    """Makes namespace NAME with loopback up and IPv6 off (no router or neighbour solicitations on
    the links added later: only what the nodes send); deletes it again if that fails."""
    ip("netns", "add", name)
    try:
        subprocess.run(["ip", "netns", "exec", name, "sysctl", "-q", "-w", "net.ipv6.conf.all.disable_ipv6=1",
                        "net.ipv6.conf.default.disable_ipv6=1"], check=True, timeout=20)
        ip("link", "set", "lo", "up", ns=name)
    except BaseException:
        subprocess.run(["ip", "netns", "delete", name], check=False, timeout=20)
        raise


def igmp_groups(pid="self"):
    """{interface: [group]} joined in PID's network namespace (/proc/PID/net/igmp), 224.0.0.1 (all
    hosts, always joined) aside; {} once PID is gone."""
    groups, dev = {}, None
    try:
        lines = Path(f"/proc/{pid}/net/igmp").read_text().splitlines()[1:]
    except OSError:
        return groups
    for line in lines:
        f = line.split()
        if not line[:1].isspace():
            dev = f[1].rstrip(":")
        elif f and len(f[0]) == 8:
            group = ".".join(str(int(f[0][i:i + 2], 16)) for i in (6, 4, 2, 0))  # little-endian hex
            if group != "224.0.0.1":
                groups.setdefault(dev, set()).add(group)
    return {d: sorted(g) for d, g in groups.items()}


class LoopbackNamespace:
    """A fresh namespace with LOOPBACK_SETUP while in the with block, deleted on exit; where
    namespaces cannot be made (can_isolate()), the host itself: prefix() is then empty."""

    def __init__(self, tag="fcs_test_"):
        self.name = tag + uuid.uuid4().hex[:8] if can_isolate() else None

    def __enter__(self):
        if self.name:
            subprocess.run(["ip", "netns", "add", self.name], check=True)
            try:
                subprocess.run([*self.prefix(), "sh", "-c", LOOPBACK_SETUP], check=True)
            except BaseException:
                self.__exit__()
                raise
        return self

    def __exit__(self, *exc):
        if self.name:
            subprocess.run(["ip", "netns", "delete", self.name], check=False)

    def prefix(self):
        """The command that execs argv inside (`ip netns exec` execs: the PID stays argv's)."""
        return ["ip", "netns", "exec", self.name] if self.name else []


def run_isolated(argv, timeout):
    """Runs argv in a LoopbackNamespace of its own; returns its exit code."""
    with LoopbackNamespace() as ns:
        return subprocess.run([*ns.prefix(), *argv], timeout=timeout).returncode
