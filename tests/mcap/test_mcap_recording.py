#!/usr/bin/env python3
"""fcs_record --format mcap against readers nobody here wrote (@mcap/core, Foxglove's OMG IDL
parser and CDR deserializer: tests/mcap/check_recording.mjs, installed by `npm ci` from the
committed package-lock.json into the build directory). Each case is its own ctest entry:
  Flight      a lockstep paper run (12,000 steps) recorded as MCAP: one schema per type, one
              channel per topic, a message per step and topic; every command and truth sample
              bit-equal to fcs_sim's (its trace CSV and its run --mcap file); fcs_sim metrics of
              the recording equal those of fcs_sim's own run; fcs_replay of the recording (no
              plant) gives bit-equal estimates and commands
  Killed      the recorder is SIGKILLed mid-run: a stream reader reads the cut file up to its
              last complete chunk, and `fcs_record recover` gives an indexed file with exactly
              the messages of those chunks; restarted as fcs_launch --respawn restarts it (the
              set on fcs_local_udp), it records the rest
  BadInput    a cut or corrupted MCAP given to fcs_replay / fcs_sim metrics exits 2 naming the
              file, the byte offset and what is wrong; a bad --out leaves nothing written
Each set runs in a network namespace of its own (fcs_harness.netns), on its own domain."""
import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import time
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "launch_scripts"))
from fcs_harness.logs import wait_for_log  # noqa: E402
from fcs_harness.netns import run_isolated  # noqa: E402
from fcs_harness.nodes import NODES, NodeProcesses  # noqa: E402
from fcs_harness.npm import npm_folder  # noqa: E402
from fcs_harness.shm import remove_leaked_shm, shm_files  # noqa: E402

ARGS = None
HERE = Path(__file__).resolve().parent
STEPS = 12000  # the paper scenario: 60 s at 200 Hz
NODE_NAMES = [f"fcs_{n}_node" for n in NODES]


def readers_dir():
    """The npm readers, installed once per build directory from the committed lock file."""
    return npm_folder(HERE, Path(ARGS.work_dir) / "mcap_readers", ["check_recording.mjs"])


def node_check(*args):
    """check_recording.mjs ARGS: (exit code, its JSON report or None, stderr)."""
    d = readers_dir()
    args = [str(a.resolve()) if isinstance(a, Path) else str(a) for a in args]  # (node runs in d)
    p = subprocess.run(["node", str(d / "check_recording.mjs"), *args], cwd=d, capture_output=True, text=True,
                       timeout=600)
    report = json.loads(p.stdout) if p.returncode == 0 and p.stdout.strip() else None
    return p.returncode, report, p.stderr


def first_chunk(data):
    """(offset, length) of the first Chunk record of an MCAP file's bytes (walking the records)."""
    at = 8  # the magic
    while at + 9 <= len(data):
        opcode, length = data[at], int.from_bytes(data[at + 1:at + 9], "little")
        if opcode == 0x06:
            return at, 9 + length
        at += 9 + length
    raise AssertionError("no chunk in the file")


def bin_path(name):
    return str(Path(ARGS.bin_dir) / name)


def inner_replay(run_dir, domain, recording):
    """Inside the namespace: the set without its plant, fcs_replay publishing the MCAP recording's
    fcs/sensors/clean in lockstep, recorded again as MCAP to run_dir/rec."""
    before = shm_files()
    with NodeProcesses(ARGS.bin_dir, run_dir, domain) as ns:
        ns.start("fcs_record", "--mode", "lockstep", "--out", str(run_dir / "rec"), "--format", "mcap")
        for node in NODES:
            ns.start_node(node, *(["--ekf", "in"] if node == "controller" else []))
        ns.start("fcs_replay", str(recording), "--mode", "lockstep", "--expect", *NODE_NAMES, "fcs_record")
        for name in ["fcs_replay", *NODE_NAMES]:
            rc = ns.wait(name, timeout=300)
            assert rc == 0, f"{name} exited {rc}:\n{ns.log(name)[-3000:]}"
        ns.procs["fcs_record"].send_signal(signal.SIGTERM)  # (no fcs/plant/truth: --count would never end it)
        rc = ns.wait("fcs_record", timeout=60)
        assert rc == 0, f"fcs_record exited {rc}:\n{ns.log('fcs_record')[-3000:]}"
    remove_leaked_shm(before)


