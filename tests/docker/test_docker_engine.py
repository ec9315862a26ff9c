#!/usr/bin/env python3
"""docker/ on a real engine (issue 19): the runtime image built from the host's build, and
the compose set flown in containers with Debian's Compose v1 (docker-compose 1.29).

    test_docker_engine.py --repo DIR --build-dir BUILD --fcs-sim PATH [unittest args]

GIVEN a private dockerd (engine.py: own data root, socket and pidfile, no bridge, no
iptables, registry pulls sent to a dead loopback port), debian:bookworm-slim imported from
a debootstrap rootfs (cached), and the runtime image built from BUILD's install tree
(docker/stage.sh; --build-arg FCS_BINARIES=prebuilt: nothing is compiled in Docker),
- the image is at most 150 MB and holds the executables and the packages stage.sh found;
- both compose files pass `config` of Compose v1 (and of v2 where it is installed);
- lockstep with the recorder profile: the recorded commands and truth are bit-identical to
  fcs_sim's trace, every container exits 0; beside it, a container of the same namespaces
  without any security files (fcs_echo) receives the commands: the control for the secure run;
- realtime 10 s: every node steps at 200 Hz within 1 % and every container exits 0 (judged
  as tests/dds/test_realtime.py does: a flight whose control loop was late is flown again);
  on a host with cgroup v1 RT group scheduling the engine and each container get an RT
  budget (an override file of the test's), so that the nodes get SCHED_FIFO;
- secure (docker/compose.secure.yaml, the files of launch_scripts/make_security.sh): 20 s of
  the lockstep run (FCS_DURATION=20) are bit-identical to fcs_sim's first 4000 steps; a container without the security files gets nothing
  from the set, and a node given --secure without them refuses to start, naming the file.
Every container has network_mode none or shares such a container's namespaces: loopback only.
The figures (image sizes, build time, container start to READY, lockstep wall time in
containers, and with FCS_DOCKER_FIGURES=1 without them) are printed, never asserted.

When dockerd cannot start (not root, no docker.io, an engine that exits), every test is
skipped saying why, exit 77 (ctest: Skipped); the static checks (docker_static,
docker_compose_static, docker_compose_generated) are the ones that ran then.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import unittest
from datetime import datetime
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "dds"))
sys.path.insert(0, str(HERE.parents[1] / "launch_scripts"))
from engine import CONTAINER_RT_US, Engine, EngineUnavailable, import_base, rt_group_scheduling  # noqa: E402
from fcs_harness.machine import describe_probe, read_probe, start_probe  # noqa: E402
from fcs_harness.netns import LoopbackNamespace  # noqa: E402
from fcs_harness.traces import exact, read_csv  # noqa: E402
from test_lockstep_matches_sim import CMD_COLUMNS, STEPS, TRUTH_PAIRS  # noqa: E402
from test_realtime import HOST_MISS_SHARE, RATE_HZ, RATE_TOL_HZ, node_rate, plant_span  # noqa: E402

ARGS = None
IMAGE = "fcs:latest"
MAX_IMAGE_MB = 150
NODES = ["fcs_reference_node", "fcs_noise_node", "fcs_ekf_node", "fcs_controller_node", "fcs_plant_node"]
REALTIME_S = 10
ATTEMPTS = 3
SECURITY_MOUNT = "/etc/fcs/security"
ECHO_FIELD = "delta_cmd_rad[0]="   # in each line fcs_echo prints of fcs/actuators/command
# The secure run flies the first 20 s of the scenario (FCS_DURATION=20: a lockstep node's
# run length), a prefix of fcs_sim's trace: DDS-Security makes it about 3 times slower.
SECURE_S, SECURE_STEPS = 20, 4000
COMPOSE_V1 = "/usr/bin/docker-compose"


def parse_time(stamp):
    """Docker's RFC 3339 time (nanoseconds) as a POSIX time (microseconds kept)."""
    m = re.match(r"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d)(?:\.(\d+))?Z", stamp)
    return datetime.fromisoformat(m.group(1) + "+00:00").timestamp() + float("0." + (m.group(2) or "0"))


