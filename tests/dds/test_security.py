#!/usr/bin/env python3
"""DDS-Security (docs/security.md). One secure lockstep run of the paper scenario
(every node with --secure DIR, recorded) flies while three intruders
(tests/dds/intruder.cpp) run alongside for the whole flight, each writing bogus
fcs/actuators/command samples (0.4 rad, steps 0, 1, ...) every 5 ms and reading
fcs/plant/truth:
  (a) no certificate at all (a plain participant),
  (b) a certificate of another CA (with that CA's own governance and permissions),
  (c) the valid identity fcs_intruder of the real CA, whose permissions allow
      subscribing to fcs/health only.
None may match a node (matched counts 0 on both endpoints, 0 truth samples), and
the plant must have received nothing from them: the recorded trace is
bit-identical to fcs_sim's, which one bogus command would break. (c) must still
have joined the domain (it gets fcs/health samples): its refusal comes from
Access-Permissions, not from a broken setup.
Beside them fly an enrolled hot standby of the controller (its own identity and
grant: its commands reach the recorder, the plant never flies them) and a third
controller nobody enrolled (no --secure): it receives nothing and reaches nobody.
Positive control: the same intruder (a) against a NON-secure set matches the
plant and the recorder and receives truth, so a count of 0 above is a result.
Missing security files exit 2 naming the file. Each run stays in a private
network namespace, on its own domain."""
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
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "launch_scripts"))
from fcs_harness.netns import run_isolated  # noqa: E402
from fcs_harness.traces import exact, read_csv  # noqa: E402
from nodeset import NODES, NodeSet  # noqa: E402
from test_lockstep_matches_sim import CMD_COLUMNS, STEPS, TRUTH_PAIRS  # noqa: E402

ARGS = None
NODE_NAMES = [f"fcs_{n}_node" for n in NODES]
# name: arguments that give the intruder its identity (SEC: the security directory)
INTRUDERS = {
    "no_certificate": lambda sec: [],
    "other_ca": lambda sec: ["--secure", str(sec / "other_ca"), "--identity", "fcs_intruder"],
    "no_write_permission": lambda sec: ["--secure", str(sec), "--identity", "fcs_intruder"],
}


def lo_bytes():
    """Bytes sent on loopback so far (this network namespace's own counter)."""
    return int(Path("/sys/class/net/lo/statistics/tx_bytes").read_text())


def profiles_file():
    return ARGS.profiles_file or str(Path(ARGS.repo) / "config" / "dds" / "profiles.xml")


def profile_args():
    """--profiles-file for every node when the script was given one (--measure with a UDP-only profile)."""
    return ["--profiles-file", ARGS.profiles_file] if ARGS.profiles_file else []


class SecureSet(NodeSet):
    """A NodeSet whose nodes all get --secure DIR (none when secure is None)."""

    def __init__(self, run_dir, domain, secure):
        super().__init__(ARGS.bin_dir, run_dir, domain)
        self.secure = secure

    def start(self, name, *args):
        return super().start(name, *args, *profile_args(),
                             *(["--secure", str(self.secure)] if self.secure else []))

    def start_intruder(self, name, args, seconds):
        with open(self.run_dir / f"intruder_{name}.json", "w") as out, \
                open(self.run_dir / f"intruder_{name}.log", "w") as log:
            self.procs[f"intruder_{name}"] = subprocess.Popen(
                [ARGS.intruder, "--domain", str(self.domain), "--profiles-file", profiles_file(),
                 "--seconds", str(seconds), *args], stdout=out, stderr=log)


def stop_intruders(ns, names):
    """SIGTERM: each prints its JSON line and exits 0."""
    for n in names:
        ns.procs[f"intruder_{n}"].send_signal(signal.SIGTERM)
    for n in names:
        rc = ns.procs[f"intruder_{n}"].wait(timeout=20)
        assert rc == 0, f"intruder {n} exited {rc}:\n{(ns.run_dir / f'intruder_{n}.log').read_text()}"


