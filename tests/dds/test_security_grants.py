#!/usr/bin/env python3
"""The DDS-Security grants come from the node-set files (fcs_launch security,
docs/security.md).

Grants (no DDS): the grants written for the sim set equal, topic for topic, what
sim.yaml declares (+ fcs/health published by every fcs node, read by the sensor
source; NAME_standby for the controller and the EKF); every shipped set plus
tools.yaml gives the identities make_security.sh makes; tools.yaml is identities
only (check parses it, run refuses it); fcs_launch security refuses to overwrite;
make_security.sh without fcs_launch exits 2 naming it.

UndeclaredWrite (DDS, in a private network namespace): a set in which
fcs_reference_node does not declare fcs/reference (declared external instead, so
the set is valid) gives it a grant without it, and with that grant DDS-Security
refuses the secure reference node its fcs/reference writer: Fast DDS 2.9's
create_datawriter returns null (Permissions::check_create_datawriter: "fcs/reference
topic not found in allow rule"), the node exits 1 "cannot create writer for
fcs/reference", before it ever wrote. The control: the same node with the sim set's
grant creates its writer and waits in its loop for the clock (until --start-timeout)."""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "launch_scripts"))
from fcs_harness.netns import run_isolated  # noqa: E402

ARGS = None
HEALTH = "fcs/health"


def launcher():
    return str(Path(ARGS.bin_dir) / "fcs_launch")


def nodesets():
    return Path(ARGS.repo) / "config" / "nodesets"


def read_grants(d):
    """{identity: (publishes, subscribes)} of every DIR/NAME/permissions.xml (sets of topics)."""
    out = {}
    for f in sorted(Path(d).glob("*/permissions.xml")):
        root = ET.parse(f).getroot()
        grant = root.find("permissions/grant")
        name = grant.get("name")
        assert name == f.parent.name, f
        assert grant.findtext("subject_name") == f"CN={name},O=fcs", f
        assert grant.findtext("default") == "DENY", f
        rules = grant.findall("allow_rule")
        assert len(rules) == 1 and rules[0].findtext("domains/id_range/min") == "0" and \
            rules[0].findtext("domains/id_range/max") == "232", f
        out[name] = tuple({t.text for t in rules[0].findall(f"{kind}/topics/topic")}
                          for kind in ("publish", "subscribe"))
    return out


def declared(set_file):
    """What the set file declares, as the grants must have it."""
    want = {}
    for n in yaml.safe_load(Path(set_file).read_text())["nodes"]:
        pub = set(n.get("publishes", [])) | ({HEALTH} if n.get("fcs_options", True) else set())
        sub = set(n.get("subscribes", [])) | ({HEALTH} if n.get("source", False) else set())
        want[n["name"]] = (pub, sub)
        if n.get("standby", False):
            want[n["name"] + "_standby"] = (pub, sub)
    return want


def security(dest, *sets, extra=()):
    argv = [launcher(), "security", str(dest), *[a for s in sets for a in ("--set", str(s))], *extra]
    return subprocess.run(argv, capture_output=True, text=True, timeout=30)