class Project:
    """One compose project of docker/compose.yaml (plus FILES) under Compose v1."""

    def __init__(self, engine, name, env, files=()):
        self.engine, self.name = engine, name
        self.files = [Path(ARGS.repo) / "docker/compose.yaml", *files]
        self.env = {**engine.env, "FCS_IMAGE": IMAGE, **env}

    def compose(self, *args, check=True, timeout=300):
        argv = [COMPOSE_V1, "-p", self.name]
        for f in self.files:
            argv += ["-f", str(f)]
        r = subprocess.run([*argv, *args], env=self.env, capture_output=True, text=True, timeout=timeout)
        if check and r.returncode != 0:
            raise AssertionError(f"docker-compose {' '.join(args)} exited {r.returncode}:\n{r.stdout}\n{r.stderr}")
        return r

    def container(self, service):
        ids = self.compose("ps", "-q", service).stdout.split()
        if len(ids) != 1:
            raise AssertionError(f"{self.name}: {len(ids)} containers of {service}")
        return ids[0]

    def state(self, service):
        return json.loads(self.engine.docker("inspect", "-f", "{{json .State}}", self.container(service)).stdout)

    def wait(self, service, timeout):
        return int(self.engine.docker("wait", self.container(service), timeout=timeout).stdout.strip())

    def log(self, service):
        r = self.engine.docker("logs", "-t", self.container(service), check=False)
        return r.stdout + r.stderr

    def down(self, keep_logs_in=None):
        if keep_logs_in is not None:
            (Path(keep_logs_in) / f"{self.name}.log").write_text(self.compose("logs", "--no-color", check=False).stdout)
        self.compose("--profile", "record", "down", "-v", "--remove-orphans", check=False)


