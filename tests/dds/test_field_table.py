#!/usr/bin/env python3
"""The field table against the tools (docs/recording.md): in a short lockstep set (2 s, 400
steps; in its own network namespace when root),
  (a) fcs_record's file of every recorded topic has exactly the fields of its IDL struct as
      columns, in IDL order, one name each, as an independent reading of idl/*.idl
      (tests/fields/idl_fields.py) names them, then its writer column;
  (b) fcs_echo --csv and --json on every topic of kTopicTable (fcs/noise/faults too: fcs_fault
      sends one command) print the same names, the same header as fcs_record's and the same
      cells;
  (c) fcs_replay of that run's sensors_clean.csv, with no plant, publishes every field of it:
      the replay run's recording has the same rows, but for each sample's publication time
      and its writer;
so every field of every IDL struct reaches every tool with one name (the IDL's structs are all
reached: Header and SensorFaultMsg through the topics that hold them)."""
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
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "fields"))
from fcs_harness.logs import wait_for_log  # noqa: E402
from fcs_harness.netns import run_isolated  # noqa: E402
from fcs_harness.traces import read_csv  # noqa: E402
from idl_fields import field_names, nested_structs, read_idl, topic_table  # noqa: E402
from nodeset import NODES, NodeSet  # noqa: E402

ARGS = None
REPO = Path(__file__).resolve().parents[2]
DURATION = "2"  # s of sim time: 400 steps
STEPS = 400
NODE_NAMES = [f"fcs_{n}_node" for n in NODES]
NOT_RECORDED = ("fcs/clock", "fcs/noise/faults")  # (record.cpp: why)
TOPICS = topic_table(REPO / "nodes" / "runtime" / "include" / "fcs" / "runtime" / "topic_names.hpp")


def file_of(topic):
    return topic.removeprefix("fcs/").replace("/", "_")


class Set(NodeSet):
    def capture(self, key, name, out_path, *args):
        """A tool whose stdout is its result: stdout to out_path, stderr to KEY.log."""
        with open(out_path, "w") as out, open(self.run_dir / f"{key}.log", "w") as log:
            self.procs[key] = subprocess.Popen([str(self.bin_dir / name), "--domain", str(self.domain), *args],
                                               stdout=out, stderr=log)
        return self.procs[key]


