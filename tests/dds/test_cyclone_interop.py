#!/usr/bin/env python3
"""Another vendor's DDS sees the node set (issue 11, part 2): a Cyclone DDS 0.10 subscriber
(tests/dds/cyclone/subscriber.c, its types from our IDL through Cyclone's idlc) joins a
running realtime set on the default profile (fcs_local of config/dds/profiles.xml), as a
user's tool would.

The set flies realtime for DURATION_S seconds (Cyclone starts 1 s after every node is up,
and runs DURATION_S seconds), in a private network namespace: lo up with
multicast on, plus a second interface with 10.200.0.1/24 (multicast on, IPv6 off so the
kernel sends nothing by itself), which holds the namespace's default route and the
224.0.0.0/4 route: a packet that is not pinned to lo would leave by it. The second
interface is a dummy; on a kernel without the dummy driver, a veth whose peer sits alone in
a second namespace of the test (nothing there listens). Cyclone runs with a
CYCLONEDDS_URI written here (interface lo, multicast allowed on it, for discovery).

THEN Cyclone discovered at least 5 participants of the set (DCPSParticipant built-in topic,
by their names); it decoded at least 100 fcs/actuators/command samples; every decoded
sample equals, field by field, the row fcs_record recorded with the same seq (every header
field, the three commands and the mode; exact: both sides print doubles at %.17g, which is
lossless, so the comparison is of the doubles' bits); the second interface's tx_packets
counter is the same after the set ended as before it started, while one datagram sent to
the SPDP group without choosing an interface (the control, after the run) does raise it, so
that the unchanged counter means something; no multicast group was joined on it.

--profiles-file FILE flies the nodes on another profiles file (e.g. the unicast-only
discovery of before, to see the test fail: Cyclone then finds 0 participants).
Needs root and iproute2 (skipped otherwise); the namespaces are deleted at the end, every
process is stopped by its PID.

  python3 tests/dds/test_cyclone_interop.py --bin-dir BUILD/nodes \
      --subscriber BUILD/tests/dds/cyclone/fcs_cyclone_subscriber [--profiles-file FILE]
"""
import argparse
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import unittest
import uuid
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent.parent / "launch_scripts"))
from fcs_harness.netns import can_isolate, igmp_groups  # noqa: E402
from fcs_harness.traces import exact, read_csv  # noqa: E402
from nodeset import NODES, NodeSet  # noqa: E402

ARGS = None
DURATION_S = 10.0
IFACE, IFACE_ADDR, PEER = "fcsside0", "10.200.0.1/24", "fcsside1"
SPDP_GROUP = "239.255.0.1"
SET_NAMES = {f"fcs_{n}_node" for n in NODES} | {"fcs_plant_node", "fcs_record"}
MIN_PARTICIPANTS, MIN_SAMPLES = 5, 100
DOUBLE_FIELDS = ("delta_cmd_rad[0]", "delta_cmd_rad[1]", "delta_cmd_rad[2]")  # the rest are whole numbers (mode: an enum)

CYCLONE_XML = """<?xml version="1.0" encoding="UTF-8" ?>
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" multicast="true"/>
      </Interfaces>
      <AllowMulticast>spdp</AllowMulticast>
    </General>
  </Domain>
</CycloneDDS>
"""


def sh(ns, *argv):
    return subprocess.run(["ip", "netns", "exec", ns, *argv], check=True, capture_output=True, text=True, timeout=20)


def add_second_interface(ns, sink):
    """IFACE in namespace NS: a dummy, or where the kernel has no dummy driver a veth whose peer is
    alone in namespace SINK (created here; nothing listens there). Returns which."""
    if subprocess.run(["ip", "netns", "exec", ns, "ip", "link", "add", IFACE, "type", "dummy"],
                      capture_output=True, timeout=20).returncode == 0:
        return "dummy"
    subprocess.run(["ip", "netns", "add", sink], check=True, timeout=20)
    sh(sink, "sysctl", "-q", "-w", "net.ipv6.conf.default.disable_ipv6=1", "net.ipv6.conf.all.disable_ipv6=1")
    subprocess.run(["ip", "link", "add", IFACE, "netns", ns, "type", "veth", "peer", "name", PEER, "netns", sink],
                   check=True, timeout=20)  # (created straight inside the two namespaces)
    sh(sink, "ip", "link", "set", PEER, "up")
    return "veth (no dummy driver in this kernel)"


def tx_packets():
    return int(Path(f"/sys/class/net/{IFACE}/statistics/tx_packets").read_text())


