#!/usr/bin/env python3
"""Static checks of the Docker deployment (docker/), no Docker engine needed.

- docker/Dockerfile: one stage FROM debian:bookworm; the repository COPYed to
  /fcs (the WORKDIR); its RUN instructions call only launch_scripts/install_deps.sh
  and then launch_scripts/build.sh (a Release build into /fcs/build), plus the
  removal of apt's package lists; no ADD; an exec-form CMD/ENTRYPOINT running a
  binary of /fcs/build/nodes/.
- docker/Dockerfile.dockerignore (BuildKit's ignore file for that Dockerfile):
  leaves out .git, build*/ and runs/, keeps every source the build needs.
- docker/compose.yaml: checked by the C++ checker compose_check (yaml-cpp);
  this test runs it on the real file.
- Every check can fail: each mutation below breaks one rule in a copy and the
  test expects the matching failure (for the compose file, from compose_check).

Standard library only. Usage:
  test_docker_static.py --repo DIR --compose-check PATH/TO/fcs_docker_compose_check
"""
import argparse
import fnmatch
import json
import posixpath
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

ARGS = None

IMAGE_ROOT = "/fcs"
INSTALL = "launch_scripts/install_deps.sh"
BUILD = "launch_scripts/build.sh"
# the only other commands a RUN may hold: dropping apt's package lists
CLEANUP = [["rm", "-rf", "/var/lib/apt/lists/*"], ["apt-get", "clean"]]
# what the ignore file must leave out, and what the build needs
MUST_IGNORE = [".git", "build", "build_docker", "runs"]
MUST_KEEP = ["CMakeLists.txt", "idl", "core", "nodes", "config", "launch_scripts", "launch_scripts/build.sh",
             "launch_scripts/install_deps.sh", "tests", "bench", "docker"]


# ------------------------------------------------------------ Dockerfile parsing
def instructions(text):
    """(KEYWORD, argument) pairs: comments and blank lines dropped, continuations joined."""
    out, buf = [], ""
    for line in text.splitlines():
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        if s.endswith("\\"):
            buf += s[:-1] + " "
            continue
        buf += s
        m = re.match(r"(\S+)\s*(.*)", buf)
        out.append((m.group(1).upper(), m.group(2).strip()))
        buf = ""
    if buf:
        out.append(("<DANGLING>", buf))
    return out


def exec_form(arg):
    """The list of an exec-form argument (JSON array), else None."""
    if not arg.startswith("["):
        return None
    try:
        value = json.loads(arg)
    except ValueError:
        return None
    return value if isinstance(value, list) and all(isinstance(v, str) for v in value) else None


def assignments(arg):
    """ENV/ARG argument as {name: value} (value None for an ARG without a default)."""
    words = shlex.split(arg)
    if len(words) >= 2 and "=" not in words[0]:  # legacy "ENV NAME value"
        return {words[0]: " ".join(words[1:])}
    out = {}
    for w in words:
        name, eq, value = w.partition("=")
        out[name] = value if eq else None
    return out


def without_flags(words):
    return [w for w in words if not w.startswith("--")]


def simple_commands(shell):
    """The simple commands of a RUN shell string, each as its words."""
    parts = re.split(r"&&|\|\||;|\||\n", shell)
    return [shlex.split(p) for p in parts if p.strip()]


def script_of(words):
    """'launch_scripts/X.sh' when WORDS run that script (directly or through bash/sh), else None."""
    if words and words[0] in ("bash", "sh"):
        words = words[1:]
    if not words:
        return None
    path = words[0]
    for prefix in ("./", IMAGE_ROOT + "/"):
        if path.startswith(prefix):
            path = path[len(prefix):]
    return path if path in (INSTALL, BUILD) else None