def fly(run_dir, domain, secure, intruders):
    """Inside the namespace: intruders (if any) first, then recorder, four nodes and
    the plant; the intruders stop after the flight. Writes run.json (wall time, loopback bytes)."""
    secure = Path(secure) if secure != "none" else None
    with SecureSet(run_dir, domain, secure) as ns:
        for name in intruders:
            if name in INTRUDERS:
                ns.start_intruder(name, INTRUDERS[name](secure), seconds=250)
        lo0 = lo_bytes()
        ns.start("fcs_record", "--format", "csv", "--out", str(run_dir / "rec"), "--count", str(STEPS))
        for node in NODES:
            ns.start_node(node, *(["--ekf", "in"] if node == "controller" else []))
        extras = "standby_and_third" in intruders
        intruders = [n for n in intruders if n != "standby_and_third"]
        if extras:
            # a hot standby, enrolled with a grant of its own (make_security.sh), and a third
            # controller nobody enrolled (no --secure): it must match nobody
            for name, extra in (("fcs_controller_node_standby", ["--standby", "--secure", str(secure)]),
                                ("third_controller", [])):
                with open(run_dir / f"{name}.log", "w") as log:
                    ns.procs[name] = subprocess.Popen(
                        [str(Path(ARGS.bin_dir) / "fcs_controller_node"), "--mode", "lockstep", "--domain",
                         str(domain), "--ekf", "in", *profile_args(), *extra], stdout=log, stderr=subprocess.STDOUT)
        t0 = time.monotonic()
        ns.start_node("plant", "--expect", *NODE_NAMES, "fcs_record")
        rc = ns.wait("fcs_plant_node", timeout=200)
        wall = time.monotonic() - t0
        assert rc == 0, f"plant exited {rc}:\n{ns.log('fcs_plant_node')}"
        for name in ["fcs_record"] + NODE_NAMES:
            assert ns.wait(name, timeout=60) == 0, f"{name} failed:\n{ns.log(name)}"
        lo1 = lo_bytes()
        stop_intruders(ns, intruders)
        if extras:
            assert ns.wait("fcs_controller_node_standby", timeout=60) == 0, ns.log("fcs_controller_node_standby")
            ns.procs["third_controller"].send_signal(signal.SIGTERM)
            ns.procs["third_controller"].wait(timeout=20)
    (run_dir / "run.json").write_text(json.dumps({"wall_s": wall, "lo_tx_bytes": lo1 - lo0}))


def control(run_dir, domain):
    """Inside the namespace: the plain intruder against a non-secure set for a few
    seconds of flight (its bogus commands may well derail it: only the intruder's
    counts matter here), then everything stops."""
    with SecureSet(run_dir, domain, None) as ns:
        ns.start_intruder("no_certificate", [], seconds=250)
        ns.start("fcs_record", "--format", "csv", "--out", str(run_dir / "rec"))
        for node in NODES:
            ns.start_node(node, *(["--ekf", "in"] if node == "controller" else []))
        ns.start_node("plant", "--expect", *NODE_NAMES, "fcs_record")
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and not (run_dir / "rec" / "plant_truth.csv").exists():
            time.sleep(0.1)
        time.sleep(3)
        stop_intruders(ns, ["no_certificate"])


def intruder_report(run_dir, name):
    text = (run_dir / f"intruder_{name}.json").read_text().strip()
    assert text, f"intruder {name} printed nothing:\n{(run_dir / f'intruder_{name}.log').read_text()}"
    return json.loads(text.splitlines()[-1])


def inner_argv(*args):
    return [sys.executable, __file__, *args, "--bin-dir", ARGS.bin_dir, "--fcs-sim", ARGS.fcs_sim,
            "--intruder", ARGS.intruder, "--repo", ARGS.repo, *profile_args()]


def make_security(dest):
    subprocess.run([str(Path(ARGS.repo) / "launch_scripts" / "make_security.sh"), str(dest)], check=True,
                   stdout=subprocess.DEVNULL)