def fly(run_dir, domain):
    """Inside the namespace: a realtime set with fcs_record, then the Cyclone subscriber; writes results.json."""
    xml = run_dir / "cyclonedds.xml"
    xml.write_text(CYCLONE_XML)
    env = dict(os.environ, CYCLONEDDS_URI=f"file://{xml}")
    profile = ["--profiles-file", ARGS.profiles_file] if ARGS.profiles_file else []
    res = {"tx_before": tx_packets(), "groups": {}}
    with NodeSet(ARGS.bin_dir, run_dir, domain, mode="realtime") as ns:
        ns.start("fcs_record", "--format", "csv", "--mode", "realtime", "--duration", str(DURATION_S + 6), "--out", str(run_dir / "rec"),
                 *profile)
        for node in NODES:
            ns.start_node(node, "--duration", str(DURATION_S + 4), *profile)
        ns.start_node("plant", "--duration", str(DURATION_S), "--expect", *[f"fcs_{n}_node" for n in NODES],
                      "fcs_record", *profile)
        # Cyclone joins the running set, as a user's tool would: once every node is up and flying.
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline and not all("] up: " in ns.log(n) for n in ns.procs):
            time.sleep(0.1)
        time.sleep(1.0)
        with open(run_dir / "cyclone.log", "w") as log:
            cyc = subprocess.Popen([ARGS.subscriber, "--domain", str(domain), "--out", str(run_dir / "cyclone.csv"),
                                    "--duration", str(DURATION_S)], stdout=log, stderr=subprocess.STDOUT, env=env)
        ns.procs["fcs_cyclone_subscriber"] = cyc  # (stopped with the others, by PID, whatever happens)
        t_end = time.monotonic() + DURATION_S + 40
        while ns.procs["fcs_plant_node"].poll() is None and time.monotonic() < t_end:
            for dev, g in igmp_groups().items():
                res["groups"][dev] = sorted(set(res["groups"].get(dev, [])) | set(g))
            time.sleep(0.5)
        res["rc"] = {}
        for name in ["fcs_plant_node", *[f"fcs_{n}_node" for n in NODES], "fcs_record", "fcs_cyclone_subscriber"]:
            try:
                res["rc"][name] = ns.wait(name, timeout=max(1.0, t_end - time.monotonic()))
            except subprocess.TimeoutExpired:
                res["rc"][name] = None  # stopped by stop_all (SIGTERM, then SIGKILL)
    res["tx_after"] = tx_packets()
    # The control: a datagram to the SPDP group without IP_MULTICAST_IF follows the 224.0.0.0/4 route.
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.sendto(b"fcs control", (SPDP_GROUP, 7400 + 250 * domain))
    time.sleep(0.2)
    res["tx_control"] = tx_packets()
    (run_dir / "results.json").write_text(json.dumps(res, indent=1))


