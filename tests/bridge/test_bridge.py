#!/usr/bin/env python3
"""fcs_bridge against clients (label dds; each case in a network namespace of its own, on its
own domain, so that the timing-free ones run in parallel):
  Live      a realtime set (plant, noise, EKF, controller, reference) with fcs_record (CSV) and
            the bridge, every one a DDS-Security participant (make_security.sh: the bridge's
            identity and its subscribe-only grants from config/nodesets/tools.yaml): @foxglove/ws-protocol's FoxgloveClient over `ws` (live_client.mjs,
            installed by `npm ci` from the committed package-lock.json) lists the channels,
            subscribes to all and decodes every message with @foxglove/omgidl-serialization
            from the advertised schemas (--topics leaves fcs/noise/faults out, --max-rate-hz
            sends fcs/plant/truth at 50 Hz); 3 s of fcs/actuators/command arrive without a gap
            (every step once) and equal, sample for sample by header.seq, what fcs_record
            recorded; the ?encoding=json connection's objects equal the CDR-decoded samples.
  Stalled   a client that completes the handshake, subscribes to everything and never reads:
            the set keeps 200 Hz +- 1 % at every node (fcs/health), the bridge's drop counter
            (its rejected_samples on fcs/health) grows, and its RSS stays bounded. The one timed
            case (RUN_SERIAL); as tests/dds/test_realtime.py, a flight during which a bare
            control loop could not keep time either is skipped rather than failed.
  BadInput  malformed JSON, an unknown op, a subscribe to an unknown channel, a duplicate
            subscription id, 65 subscriptions (64 is the most), a binary frame, a 16 MiB frame, a wrong or missing subprotocol, a
            wrong or missing token, a bad encoding, a path out of the web directory, garbage
            instead of HTTP, a 9th client over --max-clients 8, and 1,000 connect/disconnect
            cycles: each gets an error status, an
            HTTP error or a close naming it, another client stays served throughout, and the
            bridge's fd count and RSS return to their level."""
import argparse
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time
import unittest
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parents[1] / "launch_scripts"))
sys.path.insert(0, str(HERE.parents[1] / "tests" / "dds"))
import ws_raw  # noqa: E402
from fcs_harness.logs import wait_for_log  # noqa: E402
from fcs_harness.machine import describe_probe, read_probe, start_probe  # noqa: E402
from fcs_harness.netns import run_isolated  # noqa: E402
from fcs_harness.nodes import NODES, NodeProcesses  # noqa: E402
from fcs_harness.npm import npm_folder  # noqa: E402
from fcs_harness.traces import read_csv  # noqa: E402

ARGS = None
PORT = 8765  # (each case has a network namespace of its own: no two bridges share a loopback)
NODE_NAMES = [f"fcs_{n}_node" for n in NODES] + ["fcs_plant_node"]
RATE_HZ, RATE_TOL_HZ = 200.0, 2.0  # 200 Hz +- 1 %
HOST_MISS_SHARE = 0.005            # as tests/dds/test_realtime.py
LONG_FLIGHT_S, LONG_CLIENT_S = 60, 55
CHANNELS = 10                      # kTopicTable
LIVE_TOPICS = ["fcs/clock", "fcs/plant/truth", "fcs/sensors/clean", "fcs/sensors/measured", "fcs/estimate",
               "fcs/reference", "fcs/actuators/command", "fcs/controller/status", "fcs/health"]


def clients_dir():
    """The npm clients, installed once per build directory from the committed lock file."""
    return npm_folder(HERE, Path(ARGS.work_dir) / "bridge_clients", ["live_client.mjs"])


class SecureProcesses(NodeProcesses):
    """Every process started with --secure DIR."""

    def __init__(self, *args, secure, **kwargs):
        super().__init__(*args, **kwargs)
        self.secure = secure

    def start(self, name, *args, **kwargs):
        return super().start(name, *args, "--secure", str(self.secure), **kwargs)


def start_bridge(ns, *args):
    ns.start("fcs_bridge", "--mode", "realtime", "--sched", "other", "--port", str(PORT), *args)
    wait_for_log(ns, "fcs_bridge", "serving http://", timeout=30)
    return ns.procs["fcs_bridge"].pid


