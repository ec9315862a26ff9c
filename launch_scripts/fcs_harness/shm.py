"""Fast DDS shared-memory files in /dev/shm: which exist, which processes hold them, and
removing the ones a SIGKILLed node leaked (it could not remove them itself)."""
import os

from fcs_harness.nodes import exe_name

SHM_PREFIXES = ("fastrtps_", "fast_datasharing_")  # Fast DDS SHM transport and data-sharing files


def shm_files():
    try:
        return {n for n in os.listdir("/dev/shm") if n.startswith(SHM_PREFIXES)}
    except OSError:
        return set()


def shm_device():
    """The device of this process's /dev/shm (launch_scripts/private_shm.sh gives a test its own)."""
    return os.stat("/dev/shm").st_dev


def shm_of(pid, device=None):
    """The /dev/shm file names PID maps or holds open (those seen before it went away), of our
    /dev/shm only (device): another test's private one has files of the same names."""
    device = shm_device() if device is None else device
    names = set()
    try:
        with open(f"/proc/{pid}/maps") as maps:
            for line in maps:
                i = line.find("/dev/shm/")
                if i < 0:
                    continue
                major, minor = (int(x, 16) for x in line.split()[3].split(":"))
                if os.makedev(major, minor) == device:
                    names.add(line[i + 9:].split()[0])
        for fd in os.listdir(f"/proc/{pid}/fd"):
            path = f"/proc/{pid}/fd/{fd}"
            target = os.readlink(path)
            if target.startswith("/dev/shm/") and os.stat(path).st_dev == device:
                names.add(target[9:].split()[0])
    except OSError:
        pass
    return names


def shm_holders():
    """{/dev/shm file name: [(pid, exe)]} of the files live processes map or hold open (root sees every process)."""
    held, device = {}, shm_device()
    for pid in filter(str.isdigit, os.listdir("/proc")):
        for n in shm_of(pid, device):
            held.setdefault(n, []).append((int(pid), exe_name(pid)))
    return held


def remove_leaked_shm(before):
    """Removes the /dev/shm files that appeared since `before` (a shm_files() set) and
    that no live process holds: those of a node the test killed with SIGKILL, which
    could not remove them itself. Returns their names."""
    leaked = sorted(shm_files() - before - set(shm_holders()))
    for name in leaked:
        try:
            os.unlink(f"/dev/shm/{name}")
        except OSError:
            pass
    return leaked