def inner_flight(run_dir, domain, recorder_args, kill_at_bytes=0):
    """Inside the namespace: a lockstep paper run (EKF in) with fcs_record writing run_dir/rec.
    kill_at_bytes > 0: SIGKILL the recorder once run.mcap has grown that big, then let the set end."""
    before = shm_files()
    # A set that restarts a node flies as fcs_launch --respawn flies it: on fcs_local_udp, where the
    # restarted node rejoins at once (over shared memory it waits for the dead port's health check).
    profile = ("--profile", "fcs_local_udp") if kill_at_bytes else ()
    with NodeProcesses(ARGS.bin_dir, run_dir, domain) as ns:
        ns.start("fcs_record", "--mode", "lockstep", "--out", str(run_dir / "rec"),  # (MCAP: the default)
                 "--count", str(STEPS), *recorder_args, *profile)
        for node in NODES:
            ns.start_node(node, *(["--ekf", "in"] if node == "controller" else []), *profile)
        ns.start_node("plant", "--expect", *NODE_NAMES, "fcs_record", *profile)
        wait_for_log(ns, "fcs_plant_node", "node set ready", timeout=60)
        if kill_at_bytes:
            mcap = run_dir / "rec" / "run.mcap"
            deadline = time.monotonic() + 120
            while (not mcap.exists() or mcap.stat().st_size < kill_at_bytes) and time.monotonic() < deadline:
                assert ns.procs["fcs_plant_node"].poll() is None, "the run ended before the recorder was killed"
                time.sleep(0.01)
            ns.procs["fcs_record"].send_signal(signal.SIGKILL)
            ns.procs["fcs_record"].wait()
            (run_dir / "killed_at").write_text(f"{mcap.stat().st_size}\n")
            # Restarted as fcs_launch --respawn restarts it: it records the rest to rec/restart-1/.
            os.environ["FCS_RESTART"] = "1"
            ns.start("fcs_record", "--mode", "lockstep", "--out", str(run_dir / "rec"), "--format", "mcap", *profile)
            del os.environ["FCS_RESTART"]
        for name in ["fcs_plant_node", *NODE_NAMES] + ([] if kill_at_bytes else ["fcs_record"]):
            rc = ns.wait(name, timeout=300)
            assert rc == 0, f"{name} exited {rc}:\n{ns.log(name)[-3000:]}"
        if kill_at_bytes:
            ns.procs["fcs_record"].send_signal(signal.SIGTERM)  # (it never gets --count of every topic)
            rc = ns.wait("fcs_record", timeout=60)
            assert rc == 0, f"the restarted fcs_record exited {rc}:\n{ns.log('fcs_record')[-3000:]}"
    remove_leaked_shm(before)


