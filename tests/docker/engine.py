"""A private Docker engine for the engine test (test_docker_engine.py), and the Debian base
image it builds on, made offline.

Engine: Debian's dockerd with its own data root, exec root, socket, pidfile and config
file under one work directory, its own cgroup parent and containerd namespaces, no bridge, no iptables, NAT or ip_forward changes, started
and stopped by this process and removed with its work directory. It never talks to another
dockerd: every client call names its socket. No packet leaves the machine through it:
  - its registry client goes through an HTTP proxy on a closed loopback port, so a pull (of
    an image the test did not make) fails on loopback instead of reaching a registry;
  - the containers have network_mode none or join such a container's namespaces
    (docker/compose.yaml's local set): loopback only;
  - only `docker build --network host` reaches the network, for apt-get from Debian's
    mirror (the runtime stage's packages), as debootstrap does.

Base image: `debootstrap --variant=minbase bookworm ROOT`, slimmed as Debian's slim images
are (no documentation, man pages or translations; a dpkg config that keeps them out of later
packages), then `tar -C ROOT -c . | docker import - debian:bookworm-slim`. The tarball is
cached between runs in CACHE_DIR (FCS_CACHE_DIR, default ~/.cache/fcs/docker).
"""
import os
import shutil
import signal
import subprocess
import tempfile
import time
from pathlib import Path

SUITE = "bookworm"
BASE_TAG = "debian:bookworm-slim"   # docker/Dockerfile's runtime stage
# The closed port the engine's registry client is sent to (discard: nothing listens here).
DEAD_PROXY = "http://127.0.0.1:9"
# What Debian's slim images leave out (debuerreotype's slimify), as a dpkg config.
SLIM_DPKG_CFG = """path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/groff/*
path-exclude /usr/share/info/*
path-exclude /usr/share/linda/*
path-exclude /usr/share/lintian/overrides/*
path-exclude /usr/share/locale/*
path-exclude /usr/share/man/*
"""


# cgroup v1 with RT group scheduling: a cgroup's SCHED_FIFO threads share its
# cpu.rt_runtime_us, 0 for a new cgroup, so a container gets SCHED_FIFO only with a budget of
# its own out of the engine's (docker/README.md, "Realtime"). Out of the root's 950000 us a
# second: the engine's, and each container's (six containers fit, the root keeps the rest).
RT_RUNTIME_FILE = Path("/sys/fs/cgroup/cpu/cpu.rt_runtime_us")
ENGINE_RT_US, CONTAINER_RT_US = 600000, 95000


def rt_group_scheduling():
    return RT_RUNTIME_FILE.exists()


class EngineUnavailable(Exception):
    """dockerd cannot start here (the reason says why): the test is skipped, saying so."""


def docker_cli():
    """Debian's client (the engine's own version) when installed, else the first docker on PATH."""
    return "/usr/bin/docker" if Path("/usr/bin/docker").exists() else shutil.which("docker")


class Engine:
    def __init__(self, work):
        self.work = Path(work)
        self.sock = self.work / "docker.sock"
        self.log_path = self.work / "dockerd.log"
        self.proc = None
        # the engine's own cgroup parent (cgroup v1 or v2), removed again by stop()
        self.cgroup = f"fcs_docker_test_{os.getpid()}"
        self.env = {**os.environ, "DOCKER_HOST": f"unix://{self.sock}", "DOCKER_BUILDKIT": "1",
                    "DOCKER_CONFIG": str(self.work / "client")}
        for var in ("DOCKER_CONTEXT", "DOCKER_TLS_VERIFY", "DOCKER_CERT_PATH"):
            self.env.pop(var, None)

    def start(self, timeout_s=60):
        if os.geteuid() != 0:
            raise EngineUnavailable("dockerd needs root, and this test runs as uid %d" % os.geteuid())
        dockerd = shutil.which("dockerd") or ("/usr/sbin/dockerd" if Path("/usr/sbin/dockerd").exists() else None)
        if dockerd is None or docker_cli() is None:
            raise EngineUnavailable("no dockerd or docker client (launch_scripts/install_deps.sh installs docker.io)")
        for d in ("data", "exec", "client"):
            (self.work / d).mkdir(parents=True, exist_ok=True)
        (self.work / "daemon.json").write_text("{}\n")  # not the host's /etc/docker/daemon.json
        argv = [dockerd, "--config-file", str(self.work / "daemon.json"), "--data-root", str(self.work / "data"),
                "--exec-root", str(self.work / "exec"), "--pidfile", str(self.work / "docker.pid"),
                "-H", f"unix://{self.sock}", "--bridge=none", "--iptables=false", "--ip-masq=false",
                "--ip-forward=false", "--cgroup-parent", f"/{self.cgroup}",
                # its own containerd namespaces, should it find a system containerd to use
                # (without one it starts its own, under the exec root)
                "--containerd-namespace", self.cgroup, "--containerd-plugins-namespace", f"{self.cgroup}_plugins"]
        if rt_group_scheduling():
            argv.append(f"--cpu-rt-runtime={ENGINE_RT_US}")
        env = {k: v for k, v in os.environ.items() if "proxy" not in k.lower()}
        env.update(HTTP_PROXY=DEAD_PROXY, HTTPS_PROXY=DEAD_PROXY, http_proxy=DEAD_PROXY, https_proxy=DEAD_PROXY)
        self.log = open(self.log_path, "w")
        self.proc = subprocess.Popen(argv, stdout=self.log, stderr=subprocess.STDOUT, env=env,
                                     start_new_session=True)
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            if self.proc.poll() is not None:
                raise EngineUnavailable(f"dockerd exited {self.proc.returncode} at start:\n{self.log_tail()}")
            if self.sock.exists() and self.docker("version", check=False).returncode == 0:
                return self
            time.sleep(0.2)
        self.stop()
        raise EngineUnavailable(f"dockerd did not answer within {timeout_s} s:\n{self.log_tail()}")

    def log_tail(self, n=15):
        return "\n".join(self.log_path.read_text(errors="replace").splitlines()[-n:])

    def docker(self, *args, check=True, timeout=600, **kw):
        """`docker ARGS` against this engine, output captured as text."""
        kw.setdefault("capture_output", True)
        r = subprocess.run([docker_cli(), *args], env=self.env, text=True, timeout=timeout, **kw)
        if check and r.returncode != 0:
            raise AssertionError(f"docker {' '.join(args)} exited {r.returncode}:\n{r.stdout}\n{r.stderr}")
        return r

    def stop(self):
        """SIGTERM to our dockerd (it stops its containers and its containerd), SIGKILL after 60 s;
        then its work directory goes."""
        if self.proc is not None and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=60)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait(timeout=30)
        if self.proc is not None:
            self.log.close()
        # what a killed engine can leave mounted under its roots (overlays, netns files)
        mounts = [line.split()[1] for line in Path("/proc/mounts").read_text().splitlines()
                  if line.split()[1].startswith(str(self.work) + "/")]
        for m in sorted(mounts, key=len, reverse=True):
            subprocess.run(["umount", "-l", m], check=False)
        shutil.rmtree(self.work, ignore_errors=True)
        # the cgroup directories its containers and builds left (empty once they are gone)
        for parent in [*Path("/sys/fs/cgroup").glob(f"*/{self.cgroup}"), Path("/sys/fs/cgroup") / self.cgroup]:
            for d in sorted((p for p in [parent, *parent.rglob("*")] if p.is_dir()), key=lambda p: -len(p.parts)):
                try:
                    d.rmdir()
                except OSError:
                    pass