def end(ns, names, timeout):
    """Waits for each; SIGTERM ends one that still waits for more (an echo that missed a sample)."""
    deadline = time.monotonic() + timeout
    for name in names:
        try:
            ns.procs[name].wait(timeout=max(0.1, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            ns.procs[name].send_signal(signal.SIGTERM)
            ns.procs[name].wait(timeout=10)


def finish(ns, names, timeout=60):
    for name in names:
        rc = ns.wait(name, timeout=timeout)
        assert rc == 0, f"{name} exited {rc}:\n{ns.log(name)[-3000:]}"


def inner_flight(run_dir, domain):
    """The recorded lockstep set, every topic echoed twice (CSV and JSON), one fault command."""
    with Set(ARGS.bin_dir, run_dir, domain) as ns:
        ns.start("fcs_record", "--format", "csv", "--mode", "lockstep", "--out", str(run_dir / "rec"))
        for node in NODES:
            ns.start_node(node, "--duration", DURATION, *(["--ekf", "in"] if node == "controller" else []))
        echoes = []
        for i, (topic, _) in enumerate(TOPICS):
            for fmt in ("csv", "json"):
                key = f"echo_{fmt}_{i}"
                count = "1" if topic == "fcs/noise/faults" else "2"
                ns.capture(key, "fcs_echo", run_dir / f"{key}.out", topic, f"--{fmt}", "--count", count)
                echoes.append(key)
        for key in echoes:
            wait_for_log(ns, key, "] up: ", timeout=60)
        time.sleep(2.0)  # every echo's VOLATILE reader matched before the first sample (discovery: < 0.1 s)
        # One command on fcs/noise/faults: a bias that would begin after the run (changes nothing flown).
        ns.start("fcs_fault", "set", "--slot", "7", "--kind", "bias", "--channels", "h", "--magnitude", "1",
                 "--start", "1000", "--wait", "20",
                 "--readers", "3")  # the noise node and both echoes: the first to match is not the last
        finish(ns, ["fcs_fault"], timeout=40)
        ns.start_node("plant", "--duration", DURATION, "--expect", *NODE_NAMES, "fcs_record")
        finish(ns, ["fcs_plant_node"], timeout=120)
        finish(ns, NODE_NAMES)
        end(ns, echoes, timeout=10)
        ns.procs["fcs_record"].send_signal(signal.SIGTERM)
        finish(ns, ["fcs_record"])


def inner_replay(run_dir, domain, recording):
    """The set without its plant: fcs_replay publishes the recorded clean samples in lockstep."""
    with Set(ARGS.bin_dir, run_dir, domain) as ns:
        ns.start("fcs_record", "--format", "csv", "--mode", "lockstep", "--out", str(run_dir / "rec"))
        for node in NODES:
            ns.start_node(node, "--duration", DURATION, *(["--ekf", "in"] if node == "controller" else []))
        ns.start("fcs_replay", str(recording / "sensors_clean.csv"), "--mode", "lockstep", "--duration", DURATION,
                 "--expect", *NODE_NAMES, "fcs_record")
        finish(ns, ["fcs_replay"], timeout=120)
        finish(ns, NODE_NAMES)
        ns.procs["fcs_record"].send_signal(signal.SIGTERM)
        finish(ns, ["fcs_record"])


def json_lines(path):
    """The objects of a JSON-lines file, each as its (key, value) pairs in order (a key twice stays twice)."""
    return [json.loads(line, object_pairs_hook=lambda pairs: pairs) for line in Path(path).read_text().splitlines()]


class FieldTable(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="fcs_fields_"))
        cls.structs, _ = read_idl(REPO / "idl")
        cls.flight = cls.tmp / "flight"
        cls.flight_rc = cls.inner("flight", cls.flight, 60 + os.getpid() % 30)

    @classmethod
    def tearDownClass(cls):
        if not os.environ.get("FCS_KEEP_TEST_DIRS"):
            shutil.rmtree(cls.tmp, ignore_errors=True)

    @staticmethod
    def inner(kind, run_dir, domain):
        return run_isolated([sys.executable, __file__, "--inner", kind, str(run_dir), str(domain),
                             "--bin-dir", ARGS.bin_dir], timeout=500)

    def setUp(self):
        self.assertEqual(self.flight_rc, 0, f"the lockstep run failed (logs in {self.flight})")

    def names(self, type_):
        names = field_names(self.structs, type_)
        self.assertEqual(len(set(names)), len(names), f"{type_}: a name twice in the IDL reading")
        return names

    def test_a_record_has_every_field_of_every_recorded_topic(self):
        recorded = [(t, ty) for t, ty in TOPICS if t not in NOT_RECORDED]
        rec = self.flight / "rec"
        self.assertEqual(sorted(p.stem for p in rec.glob("*.csv")), sorted(file_of(t) for t, _ in recorded),
                         "the files fcs_record wrote")
        for topic, type_ in recorded:
            with self.subTest(topic=topic):
                lines = (rec / f"{file_of(topic)}.csv").read_text().splitlines()
                self.assertEqual(lines[0].split(","), self.names(type_) + ["writer"], topic)
                rows = read_csv(rec / f"{file_of(topic)}.csv")
                self.assertGreater(len(rows), 0, f"{topic}: no row")
                self.assertTrue(all(None not in r and len(r) == len(self.names(type_)) + 1 for r in rows),
                                f"{topic}: a row with other cells than the header")
                if topic != "fcs/health":
                    self.assertEqual([int(r["header.step"]) for r in rows], list(range(STEPS)), topic)
        covered = set().union(*(nested_structs(self.structs, ty) for _, ty in recorded))
        print(f"\nfcs_record: {len(recorded)} topics, {sum(len(self.names(ty)) for _, ty in recorded)} columns "
              f"(+ writer each), the IDL's names; structs covered {sorted(covered)}")

    def test_b_echo_prints_every_field_of_every_topic_as_the_record_names_it(self):
        shown = set()
        for i, (topic, type_) in enumerate(TOPICS):
            with self.subTest(topic=topic):
                names = self.names(type_)
                csv_lines = (self.flight / f"echo_csv_{i}.out").read_text().splitlines()
                self.assertEqual(csv_lines[0].split(","), names, f"fcs_echo {topic} --csv header")
                self.assertGreater(len(csv_lines), 1, f"fcs_echo {topic} --csv: no sample\n"
                                   f"{(self.flight / f'echo_csv_{i}.log').read_text()[-2000:]}")
                objects = json_lines(self.flight / f"echo_json_{i}.out")
                self.assertGreater(len(objects), 0, f"fcs_echo {topic} --json: no sample\n"
                                   f"{(self.flight / f'echo_json_{i}.log').read_text()[-2000:]}")
                for o in objects:
                    self.assertEqual([k for k, _ in o], names, f"fcs_echo {topic} --json keys")
                if topic not in NOT_RECORDED and topic != "fcs/health":  # (health: many writers, some late)
                    rows = read_csv(self.flight / "rec" / f"{file_of(topic)}.csv")
                    for e in read_csv(self.flight / f"echo_csv_{i}.out"):  # the very cells fcs_record wrote
                        same = [r for r in rows if r["header.seq"] == e["header.seq"]]
                        self.assertEqual(len(same), 1, f"{topic}: echo seq {e['header.seq']} in the recording")
                        self.assertEqual({k: v for k, v in same[0].items() if k != "writer"}, e, topic)
                shown |= nested_structs(self.structs, type_)
        self.assertEqual(shown, set(self.structs), "structs no topic reaches")
        print(f"\nfcs_echo: {len(TOPICS)} topics, every field of all {len(self.structs)} IDL structs, "
              "the same names in --csv and --json as fcs_record's columns")

    def test_c_replay_publishes_every_field_it_reads(self):
        replay = self.tmp / "replay"
        rc = self.inner("replay", replay, 95 + os.getpid() % 30)
        self.assertEqual(rc, 0, f"the replay run failed (logs in {replay})")
        names = self.names("fcs::msg::SensorSample")
        a = read_csv(self.flight / "rec" / "sensors_clean.csv")
        b = read_csv(replay / "rec" / "sensors_clean.csv")
        self.assertEqual(list(b[0]), names + ["writer"])
        self.assertEqual((len(a), len(b)), (STEPS, STEPS))
        same = [c for c in names if c != "header.stamp_ns"]  # (its publication time is the replay's own)
        for k, (x, y) in enumerate(zip(a, b)):
            self.assertEqual({c: x[c] for c in same}, {c: y[c] for c in same}, f"step {k}")
        print(f"\nfcs_replay: {STEPS} samples, all {len(names)} fields of fcs::msg::SensorSample read and published "
              f"({len(same)} as recorded, header.stamp_ns its own)")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("--inner", nargs=3, metavar=("KIND", "RUN_DIR", "DOMAIN"))
    ARGS, rest = parser.parse_known_args()
    if ARGS.inner:
        kind, run_dir, domain = ARGS.inner[0], Path(ARGS.inner[1]), int(ARGS.inner[2])
        if kind == "flight":
            inner_flight(run_dir, domain)
        else:
            inner_replay(run_dir, domain, run_dir.parent / "flight" / "rec")
        sys.exit(0)
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