class CycloneSeesTheSet(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not can_isolate():
            raise unittest.SkipTest("needs root and iproute2 (a private network namespace)")
        cls.t0 = time.monotonic()
        cls.tmp = Path(tempfile.mkdtemp(prefix="fcs_cyclone_"))
        cls.run_dir = cls.tmp / "run"
        cls.run_dir.mkdir()
        cls.ns = "fcs_cyc_" + uuid.uuid4().hex[:8]
        cls.sink = cls.ns + "_sink"
        subprocess.run(["ip", "netns", "add", cls.ns], check=True, timeout=20)
        try:
            sh(cls.ns, "ip", "link", "set", "lo", "up")
            sh(cls.ns, "ip", "link", "set", "lo", "multicast", "on")
            # IPv6 off on new interfaces before the second one exists: no router or neighbour
            # solicitation, no MLD report from the kernel, so its counter moves only for what a process sends.
            sh(cls.ns, "sysctl", "-q", "-w", "net.ipv6.conf.default.disable_ipv6=1")
            cls.kind = add_second_interface(cls.ns, cls.sink)
            sh(cls.ns, "sysctl", "-q", "-w", f"net.ipv6.conf.{IFACE}.disable_ipv6=1")
            sh(cls.ns, "ip", "addr", "add", IFACE_ADDR, "dev", IFACE)
            sh(cls.ns, "ip", "link", "set", IFACE, "multicast", "on")
            sh(cls.ns, "ip", "link", "set", IFACE, "up")
            sh(cls.ns, "ip", "route", "add", "default", "dev", IFACE)
            sh(cls.ns, "ip", "route", "replace", "224.0.0.0/4", "dev", IFACE)
            cls.routes = sh(cls.ns, "ip", "-4", "route", "show").stdout
            domain = 100 + os.getpid() % 100
            argv = [sys.executable, __file__, "--inner", str(cls.run_dir), str(domain), "--bin-dir", ARGS.bin_dir,
                    "--subscriber", ARGS.subscriber,
                    *(["--profiles-file", ARGS.profiles_file] if ARGS.profiles_file else [])]
            rc = subprocess.run(["ip", "netns", "exec", cls.ns, *argv], timeout=DURATION_S + 120).returncode
        finally:
            for ns in (cls.ns, cls.sink):
                subprocess.run(["ip", "netns", "delete", ns], check=False, timeout=20, stderr=subprocess.DEVNULL)
        cls.wall_s = time.monotonic() - cls.t0
        assert rc == 0, f"the run in the namespace failed (exit {rc}); logs in {cls.run_dir}"
        cls.res = json.loads((cls.run_dir / "results.json").read_text())
        cls.log = (cls.run_dir / "cyclone.log").read_text()
        lines = cls.log.splitlines()
        cls.participants = [l.split()[1] for l in lines if l.startswith("participant ")]
        cls.reported = {k: int(l.split(": ")[1]) for l in lines for k in ("participants discovered", "samples decoded")
                        if l.startswith(k + ": ")}
        cls.cyclone = read_csv(cls.run_dir / "cyclone.csv")
        cls.recorded = read_csv(cls.run_dir / "rec" / "actuators_command.csv")
        print(f"\nroutes in the namespace:\n{cls.routes.rstrip()}\nmulticast groups joined: {cls.res['groups']}\n"
              f"Cyclone: {cls.reported.get('participants discovered')} participants discovered "
              f"({', '.join(sorted(cls.participants))}), {len(cls.cyclone)} fcs/actuators/command samples decoded; "
              f"fcs_record: {len(cls.recorded)} rows\n{IFACE} ({cls.kind}) tx_packets: {cls.res['tx_before']} before, "
              f"{cls.res['tx_after']} after the set, {cls.res['tx_control']} after the control datagram\n"
              f"exit codes: {cls.res['rc']}\nwall time {cls.wall_s:.1f} s")

    @classmethod
    def tearDownClass(cls):
        if not os.environ.get("FCS_KEEP_TEST_DIRS"):
            shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_a_cyclone_discovers_the_set(self):
        of_set = sorted(set(self.participants) & SET_NAMES)
        self.assertGreaterEqual(len(of_set), MIN_PARTICIPANTS,
                                f"Cyclone discovered {self.participants} ({self.reported}); log:\n{self.log[-2000:]}")
        self.assertEqual(self.reported.get("participants discovered"), len(self.participants), self.log[-2000:])

    def test_b_cyclone_decodes_the_commands_as_recorded(self):
        self.assertGreaterEqual(len(self.cyclone), MIN_SAMPLES, f"log:\n{self.log[-2000:]}")
        self.assertEqual(self.reported.get("samples decoded"), len(self.cyclone))
        by_seq = {}
        for r in self.recorded:
            self.assertNotIn(r["header.seq"], by_seq, f"fcs_record has seq {r['header.seq']} twice")
            by_seq[r["header.seq"]] = r
        missing = [c["header.seq"] for c in self.cyclone if c["header.seq"] not in by_seq]
        self.assertEqual(missing, [], "samples Cyclone decoded that fcs_record did not record")
        fields = list(self.cyclone[0])
        self.assertEqual([f for f in fields if f not in self.recorded[0]], [], "columns fcs_record does not have")
        for c in self.cyclone:
            r = by_seq[c["header.seq"]]
            for f in fields:
                if f in DOUBLE_FIELDS:
                    self.assertTrue(exact(c[f], r[f]),
                                    f"seq {c['header.seq']}: {f} {c[f]} (Cyclone) vs {r[f]} (fcs_record)")
                else:  # whole numbers, both sides (the mode: its number)
                    self.assertEqual(int(c[f]), int(r[f]), f"seq {c['header.seq']}: {f}")
        print(f"\n{len(self.cyclone)} samples decoded by Cyclone equal fcs_record's rows of the same seq "
              f"(seq {self.cyclone[0]['header.seq']}..{self.cyclone[-1]['header.seq']}; {', '.join(fields)}; "
              "doubles bit for bit)")

    def test_c_nothing_left_by_the_second_interface(self):
        self.assertEqual(self.res["tx_after"], self.res["tx_before"], f"packets sent on {IFACE} during the run")
        self.assertGreater(self.res["tx_control"], self.res["tx_after"],
                           f"the control datagram did not leave by {IFACE}: its counter proves nothing")
        self.assertNotIn(IFACE, self.res["groups"], "a multicast group was joined on the second interface")

    def test_d_the_set_ran(self):
        for name in ("fcs_plant_node", "fcs_record"):
            log = (self.run_dir / f"{name}.log").read_text()
            self.assertEqual(self.res["rc"][name], 0, f"{name}; log:\n{log[-2000:]}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("--subscriber", required=True, help="fcs_cyclone_subscriber")
    parser.add_argument("--profiles-file", help="Fast DDS XML profiles for the nodes (default: their config's)")
    parser.add_argument("--inner", nargs=2, metavar=("RUN_DIR", "DOMAIN"))
    ARGS, rest = parser.parse_known_args()
    if ARGS.inner:
        fly(Path(ARGS.inner[0]), int(ARGS.inner[1]))
        sys.exit(0)
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