class Grants(unittest.TestCase):
    def setUp(self):
        self.tmp = Path(tempfile.mkdtemp(prefix="fcs_grants_"))

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def test_sim_grants_equal_what_the_set_declares(self):
        p = security(self.tmp / "g", nodesets() / "sim.yaml",
                     extra=("--not-before", "2024-01-01T00:00:00", "--not-after", "2034-01-01T00:00:00"))
        self.assertEqual(p.returncode, 0, p.stderr)
        got, want = read_grants(self.tmp / "g"), declared(nodesets() / "sim.yaml")
        self.assertEqual(sorted(got), sorted(want))
        for name in want:
            with self.subTest(identity=name):
                self.assertEqual(got[name], want[name])
        # spelled out once, the parts that matter most
        self.assertEqual(got["fcs_controller_node"][0], {"fcs/actuators/command", "fcs/controller/status", HEALTH})
        self.assertEqual(got["fcs_plant_node"][1], {"fcs/actuators/command", HEALTH})  # the start gate
        self.assertEqual(got["fcs_reference_node"], ({"fcs/reference", HEALTH}, {"fcs/clock"}))
        xml = (self.tmp / "g" / "fcs_reference_node" / "permissions.xml").read_text()
        self.assertIn("<validity><not_before>2024-01-01T00:00:00</not_before>"
                      "<not_after>2034-01-01T00:00:00</not_after></validity>", xml)
        self.assertEqual(len(p.stdout.splitlines()), len(want), p.stdout)

    def test_every_shipped_set_and_the_tools(self):
        files = sorted(nodesets().glob("*.yaml"))
        p = security(self.tmp / "g", *files)
        self.assertEqual(p.returncode, 0, p.stderr)
        got = read_grants(self.tmp / "g")
        self.assertEqual(sorted(got), sorted([
            "fcs_plant_node", "fcs_noise_node", "fcs_ekf_node", "fcs_controller_node", "fcs_reference_node",
            "fcs_controller_node_standby", "fcs_ekf_node_standby", "fcs_record", "fcs_echo", "fcs_topics",
            "fcs_top", "fcs_bridge", "fcs_replay", "fcs_sensor_publisher", "fcs_fault", "fcs_intruder", "fcs_launch"]))
        union = {}
        for f in files:  # a name in several sets gets the union of its declarations
            for name, (pub, sub) in declared(f).items():
                u = union.setdefault(name, (set(), set()))
                u[0].update(pub)
                u[1].update(sub)
        self.assertEqual(got, union)
        self.assertEqual(got["fcs_intruder"], (set(), {HEALTH}))
        self.assertEqual(got["fcs_launch"], (set(), {HEALTH}), "the launcher only reads its nodes' health")
        self.assertEqual(got["fcs_fault"], ({"fcs/noise/faults"}, set()))
        self.assertEqual(got["fcs_bridge"][0], {HEALTH}, "the bridge is subscribe-only (its own health aside)")
        writers = {t: sorted(n for n, (pub, _) in got.items() if t in pub) for t in ("fcs/actuators/command",
                                                                                   "fcs/sensors/clean")}
        self.assertEqual(writers["fcs/actuators/command"], ["fcs_controller_node", "fcs_controller_node_standby"])
        self.assertEqual(writers["fcs/sensors/clean"], ["fcs_plant_node", "fcs_replay", "fcs_sensor_publisher"])

    def test_tools_are_identities_only_and_existing_grants_are_kept(self):
        tools = nodesets() / "tools.yaml"
        p = subprocess.run([launcher(), "check", "--set", str(tools)], capture_output=True, text=True, timeout=30)
        self.assertEqual(p.returncode, 0, p.stderr)
        # refused before anything starts: no DDS participant exists (no namespace needed)
        p = subprocess.run([launcher(), "run", "--set", str(tools)], capture_output=True, text=True, timeout=30)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("identities only", p.stderr)
        self.assertEqual(security(self.tmp / "g", tools).returncode, 0)
        before = (self.tmp / "g" / "fcs_echo" / "permissions.xml").read_text()
        p = security(self.tmp / "g", tools)
        self.assertEqual(p.returncode, 2)
        self.assertIn("refusing to overwrite", p.stderr)
        self.assertEqual((self.tmp / "g" / "fcs_echo" / "permissions.xml").read_text(), before)
        self.assertEqual(security(self.tmp / "g", tools, extra=("--overwrite",)).returncode, 0)
        bad = self.tmp / "bad.yaml"
        bad.write_text("set: bad\nnodes:\n  - name: fcs_x\n    publishes: [fcs/nowhere]\n")
        p = security(self.tmp / "b", bad)
        self.assertEqual(p.returncode, 2)
        self.assertIn(f"{bad}:4", p.stderr)
        self.assertEqual(security(self.tmp / "c", tools, extra=("--not-after", "soon")).returncode, 2)

    def test_make_security_needs_fcs_launch(self):
        script = str(Path(ARGS.repo) / "launch_scripts" / "make_security.sh")
        p = subprocess.run([script, "--build", str(self.tmp / "nobuild"), str(self.tmp / "sec")],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn(str(self.tmp / "nobuild" / "nodes" / "fcs_launch"), p.stderr)
        self.assertFalse((self.tmp / "sec").exists())
        p = subprocess.run([script, "--build", str(Path(ARGS.bin_dir).parent), "--set", str(self.tmp / "none.yaml"),
                            str(self.tmp / "sec")], capture_output=True, text=True)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("cannot read the node-set file", p.stderr)
        self.assertFalse((self.tmp / "sec").exists())


def undeclared_set(dest):
    """sim.yaml with fcs_reference_node declaring no publication (fcs/reference external)."""
    text = (nodesets() / "sim.yaml").read_text()
    old = "  - name: fcs_reference_node\n    publishes: [fcs/reference]\n"
    assert text.count(old) == 1 and text.count("\nexternal: [fcs/noise/faults]\n") == 1
    text = text.replace(old, "  - name: fcs_reference_node\n    publishes: []\n")
    text = text.replace("\nexternal: [fcs/noise/faults]\n", "\nexternal: [fcs/noise/faults, fcs/reference]\n")
    dest.write_text(text.replace("set: sim\n", "set: undeclared\n"))
    return dest


def reference_node(secure, domain):
    """Inside the namespace: the secure reference node in lockstep, until it fails (rc, output)."""
    p = subprocess.run([str(Path(ARGS.bin_dir) / "fcs_reference_node"), "--mode", "lockstep", "--domain", str(domain),
                        "--start-timeout", "3", "--secure", str(secure)],
                       capture_output=True, text=True, timeout=90)
    return p.returncode, p.stdout + p.stderr


def inner(tmp, domain):
    rc, out = reference_node(tmp / "sec_undeclared", domain)
    print(f"--- reference node, grant without fcs/reference: exit {rc}\n{out}", flush=True)
    assert rc == 1, f"exit {rc}"
    assert "cannot create writer for fcs/reference" in out
    assert "fcs/reference topic not found in allow rule" in out  # Fast DDS's Access-Permissions said no
    rc, out = reference_node(tmp / "sec_sim", domain)
    print(f"--- reference node, the sim set's grant: exit {rc}\n{out}", flush=True)
    assert "cannot create writer" not in out
    assert "lockstep stalled" in out and "after 0 steps" in out, "it did not reach its loop"  # waited for the clock
    assert rc != 0


class UndeclaredWrite(unittest.TestCase):
    def test_the_grants_refuse_a_node_writing_a_topic_it_did_not_declare(self):
        tmp = Path(tempfile.mkdtemp(prefix="fcs_undeclared_"))
        try:
            bad = undeclared_set(tmp / "undeclared.yaml")
            p = subprocess.run([launcher(), "check", "--set", str(bad)], capture_output=True, text=True, timeout=30)
            self.assertEqual(p.returncode, 0, p.stderr)  # a valid set: the refusal is DDS-Security's
            script = str(Path(ARGS.repo) / "launch_scripts" / "make_security.sh")
            build = str(Path(ARGS.bin_dir).parent)
            for name, s in (("sec_undeclared", bad), ("sec_sim", "sim")):
                subprocess.run([script, "--build", build, "--set", str(s), str(tmp / name)], check=True,
                               stdout=subprocess.DEVNULL)
            self.assertEqual(read_grants(tmp / "sec_undeclared")["fcs_reference_node"], ({HEALTH}, {"fcs/clock"}))
            rc = run_isolated([sys.executable, __file__, "--bin-dir", ARGS.bin_dir, "--repo", ARGS.repo,
                               "--inner", str(tmp), str(120 + os.getpid() % 40)], timeout=240)
            self.assertEqual(rc, 0, "see the output above")
        finally:
            if not os.environ.get("FCS_KEEP_TEST_DIRS"):
                shutil.rmtree(tmp)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("--repo", required=True)
    parser.add_argument("--inner", nargs=2, metavar=("TMP", "DOMAIN"))
    ARGS, rest = parser.parse_known_args()
    if ARGS.inner:
        inner(Path(ARGS.inner[0]), int(ARGS.inner[1]))
        sys.exit(0)
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