class EngineTest(unittest.TestCase):
    engine = None
    unavailable = None

    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="fcs_docker_engine_"))
        cls.figures = {}
        cls.engine = Engine(cls.tmp / "engine")
        try:
            cls.engine.start()
        except EngineUnavailable as e:
            cls.unavailable = str(e)
            cls.engine = None
            raise unittest.SkipTest(f"dockerd cannot start here: {e}")
        version = cls.engine.docker("version", "--format", "{{.Server.Version}}").stdout.strip()
        print(f"\n=== docker engine test: on a private dockerd {version} (data root {cls.engine.work}/data)",
              flush=True)
        try:
            cls.figures["base image s"] = import_base(cls.engine, lambda s: print(s, flush=True))
            stage = cls.tmp / "stage"
            subprocess.run([str(Path(ARGS.repo) / "docker/stage.sh"), ARGS.build_dir, str(stage)], check=True,
                           timeout=300)
            cls.runtime_packages = (stage / "share/fcs/runtime-packages").read_text().split()
            t0 = time.monotonic()
            cls.engine.docker("build", "--network", "host", "-f", str(Path(ARGS.repo) / "docker/Dockerfile"),
                              "--build-arg", "FCS_BINARIES=prebuilt", "-t", IMAGE, str(stage), timeout=900)
            cls.figures["runtime image build s"] = time.monotonic() - t0
            cls.image_bytes = int(cls.engine.docker("image", "inspect", "-f", "{{.Size}}", IMAGE).stdout)
            cls.sec = cls.tmp / "sec"
            subprocess.run([str(Path(ARGS.repo) / "launch_scripts/make_security.sh"), "--build", ARGS.build_dir,
                            str(cls.sec)], check=True, capture_output=True, timeout=120)
            subprocess.run([ARGS.fcs_sim, "run", "--ekf", "in", "--out", str(cls.tmp / "sim")], check=True,
                           stdout=subprocess.DEVNULL, timeout=300)
            cls.sim = read_csv(cls.tmp / "sim" / "trace_ekf_in.csv")
        except BaseException:
            cls.tearDownClass()
            raise

    @classmethod
    def tearDownClass(cls):
        if cls.figures:
            print("=== docker engine test figures:\n" + "\n".join(f"  {k}: {v:.2f}" if isinstance(v, float)
                                                             else f"  {k}: {v}" for k, v in cls.figures.items()))
        if cls.engine is not None:
            cls.engine.stop()
        if not os.environ.get("FCS_KEEP_TEST_DIRS"):
            shutil.rmtree(cls.tmp, ignore_errors=True)

    # ------------------------------------------------------------ flights
    def fly_lockstep(self, name, files=(), env=(), beside=None):
        """The set in lockstep with the recorder: up, the plant's end, the recorder stopped.
        BESIDE: the argv of a container started in the set's namespaces once it is up.
        Returns (recording dir, {service: exit code}, the beside container's (exit, output))."""
        p = Project(self.engine, name, {"FCS_MODE": "lockstep", "FCS_EXPECT_EXTRA": "fcs_record", "FCS_RECORD_FORMAT": "csv",
                                        "FCS_RECORD_NAME": "run", **dict(env)}, files)
        try:
            t0 = time.monotonic()
            p.compose("--profile", "record", "up", "-d", "--no-build")
            side = None
            if beside is not None:
                ref = p.container("fcs_reference_node")
                side = self.engine.docker("run", "-d", "--network", f"container:{ref}", "--ipc", f"container:{ref}",
                                          IMAGE, *beside).stdout.strip()
            plant_rc = p.wait("fcs_plant_node", timeout=300)
            wall = time.monotonic() - t0
            p.compose("--profile", "record", "stop", "fcs_record")
            codes = {s: p.state(s)["ExitCode"] for s in [*NODES, "fcs_record"]}
            self.assertEqual(plant_rc, codes["fcs_plant_node"])
            rec = self.tmp / name
            self.engine.docker("cp", f"{p.container('fcs_record')}:/records/run", str(rec))
            self.figures[f"{name}: compose up to the plant's end s"] = wall
            self.figures[f"{name}: first container start to READY s"] = self.start_to_ready(p)
            side_result = None
            if side is not None:
                rc = int(self.engine.docker("wait", side, timeout=120).stdout.strip())
                out = self.engine.docker("logs", side, check=False)
                side_result = (rc, out.stdout + out.stderr)
                self.engine.docker("rm", side, check=False)
            return rec, codes, side_result
        finally:
            p.down(self.tmp)

    def start_to_ready(self, p):
        """From the first container's start to the plant's 'node set ready: step 0'."""
        first = min(parse_time(p.state(s)["StartedAt"]) for s in NODES)
        line = next((ln for ln in p.log("fcs_plant_node").splitlines() if "node set ready: step 0" in ln), None)
        self.assertIsNotNone(line, "the plant never logged 'node set ready: step 0'")
        return parse_time(line.split()[0]) - first

    def assertMatchesSim(self, rec, steps=STEPS):
        """The recording's truth and commands are fcs_sim's first STEPS steps, bit for bit."""
        truth = read_csv(rec / "plant_truth.csv")
        cmd = read_csv(rec / "actuators_command.csv")
        self.assertEqual((len(truth), len(cmd)), (steps, steps))
        for k, (s, t, c) in enumerate(zip(self.sim[:steps], truth, cmd)):
            for a, b in TRUTH_PAIRS:
                self.assertTrue(exact(s[a], t[b]), f"truth {a} differs at step {k}: {s[a]} vs {t[b]}")
            for a, b in CMD_COLUMNS:
                self.assertTrue(exact(s[a], c[b]), f"command {a} differs at step {k}: {s[a]} vs {c[b]}")

    # ------------------------------------------------------------ tests
    def test_the_runtime_image_is_slim_and_holds_what_stage_found(self):
        mb = self.image_bytes / 1e6
        self.figures["runtime image MB"] = mb
        self.assertLessEqual(mb, MAX_IMAGE_MB)
        r = self.engine.docker("run", "--rm", "--network", "none", IMAGE, "sh", "-c",
                               "ls /opt/fcs/bin; dpkg-query -W -f='${Package}\\n'; ls /usr/include /opt/fcs")
        for exe in ["fcs_sim", "fcs_launch", "fcs_record", *NODES]:
            self.assertIn(exe, r.stdout.split(), f"{exe} is not in /opt/fcs/bin")
        for pkg in self.runtime_packages:
            self.assertIn(pkg, r.stdout.split(), f"the runtime package {pkg} is not installed")
        for dev in ("g++", "cmake", "libfastrtps-dev", "fastddsgen"):
            self.assertNotIn(dev, r.stdout.split(), f"{dev} is in the runtime image")
        self.assertNotIn("include", r.stdout.split(), "/opt/fcs/include: the headers are left out")
        self.assertIn("libfastrtps2.9", self.runtime_packages)

    def test_both_compose_files_pass_compose_config(self):
        secure = Path(ARGS.repo) / "docker/compose.secure.yaml"
        p = Project(self.engine, "fcscfg", {"FCS_SECURITY_DIR": str(self.sec)}, [secure])
        cfg = p.compose("--profile", "record", "config").stdout
        import yaml  # PyYAML: Debian's docker-compose depends on it
        services = yaml.safe_load(cfg)["services"]
        self.assertEqual(set(services), {*NODES, "fcs_record", *[f"{n}_multihost" for n in NODES]})
        for name, svc in services.items():
            cmd = svc["command"] if isinstance(svc["command"], str) else " ".join(svc["command"])
            self.assertIn(f"--secure {SECURITY_MOUNT}", cmd, name)
            node = name.removesuffix("_multihost")
            self.assertIn(f"{self.sec}/{node}:{SECURITY_MOUNT}/{node}:ro", svc["volumes"], name)
        # without FCS_SECURITY_DIR the secure file is refused, naming the variable
        env = {k: v for k, v in p.env.items() if k != "FCS_SECURITY_DIR"}
        r = subprocess.run([COMPOSE_V1, "-p", "fcscfg", "-f", str(p.files[0]), "-f", str(secure), "config"],
                           env=env, capture_output=True, text=True, timeout=60)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("FCS_SECURITY_DIR", r.stderr)
        v2 = subprocess.run(["docker", "compose", "version"], env=self.engine.env, capture_output=True, text=True)
        if v2.returncode == 0:
            r = subprocess.run(["docker", "compose", "-p", "fcscfg", "-f", str(p.files[0]), "-f", str(secure),
                                "--profile", "record", "config", "-q"], env=p.env, capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            print(f"Compose v2 ({v2.stdout.strip()}) accepts both files too")
        else:
            print("Compose v2 is not installed here: only v1 ran (compose_check checks the v1/v2 common top level)")

    def test_lockstep_with_the_recorder_is_bit_identical_to_fcs_sim(self):
        rec, codes, (echo_rc, echo_out) = self.fly_lockstep(
            "fcslock", beside=["timeout", "60", "fcs_echo", "fcs/actuators/command", "--count", "3"])
        self.assertEqual(codes, {s: 0 for s in codes}, "every container exits 0")
        self.assertMatchesSim(rec)
        # the control of the secure run: without security, a container beside the set hears it
        self.assertEqual(echo_rc, 0, f"fcs_echo beside the plain set: {echo_out}")
        self.assertEqual(len([ln for ln in echo_out.splitlines() if ECHO_FIELD in ln]), 3, echo_out)
        if os.environ.get("FCS_DOCKER_FIGURES") == "1":  # (a figure only: about 10 s, kept out of the suite)
            self.figures["lockstep without containers s"] = self.native_lockstep_wall()

    def native_lockstep_wall(self):
        """The same run with fcs_launch on the host (its own network namespace), for the figures."""
        with LoopbackNamespace("fcs_dockcmp_") as ns:
            t0 = time.monotonic()
            subprocess.run([*ns.prefix(), str(Path(ARGS.build_dir) / "nodes/fcs_launch"), "run", "--set", "sim",
                            "--mode", "lockstep", "--domain", "7", "--run-dir", str(self.tmp / "native"),
                            "--record-format", "csv", "--record", str(self.tmp / "native_rec")], check=True, stdout=subprocess.DEVNULL,
                           stderr=subprocess.STDOUT, timeout=300)
            return time.monotonic() - t0

    def rt_override(self):
        """On a host with cgroup v1 RT group scheduling: the compose override that gives every
        local service an RT budget (cpu_rt_runtime), without which it runs SCHED_OTHER; none
        elsewhere (cgroup v2 has no such budget, and Docker refuses one there)."""
        if not rt_group_scheduling():
            return []
        f = self.tmp / "compose.rt.yaml"
        f.write_text("services:\n" + "".join(f"  {s}:\n    cpu_rt_runtime: {CONTAINER_RT_US}\n"
                                             for s in [*NODES, "fcs_record"]))
        return [f]

    def test_realtime_10_s_holds_200_hz_at_every_node(self):
        for attempt in range(ATTEMPTS):
            name = f"fcsrt{attempt}"
            p = Project(self.engine, name, {"FCS_MODE": "realtime", "FCS_DURATION": str(REALTIME_S),
                                            "FCS_EXPECT_EXTRA": "fcs_record", "FCS_RECORD_NAME": "run",
                                            "FCS_RECORD_FORMAT": "csv"},
                        self.rt_override())
            probe_file = self.tmp / f"probe{attempt}.json"
            try:
                probe = start_probe(REALTIME_S + 15, probe_file)
                p.compose("--profile", "record", "up", "-d", "--no-build")
                for s in [*NODES, "fcs_record"]:
                    p.wait(s, timeout=REALTIME_S + 60)
                probe.wait(timeout=60)
                codes = {s: p.state(s)["ExitCode"] for s in [*NODES, "fcs_record"]}
                sched = next((ln.split("] ")[-1] for ln in p.log("fcs_plant_node").splitlines() if "SCHED_" in ln),
                             "(no SCHED line)")
                self.engine.docker("cp", f"{p.container('fcs_record')}:/records/run", str(self.tmp / name))
            finally:
                p.down(self.tmp)
            self.assertEqual(codes, {s: 0 for s in codes}, "every container exits 0")
            health = read_csv(self.tmp / name / "health.csv")
            span = plant_span(health)
            rates = {n: node_rate(health, n, *span) for n in NODES}
            host = read_probe(probe_file)
            print(f"--- realtime flight {attempt + 1}: plant {sched}; {describe_probe(host)}\n" +
                  "\n".join(f"{n}: {r:.2f} Hz over {sec:.1f} s" for n, (r, sec) in rates.items()), flush=True)
            off = [f"{n} at {r:.2f} Hz" for n, (r, _) in rates.items() if abs(r - RATE_HZ) > RATE_TOL_HZ]
            late = host["missed"] > HOST_MISS_SHARE * host["n"]
            if not off or not late:
                break  # judged: every rate held, or the machine kept time and a miss is ours
            print(f"flight {attempt + 1} missed ({'; '.join(off)}) while the control loop was late: flying again")
        if off and late:
            self.skipTest(f"the machine did not keep time in {ATTEMPTS} flights (last: {describe_probe(host)})")
        for n, (rate, _) in rates.items():
            self.assertAlmostEqual(rate, RATE_HZ, delta=RATE_TOL_HZ, msg=n)

    def test_secure_run_is_bit_identical_and_refuses_a_container_without_the_files(self):
        secure = [Path(ARGS.repo) / "docker/compose.secure.yaml"]
        rec, codes, (echo_rc, echo_out) = self.fly_lockstep(
            "fcssec", files=secure, env={"FCS_SECURITY_DIR": str(self.sec), "FCS_DURATION": str(SECURE_S)},
            beside=["timeout", "20", "fcs_echo", "fcs/actuators/command", "--count", "3"])
        self.assertEqual(codes, {s: 0 for s in codes}, "every container exits 0")
        self.assertMatchesSim(rec, SECURE_STEPS)
        # no security files, no --secure: it hears nothing and is stopped by timeout (124)
        self.assertEqual(echo_rc, 124, f"fcs_echo without security files beside the secure set: {echo_out}")
        self.assertNotIn(ECHO_FIELD, echo_out)
        # --secure without the files mounted: the node refuses to start, naming what is missing
        r = self.engine.docker("run", "--rm", "--network", "none", IMAGE, "fcs_reference_node", "--mode",
                               "lockstep", "--secure", SECURITY_MOUNT, check=False, timeout=60)
        self.assertNotEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn(SECURITY_MOUNT, r.stdout + r.stderr)
        print(f"a node with --secure and no security files exits {r.returncode}: "
              f"{(r.stdout + r.stderr).strip().splitlines()[-1]}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--repo", required=True)
    parser.add_argument("--build-dir", required=True, help="the host's build (its install tree goes into the image)")
    parser.add_argument("--fcs-sim", required=True)
    ARGS, rest = parser.parse_known_args()
    ARGS.build_dir = str(Path(ARGS.build_dir).resolve())
    result = unittest.main(argv=[sys.argv[0], *rest], verbosity=2, exit=False).result
    if EngineTest.unavailable:
        print(f"=== docker engine test SKIPPED: dockerd cannot start here: {EngineTest.unavailable}\n"
              "    Only the static checks ran (ctest -R 'docker_(static|compose)').", flush=True)
        sys.exit(77)
    sys.exit(0 if result.wasSuccessful() else 1)