def start_set(ns, flight_s, *expect):
    """The realtime set with fcs_record (CSV, every topic) for flight_s of plant time."""
    ns.start("fcs_record", "--format", "csv", "--mode", "realtime", "--duration", str(flight_s + 8),
             "--out", str(ns.run_dir / "rec"))
    for node in NODES:
        ns.start_node(node, "--duration", str(flight_s + 4))
    ns.start_node("plant", "--duration", str(flight_s), "--expect", *[f"fcs_{n}_node" for n in NODES], "fcs_record",
                  *expect)
    wait_for_log(ns, "fcs_plant_node", "node set ready", timeout=60)


def end_set(ns, flight_s):
    """Once the plant has flown: the others are stopped (SIGTERM ends a realtime node's run with
    exit 0), the nodes first, then the recorder (their last reports recorded), then the bridge."""
    rc = ns.wait("fcs_plant_node", timeout=flight_s + 40)
    assert rc == 0, f"fcs_plant_node exited {rc}:\n{ns.log('fcs_plant_node')[-3000:]}"
    for group in ([f"fcs_{n}_node" for n in NODES], ["fcs_record"], ["fcs_bridge"]):
        for name in group:
            if name in ns.procs:
                ns.procs[name].send_signal(signal.SIGTERM)
        for name in group:
            if name in ns.procs:
                rc = ns.wait(name, timeout=30)
                assert rc == 0, f"{name} exited {rc}:\n{ns.log(name)[-3000:]}"


def proc_status(pid):
    """(open fds, VmRSS kB) of a process."""
    rss = next(int(l.split()[1]) for l in Path(f"/proc/{pid}/status").read_text().splitlines() if l.startswith("VmRSS:"))
    return len(os.listdir(f"/proc/{pid}/fd")), rss


# ---- inside the namespaces -----------------------------------------------------------

def inner_live(run_dir, domain):
    flight_s = 6
    secure = run_dir / "sec"
    subprocess.run([str(HERE.parents[1] / "launch_scripts" / "make_security.sh"), "--build",
                    str(Path(ARGS.bin_dir).parent), str(secure)], check=True, stdout=subprocess.DEVNULL, timeout=120)
    with SecureProcesses(ARGS.bin_dir, run_dir, domain, mode="realtime", secure=secure) as ns:
        # Every topic but the operator's fault commands (--topics), the truth at a quarter of its rate.
        start_bridge(ns, "--duration", str(flight_s + 10), "--topics", ",".join(LIVE_TOPICS),
                     "--max-rate-hz", "fcs/plant/truth=50")
        start_set(ns, flight_s, "fcs_bridge")
        p = subprocess.run(["node", str(clients_dir() / "live_client.mjs"), f"ws://127.0.0.1:{PORT}/", "3",
                            str(run_dir / "client.json")], capture_output=True, text=True, timeout=120)
        assert p.returncode == 0, f"live_client.mjs exited {p.returncode}:\n{p.stdout}\n{p.stderr}"
        end_set(ns, flight_s)


def inner_long(run_dir, domain):
    """A minute of flight with two clients connected for 55 s of it; the bridge's RSS sampled meanwhile."""
    flight_s, client_s = LONG_FLIGHT_S, LONG_CLIENT_S
    with NodeProcesses(ARGS.bin_dir, run_dir, domain, mode="realtime") as ns:
        pid = start_bridge(ns, "--duration", str(flight_s + 10))
        start_set(ns, flight_s, "fcs_bridge")
        client = subprocess.Popen(["node", str(clients_dir() / "live_client.mjs"), f"ws://127.0.0.1:{PORT}/",
                                   str(client_s), str(run_dir / "client.json")], stdout=subprocess.PIPE,
                                  stderr=subprocess.STDOUT, text=True)
        rss = []
        while client.poll() is None:
            rss.append(proc_status(pid)[1])
            time.sleep(0.5)
        (run_dir / "rss_kb.json").write_text(json.dumps(rss))
        out, _ = client.communicate()
        assert client.returncode == 0, f"live_client.mjs exited {client.returncode}:\n{out}"
        end_set(ns, flight_s)