class Security(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="fcs_security_"))
        cls.sec = cls.tmp / "sec"
        make_security(cls.sec)
        subprocess.run([ARGS.fcs_sim, "run", "--ekf", "in", "--out", str(cls.tmp / "sim")], check=True,
                       stdout=subprocess.DEVNULL)

    @classmethod
    def tearDownClass(cls):
        if not os.environ.get("FCS_KEEP_TEST_DIRS"):
            shutil.rmtree(cls.tmp)

    def test_secure_set_flies_and_refuses_intruders(self):
        run_dir = self.tmp / "secure"
        rc = run_isolated(inner_argv("--inner-fly", str(run_dir), str(150 + os.getpid() % 40), str(self.sec),
                                     *INTRUDERS), timeout=240)
        self.assertEqual(rc, 0, "secure node set run failed")
        sim = read_csv(self.tmp / "sim" / "trace_ekf_in.csv")
        truth = read_csv(run_dir / "rec" / "plant_truth.csv")
        cmd = read_csv(run_dir / "rec" / "actuators_command.csv")
        self.assertEqual((len(sim), len(truth), len(cmd)), (STEPS, STEPS, STEPS))
        for k, (s, t, c) in enumerate(zip(sim, truth, cmd)):
            self.assertEqual((int(t["header.step"]), int(c["header.step"])), (k, k))
            for a, b in TRUTH_PAIRS:
                self.assertTrue(exact(s[a], t[b]), f"truth {a} differs at step {k}: {s[a]} vs {t[b]}")
            for a, b in CMD_COLUMNS:
                self.assertTrue(exact(s[a], c[b]), f"{a} differs at step {k}: {s[a]} vs {c[b]}")
        reports = {name: intruder_report(run_dir, name) for name in INTRUDERS}
        for name, r in reports.items():
            with self.subTest(intruder=name):
                for key in ("command_matched_max", "command_matched_total", "truth_matched_max",
                            "truth_matched_total", "truth_samples"):
                    self.assertEqual(r[key], 0, f"{name}: {key} = {r[key]} ({r})")
        # (a) and (b) really tried: their writer existed and wrote the whole flight, and they heard nothing at all.
        for name in ("no_certificate", "other_ca"):
            r = reports[name]
            self.assertTrue(r["command_writer"] and r["truth_reader"], r)
            self.assertGreater(r["commands_written"], 100, r)
            self.assertEqual(r["health_samples"], 0, r)
        # (c): its own permissions refuse the writer and the truth reader, but it is in the
        # domain: fcs/health, which it may read, reaches it.
        r = reports["no_write_permission"]
        self.assertFalse(r["command_writer"], r)
        self.assertFalse(r["truth_reader"], r)
        self.assertTrue(r["health_reader"], r)
        self.assertGreater(r["health_samples"], 0, r)
        run = json.loads((run_dir / "run.json").read_text())
        print(f"secure: {STEPS} steps bit-identical with 3 intruders alongside; lockstep wall {run['wall_s']:.2f} s, "
              f"{run['lo_tx_bytes']} bytes on loopback; intruders: {json.dumps(reports)}")

    def test_an_enrolled_standby_commands_along_and_an_unenrolled_controller_reaches_nobody(self):
        # (a flight of its own: the unenrolled controller's plain fcs/health would reach intruder (a))
        run_dir = self.tmp / "standby"
        rc = run_isolated(inner_argv("--inner-fly", str(run_dir), str(110 + os.getpid() % 30), str(self.sec),
                                     "standby_and_third"), timeout=240)
        self.assertEqual(rc, 0, "secure node set run with a standby failed")
        sim = read_csv(self.tmp / "sim" / "trace_ekf_in.csv")
        truth = read_csv(run_dir / "rec" / "plant_truth.csv")
        every_cmd = read_csv(run_dir / "rec" / "actuators_command.csv")
        cmd = [c for c in every_cmd if c["header.strength"] == "2"]
        self.assertEqual(len({c["writer"] for c in every_cmd}), 2, "a third command writer was recorded")
        self.assertGreater(sum(1 for c in every_cmd if c["header.strength"] == "1"), STEPS // 2, "the standby commanded")
        self.assertIn("after 0 steps", (run_dir / "third_controller.log").read_text(),
                      "the unenrolled controller received inputs")
        self.assertIn("standby writer", (run_dir / "fcs_plant_node.log").read_text())
        self.assertEqual((len(truth), len(cmd)), (STEPS, STEPS))
        for k, (s, t, c) in enumerate(zip(sim, truth, cmd)):  # the standby's commands were never flown
            for a, b in TRUTH_PAIRS:
                self.assertTrue(exact(s[a], t[b]), f"truth {a} differs at step {k}: {s[a]} vs {t[b]}")
            for a, b in CMD_COLUMNS:
                self.assertTrue(exact(s[a], c[b]), f"{a} differs at step {k}: {s[a]} vs {c[b]}")

    def test_positive_control_intruder_matches_a_non_secure_set(self):
        run_dir = self.tmp / "control"
        rc = run_isolated(inner_argv("--inner-control", str(run_dir), str(190 + os.getpid() % 40)), timeout=90)
        self.assertEqual(rc, 0, "control run failed")
        r = intruder_report(run_dir, "no_certificate")
        self.assertTrue(r["command_writer"] and r["truth_reader"], r)
        self.assertGreaterEqual(r["command_matched_max"], 1, r)  # the plant (and the recorder) read its commands
        self.assertGreaterEqual(r["truth_matched_max"], 1, r)
        self.assertGreater(r["truth_samples"], 0, r)
        self.assertGreater(r["health_samples"], 0, r)
        print(f"control (no security): intruder {json.dumps(r)}")

    def test_missing_security_file_exits_2_naming_it(self):
        broken = self.tmp / "broken"
        make_security(broken)
        (broken / "fcs_ekf_node" / "permissions.smime").unlink()
        # No DDS entity is created before the check, so this needs no namespace: nothing is sent.
        p = subprocess.run([str(Path(ARGS.bin_dir) / "fcs_ekf_node"), "--secure", str(broken)],
                           capture_output=True, text=True, timeout=20)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn(str(broken / "fcs_ekf_node" / "permissions.smime"), p.stderr)
        p = subprocess.run([str(Path(ARGS.bin_dir) / "fcs_record"), "--out", str(self.tmp / "unused"),
                            "--secure", str(self.tmp / "nowhere")], capture_output=True, text=True, timeout=20)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn(str(self.tmp / "nowhere" / "ca_cert.pem"), p.stderr)
        if ARGS.publisher:  # the example, on the plain Fast DDS API, checks its files the same way
            (broken / "fcs_sensor_publisher" / "key.pem").unlink()
            p = subprocess.run([ARGS.publisher, ARGS.publisher_csv, "--secure", str(broken)], capture_output=True,
                               text=True, timeout=20)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn(str(broken / "fcs_sensor_publisher" / "key.pem"), p.stderr)

    def test_make_security_refuses_to_overwrite_and_bad_arguments(self):
        script = str(Path(ARGS.repo) / "launch_scripts" / "make_security.sh")
        before = (self.sec / "ca_cert.pem").read_bytes()
        p = subprocess.run([script, str(self.sec)], capture_output=True, text=True)
        self.assertEqual(p.returncode, 2)
        self.assertIn("refusing to overwrite", p.stderr)
        self.assertEqual((self.sec / "ca_cert.pem").read_bytes(), before)
        for argv in ([script], [script, "a", "b"], [script, "--bogus"]):
            self.assertEqual(subprocess.run(argv, capture_output=True).returncode, 2, argv)


def measure(n):
    """--measure N: N secure and N plain lockstep flights (no intruders), medians."""
    tmp = Path(tempfile.mkdtemp(prefix="fcs_security_measure_"))
    make_security(tmp / "sec")
    runs = {"plain": [], "secure": []}
    for i in range(n):
        for kind in ("plain", "secure"):
            run_dir = tmp / f"{kind}_{i}"
            rc = run_isolated(inner_argv("--inner-fly", str(run_dir), str(150 + i),
                                         str(tmp / "sec") if kind == "secure" else "none"), timeout=240)
            assert rc == 0, f"{kind} run {i} failed (see {run_dir})"
            runs[kind].append(json.loads((run_dir / "run.json").read_text()))
            print(kind, i, runs[kind][-1], flush=True)
    for kind, rs in runs.items():
        walls = sorted(r["wall_s"] for r in rs)
        lo = sorted(r["lo_tx_bytes"] for r in rs)
        print(f"{kind}: wall median {walls[len(walls) // 2]:.2f} s (all {', '.join(f'{w:.2f}' for w in walls)}); "
              f"loopback bytes median {lo[len(lo) // 2]}")
    shutil.rmtree(tmp)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("--fcs-sim", required=True)
    parser.add_argument("--intruder", required=True)
    parser.add_argument("--repo", required=True)
    parser.add_argument("--inner-fly", nargs="+", metavar="RUN_DIR DOMAIN SECURE_DIR|none [INTRUDER...]")
    parser.add_argument("--inner-control", nargs=2, metavar=("RUN_DIR", "DOMAIN"))
    parser.add_argument("--measure", type=int, metavar="N",
                        help="fly N secure and N plain lockstep runs (no intruders), print wall-time medians")
    parser.add_argument("--publisher", help="fcs_example_sensor_publisher, to check its --secure file errors too")
    parser.add_argument("--publisher-csv", help="a valid CSV for it (examples/sensor_publisher/sample_flight.csv)")
    parser.add_argument("--profiles-file", help="XML profiles for every process (default config/dds/profiles.xml)")
    ARGS, rest = parser.parse_known_args()
    if ARGS.inner_fly:
        fly(Path(ARGS.inner_fly[0]), int(ARGS.inner_fly[1]), ARGS.inner_fly[2], ARGS.inner_fly[3:])
        sys.exit(0)
    if ARGS.inner_control:
        control(Path(ARGS.inner_control[0]), int(ARGS.inner_control[1]))
        sys.exit(0)
    if ARGS.measure:
        measure(ARGS.measure)
        sys.exit(0)
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
