#!/usr/bin/env python3
"""A fleet over a Fast DDS Discovery Server (issue 17; docs/fleets.md).

Three private network namespaces on one L2 segment (a bridge in the ground's
namespace, a veth pair to each other host; 10.214.0.0/24, nothing else in them
but lo, IPv6 off):

  ground  10.214.0.1: fast-discovery-server -x (multihost_profile.py --serve), fcs_topics --vehicle '*'
  host a  10.214.0.2: vehicles v1 and v2 (each: recorder, four nodes, plant)
  host b  10.214.0.3: vehicles v3 and v4

Every participant is a Discovery Server client (multihost_profile.py
--discovery-server), UDP only, one domain; each vehicle's nodes run with
--vehicle vN, the DDS partition of all their endpoints.

- FleetFlies: GIVEN the four vehicles in lockstep, WHEN the discovery server is
  killed mid-run, THEN every vehicle's recording is bit-identical to fcs_sim (all
  12000 steps), each vehicle's plant flew its own controller's commands only (one
  command writer in each recording, four different ones, no second writer logged,
  no foreign sample on fcs/health) and the ground saw all four vehicles' commands,
  still after the server was gone;
  WHEN the server is started again, THEN a late vehicle v5 joins and flies
  bit-identical too (the time it took to match is printed).
- OneHostFleet: two start_nodeset.sh sets, --vehicle v1 and v2, on one host and one domain (the
  local profile, no server): both bit-identical to fcs_sim, each with its own command writer only;
  the example sensor publisher with --vehicle v2 never sees v1's nodes, with v1 it does.
- DiscoveryTraffic: the bytes on the veths in the first 10 s of the four vehicles'
  discovery (every node up but the plants, so no sample flows), with the server
  and with unicast initial peers (SIMPLE discovery, multihost_profile.py --peer);
  printed, and each must have carried discovery at all.

Needs root, iproute2 and fast-discovery-server (Debian fastdds-tools); skipped
otherwise, saying why. Every process is stopped by its PID, every namespace
deleted at the end.

  python3 tests/dds/test_fleet.py --bin-dir BUILD/nodes --fcs-sim BUILD/nodes/fcs_sim
"""
import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest
import uuid
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(REPO / "launch_scripts"))
from fcs_harness.logs import wait_for_line  # noqa: E402
from fcs_harness.netns import add_namespace, ip  # noqa: E402
from fcs_harness.traces import exact, read_csv  # noqa: E402
from nodeset import NODES, NodeSet  # noqa: E402
from test_lockstep_matches_sim import CMD_COLUMNS, STEPS, TRUTH_PAIRS  # noqa: E402

ARGS = None
SUBNET, PREFIX_LEN = "10.214.0", 24
ADDR = {"ground": f"{SUBNET}.1", "a": f"{SUBNET}.2", "b": f"{SUBNET}.3"}
SERVER_PORT = 11811
VEHICLES = {"v1": "a", "v2": "a", "v3": "b", "v4": "b"}
LATE = ("v5", "a")
GENERATOR = REPO / "launch_scripts" / "multihost_profile.py"
SERVER = shutil.which("fast-discovery-server")
TRAFFIC_WINDOW_S = 10.0


class Lan:
    """The ground's namespace holds a bridge; hosts a and b hang off it by veth pairs."""

    def __init__(self):
        tag = uuid.uuid4().hex[:6]
        self.ns = {side: f"fcs_fleet_{tag}_{side}" for side in ADDR}
        self.veth = {side: (f"ffl{tag}{side}g", f"ffl{tag}{side}h") for side in ("a", "b")}  # (<= 15 characters)
        self.created = []

    def __enter__(self):
        try:
            for ns in self.ns.values():
                add_namespace(ns)
                self.created.append(ns)
            g = self.ns["ground"]
            ip("link", "add", "br0", "type", "bridge", ns=g)
            ip("addr", "add", f"{ADDR['ground']}/{PREFIX_LEN}", "dev", "br0", ns=g)
            ip("link", "set", "br0", "up", ns=g)
            for side in ("a", "b"):
                ground_end, host_end = self.veth[side]
                # created straight inside the namespaces: never an interface of the host's namespace
                ip("link", "add", ground_end, "netns", g, "type", "veth", "peer", "name", host_end,
                   "netns", self.ns[side])
                ip("link", "set", ground_end, "master", "br0", ns=g)
                ip("link", "set", ground_end, "up", ns=g)
                ip("addr", "add", f"{ADDR[side]}/{PREFIX_LEN}", "dev", host_end, ns=self.ns[side])
                ip("link", "set", host_end, "up", ns=self.ns[side])
            return self
        except BaseException:
            self.__exit__()
            raise

    def __exit__(self, *exc):
        for ns in self.created:
            subprocess.run(["ip", "netns", "delete", ns], check=False, timeout=20)
        self.created = []

    def prefix(self, side):
        return ("ip", "netns", "exec", self.ns[side])

    def veth_bytes(self):
        """rx + tx bytes on the hosts' veth ends (what crossed between the hosts and the ground)."""
        total = 0
        for side in ("a", "b"):
            out = ip("-s", "-j", "link", "show", "dev", self.veth[side][1], ns=self.ns[side]).stdout
            stats = json.loads(out)[0]["stats64"]
            total += stats["rx"]["bytes"] + stats["tx"]["bytes"]
        return total