class McapRecording(unittest.TestCase):
    def setUp(self):
        # Kept after the case (logs, recordings) until it runs again.
        self.tmp = Path(ARGS.work_dir) / f"run_{self._testMethodName}"
        shutil.rmtree(self.tmp, ignore_errors=True)
        self.tmp.mkdir(parents=True)

    def inner(self, kind, run_dir, *extra):
        # Its own domain (the cases run in parallel, and shared memory crosses network namespaces).
        domain = {"flight": 100, "replay": 180, "killed": 140}[kind] + os.getpid() % 40
        return run_isolated([sys.executable, __file__, "--inner", kind, str(run_dir), str(domain),
                             "--bin-dir", ARGS.bin_dir, "--fcs-sim", ARGS.fcs_sim, "--work-dir", ARGS.work_dir, *extra],
                            timeout=600)

    def sim_run(self, out, *extra):
        p = subprocess.run([ARGS.fcs_sim, "run", "--scenario", "paper", "--ekf", "in", "--out", str(out), *extra],
                           capture_output=True, text=True, timeout=300)
        self.assertEqual(p.returncode, 0, p.stderr)

    def test_flight(self):
        run_dir = self.tmp / "flight"
        self.assertEqual(self.inner("flight", run_dir), 0, f"the recorded lockstep run failed (logs in {run_dir})")
        sim = self.tmp / "sim"
        self.sim_run(sim, "--mcap", str(self.tmp / "sim.mcap"))
        rc, report, err = node_check("check", run_dir / "rec" / "run.mcap", self.tmp / "sim.mcap",
                                     sim / "trace_ekf_in.csv", STEPS)
        self.assertEqual(rc, 0, f"@mcap/core + omgidl-serialization found:\n{err}")
        self.assertEqual(report["compared"], STEPS)
        self.assertEqual(report["compression"], ["zstd"])
        print(f"\n@mcap/core: {report['schemas']} schemas, {report['channels']} channels, {report['chunks']} zstd chunks; "
              f"{STEPS} commands and truth samples bit-equal to fcs_sim's")
        # fcs_sim metrics reads the MCAP recording to the same metrics as its own run.
        p = subprocess.run([ARGS.fcs_sim, "metrics", "--ekf-in", str(run_dir / "rec" / "run.mcap"), "--json",
                            str(self.tmp / "rec_metrics.json")], capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        ours = json.loads((self.tmp / "rec_metrics.json").read_text())["runs"]
        theirs = json.loads((sim / "metrics.json").read_text())["runs"]
        self.assertEqual(ours, theirs, "metrics of the MCAP recording differ from fcs_sim's run")
        # fcs_replay of the MCAP recording as the sensor source: the same estimates and commands.
        replay = self.tmp / "replay"
        self.assertEqual(self.inner("replay", replay, str(run_dir / "rec" / "run.mcap")), 0,
                         f"the replay run failed (logs in {replay})")
        for topic, field in (("fcs/estimate", "x_hat"), ("fcs/actuators/command", "delta_cmd_rad")):
            rc, report, err = node_check("same", run_dir / "rec" / "run.mcap", replay / "rec" / "run.mcap", topic, field,
                                         STEPS)
            self.assertEqual(rc, 0, f"replay of the MCAP recording, {topic}:\n{err}")

    def test_killed(self):
        run_dir = self.tmp / "killed"
        # Small chunks, killed a few hundred kB in: many complete chunks, one open.
        self.assertEqual(self.inner("killed", run_dir), 0, f"the killed-recorder run failed (logs in {run_dir})")
        cut = run_dir / "rec" / "run.mcap"
        rc, stream, err = node_check("stream", cut)
        self.assertEqual(rc, 0, err)
        self.assertFalse(stream["footer"], "a killed recorder's file has a footer?")
        streamed = sum(stream["messages"].values())
        self.assertGreater(streamed, 0, "the stream reader read nothing of the cut file")
        rc, _, err = node_check("indexed", cut)
        self.assertNotEqual(rc, 0, "McapIndexedReader opened a file without a summary")

        recovered = self.tmp / "recovered.mcap"
        p = subprocess.run([bin_path("fcs_record"), "recover", str(cut), str(recovered)], capture_output=True, text=True,
                           timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn(f"read {streamed} messages", p.stdout)
        rc, indexed, err = node_check("indexed", recovered)
        self.assertEqual(rc, 0, err)
        self.assertEqual(indexed["messages"], stream["messages"], "recover kept other messages than the complete chunks hold")
        self.assertEqual(indexed["statistics"], streamed)
        # The restarted recorder: a complete file of the rest, and gap.txt naming where the first part ends.
        rc, rest, err = node_check("indexed", run_dir / "rec" / "restart-1" / "run.mcap")
        self.assertEqual(rc, 0, err)
        self.assertGreater(rest["messages"].get("fcs/plant/truth", 0), 0,
                           f"the restarted recorder recorded no truth:\n{(run_dir / 'fcs_record.log').read_text()[-3000:]}")
        gap = dict(line.split() for line in (run_dir / "rec" / "restart-1" / "gap.txt").read_text().splitlines()
                   if line.startswith("  fcs/"))
        self.assertGreaterEqual(int(gap["fcs/plant/truth"]), 0, gap)
        self.assertLess(int(gap["fcs/plant/truth"]), STEPS - 1, gap)
        print(f"\nkilled at {(run_dir / 'killed_at').read_text().strip()} bytes: {streamed} messages in complete chunks, "
              f"all in the recovered file ({indexed['chunks']} chunks)")
        # recover refuses to overwrite, and what is not MCAP.
        p = subprocess.run([bin_path("fcs_record"), "recover", str(cut), str(recovered)], capture_output=True, text=True)
        self.assertEqual(p.returncode, 2)
        self.assertIn("exists", p.stderr)
        (self.tmp / "notes.txt").write_text("not a recording\n")
        p = subprocess.run([bin_path("fcs_record"), "recover", str(self.tmp / "notes.txt"), str(self.tmp / "x.mcap")],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 2)
        self.assertIn("byte 0: not an MCAP file", p.stderr)
        self.assertFalse((self.tmp / "x.mcap").exists())

    def test_bad_input(self):
        good = self.tmp / "good.mcap"
        self.sim_run(self.tmp / "sim", "--duration", "2", "--mcap", str(good))
        data = good.read_bytes()
        cut = self.tmp / "cut.mcap"
        cut.write_bytes(data[:len(data) // 2])
        corrupt = self.tmp / "corrupt.mcap"
        body = bytearray(data)
        chunk = first_chunk(data)
        body[chunk[0] + chunk[1] // 2] ^= 0x5A  # inside the first chunk's compressed records
        corrupt.write_bytes(bytes(body))
        for f, what in ((cut, f"byte {len(data) // 2}: no MCAP magic at the end of the file"),
                        (corrupt, f"byte {chunk[0]}: Chunk")):
            for argv in ([bin_path("fcs_replay"), str(f), "--domain", "231"],
                         [ARGS.fcs_sim, "metrics", "--ekf-in", str(f)]):
                p = subprocess.run(argv, capture_output=True, text=True, timeout=60)
                out = p.stderr + p.stdout
                self.assertEqual(p.returncode, 2, f"{argv}: exit {p.returncode}\n{out}")
                self.assertIn(f"{f}: byte ", out, argv)
                self.assertIn(what, out, argv)
        # fcs_record with a bad --out: exit 2 before any DDS entity, nothing written.
        blocker = self.tmp / "a_file"
        blocker.write_text("x")
        p = subprocess.run([bin_path("fcs_record"), "--format", "mcap", "--out", str(blocker / "rec"), "--domain", "231"],
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("exists and is not a directory", p.stderr + p.stdout)
        self.assertEqual(blocker.read_text(), "x")
        taken = self.tmp / "taken"
        taken.mkdir()
        (taken / "run.mcap").write_bytes(data)
        p = subprocess.run([bin_path("fcs_record"), "--format", "mcap", "--out", str(taken), "--domain", "231"],
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("never overwrites", p.stderr + p.stdout)
        self.assertEqual((taken / "run.mcap").read_bytes(), data, "a refused recorder touched the recording there")
        self.assertEqual(sorted(x.name for x in taken.iterdir()), ["run.mcap"])


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("--fcs-sim", required=True)
    parser.add_argument("--work-dir", required=True, help="where npm installs the readers (the build directory)")
    parser.add_argument("--inner", nargs=3, metavar=("KIND", "RUN_DIR", "DOMAIN"))
    ARGS, rest = parser.parse_known_args()
    ARGS.work_dir = str(Path(ARGS.work_dir).resolve())
    if ARGS.inner:
        kind, run_dir, domain = ARGS.inner[0], Path(ARGS.inner[1]), int(ARGS.inner[2])
        if kind == "flight":
            inner_flight(run_dir, domain, [])
        elif kind == "replay":
            inner_replay(run_dir, domain, Path(rest.pop(0)))
        else:
            inner_flight(run_dir, domain, ["--chunk-size", "16384", "--compression", "lz4"], kill_at_bytes=300_000)
        sys.exit(0)
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
