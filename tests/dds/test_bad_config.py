#!/usr/bin/env python3
"""Bad configuration makes every node that loads the file exit 2 naming the file
and the key, before any DDS entity exists (no shared-memory segment appears, inside
a private network namespace when root): missing directory, malformed YAML,
missing key, wrong type, out of range, a bad fault entry, a bad --param, a missing
or malformed XML profiles file, and a profiles file without the named profile.
A node that does not load the broken file (fcs::config::nodeFiles) starts."""
import argparse
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from nodeset import NODES, shm_files  # noqa: E402

ARGS = None
HERE = Path(__file__).resolve().parent
CONFIG = HERE.parent.parent / "config"


def isolated(argv):
    """argv inside a fresh network namespace (root) so nothing could leave even if it tried."""
    import os
    if os.geteuid() != 0 or shutil.which("unshare") is None:
        return argv
    return ["unshare", "--net", *argv]


class BadConfigExitsTwo(unittest.TestCase):
    def setUp(self):
        self.tmp = Path(tempfile.mkdtemp(prefix="fcs_badcfg_"))
        self.cfg = self.tmp / "config"
        shutil.copytree(CONFIG, self.cfg)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def edit(self, name, old, new):
        p = self.cfg / name
        text = p.read_text()
        self.assertIn(old, text, f"{name} lacks {old!r}")
        p.write_text(text.replace(old, new, 1))

    def expect(self, *parts, extra=(), nodes=NODES):
        for node in nodes:
            exe = str(Path(ARGS.bin_dir) / f"fcs_{node}_node")
            before = shm_files()
            r = subprocess.run(isolated([exe, "--config", str(self.cfg), "--mode", "lockstep", *extra]),
                               capture_output=True, text=True, timeout=30)
            self.assertEqual(r.returncode, 2, f"{node}: {r.stderr}")
            for part in parts:
                self.assertIn(part, r.stderr, f"{node}: {r.stderr}")
            self.assertEqual(shm_files() - before, set(), f"{node} created DDS shared memory before failing")

    def starts(self, nodes):
        for node in nodes:
            exe = str(Path(ARGS.bin_dir) / f"fcs_{node}_node")
            r = subprocess.run(isolated([exe, "--config", str(self.cfg), "--mode", "realtime", "--duration", "1",
                                         "--sched", "other"]), capture_output=True, text=True, timeout=30)
            self.assertEqual(r.returncode, 0, f"{node}: {r.stderr}")

    def test_malformed_yaml_names_file_line_and_column(self):
        self.edit("ekf.yaml", "qx_factor: 0.02", "qx_factor: [0.02")
        self.expect(str(self.cfg / "ekf.yaml"), "YAML syntax error at line", nodes=["ekf"])

    def test_a_broken_file_stops_only_the_node_that_loads_it(self):
        self.edit("controller.yaml", "c1: 0.98", "c1: 1.5")
        self.expect(str(self.cfg / "controller.yaml"), "c1: must be in (0, 1), got 1.5", nodes=["controller"])
        self.starts(["noise", "ekf", "reference"])

    def test_bad_param_is_named_with_what_is_allowed(self):
        self.expect("--param controller.c1=2: config error: ", "controller.yaml: c1: must be in (0, 1), got 2",
                    extra=["--param", "controller.c1=2"], nodes=["controller"])
        self.expect("--param controller.filter1.wn=6: config error: ", "filter1.wn: unknown key; allowed keys: wn_radps",
                    extra=["--param", "controller.filter1.wn=6"], nodes=["controller"])
        self.expect("--param controller.c1=0.9: config error: a file this node does not load: controller; allowed: "
                    "airframe, plant, ", extra=["--param", "controller.c1=0.9"], nodes=["ekf", "noise", "reference"])

    def test_missing_key_is_named(self):
        self.edit("failsafe.yaml", "  recover_s: 0.1", "")
        self.expect(str(self.cfg / "failsafe.yaml"), "staleness.recover_s: missing required key")

    def test_wrong_type_says_what_is_expected(self):
        self.edit("controller.yaml", "c1: 0.98", "c1: fast")
        self.expect(str(self.cfg / "controller.yaml"), "c1: expected a number, got 'fast'", nodes=["controller"])

    def test_out_of_range_says_the_allowed_range(self):
        self.edit("failsafe.yaml", "hold_s: 0.2", "hold_s: -1")
        self.expect("actuators.hold_s: must be in [0, 60], got -1")

    def test_bad_fault_entry_is_named(self):
        self.edit("noise.yaml", "faults: []", "faults: [{kind: stuck, channels: [gamma], start_s: 0, end_s: 1}]")
        self.expect("faults[0].channels[0]: unknown channel 'gamma'", nodes=["noise"])

    def test_missing_profiles_file(self):
        (self.cfg / "dds" / "profiles.xml").unlink()
        self.expect(str(self.cfg / "dds" / "profiles.xml"), "DDS profiles file not found")

    def test_malformed_profiles_file(self):
        self.edit("dds/profiles.xml", "</profiles>", "</profile>")
        self.expect(str(self.cfg / "dds" / "profiles.xml"), "not a valid Fast DDS XML profiles file")

    def test_unknown_participant_profile(self):
        self.expect("no participant profile named 'fcs_nowhere'", extra=["--profile", "fcs_nowhere"])

    def test_missing_writer_profile(self):
        self.edit("dds/profiles.xml", 'profile_name="fcs_state_writer"', 'profile_name="fcs_other_writer"')
        self.expect("no data_writer profile named 'fcs_state_writer'")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin-dir", required=True)
    ARGS, rest = ap.parse_known_args()
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