def write_profile(out, side, discovery):
    how = (["--discovery-server", f"{ADDR['ground']}:{SERVER_PORT}"] if discovery == "server"
           else [arg for other in ADDR.values() if other != ADDR[side] for arg in ("--peer", other)])
    subprocess.run([sys.executable, str(GENERATOR), "--self", ADDR[side], *how, "--out", str(out)], check=True,
                   timeout=30)
    return out


class Vehicle(NodeSet):
    """One vehicle's node set in its host's namespace: every node with --vehicle NAME and the host's profile."""

    def __init__(self, tmp, name, side, lan, domain, profile):
        super().__init__(ARGS.bin_dir, tmp / name, domain)
        self.name, self.side, self.lan = name, side, lan
        self.common = ("--vehicle", name, "--profiles-file", str(profile), "--profile", "fcs_multihost")

    def start(self, node, *args, prefix=()):
        return super().start(node, *args, *self.common, prefix=self.lan.prefix(self.side))

    def start_all_but_plant(self):
        self.start("fcs_record", "--format", "csv", "--mode", "lockstep", "--out", str(self.run_dir / "rec"), "--count", str(STEPS))
        for node in NODES:
            self.start_node(node, *(["--ekf", "in"] if node == "controller" else []))

    def start_plant(self):
        return self.start_node("plant", "--expect", *[f"fcs_{n}_node" for n in NODES], "fcs_record")

    def wait_all(self, timeout):
        rc = self.wait("fcs_plant_node", timeout)
        assert rc == 0, f"{self.name}: plant exited {rc}:\n{self.log('fcs_plant_node')[-3000:]}"
        for node in ["fcs_record"] + [f"fcs_{n}_node" for n in NODES]:
            rc = self.wait(node, 30)
            assert rc == 0, f"{self.name}: {node} exited {rc}:\n{self.log(node)[-3000:]}"


def skip_reason():
    if os.geteuid() != 0:
        return "needs root (network namespaces)"
    if shutil.which("ip") is None:
        return "needs iproute2 (ip)"
    if SERVER is None:
        return "needs fast-discovery-server (Debian package fastdds-tools)"
    return None


class FleetTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="fcs_fleet_"))
        cls.domain = 40 + os.getpid() % 30
        cls.lan = Lan().__enter__()
        cls.servers = []

    @classmethod
    def tearDownClass(cls):
        for p in cls.servers:
            if p.poll() is None:
                p.kill()
                p.wait()
        cls.lan.__exit__()
        if not os.environ.get("FCS_KEEP_TEST_DIRS"):
            shutil.rmtree(cls.tmp, ignore_errors=True)

    def start_server(self, log_name):
        profile = self.tmp / "server.xml"
        subprocess.run([sys.executable, str(GENERATOR), "--self", ADDR["ground"], "--serve", str(SERVER_PORT),
                        "--out", str(profile)], check=True, timeout=30)
        with open(self.tmp / log_name, "w") as log:
            p = subprocess.Popen([*self.lan.prefix("ground"), SERVER, "-x", str(profile)], stdout=log,
                                 stderr=subprocess.STDOUT)
        self.servers.append(p)
        time.sleep(0.5)  # (the server's participant is up well within this; the clients retry anyway)
        self.assertIsNone(p.poll(), (self.tmp / log_name).read_text())
        return p

    def assertMatchesSim(self, rec, vehicle):
        if not (self.tmp / "sim").exists():
            subprocess.run([ARGS.fcs_sim, "run", "--ekf", "in", "--out", str(self.tmp / "sim")], check=True,
                           stdout=subprocess.DEVNULL, timeout=300)
        sim = read_csv(self.tmp / "sim" / "trace_ekf_in.csv")
        truth = read_csv(rec / "plant_truth.csv")
        cmd = read_csv(rec / "actuators_command.csv")
        self.assertEqual((len(sim), len(truth), len(cmd)), (STEPS, STEPS, STEPS), vehicle)
        for k, (s, t, c) in enumerate(zip(sim, truth, cmd)):
            self.assertEqual((int(t["header.step"]), int(c["header.step"])), (k, k), vehicle)
            for a, b in TRUTH_PAIRS:
                self.assertTrue(exact(s[a], t[b]), f"{vehicle}: truth {a} differs at step {k}: {s[a]} vs {t[b]}")
            for a, b in CMD_COLUMNS:
                self.assertTrue(exact(s[a], c[b]), f"{vehicle}: {a} differs at step {k}: {s[a]} vs {c[b]}")
        return {c["writer"] for c in cmd}

    def stop(self, p):
        p.send_signal(signal.SIGTERM)
        try:
            p.wait(timeout=5)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


