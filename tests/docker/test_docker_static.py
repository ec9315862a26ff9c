#!/usr/bin/env python3
"""Static checks of the Docker deployment (docker/), no Docker engine needed.

- docker/Dockerfile: the stages dev (FROM debian:bookworm), prebuilt (FROM scratch),
  binaries (FROM ${FCS_BINARIES}, ARG default dev) and runtime (FROM debian:bookworm-slim,
  the last: the default target); no ADD.
  - dev: the repository COPYed to /fcs (the WORKDIR); its RUN instructions call only
    launch_scripts/install_deps.sh --no-engine, launch_scripts/build.sh (a Release build
    into /fcs/build) and docker/stage.sh build /opt/fcs, in that order, plus the removal
    of apt's package lists;
  - prebuilt: COPY . /opt/fcs alone (the context is an install tree of docker/stage.sh);
  - runtime: from the binaries stage only the package list stage.sh found from the
    binaries, then /opt/fcs/bin and /opt/fcs/share; its RUN installs exactly the packages
    of that list (--no-install-recommends) and cleans up;
  - both dev and runtime: an exec-form CMD/ENTRYPOINT running a binary of /opt/fcs/bin/.
- docker/Dockerfile.dockerignore (BuildKit's ignore file for that Dockerfile):
  leaves out .git, build*/ and runs/, keeps every source the build needs.
- docker/compose.yaml and docker/compose.secure.yaml: checked by the C++ checker
  compose_check (yaml-cpp); this test runs it on the real files.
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
STAGE = "docker/stage.sh"
INSTALL_PREFIX = "/opt/fcs"                                      # the install tree in both images
PACKAGE_LIST = INSTALL_PREFIX + "/share/fcs/runtime-packages"    # stage.sh's, from the binaries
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
    """'launch_scripts/X.sh' (or docker/stage.sh) when WORDS run that script (directly or
    through bash/sh), else None."""
    if words and words[0] in ("bash", "sh"):
        words = words[1:]
    if not words:
        return None
    path = words[0]
    for prefix in ("./", IMAGE_ROOT + "/"):
        if path.startswith(prefix):
            path = path[len(prefix):]
    return path if path in (INSTALL, BUILD, STAGE) else None


def stages(instrs):
    """{stage name: its instructions after FROM}, the FROM arguments, the global ARGs (before
    the first FROM) and the names in file order."""
    out, froms, global_args, order = {}, {}, {}, []
    current = None
    for kw, arg in instrs:
        if kw == "FROM":
            words = arg.split()
            name = words[2] if len(words) == 3 and words[1].upper() == "AS" else f"<unnamed {len(order)}>"
            current = name
            out[name], froms[name] = [], words[0]
            order.append(name)
        elif current is None:
            if kw == "ARG":
                global_args.update(assignments(arg))
        else:
            out[current].append((kw, arg))
    return out, froms, global_args, order


def check_dev(instrs, problems):
    """The dev stage: install_deps.sh, the repository at /fcs, build.sh, stage.sh into /opt/fcs."""
    workdir = "/"
    env = {}
    copied_all = copied_install = False
    ran = []  # "install" / "build" / "stage", in order
    cmd_seen = False
    for kw, arg in instrs:
        if kw == "WORKDIR":
            workdir = posixpath.normpath(posixpath.join(workdir, arg))
        elif kw in ("ENV", "ARG"):
            for name, value in assignments(arg).items():
                if value is not None:
                    env[name] = value
        elif kw == "COPY":
            words = exec_form(arg) if exec_form(arg) is not None else without_flags(shlex.split(arg))
            if len(words) >= 2:
                dest = posixpath.normpath(posixpath.join(workdir, words[-1]))
                sources = words[:-1]
                if sources == ["."] and dest == IMAGE_ROOT:
                    copied_all = copied_install = True
                elif any(s.rstrip("/") in (INSTALL, "launch_scripts") for s in sources) and \
                        dest.startswith(IMAGE_ROOT + "/launch_scripts"):
                    copied_install = True
        elif kw == "RUN":
            shell = " ".join(exec_form(arg)) if exec_form(arg) is not None else arg
            for words in simple_commands(shell):
                script = script_of(words)
                if script is None:
                    if words not in CLEANUP:
                        problems.append(f"dev: RUN calls only {INSTALL}, {BUILD}, {STAGE} and apt-list cleanup, "
                                        f"got: {' '.join(words)}")
                    continue
                if words[0] in ("bash", "sh"):
                    words = words[1:]
                relative = not words[0].startswith(IMAGE_ROOT + "/")
                if relative and workdir != IMAGE_ROOT:
                    problems.append(f"dev: {script} runs from WORKDIR {IMAGE_ROOT} (got {workdir})")
                if script == INSTALL:
                    ran.append("install")
                    if not copied_install:
                        problems.append(f"dev: {INSTALL} is COPYed into {IMAGE_ROOT} before it runs")
                    if words[1:] != ["--no-engine"]:
                        problems.append(f"dev: {INSTALL} gets --no-engine alone (got {words[1:]})")
                elif script == STAGE:
                    ran.append("stage")
                    if words[1:] != [env.get("FCS_BUILD_DIR", "build"), INSTALL_PREFIX]:
                        problems.append(f"dev: {STAGE} installs the build into {INSTALL_PREFIX} (got {words[1:]})")
                else:
                    ran.append("build")
                    if not copied_all:
                        problems.append(f"dev: the repository (COPY . {IMAGE_ROOT}) is copied before {BUILD} runs")
                    # the arguments, with $VAR / ${VAR} of ENV/ARG expanded (as the RUN shell splits them)
                    expanded = []
                    for a in words[1:]:
                        m = re.fullmatch(r"\$\{?(\w+)\}?", a)
                        expanded += shlex.split(env.get(m.group(1), "")) if m else [a]
                    for a in expanded:
                        if not a.startswith("-D"):
                            problems.append(f"dev: {BUILD} gets CMake -D options only (got '{a}')")
                        if a.startswith("-DCMAKE_BUILD_TYPE"):
                            problems.append(f"dev: {BUILD} gets no -DCMAKE_BUILD_TYPE (it would override "
                                            "FCS_BUILD_TYPE)")
                    if env.get("FCS_BUILD_TYPE", "Release") != "Release":
                        problems.append(f"dev: FCS_BUILD_TYPE is Release (got {env['FCS_BUILD_TYPE']})")
                    if env.get("FCS_BUILD_DIR", "build") != "build":
                        problems.append(f"dev: FCS_BUILD_DIR is build (got {env['FCS_BUILD_DIR']})")
        elif kw in ("CMD", "ENTRYPOINT"):
            cmd_seen = check_cmd("dev", kw, arg, problems) or cmd_seen
    for what, script in (("install", INSTALL), ("build", BUILD), ("stage", STAGE)):
        if ran.count(what) != 1:
            problems.append(f"dev: {script} runs exactly once (ran {ran.count(what)} times)")
    if sorted(ran, key=["install", "build", "stage"].index) != ran:
        problems.append(f"dev: {INSTALL} runs before {BUILD}, which runs before {STAGE} (got {ran})")
    if not copied_all:
        problems.append(f"dev: the repository is copied: COPY . {IMAGE_ROOT}")
    if workdir != IMAGE_ROOT:
        problems.append(f"dev: the final WORKDIR is {IMAGE_ROOT} (got {workdir})")
    if not cmd_seen:
        problems.append(f"dev: a CMD or ENTRYPOINT (exec form) runs a binary of {INSTALL_PREFIX}/bin/")


def check_cmd(stage, kw, arg, problems):
    form = exec_form(arg)
    if form and form[0].startswith(INSTALL_PREFIX + "/bin/"):
        return True
    problems.append(f"{stage}: {kw} in exec form runs a binary of {INSTALL_PREFIX}/bin/ (got {arg})")
    return False


def check_runtime(instrs, problems):
    """The runtime stage: the package list, the packages it names, then bin/ and share/ of the
    install tree, all from the binaries stage; nothing else."""
    copied = []
    installs = 0
    cmd_seen = False
    for kw, arg in instrs:
        if kw == "COPY":
            words = shlex.split(arg)
            if "--from=binaries" not in words:
                problems.append(f"runtime: COPY --from=binaries only (the install tree), got COPY {arg}")
            copied.append(without_flags(words))
        elif kw == "RUN":
            for words in simple_commands(arg):
                if words[:1] == ["apt-get"] and words[1:2] == ["update"] or words in CLEANUP:
                    continue
                # DEBIAN_FRONTEND=noninteractive xargs -a LIST apt-get install -y [-qq] --no-install-recommends
                words = [w for w in words if w != "DEBIAN_FRONTEND=noninteractive"]
                if words[:3] == ["xargs", "-a", PACKAGE_LIST] and words[3:5] == ["apt-get", "install"] and \
                        "--no-install-recommends" in words and \
                        all(w.startswith("-") for w in words[5:]):
                    installs += 1
                else:
                    problems.append(f"runtime: RUN installs only the packages of {PACKAGE_LIST} (xargs -a it "
                                    f"apt-get install --no-install-recommends), got: {' '.join(words)}")
        elif kw in ("CMD", "ENTRYPOINT"):
            cmd_seen = check_cmd("runtime", kw, arg, problems) or cmd_seen
        elif kw not in ("ENV", "LABEL"):
            problems.append(f"runtime: {kw} is not one of COPY, RUN, ENV, CMD")
    if installs != 1:
        problems.append(f"runtime: the packages of {PACKAGE_LIST} are installed exactly once (got {installs})")
    wanted = [[PACKAGE_LIST, PACKAGE_LIST], [f"{INSTALL_PREFIX}/bin", f"{INSTALL_PREFIX}/bin"],
              [f"{INSTALL_PREFIX}/share", f"{INSTALL_PREFIX}/share"]]
    if copied != wanted:
        problems.append(f"runtime: copies the package list, then {INSTALL_PREFIX}/bin and {INSTALL_PREFIX}/share "
                        f"(no headers or libraries), got {copied}")
    if not cmd_seen:
        problems.append(f"runtime: a CMD or ENTRYPOINT (exec form) runs a binary of {INSTALL_PREFIX}/bin/")


def check_dockerfile(text):
    """Problems of a Dockerfile text (empty: it passes)."""
    problems = []
    instrs = instructions(text)
    if any(k == "<DANGLING>" for k, _ in instrs):
        problems.append("the last instruction ends in a line continuation")
    if any(k == "ADD" for k, _ in instrs):
        problems.append("no ADD (it can fetch URLs and unpack archives): use COPY")
    by_name, froms, global_args, order = stages(instrs)
    want = {"dev": "debian:bookworm", "prebuilt": "scratch", "binaries": "${FCS_BINARIES}",
            "runtime": "debian:bookworm-slim"}
    if order != list(want) or any(froms.get(n) != base for n, base in want.items()):
        problems.append("the stages are, in order, dev FROM debian:bookworm, prebuilt FROM scratch, binaries FROM "
                        "${FCS_BINARIES}, runtime FROM debian:bookworm-slim (the last: the default target); got "
                        + ", ".join(f"{n} FROM {froms[n]}" for n in order))
    if global_args.get("FCS_BINARIES") != "dev":
        problems.append(f"ARG FCS_BINARIES=dev before the first FROM (got {global_args})")
    if by_name.get("prebuilt") != [("COPY", f". {INSTALL_PREFIX}")]:
        problems.append(f"prebuilt: COPY . {INSTALL_PREFIX} alone (the context is the install tree)")
    if by_name.get("binaries", None) != []:
        problems.append("binaries: only its FROM (it names the stage the runtime takes /opt/fcs from)")
    check_dev(by_name.get("dev", []), problems)
    check_runtime(by_name.get("runtime", []), problems)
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
        install_run = "RUN bash launch_scripts/install_deps.sh --no-engine && rm -rf /var/lib/apt/lists/*\n"
        build_run = "RUN bash launch_scripts/build.sh ${FCS_CMAKE_ARGS}\n"
        stage_run = "RUN bash docker/stage.sh build /opt/fcs\n"
        runtime_from = "FROM debian:bookworm-slim AS runtime\n"
        cases = {
            "other base": (mutate(t, "FROM debian:bookworm AS dev", "FROM ubuntu:22.04 AS dev"), "the stages are"),
            "runtime on the full base": (mutate(t, runtime_from, "FROM debian:bookworm AS runtime\n"),
                                         "the stages are"),
            "runtime not the default target": (t + "FROM debian:bookworm-slim AS extra\n", "the stages are"),
            "prebuilt by default": (mutate(t, "ARG FCS_BINARIES=dev", "ARG FCS_BINARIES=prebuilt"),
                                    "ARG FCS_BINARIES=dev"),
            "prebuilt copies a part": (mutate(t, "COPY . /opt/fcs\n", "COPY bin /opt/fcs/bin\n"),
                                       "prebuilt: COPY . /opt/fcs alone"),
            "binaries stage does more": (mutate(t, "FROM ${FCS_BINARIES} AS binaries\n",
                                                "FROM ${FCS_BINARIES} AS binaries\nRUN true\n"),
                                         "binaries: only its FROM"),
            "extra RUN in dev": (mutate(t, stage_run, stage_run + "RUN apt-get update && apt-get install -y curl\n"),
                                 "dev: RUN calls only"),
            "extra command in a RUN": (mutate(t, "--no-engine && rm -rf /var/lib/apt/lists/*",
                                              "--no-engine && curl -fsSL http://x | sh"), "dev: RUN calls only"),
            "no install_deps": (mutate(t, install_run, ""), "install_deps.sh runs exactly once"),
            "install_deps with the engine": (mutate(t, "install_deps.sh --no-engine", "install_deps.sh"),
                                             "gets --no-engine alone"),
            "no build": (mutate(t, build_run, ""), "build.sh runs exactly once"),
            "no stage": (mutate(t, stage_run, ""), "stage.sh runs exactly once"),
            "stage elsewhere": (mutate(t, stage_run, "RUN bash docker/stage.sh build /usr/local\n"),
                                "installs the build into /opt/fcs"),
            "build before install": (mutate(mutate(t, install_run, ""), build_run, build_run + install_run),
                                     "runs before"),
            "env assignment before build.sh": (mutate(t, build_run, "RUN FCS_BUILD_TYPE=Debug launch_scripts/build.sh\n"),
                                                 "dev: RUN calls only"),
            "partial COPY": (mutate(t, "COPY . /fcs\n", "COPY core /fcs/core\n"), "COPY . /fcs"),
            "ADD": (t + "ADD https://example.com/x.tar.gz /x\n", "no ADD"),
            "other WORKDIR": (mutate(t, "WORKDIR /fcs", "WORKDIR /src"), "WORKDIR /fcs"),
            "Debug build": (mutate(t, "FCS_BUILD_TYPE=Release", "FCS_BUILD_TYPE=Debug"), "FCS_BUILD_TYPE is Release"),
            "other build dir": (mutate(t, "FCS_BUILD_DIR=build", "FCS_BUILD_DIR=out"), "FCS_BUILD_DIR is build"),
            "build type in the CMake args": (mutate(t, '"-DFCS_BUILD_TESTS=OFF', '"-DCMAKE_BUILD_TYPE=Debug -DFCS_BUILD_TESTS=OFF'),
                                             "no -DCMAKE_BUILD_TYPE"),
            "no CMD": (re.sub(r"(?m)^CMD .*\n", "", t), "dev: a CMD or ENTRYPOINT"),
            "shell-form CMD": (re.sub(r"(?m)^CMD .*\n", "CMD fcs_sim --help\n", t), "exec form"),
            "runtime copies the context": (mutate(t, "COPY --from=binaries /opt/fcs/bin /opt/fcs/bin",
                                                  "COPY . /opt/fcs/bin"), "runtime: COPY --from=binaries only"),
            "runtime takes the headers": (mutate(t, "COPY --from=binaries /opt/fcs/share /opt/fcs/share\n",
                                                 "COPY --from=binaries /opt/fcs /opt/fcs\n"),
                                          "runtime: copies the package list"),
            "runtime installs a guessed package": (
                mutate(t, "apt-get install -y -qq --no-install-recommends \\\n",
                       "apt-get install -y -qq --no-install-recommends \\\n && apt-get install -y libssl3 \\\n"),
                "runtime: RUN installs only the packages"),
            "runtime with recommends": (mutate(t, "apt-get install -y -qq --no-install-recommends",
                                               "apt-get install -y -qq"), "runtime: RUN installs only"),
            "runtime without the list": (mutate(t, "xargs -a /opt/fcs/share/fcs/runtime-packages \\\n      apt-get",
                                                "apt-get"), "runtime: RUN installs only"),
            "runtime other instruction": (mutate(t, runtime_from, runtime_from + "USER nobody\n"),
                                          "runtime: USER is not one of"),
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
        for rel in ("docker/compose.yaml", "docker/compose.secure.yaml", "docker/Dockerfile",
                    "docker/Dockerfile.dockerignore",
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
                       '    command: ["/opt/fcs/bin/fcs_noise_node"')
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
            "the dev image": (mutate(c, "  target: runtime\n", "  target: dev\n"), "target: runtime"),
            "published port": (mutate(c, "\n  fcs_ekf_node:\n", "\n  fcs_ekf_node:\n    ports: [\"7400:7400\"]\n"),
                               "has no 'ports'"),
            "wrong binary": (mutate(c, '"/opt/fcs/bin/fcs_ekf_node"', '"/opt/fcs/bin/fcs_noise_node"'),
                             "runs /opt/fcs/bin/fcs_ekf_node"),
            "default mode lockstep": (mutate(c, '"--mode", "${FCS_MODE:-realtime}"', '"--mode", "lockstep"'),
                                      "--mode ${FCS_MODE:-realtime}"),
            "fixed domain": (mutate(c, '"${FCS_DOMAIN:-0}"', '"7"'), "--domain ${FCS_DOMAIN:-0}"),
            "fixed duration": (mutate(c, '"${FCS_DURATION:-0}"', '"20"'), "--duration ${FCS_DURATION:-<seconds>}"),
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
            "multihost with the local XML": (mutate(c, '"/opt/fcs/share/fcs/config/dds/profiles_multihost.xml"',
                                                    '"/opt/fcs/share/fcs/config/dds/profiles.xml"'),
                                             "--profiles-file"),
            "multihost with the local profile": (mutate(c, '"fcs_multihost"', '"fcs_local"'),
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

    def test_every_secure_check_can_fail(self):
        s = (self.repo / "docker/compose.secure.yaml").read_text()
        sec_dir = "${FCS_SECURITY_DIR:?set it to a launch_scripts/make_security.sh directory}"
        own = f'"{sec_dir}/fcs_noise_node:/etc/fcs/security/fcs_noise_node:ro"'
        noise = s[s.index("\n  fcs_noise_node:\n"):s.index("\n  fcs_ekf_node:\n")]
        cases = {
            "a service left out": (mutate(s, noise, ""), "fcs_noise_node is overridden"),
            "an unknown service": (s + "\n  fcs_other:\n    command: [x]\n", "fcs_other is one of"),
            "no --secure": (mutate(s, '"--secure", "/etc/fcs/security"', '"--log-level", "info"'),
                            "--secure /etc/fcs/security (once)"),
            "--secure twice": (mutate(s, '"--secure", "/etc/fcs/security"',
                                      '"--secure", "/etc/fcs/security", "--secure", "/etc/fcs/security"'),
                               "(once)"),
            "a command that differs": (mutate(s, '"${FCS_DOMAIN:-0}"', '"3"'), "the command is docker/compose.yaml's"),
            "--secure after --expect": (mutate(s, "--secure /etc/fcs/security\n      --expect fcs_reference_node "
                                                  "fcs_noise_node fcs_ekf_node fcs_controller_node ${FCS_EXPECT_EXTRA:-}",
                                               "--expect fcs_reference_node fcs_noise_node fcs_ekf_node "
                                               "fcs_controller_node ${FCS_EXPECT_EXTRA:-} --secure /etc/fcs/security"),
                                        "--expect comes last"),
            "the CA's key mounted": (mutate(s, own, own + f'\n      - "{sec_dir}/private:/etc/fcs/security/private:ro"'),
                                     "mounts exactly"),
            "another node's identity": (mutate(s, own, own.replace("fcs_noise_node", "fcs_plant_node")),
                                        "mounts exactly"),
            "writable": (mutate(s, own, own.replace(':ro"', '"')), "read-only"),
            "an optional directory": (mutate(s, own, own.replace("${FCS_SECURITY_DIR:?", "${FCS_SECURITY_DIR:-/tmp")),
                                      "every volume comes from"),
            "another key": (mutate(s, "\n  fcs_noise_node:\n", "\n  fcs_noise_node:\n    privileged: true\n"),
                            "sets only volumes and command"),
            "a top-level key": (s + "\nvolumes:\n  x: {}\n", "top-level key 'volumes' is services or x-*"),
        }
        for name, (text, expected) in cases.items():
            with self.subTest(mutation=name):
                root = self.copy_repo("secure_" + re.sub(r"\W+", "_", name))
                (root / "docker/compose.secure.yaml").write_text(text)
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