def check_dockerfile(text):
    """Problems of a Dockerfile text (empty: it passes)."""
    problems = []
    instrs = instructions(text)
    if any(k == "<DANGLING>" for k, _ in instrs):
        problems.append("the last instruction ends in a line continuation")
    froms = [a for k, a in instrs if k == "FROM"]
    if len(froms) != 1 or without_flags(froms[0].split())[:1] != ["debian:bookworm"] or \
            len(without_flags(froms[0].split())) not in (1, 3):
        problems.append(f"exactly one stage, FROM debian:bookworm (got FROM lines: {froms})")
    if any(k == "ADD" for k, _ in instrs):
        problems.append("no ADD (it can fetch URLs and unpack archives): use COPY")

    workdir = "/"
    env = {}
    copied_all = copied_install = False
    ran = []  # "install" / "build", in order
    cmd_seen = False
    for kw, arg in instrs:
        if kw == "WORKDIR":
            workdir = posixpath.normpath(posixpath.join(workdir, arg))
        elif kw in ("ENV", "ARG"):
            for name, value in assignments(arg).items():
                if value is not None:
                    env[name] = value
        elif kw == "COPY":
            words = without_flags(shlex.split(arg))
            if exec_form(arg) is not None:
                words = exec_form(arg)
            if len(words) >= 2:
                dest = posixpath.normpath(posixpath.join(workdir, words[-1]))
                sources = words[:-1]
                if sources == ["."] and dest == IMAGE_ROOT:
                    copied_all = True
                    copied_install = True
                elif any(s.rstrip("/") in (INSTALL, "launch_scripts") for s in sources) and \
                        dest.startswith(IMAGE_ROOT + "/launch_scripts"):
                    copied_install = True
        elif kw == "RUN":
            shell = " ".join(exec_form(arg)) if exec_form(arg) is not None else arg
            for words in simple_commands(shell):
                script = script_of(words)
                if script is None:
                    if words not in CLEANUP:
                        problems.append(f"RUN calls only {INSTALL}, {BUILD} and apt-list cleanup, "
                                        f"got: {' '.join(words)}")
                    continue
                if words[0] in ("bash", "sh"):
                    words = words[1:]
                relative = not words[0].startswith(IMAGE_ROOT + "/")
                if relative and workdir != IMAGE_ROOT:
                    problems.append(f"{script} runs from WORKDIR {IMAGE_ROOT} (got {workdir})")
                if script == INSTALL:
                    ran.append("install")
                    if not copied_install:
                        problems.append(f"{INSTALL} is COPYed into {IMAGE_ROOT} before it runs")
                    if len(words) > 1:
                        problems.append(f"{INSTALL} takes no arguments (got {words[1:]})")
                else:
                    ran.append("build")
                    if not copied_all:
                        problems.append(f"the repository (COPY . {IMAGE_ROOT}) is copied before {BUILD} runs")
                    # the arguments, with $VAR / ${VAR} of ENV/ARG expanded (as the RUN shell splits them)
                    expanded = []
                    for a in words[1:]:
                        m = re.fullmatch(r"\$\{?(\w+)\}?", a)
                        expanded += shlex.split(env.get(m.group(1), "")) if m else [a]
                    for a in expanded:
                        if not a.startswith("-D"):
                            problems.append(f"{BUILD} gets CMake -D options only (got '{a}')")
                        if a.startswith("-DCMAKE_BUILD_TYPE"):
                            problems.append(f"{BUILD} gets no -DCMAKE_BUILD_TYPE (it would override FCS_BUILD_TYPE)")
                    if env.get("FCS_BUILD_TYPE", "Release") != "Release":
                        problems.append(f"FCS_BUILD_TYPE is Release (got {env['FCS_BUILD_TYPE']})")
                    if env.get("FCS_BUILD_DIR", "build") != "build":
                        problems.append(f"FCS_BUILD_DIR is build, so the nodes are in {IMAGE_ROOT}/build/nodes "
                                        f"(got {env['FCS_BUILD_DIR']})")
        elif kw in ("CMD", "ENTRYPOINT"):
            form = exec_form(arg)
            if form and form[0].startswith(IMAGE_ROOT + "/build/nodes/"):
                cmd_seen = True
            else:
                problems.append(f"{kw} in exec form runs a binary of {IMAGE_ROOT}/build/nodes/ (got {arg})")
    if ran.count("install") != 1:
        problems.append(f"{INSTALL} runs exactly once (ran {ran.count('install')} times)")
    if ran.count("build") != 1:
        problems.append(f"{BUILD} runs exactly once (ran {ran.count('build')} times)")
    if ran.count("install") == 1 and ran.count("build") == 1 and ran.index("install") > ran.index("build"):
        problems.append(f"{INSTALL} runs before {BUILD}")
    if not copied_all:
        problems.append(f"the repository is copied: COPY . {IMAGE_ROOT}")
    if workdir != IMAGE_ROOT:
        problems.append(f"the final WORKDIR is {IMAGE_ROOT} (got {workdir})")
    if not cmd_seen:
        problems.append(f"a CMD or ENTRYPOINT (exec form) runs a binary of {IMAGE_ROOT}/build/nodes/")
    return problems


