"""An npm folder of a test: its package.json, committed lock file and scripts copied into a
work directory and `npm ci` run there once per lock file (the real clients nobody here wrote:
@mcap/core, @foxglove/ws-protocol, playwright-core, ...)."""
import fcntl
import shutil
import subprocess
from pathlib import Path


def npm_folder(src_dir, work_dir, scripts):
    """work_dir holding src_dir's package.json, package-lock.json and scripts, with node_modules
    installed by `npm ci` from that lock file. Cases running in parallel share it: one installs
    under a file lock, the others wait; a changed lock file installs again."""
    src_dir, work_dir = Path(src_dir), Path(work_dir)
    work_dir.mkdir(parents=True, exist_ok=True)
    with open(work_dir / ".install.lock", "w") as lock_file:
        fcntl.flock(lock_file, fcntl.LOCK_EX)
        for f in ("package.json", "package-lock.json", *scripts):
            shutil.copy(src_dir / f, work_dir / f)
        stamp = work_dir / "node_modules" / ".fcs-lock"
        lock = (src_dir / "package-lock.json").read_text()
        if not stamp.exists() or stamp.read_text() != lock:
            p = subprocess.run(["npm", "ci", "--no-audit", "--no-fund"], cwd=work_dir, capture_output=True, text=True,
                               timeout=600)
            if p.returncode != 0:
                raise RuntimeError(f"npm ci in {work_dir} failed (exit {p.returncode}):\n{p.stdout}\n{p.stderr}")
            stamp.write_text(lock)
    return work_dir