class FleetFlies(FleetTest):
    def test_four_vehicles_fly_apart_and_a_late_one_joins_after_a_server_restart(self):
        profile = {side: write_profile(self.tmp / f"profiles_{side}.xml", side, "server") for side in ADDR}
        server = self.start_server("server.log")
        vehicles = {v: Vehicle(self.tmp, v, side, self.lan, self.domain, profile[side]) for v, side in VEHICLES.items()}
        ground_out = self.tmp / "ground.json"
        try:
            for v in vehicles.values():
                v.start_all_but_plant()
            with open(ground_out, "w") as out:
                t_ground = time.monotonic()  # (its window begins after this: its first_s / last_s are later still)
                ground = subprocess.Popen([*self.lan.prefix("ground"), str(Path(ARGS.bin_dir) / "fcs_topics"),
                                           "--vehicle", "*", "--json", "--duration", "40", "--domain",
                                           str(self.domain), "--profiles-file", str(profile["ground"]),
                                           "--profile", "fcs_multihost"], stdout=out, stderr=subprocess.DEVNULL)
            t_fly = time.monotonic()
            for v in vehicles.values():
                v.start_plant()
            for v in vehicles.values():
                wait_for_line(v.run_dir / "fcs_plant_node.log", "node set ready: step 0", 60)
            time.sleep(1.0)
            self.stop(server)  # mid-run: every vehicle is matched already
            t_server_stopped = time.monotonic()
            self.assertTrue(all(v.procs["fcs_plant_node"].poll() is None for v in vehicles.values()),
                            "a vehicle had finished before the server was stopped: not mid-run")
            for v in vehicles.values():
                v.wait_all(timeout=240)
            fleet_wall = time.monotonic() - t_fly
            ground.send_signal(signal.SIGINT)  # (ends its window: it prints what it saw)
            ground.wait(timeout=10)

            writers = {}
            for name, v in vehicles.items():
                writers[name] = self.assertMatchesSim(v.run_dir / "rec", name)
                self.assertEqual(len(writers[name]), 1, f"{name}: commands of {writers[name]} recorded")
                plant_log = v.log("fcs_plant_node")
                self.assertNotIn("a second writer", plant_log, name)
                health = [h for h in read_csv(v.run_dir / "rec" / "health.csv") if h["node"] == "fcs_plant_node"]
                self.assertEqual(int(float(health[-1]["foreign_samples"])), 0, name)
            self.assertEqual(len(set().union(*writers.values())), len(VEHICLES), f"command writers: {writers}")

            seen = json.loads(ground_out.read_text())["topics"]
            commands = {t["vehicle"]: t for t in seen if t["topic"] == "fcs/actuators/command"}
            self.assertEqual(sorted(commands), sorted(VEHICLES), f"the ground saw commands of {sorted(commands)}")
            for name, t in commands.items():
                self.assertEqual(t["publishers"], 1, name)
                # It kept watching every vehicle without the server: commands came after it stopped. (How many
                # of the 12000 a ground sees depends on its CPU share against four lockstep sets: 944 of v1's in one run.)
                self.assertIsNotNone(t["last_s"], name)
                self.assertGreater(t_ground + t["last_s"], t_server_stopped,
                                   f"{name}: the ground's last command came before the server stopped ({t['samples']} seen)")

            # The server again; a late vehicle joins through it.
            self.start_server("server2.log")
            name, side = LATE
            late = Vehicle(self.tmp, name, side, self.lan, self.domain, profile[side])
            vehicles[name] = late
            t0 = time.monotonic()
            late.start_all_but_plant()
            late.start_plant()
            matched = wait_for_line(late.run_dir / "fcs_plant_node.log", "node set ready: step 0", 60) - t0
            late.wait_all(timeout=240)
            self.assertEqual(len(self.assertMatchesSim(late.run_dir / "rec", name)), 1)
            print(f"\nfleet: {len(VEHICLES)} vehicles bit-identical to fcs_sim after the discovery server was "
                  f"stopped mid-run (all {STEPS} steps of all of them in {fleet_wall:.1f} s); the ground saw {sorted(commands)} ({', '.join(str(t['samples']) for t in commands.values())} commands); late vehicle {name} matched (every "
                  f"node READY at its plant) {matched:.2f} s after its start, through the restarted server",
                  flush=True)
        finally:
            for v in vehicles.values():
                v.stop_all()