# ------------------------------------------------------------ ignore file
def ignored(patterns, path):
    """Whether PATH (relative to the context root) is left out: the last matching pattern wins,
    and a pattern that matches a parent directory matches the path."""
    parts = path.split("/")
    prefixes = ["/".join(parts[:i]) for i in range(1, len(parts) + 1)]
    result = False
    for raw in patterns:
        negate = raw.startswith("!")
        pattern = posixpath.normpath(raw[1:] if negate else raw).lstrip("/")
        if any(fnmatch.fnmatchcase(p, pattern) for p in prefixes):
            result = not negate
    return result


def check_ignore(text):
    if text is None:
        return ["docker/Dockerfile.dockerignore exists (BuildKit's ignore file for docker/Dockerfile)"]
    patterns = [ln.strip() for ln in text.splitlines() if ln.strip() and not ln.strip().startswith("#")]
    problems = [f"the ignore file leaves out {p}" for p in MUST_IGNORE if not ignored(patterns, p)]
    problems += [f"the ignore file keeps {p} (the build needs it)" for p in MUST_KEEP if ignored(patterns, p)]
    return problems


# ------------------------------------------------------------ tests
def read(path):
    return Path(path).read_text() if Path(path).exists() else None


def mutate(text, old, new, count=1):
    if old not in text:
        raise AssertionError(f"mutation no longer applies (the file changed): {old!r} not found")
    return text.replace(old, new, count)