def cache_dir():
    base = os.environ.get("FCS_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "fcs")
    return Path(base) / "docker"


def base_tarball(log):
    """The slim bookworm rootfs as a tarball: from the cache, else made with debootstrap (which
    downloads from Debian's mirror) and cached. Returns (path, seconds spent making it, 0 if cached)."""
    tar = cache_dir() / f"{SUITE}-minbase-slim.tar"
    if tar.exists():
        return tar, 0.0
    if shutil.which("debootstrap") is None:
        raise AssertionError("debootstrap is missing (launch_scripts/install_deps.sh installs it)")
    tar.parent.mkdir(parents=True, exist_ok=True)
    t0 = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="fcs_rootfs_", dir=tar.parent) as tmp:
        root = Path(tmp) / "root"
        r = subprocess.run(["debootstrap", "--variant=minbase", SUITE, str(root)], capture_output=True, text=True,
                           timeout=1200)
        if r.returncode != 0:
            raise AssertionError(f"debootstrap exited {r.returncode}:\n{r.stdout[-3000:]}\n{r.stderr[-2000:]}")
        slim(root)
        part = tar.with_suffix(".part")
        subprocess.run(["tar", "-C", str(root), "--numeric-owner", "-cf", str(part), "."], check=True, timeout=600)
        part.rename(tar)  # whole or not at all
    log(f"base rootfs made with debootstrap --variant=minbase {SUITE} in {time.monotonic() - t0:.0f} s, cached: {tar}")
    return tar, time.monotonic() - t0


def slim(root):
    """ROOT as Debian's slim images are: no apt lists or package cache, no documentation (but
    the copyright files), man pages or translations, and the dpkg config that keeps them out."""
    for pattern in ("var/lib/apt/lists/*", "var/cache/apt/*.bin", "var/cache/apt/archives/*.deb",
                    "usr/share/groff/*", "usr/share/info/*", "usr/share/linda/*", "usr/share/lintian/overrides/*",
                    "usr/share/locale/*", "usr/share/man/*"):
        for p in root.glob(pattern):
            shutil.rmtree(p) if p.is_dir() and not p.is_symlink() else p.unlink()
    for doc in (root / "usr/share/doc").glob("*"):
        if doc.is_dir() and not doc.is_symlink():
            for p in doc.iterdir():
                if p.name != "copyright":
                    shutil.rmtree(p) if p.is_dir() and not p.is_symlink() else p.unlink()
    (root / "etc/dpkg/dpkg.cfg.d/docker").write_text(SLIM_DPKG_CFG)
    # debootstrap leaves the host's resolver and name; the image gets Docker's at run time
    for f in ("etc/resolv.conf", "etc/hostname"):
        (root / f).unlink(missing_ok=True)


def import_base(engine, log):
    """debian:bookworm-slim in ENGINE, from the (cached) rootfs tarball. Returns the seconds it took."""
    tar, made_s = base_tarball(log)
    t0 = time.monotonic()
    with open(tar, "rb") as f:
        engine.docker("import", "-", BASE_TAG, stdin=f, timeout=600)
    return made_s + time.monotonic() - t0