class OneHostFleet(FleetTest):
    def test_two_launcher_sets_on_one_domain_fly_apart(self):
        """start_nodeset.sh --vehicle v1 and --vehicle v2 on one host and one domain (the local profile):
        both end 0, each recording bit-identical to fcs_sim with its own single command writer."""
        script = str(REPO / "launch_scripts" / "start_nodeset.sh")
        procs = {}
        for v in ("v1", "v2"):
            with open(self.tmp / f"launch_{v}.log", "w") as out:  # (the launcher keeps its own copy of the fd)
                argv = [script, "--mode", "lockstep", "--sensors", "plant", "--ekf", "in", "--vehicle", v,
                        "--domain", str(self.domain), "--record-format", "csv", "--record", str(self.tmp / v / "rec"),
                        "--run-dir", str(self.tmp / v / "run"), "--build", str(Path(ARGS.bin_dir).parent)]
                procs[v] = subprocess.Popen([*self.lan.prefix("a"), *argv], stdout=out, stderr=subprocess.STDOUT)
        writers = {}
        for v, p in procs.items():
            rc = p.wait(timeout=300)
            self.assertEqual(rc, 0, (self.tmp / f"launch_{v}.log").read_text()[-3000:])
            writers[v] = self.assertMatchesSim(self.tmp / v / "rec", v)
            self.assertEqual(len(writers[v]), 1, v)
            self.assertNotIn("a second writer", (self.tmp / v / "run" / "fcs_plant_node.log").read_text(), v)
        self.assertNotEqual(writers["v1"], writers["v2"])

    def test_a_sensor_publisher_reaches_its_own_vehicle_only(self):
        """examples/sensor_publisher --vehicle: with v2 it never sees v1's noise node READY (exit 1 after
        --wait-timeout); with v1 it sees it READY and publishes its file (exit 0)."""
        publisher = Path(ARGS.bin_dir).parent / "examples" / "sensor_publisher" / "fcs_example_sensor_publisher"
        csv_file = REPO / "examples" / "sensor_publisher" / "sample_flight.csv"
        with NodeSet(ARGS.bin_dir, self.tmp / "publisher", self.domain, mode="realtime") as ns:
            ns.start_node("noise", "--vehicle", "v1", "--duration", "30", prefix=self.lan.prefix("a"))
            rcs = {}
            for v, timeout in (("v2", "3"), ("v1", "20")):
                r = subprocess.run([*self.lan.prefix("a"), str(publisher), str(csv_file), "--vehicle", v, "--domain",
                                    str(self.domain), "--expect", "fcs_noise_node", "--min-readers", "0",
                                    "--wait-timeout", timeout],
                                   capture_output=True, text=True, timeout=60)
                rcs[v] = (r.returncode, r.stderr[-600:])
        self.assertEqual(rcs["v2"][0], 1, rcs["v2"][1])
        self.assertEqual(rcs["v1"][0], 0, rcs["v1"][1])


class DiscoveryTraffic(FleetTest):
    def discovery_bytes(self, discovery):
        profile = {side: write_profile(self.tmp / f"{discovery}_{side}.xml", side, discovery) for side in ADDR}
        server = self.start_server(f"server_{discovery}.log") if discovery == "server" else None
        vehicles = [Vehicle(self.tmp / discovery, v, side, self.lan, self.domain, profile[side])
                    for v, side in VEHICLES.items()]
        try:
            b0 = self.lan.veth_bytes()
            for v in vehicles:
                v.start_all_but_plant()
            time.sleep(TRAFFIC_WINDOW_S)
            return self.lan.veth_bytes() - b0
        finally:
            for v in vehicles:
                v.stop_all()
            if server:
                self.stop(server)

    def test_discovery_traffic_with_the_server_and_with_initial_peers(self):
        with_server = self.discovery_bytes("server")
        with_peers = self.discovery_bytes("peers")
        print(f"\ndiscovery traffic on the veths, first {TRAFFIC_WINDOW_S:.0f} s of {len(VEHICLES)} vehicles "
              f"({len(VEHICLES) * (len(NODES) + 1)} participants, no samples flowing): discovery server "
              f"{with_server / 1e3:.0f} kB, unicast initial peers {with_peers / 1e3:.0f} kB "
              f"({with_peers / max(with_server, 1):.1f}x)", flush=True)
        self.assertGreater(with_server, 0)
        self.assertGreater(with_peers, 0)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin-dir", required=True)
    ap.add_argument("--fcs-sim", required=True)
    ARGS, rest = ap.parse_known_args()
    if skip_reason():
        print(f"test_fleet.py: skipped: {skip_reason()}", flush=True)
        sys.exit(77)  # (ctest: SKIP_RETURN_CODE)
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