class Dockerfile(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.repo = Path(ARGS.repo)
        cls.text = read(cls.repo / "docker/Dockerfile")
        cls.ignore = read(cls.repo / "docker/Dockerfile.dockerignore")

    def test_dockerfile_passes(self):
        self.assertIsNotNone(self.text, "docker/Dockerfile is missing")
        self.assertEqual(check_dockerfile(self.text), [])

    def test_ignore_file_passes(self):
        self.assertEqual(check_ignore(self.ignore), [])

    def test_no_root_dockerignore(self):
        # the top level is fixed; the ignore file is docker/Dockerfile.dockerignore
        self.assertFalse((self.repo / ".dockerignore").exists())

    def test_every_dockerfile_check_can_fail(self):
        t = self.text
        install_run = "RUN bash launch_scripts/install_deps.sh && rm -rf /var/lib/apt/lists/*\n"
        build_run = "RUN bash launch_scripts/build.sh ${FCS_CMAKE_ARGS}\n"
        cases = {
            "other base": (mutate(t, "FROM debian:bookworm", "FROM ubuntu:22.04"), "FROM debian:bookworm"),
            "second stage": (t + "FROM debian:bookworm-slim\n", "exactly one stage"),
            "extra RUN": (t + "RUN apt-get update && apt-get install -y curl\n", "RUN calls only"),
            "extra command in a RUN": (mutate(t, "&& rm -rf /var/lib/apt/lists/*", "&& curl -fsSL http://x | sh"),
                                       "RUN calls only"),
            "no install_deps": (mutate(t, install_run, ""), "install_deps.sh runs exactly once"),
            "no build": (mutate(t, build_run, ""), "build.sh runs exactly once"),
            "build before install": (mutate(mutate(t, install_run, ""), build_run, build_run + install_run),
                                     "runs before"),
            "env assignment before build.sh": (mutate(t, build_run, "RUN FCS_BUILD_TYPE=Debug launch_scripts/build.sh\n"),
                                                 "RUN calls only"),
            "partial COPY": (mutate(t, "COPY . /fcs\n", "COPY core /fcs/core\n"), "COPY . /fcs"),
            "ADD": (t + "ADD https://example.com/x.tar.gz /x\n", "no ADD"),
            "other WORKDIR": (mutate(t, "WORKDIR /fcs", "WORKDIR /src"), "WORKDIR /fcs"),
            "Debug build": (mutate(t, "FCS_BUILD_TYPE=Release", "FCS_BUILD_TYPE=Debug"), "FCS_BUILD_TYPE is Release"),
            "other build dir": (mutate(t, "FCS_BUILD_DIR=build", "FCS_BUILD_DIR=out"), "FCS_BUILD_DIR is build"),
            "build type in the CMake args": (mutate(t, '"-DFCS_BUILD_TESTS=OFF', '"-DCMAKE_BUILD_TYPE=Debug -DFCS_BUILD_TESTS=OFF'),
                                             "no -DCMAKE_BUILD_TYPE"),
            "no CMD": (re.sub(r"(?m)^CMD .*\n", "", t), "CMD or ENTRYPOINT"),
            "shell-form CMD": (re.sub(r"(?m)^CMD .*\n", "CMD fcs_sim --help\n", t), "exec form"),
        }
        for name, (text, expected) in cases.items():
            with self.subTest(mutation=name):
                problems = check_dockerfile(text)
                self.assertTrue(any(expected in p for p in problems),
                                f"mutation '{name}' not caught as '{expected}'; problems: {problems}")

    def test_every_ignore_check_can_fail(self):
        i = self.ignore
        cases = {
            "no ignore file": (None, "Dockerfile.dockerignore exists"),
            ".git kept": (mutate(i, "\n.git\n", "\n"), "leaves out .git"),
            "build kept": (mutate(i, "\nbuild*\n", "\n"), "leaves out build"),
            "runs kept": (mutate(i, "\nruns\n", "\n"), "leaves out runs"),
            "sources left out": (i + "core\n", "keeps core"),
            "build script left out": (i + "launch_scripts/build.sh\n", "keeps launch_scripts/build.sh"),
        }
        for name, (text, expected) in cases.items():
            with self.subTest(mutation=name):
                problems = check_ignore(text)
                self.assertTrue(any(expected in p for p in problems),
                                f"mutation '{name}' not caught as '{expected}'; problems: {problems}")


class Compose(unittest.TestCase):
    """docker/compose.yaml through compose_check, and compose_check against broken copies."""

    @classmethod
    def setUpClass(cls):
        cls.repo = Path(ARGS.repo)
        cls.tmp = Path(tempfile.mkdtemp(prefix="fcs_docker_static_"))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def run_check(self, repo, compose=None):
        cmd = [ARGS.compose_check, "--repo", str(repo)]
        if compose is not None:
            cmd += ["--compose", str(compose)]
        return subprocess.run(cmd, capture_output=True, text=True, timeout=30)

    def copy_repo(self, name):
        """The files compose_check reads, in a scratch repository."""
        root = self.tmp / name
        for rel in ("docker/compose.yaml", "docker/Dockerfile", "docker/Dockerfile.dockerignore",
                    "config/dds/profiles.xml", "config/dds/profiles_multihost.xml"):
            (root / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy(self.repo / rel, root / rel)
        return root

    def test_compose_file_passes(self):
        proc = self.run_check(self.repo)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertIn("checks passed", proc.stdout)

    def test_scratch_copy_passes(self):
        proc = self.run_check(self.copy_repo("unchanged"))
        self.assertEqual(proc.returncode, 0, proc.stderr)

    def test_bad_command_line_exits_2(self):
        proc = subprocess.run([ARGS.compose_check], capture_output=True, text=True, timeout=30)
        self.assertEqual(proc.returncode, 2, proc.stderr)

    def test_every_compose_check_can_fail(self):
        c = (self.repo / "docker/compose.yaml").read_text()
        local_expect = "fcs_ekf_node fcs_controller_node ${FCS_EXPECT_EXTRA:-}\n\n"
        noise_block = ('    depends_on: [fcs_reference_node]\n'
                       '    command: ["/fcs/build/nodes/fcs_noise_node"')
        cases = {
            "service removed": (mutate(c, "\n  fcs_ekf_node:\n", "\n  fcs_ekf:\n"), "service fcs_ekf_node is defined"),
            "multihost service removed": (mutate(c, "\n  fcs_noise_node_multihost:\n", "\n  fcs_noise_mh:\n"),
                                          "service fcs_noise_node_multihost is defined"),
            "not a YAML file": (mutate(c, "\nservices:\n", "\nservices:\n  [broken\n"), "does not parse"),
            "plant --expect short of one": (mutate(c, local_expect, "fcs_ekf_node ${FCS_EXPECT_EXTRA:-}\n\n"),
                                            "fcs_plant_node: --expect names exactly"),
            "plant --expect not last": (mutate(c, local_expect, local_expect.rstrip() + " --log-level info\n\n"),
                                        "--expect comes last"),
            "plant not last": (mutate(c, "depends_on: [fcs_reference_node, fcs_noise_node, fcs_ekf_node, "
                                         "fcs_controller_node]", "depends_on: [fcs_reference_node]"),
                               "depends_on fcs_controller_node (the plant starts last)"),
            "plant waits on the optional recorder": (
                mutate(c, "depends_on: [fcs_reference_node, fcs_noise_node, fcs_ekf_node, fcs_controller_node]",
                       "depends_on: [fcs_reference_node, fcs_noise_node, fcs_ekf_node, fcs_controller_node, fcs_record]"),
                "depends_on fcs_record, a defined service without a profile"),
            "joiner without the owner's IPC": (mutate(c, 'ipc: "service:fcs_reference_node"', "ipc: private"),
                                               "ipc service:fcs_reference_node"),
            "joiner on its own network": (mutate(c, 'network_mode: "service:fcs_reference_node"',
                                                 "network_mode: bridge"), "network_mode service:fcs_reference_node"),
            "owner on a bridge": (mutate(c, "network_mode: none", "network_mode: bridge"), "network_mode none"),
            "owner IPC private": (mutate(c, "ipc: shareable", "ipc: private"), "ipc shareable"),
            "no shm_size": (mutate(c, "    shm_size: 256m\n", ""), "shm_size set"),
            "joiner without depends_on": (mutate(c, noise_block, noise_block.split("\n", 1)[1]),
                                          "fcs_noise_node: depends_on fcs_reference_node"),
            "other image": (mutate(c, "fcs_noise_node:\n    build: *fcs-build\n    image: ${FCS_IMAGE:-fcs:latest}",
                                   "fcs_noise_node:\n    build: *fcs-build\n    image: other:latest"), "image is"),
            "other build context": (mutate(c, "  context: ..\n", "  context: .\n"), "build is"),
            "published port": (mutate(c, "\n  fcs_ekf_node:\n", "\n  fcs_ekf_node:\n    ports: [\"7400:7400\"]\n"),
                               "has no 'ports'"),
            "wrong binary": (mutate(c, '"/fcs/build/nodes/fcs_ekf_node"', '"/fcs/build/nodes/fcs_noise_node"'),
                             "runs /fcs/build/nodes/fcs_ekf_node"),
            "default mode lockstep": (mutate(c, '"--mode", "${FCS_MODE:-realtime}"', '"--mode", "lockstep"'),
                                      "--mode ${FCS_MODE:-realtime}"),
            "fixed domain": (mutate(c, '"${FCS_DOMAIN:-0}"', '"7"'), "--domain ${FCS_DOMAIN:-0}"),
            "fixed duration": (mutate(c, '"${FCS_DURATION:-20}"', '"20"'), "--duration ${FCS_DURATION:-<seconds>}"),
            "controller --ekf fixed": (mutate(c, '"--ekf", "${FCS_EKF:-in}"', '"--ekf", "out"'), "--ekf ${FCS_EKF:-in}"),
            "recorder always on": (mutate(c, "    profiles: [record]\n", ""), "profiles is [record]"),
            "local node in a profile": (mutate(c, "\n  fcs_ekf_node:\n", "\n  fcs_ekf_node:\n    profiles: [x]\n"),
                                        "fcs_ekf_node: has no profiles"),
            "recording outside the volume": (mutate(c, '"/records/${FCS_RECORD_NAME:-latest}"', '"/tmp/rec"'),
                                             "inside a named volume"),
            "local node with the multihost profile": (
                mutate(c, '"--ekf", "${FCS_EKF:-in}"]\n\n  # Profile "record"',
                       '"--ekf", "${FCS_EKF:-in}", "--profile", "fcs_multihost"]\n\n  # Profile "record"'),
                "no --profiles-file/--profile"),
            "multihost with the local XML": (mutate(c, '"/fcs/config/dds/profiles_multihost.xml"',
                                                    '"/fcs/config/dds/profiles.xml"'), "--profiles-file"),
            "multihost with the local profile": (mutate(c, '"--profile", "fcs_multihost"', '"--profile", "fcs_local"'),
                                                 "--profile fcs_multihost"),
            "multihost on a bridge": (mutate(c, "network_mode: host", "network_mode: bridge"), "network_mode host"),
            "top-level name (Compose v2 only)": (mutate(c, "\nservices:\n", "\nname: fcs\n\nservices:\n"),
                                                 "no top-level 'name'"),
            "top-level version": (mutate(c, "\nservices:\n", "\nversion: \"3.8\"\n\nservices:\n"),
                                  "no top-level 'version'"),
            "restart policy": (mutate(c, "\n  fcs_ekf_node:\n", "\n  fcs_ekf_node:\n    restart: on-failure\n"),
                               "fcs_ekf_node: no restart policy"),
        }
        for name, (text, expected) in cases.items():
            with self.subTest(mutation=name):
                root = self.copy_repo(re.sub(r"\W+", "_", name))
                (root / "docker/compose.yaml").write_text(text)
                proc = self.run_check(root)
                self.assertEqual(proc.returncode, 1, f"mutation '{name}' passed compose_check: {proc.stdout}")
                self.assertIn(expected, proc.stderr, f"mutation '{name}' not caught as '{expected}'")

    def test_referenced_files_are_checked(self):
        root = self.copy_repo("xml")
        xml = root / "config/dds/profiles_multihost.xml"
        xml.write_text(mutate(xml.read_text(), 'profile_name="fcs_multihost"', 'profile_name="fcs_mh"'))
        proc = self.run_check(root)
        self.assertEqual(proc.returncode, 1)
        self.assertIn("defines the participant profile fcs_multihost", proc.stderr)

        root = self.copy_repo("noignore")
        (root / "docker/Dockerfile.dockerignore").unlink()
        proc = self.run_check(root)
        self.assertEqual(proc.returncode, 1)
        self.assertIn("Dockerfile.dockerignore exists", proc.stderr)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--repo", required=True, help="the repository root")
    parser.add_argument("--compose-check", required=True, help="the compose_check executable")
    ARGS, rest = parser.parse_known_args()
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