def inner_stalled(run_dir, domain):
    flight_s = 10
    with NodeProcesses(ARGS.bin_dir, run_dir, domain, mode="realtime") as ns:
        pid = start_bridge(ns, "--duration", str(flight_s + 10), "--queue", "256")
        # Connects, subscribes to every channel, never reads (a small receive buffer fills at once).
        s, status, _, _ = ws_raw.handshake(PORT, rcvbuf=4096)
        assert status == 101, f"stalled client: HTTP {status}"
        ws_raw.send_json(s, {"op": "subscribe", "subscriptions": [{"id": i, "channelId": i} for i in range(1, CHANNELS + 1)]})
        probe = start_probe(flight_s + 2, run_dir / "probe.json")
        start_set(ns, flight_s, "fcs_bridge")
        rss = []
        while ns.procs["fcs_plant_node"].poll() is None:
            rss.append(proc_status(pid)[1])
            time.sleep(0.5)
        (run_dir / "rss_kb.json").write_text(json.dumps(rss))
        probe.wait(timeout=60)
        end_set(ns, flight_s)
        s.close()


def inner_bad_input(run_dir, domain):
    token = "s3cret"
    report = {}
    with NodeProcesses(ARGS.bin_dir, run_dir, domain, mode="realtime") as ns:
        pid = start_bridge(ns, "--token", token, "--max-clients", "8")
        q = f"/?token={token}"
        # The client that must stay served: connected throughout, asked at the end.
        keeper, status, _, rest = ws_raw.handshake(PORT, q)
        assert status == 101
        keeper_reader = ws_raw.Reader(keeper, rest)
        assert keeper_reader.next_json("serverInfo")["name"] == "fcs_bridge"
        assert len(keeper_reader.next_json("advertise")["channels"]) == CHANNELS

        def cycles(n, abrupt_every=2):
            for i in range(n):
                s, st, _, _ = ws_raw.handshake(PORT, q)
                assert st == 101, f"cycle {i}: HTTP {st}"
                if i % abrupt_every:
                    s.sendall(ws_raw.frame(b"\x03\xe8", 0x8))  # a close frame (1000), then gone
                s.close()

        cycles(50)  # the level: after the first connections made their allocations
        time.sleep(0.5)
        report["before"] = proc_status(pid)

        def status_of(payload_frames, path=q):
            s, st, _, rest = ws_raw.handshake(PORT, path)
            assert st == 101
            r = ws_raw.Reader(s, rest)
            r.next_json("advertise")
            for f in payload_frames:
                s.sendall(f)
            out = r.next_client_error()
            s.close()
            return out

        text = lambda o: ws_raw.frame(json.dumps(o).encode())  # noqa: E731
        report["malformed"] = status_of([ws_raw.frame(b"{\"op\": subscribe")])
        report["unknown_op"] = status_of([text({"op": "clientAdvertise", "channels": []})])
        report["unknown_channel"] = status_of([text({"op": "subscribe", "subscriptions": [{"id": 1, "channelId": 999}]})])
        report["duplicate_id"] = status_of([text({"op": "subscribe", "subscriptions": [{"id": 1, "channelId": 1}]}),
                                            text({"op": "subscribe", "subscriptions": [{"id": 1, "channelId": 2}]})])
        report["binary"] = status_of([ws_raw.frame(b"\x01\x00\x00\x00", 0x2)])
        report["too_many"] = status_of([text({"op": "subscribe",
                                              "subscriptions": [{"id": i, "channelId": 1} for i in range(65)]})])
        report["bad_subscribe"] = status_of([text({"op": "subscribe", "subscriptions": [{"id": "a", "channelId": 1}]})])

        # A 16 MiB frame: closed (1009, message too big) after its header, without reading it all.
        s, st, _, rest = ws_raw.handshake(PORT, q)
        r = ws_raw.Reader(s, rest)
        r.next_json("advertise")
        big = ws_raw.frame(b"x" * (16 << 20))
        try:
            s.sendall(big)
        except OSError as e:  # (the bridge may close before all of it is sent)
            report["big_send_error"] = str(e)
        try:
            while True:
                r.next()
        except ws_raw.Closed as c:
            report["big"] = {"code": c.code, "reason": c.reason}
        except OSError as e:
            report["big"] = {"code": None, "reason": f"connection reset: {e}"}
        s.close()

        def refused(path, protocols=("foxglove.websocket.v1",), headers=()):
            s, st, _, body = ws_raw.handshake(PORT, path, protocols=protocols, headers=headers)
            s.close()
            return {"status": st, "body": body.decode(errors="replace")}

        report["wrong_protocol"] = refused(q, protocols=("chat.v2",))
        report["no_protocol"] = refused(q, protocols=())
        report["wrong_token"] = refused("/?token=guess")
        report["no_token"] = refused("/")
        report["bearer_ok"] = refused("/", headers=(f"Authorization: Bearer {token}",))["status"]
        report["bearer_wrong"] = refused("/", headers=("Authorization: Bearer guess",))
        report["bad_encoding"] = refused(q + "&encoding=xml")
        report["sdk_protocol"] = ws_raw.handshake(PORT, q, protocols=("foxglove.sdk.v1",))[2].get("sec-websocket-protocol")

        def http_get(path):
            c = socket.create_connection(("127.0.0.1", PORT), timeout=10)
            c.sendall(f"GET {path} HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n".encode())
            data = b""
            while chunk := c.recv(65536):
                data += chunk
            c.close()
            head, _, body = data.partition(b"\r\n\r\n")
            lines = head.decode().split("\r\n")
            hdrs = {l.split(":", 1)[0].lower(): l.split(":", 1)[1].strip() for l in lines[1:]}
            return {"status": int(lines[0].split()[1]), "type": hdrs.get("content-type"), "size": len(body)}

        report["get_root"] = http_get("/")
        report["get_dygraph"] = http_get("/js/dygraph.min.js")
        report["get_escape"] = http_get("/../../../etc/passwd")
        report["get_escape_encoded"] = http_get("/%2e%2e/%2e%2e/etc/passwd")
        g = socket.create_connection(("127.0.0.1", PORT), timeout=10)
        g.sendall(b"\x16\x03\x01 not http at all\r\n\r\n")
        g.settimeout(15)
        try:
            report["garbage"] = g.recv(4096).decode(errors="replace")[:40]
        except OSError as e:
            report["garbage"] = f"error {e}"
        g.close()

        cycles(1000)
        time.sleep(1.0)  # the last closes reach the bridge
        report["after"] = proc_status(pid)
        keeper.sendall(text({"op": "unsubscribe", "subscriptionIds": [77]}))
        report["keeper"] = keeper_reader.next_client_error()
        # --max-clients 8: the keeper and 7 more are served, a 9th is refused.
        more = [ws_raw.handshake(PORT, q) for _ in range(7)]
        report["max_clients"] = [st for _, st, _, _ in more] + [refused(q)["status"]]
        for s, _, _, _ in more:
            s.close()
        keeper.close()
    for arg in (["--bind", "0.0.0.0"], ["--topics", "fcs/nope"], ["--max-rate-hz", "fcs/estimate=0"]):
        p = subprocess.run([str(Path(ARGS.bin_dir) / "fcs_bridge"), "--domain", str(domain), *arg], capture_output=True,
                           text=True, timeout=30)
        report["usage " + " ".join(arg)] = {"rc": p.returncode, "stderr": p.stderr}
    (run_dir / "report.json").write_text(json.dumps(report))


# ---- the cases -------------------------------------------------------------------------

class Bridge(unittest.TestCase):
    def setUp(self):
        # Kept after the case (logs, figures) until it runs again.
        self.tmp = Path(ARGS.work_dir) / f"run_{self._testMethodName}"
        shutil.rmtree(self.tmp, ignore_errors=True)
        self.tmp.mkdir(parents=True)

    def inner(self, kind, base):
        domain = base + os.getpid() % 40
        if kind in ("live", "long"):
            clients_dir()  # (installed outside the namespace)
        rc = run_isolated([sys.executable, __file__, "--inner", kind, str(self.tmp), str(domain), "--bin-dir", ARGS.bin_dir,
                           "--work-dir", ARGS.work_dir], timeout=300)
        self.assertEqual(rc, 0, f"the {kind} run failed (logs in {self.tmp})")

    def test_live(self):
        self.inner("live", 40)
        c = json.loads((self.tmp / "client.json").read_text())
        for mode, encoding, schema in (("cdr", "cdr", "omgidl"), ("json", "json", "jsonschema")):
            conn = c[mode]
            self.assertEqual(conn["serverInfo"]["name"], "fcs_bridge")
            self.assertIn("time", conn["serverInfo"]["capabilities"])
            self.assertEqual([ch["topic"] for ch in conn["channels"]], LIVE_TOPICS, f"{mode}: --topics")
            self.assertTrue(all(ch["encoding"] == encoding and ch["schemaEncoding"] == schema and
                                ch["schemaName"].startswith("fcs::msg::") for ch in conn["channels"]), conn["channels"])
            self.assertEqual(conn["decodeErrors"], [], mode)
            self.assertGreater(conn["times"], 10, f"{mode}: time messages")
        self.assertEqual((c["cdr"]["subprotocol"], c["json"]["subprotocol"]), ("foxglove.websocket.v1", "foxglove.sdk.v1"))
        for topic in ("fcs/plant/truth", "fcs/sensors/clean", "fcs/sensors/measured", "fcs/estimate", "fcs/reference",
                      "fcs/actuators/command", "fcs/controller/status", "fcs/health", "fcs/clock"):
            self.assertGreater(c["counts"]["cdr"].get(topic, 0), 0, f"no {topic} sample decoded")
        # >= 1 s of commands (the set's 200 Hz), every sample the controller wrote, in order: its
        # seq has no gap. (Not its step: in realtime a watchdog command may repeat a step.)
        cmd = [m["fields"] for m in c["command"]]
        seqs = [int(f["header.seq"]) for f in cmd]
        self.assertGreaterEqual(len(cmd), 200)
        self.assertEqual(seqs, list(range(seqs[0], seqs[0] + len(seqs))), "command samples lost or repeated")
        stamps = [int(f["header.stamp_ns"]) for f in cmd]
        print(f"\nfcs/actuators/command: {len(cmd)} samples, seq {seqs[0]}..{seqs[-1]}, "
              f"{(len(cmd) - 1) / ((stamps[-1] - stamps[0]) * 1e-9):.1f} Hz by their stamps")
        self.assertTrue(all(m["timestamp"] == m["fields"]["header.stamp_ns"] for m in c["command"]),
                        "MessageData timestamp is header.stamp_ns")
        # Sample for sample what fcs_record recorded (CSV cells: lossless text of the same values).
        rows = {r["header.seq"]: r for r in read_csv(self.tmp / "rec" / "actuators_command.csv")}
        for f in cmd:
            r = rows.get(str(f["header.seq"]))
            self.assertIsNotNone(r, f"seq {f['header.seq']} not recorded")
            for k, v in f.items():
                want = r[k]
                got = float(v) if isinstance(v, float) or k.startswith("delta") else int(v)
                self.assertEqual(got, float(want) if isinstance(got, float) else int(want), f"seq {f['header.seq']} {k}")
        # The JSON channels: the same samples.
        # --max-rate-hz fcs/plant/truth=50: a quarter of the 200 Hz samples (counted in the same window).
        ratio = c["counts"]["cdr"]["fcs/plant/truth"] / c["counts"]["cdr"]["fcs/actuators/command"]
        self.assertTrue(0.2 < ratio < 0.3, f"fcs/plant/truth limited to 50 Hz: {ratio:.3f} of the commands' count")
        self.assertEqual(c["mismatches"], [])
        self.assertGreater(c["compared"], 1000)
        print(f"{c['compared']} JSON objects equal to their CDR-decoded samples; counts {c['counts']['cdr']}")

    def test_long_flight(self):
        # GIVEN a realtime flight of a minute with the bridge serving every topic, WHEN a CDR and a
        # JSON client stay connected for 55 s of it, THEN the command stream reaches the CDR client
        # in order to the end of its window, the JSON objects equal their CDR samples, the bridge
        # reports RUNNING throughout and every message it dropped, and its memory does not grow.
        # (What a client loses is its own speed: the Node clients keep every decoded sample and
        # pause for garbage collection on a loaded machine, so losses are counted, not forbidden;
        # bridge_live asserts every command of a short window arrives.)
        self.inner("long", 160)
        c = json.loads((self.tmp / "client.json").read_text())
        self.assertEqual(c["cdr"]["decodeErrors"] + c["json"]["decodeErrors"], [])
        seqs = [int(m["fields"]["header.seq"]) for m in c["command"]]
        stamps = [int(m["fields"]["header.stamp_ns"]) for m in c["command"]]
        self.assertTrue(all(b > a for a, b in zip(seqs, seqs[1:])), "command samples repeated or out of order")
        self.assertGreater((stamps[-1] - stamps[0]) * 1e-9, 0.9 * LONG_CLIENT_S, "commands over the client's window")
        sent = seqs[-1] - seqs[0] + 1
        self.assertGreater(len(seqs), sent // 2, f"the client got {len(seqs)} of {sent} commands: the bridge stalled")
        self.assertEqual(c["mismatches"], [])
        self.assertGreater(c["compared"], 10000)
        rows = read_csv(self.tmp / "rec" / "health.csv")
        flying = [int(r["header.stamp_ns"]) for r in rows if r["node"] == "fcs_plant_node" and r["state"] == "2"]
        health = [r for r in rows if r["node"] == "fcs_bridge"]
        during = [r["state"] for r in health if flying[0] <= int(r["header.stamp_ns"]) <= flying[-1]]
        self.assertGreater(len(during), 10 * LONG_FLIGHT_S * 0.9, "bridge health reports (10 Hz) while the plant flew")
        self.assertEqual(set(during), {"2"}, "the bridge RUNNING (2) while the plant flew")
        totals = [line for line in (self.tmp / "fcs_bridge.log").read_text().splitlines()
                  if "messages sent to clients" in line]
        self.assertEqual(len(totals), 1, "the bridge's final count")
        m = re.search(r"(\d+) dropped for slow clients, (\d+) not taken in time from DDS", totals[0])
        dropped, not_taken = int(m.group(1)), int(m.group(2))
        self.assertEqual(int(health[-1]["rejected_samples"]), dropped + not_taken,
                         "the drops on fcs/health are the bridge's own count")
        rss = json.loads((self.tmp / "rss_kb.json").read_text())
        print(f"\n{len(seqs)} of {sent} commands, in order; {dropped} messages dropped for the clients; "
              f"{c['compared']} JSON objects equal; bridge RSS {rss[len(rss) // 4]} kB at a quarter, "
              f"{max(rss[len(rss) // 4:])} kB at most after")
        self.assertLess(max(rss[len(rss) // 4:]) - rss[len(rss) // 4], 8 * 1024, f"bridge RSS grew: {rss}")

    def test_stalled(self):
        self.inner("stalled", 80)
        host = read_probe(self.tmp / "probe.json")
        health = read_csv(self.tmp / "rec" / "health.csv")
        from test_realtime import node_rate, plant_span  # (tests/dds: the same rate figure)
        span = plant_span(health)
        rates = {n: node_rate(health, n, *span)[0] for n in NODE_NAMES}
        bridge = [r for r in health if r["node"] == "fcs_bridge"]
        dropped = [int(r["rejected_samples"]) for r in bridge]
        rss = json.loads((self.tmp / "rss_kb.json").read_text())
        print(f"\nrates {', '.join(f'{n} {r:.2f} Hz' for n, r in rates.items())}; {describe_probe(host)}\n"
              f"bridge dropped {dropped[-1]} messages; RSS {rss[0]}..{max(rss)} kB")
        self.assertGreater(len(bridge), 20, "bridge health reports")
        self.assertGreater(dropped[-1], 5000, "the stalled client's drops counted on fcs/health (of ~16,000 sent)")
        self.assertGreater(dropped[-1], dropped[len(dropped) // 2], "drops grow while it stalls")
        self.assertLess(max(rss) - rss[len(rss) // 4], 8 * 1024, f"bridge RSS grew: {rss}")
        log = (self.tmp / "fcs_bridge.log").read_text()
        self.assertIn("is too slow", log, "the bridge's status about the dropping client")
        missed = [f"{n} {r:.2f} Hz" for n, r in rates.items() if abs(r - RATE_HZ) > RATE_TOL_HZ]
        if missed and host["missed"] > HOST_MISS_SHARE * host["n"]:
            self.skipTest(f"the machine did not keep time ({describe_probe(host)}): {missed}")
        self.assertEqual(missed, [], "nodes off 200 Hz +- 1 % with a stalled client on the bridge")

    def test_bad_input(self):
        self.inner("bad_input", 120)
        r = json.loads((self.tmp / "report.json").read_text())
        errors = {k: r[k] for k in ("malformed", "unknown_op", "unknown_channel", "duplicate_id", "binary", "bad_subscribe",
                                    "too_many")}
        for k, s in errors.items():
            self.assertEqual((s["op"], s["level"]), ("status", 2), k)
        self.assertIn("malformed JSON", r["malformed"]["message"])
        self.assertIn("unknown op 'clientAdvertise'", r["unknown_op"]["message"])
        self.assertIn("subscribe", r["unknown_op"]["message"])  # what is allowed
        self.assertIn("unknown channel 999", r["unknown_channel"]["message"])
        self.assertIn("subscription id 1 is in use", r["duplicate_id"]["message"])
        self.assertIn("read-only", r["binary"]["message"])
        self.assertIn("'id'", r["bad_subscribe"]["message"])
        self.assertIn("at most 64 subscriptions per client (subscription 64 refused)", r["too_many"]["message"])
        self.assertEqual(r["big"]["code"], 1009, r["big"])  # message too big
        for k in ("wrong_protocol", "no_protocol"):
            self.assertEqual(r[k]["status"], 400, k)
            self.assertIn("foxglove.websocket.v1", r[k]["body"], k)
        for k in ("wrong_token", "no_token", "bearer_wrong"):
            self.assertEqual(r[k]["status"], 401, k)
        self.assertIn("token is required", r["no_token"]["body"])
        self.assertEqual(r["bearer_ok"], 101)
        self.assertEqual(r["bad_encoding"]["status"], 400)
        self.assertIn("encoding=json", r["bad_encoding"]["body"])
        self.assertEqual(r["sdk_protocol"], "foxglove.sdk.v1")
        self.assertEqual((r["get_root"]["status"], r["get_root"]["type"]), (200, "text/html; charset=utf-8"))
        self.assertEqual(r["get_dygraph"]["status"], 200)
        self.assertEqual(r["get_dygraph"]["size"], Path("/usr/share/javascript/dygraphs/dygraph.min.js").stat().st_size)
        self.assertEqual((r["get_escape"]["status"], r["get_escape_encoded"]["status"]), (404, 404))
        self.assertTrue(r["garbage"].startswith("HTTP/1.1 400"), r["garbage"])
        self.assertEqual(r["keeper"]["level"], 1)
        self.assertIn("no subscription with id 77", r["keeper"]["message"])
        (fd0, rss0), (fd1, rss1) = r["before"], r["after"]
        print(f"\nafter 1,000 connect/disconnect cycles and the bad input: fds {fd0} -> {fd1}, RSS {rss0} -> {rss1} kB")
        self.assertLessEqual(fd1, fd0, "file descriptors left open")
        self.assertLess(rss1 - rss0, 4 * 1024, "RSS did not return to its level")
        self.assertEqual(r["max_clients"], [101] * 7 + [503], "--max-clients 8")
        for arg, want in (("--bind 0.0.0.0", "--token"), ("--topics fcs/nope", "fcs/nope"),
                          ("--max-rate-hz fcs/estimate=0", "HZ > 0")):
            u = r["usage " + arg]
            self.assertEqual(u["rc"], 2, arg)
            self.assertIn(want, u["stderr"], arg)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("--work-dir", required=True)
    parser.add_argument("--inner", nargs=3, metavar=("KIND", "RUN_DIR", "DOMAIN"))
    ARGS, rest = parser.parse_known_args()
    if ARGS.inner:
        kind, run_dir, domain = ARGS.inner
        {"live": inner_live, "long": inner_long, "stalled": inner_stalled, "bad_input": inner_bad_input}[kind](Path(run_dir), int(domain))
        sys.exit(0)
    run = unittest.main(argv=[sys.argv[0], *rest], verbosity=2, exit=False).result
    sys.exit(1 if not run.wasSuccessful() else 77 if run.skipped else 0)  # (77: ctest's Skipped)
