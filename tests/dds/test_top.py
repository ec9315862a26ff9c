#!/usr/bin/env python3
"""fcs_top against a running realtime set (issue 13 part 4), in a private network namespace.

The set's nodes are started one by one (NodeProcesses.start_node, as test_realtime.py does),
not through fcs_launch: the launcher stops the whole set when a flight node dies, and under
--respawn it would bring the EKF back before its absence could be seen.

- Screen: GIVEN the realtime sim set and fcs_top in a tmux pane (inside the set's namespace),
  THEN every 200 Hz topic shows one publisher near 200 Hz, fcs/health five near 10 Hz each,
  fcs/noise/faults none, every node RUNNING and the controller NOMINAL; the sort keys reorder
  the topics (again: reversed); WHEN the EKF is killed with SIGKILL, THEN its row shows LOST
  within 1 s (fcs_top's 0.4 s threshold plus one 0.5 s refresh), fcs/estimate goes stale
  (rate 0), the controller's mode becomes DEGRADED_RAW, the others stay RUNNING; `q` quits
  with exit 0. Colour: the default pane has colour; one with TERM=vt100 (a terminal without
  colour, as over ssh to one) and one with NO_COLOR=1 have none, but still their bold and
  reverse video; on TERM=dumb (no cursor addressing) it prints the plain lines instead.
- Plain: with stdout a pipe, `--once` prints one snapshot of key=value lines (every topic
  and node, the same figures) and exits 0; without --once, a snapshot every --interval.
- Usage: a bad --interval, --sort or --vehicle '*' exits 2 naming the option.

"Near" is a band of -25 % / +30 % around the nominal rate: a flow check, not a timing
criterion (the controller steps on its inputs' arrival and on its watchdog, so on a busy
host it steps a little faster than 200 Hz; test_realtime.py holds the timing).

  python3 tests/dds/test_top.py --bin-dir BUILD/nodes
"""
import argparse
import os
import re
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
from fcs_harness.netns import LoopbackNamespace  # noqa: E402
from nodeset import NODES, NodeSet, remove_leaked_shm, shm_files  # noqa: E402

ARGS = None
NODE_NAMES = sorted([f"fcs_{n}_node" for n in NODES] + ["fcs_plant_node"])
TOPICS_200HZ = ["fcs/actuators/command", "fcs/clock", "fcs/controller/status", "fcs/estimate", "fcs/plant/truth",
                "fcs/reference", "fcs/sensors/clean", "fcs/sensors/measured"]
LOW, HIGH = 0.75, 1.3        # the band of "near" the nominal rate
LOST_BOUND_S = 1.0           # kLostAfterS 0.4 + one refresh 0.5, and the capture's own delay
FLY_S = 120                  # the nodes' --duration: longer than any test here
TOPIC_ROW = re.compile(r"^(fcs/\S+)\s+(\d+)\s+([\d.]+)\s+(\d+)\s+(\S+)\s+(\S+)\s+(\S+)\s*$")
NODE_ROW = re.compile(r"^(fcs_\w+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\d+)\s+(\d+)\s+(\S+)\s*$")
SGR = re.compile(r"\x1b\[([0-9;]*)m")


def wait_for(what, predicate, timeout_s, poll_s=0.05):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        got = predicate()
        if got:
            return got
        time.sleep(poll_s)
    raise AssertionError(f"not within {timeout_s} s: {what}")


def screen_when(tmux, what, predicate, timeout_s):
    """The main pane's text once predicate(text) holds (polled)."""
    def check():
        text = tmux.capture("main")
        return text if predicate(text) else None
    return wait_for(what, check, timeout_s, poll_s=0.02)


def parse_screen(text):
    """({topic: (pubs, hz, gaps, age, bytes, state)}, {node: (state, mode)}) of a pane's text."""
    topics, nodes = {}, {}
    for line in text.splitlines():
        if m := TOPIC_ROW.match(line):
            topics[m.group(1)] = (int(m.group(2)), float(m.group(3)), int(m.group(4)), m.group(5), m.group(6),
                                  m.group(7))
        elif m := NODE_ROW.match(line):
            nodes[m.group(1)] = (m.group(2), m.group(3))
    return topics, nodes


def parse_plain(text):
    """[{key: value}] of fcs_top's plain lines."""
    return [dict(kv.split("=", 1) for kv in line.split()) for line in text.splitlines() if line.startswith("t_s=")]


def has_colour(escaped):
    """Whether a pane captured with its escapes (capture-pane -e) sets any colour (SGR 30-38, 40-48, 90-107)."""
    for m in SGR.finditer(escaped):
        for p in filter(None, m.group(1).split(";")):
            if 30 <= int(p) <= 38 or 40 <= int(p) <= 48 or 90 <= int(p) <= 107:
                return True
    return False


class Tmux:
    """A tmux server of this test's own (its socket in the test's directory), started inside the
    set's namespace so that what runs in its panes is too; quit and stopped by the test."""

    def __init__(self, socket, prefix):
        self.socket, self.prefix = str(socket), list(prefix)
        self.started = False

    def tmux(self, *args, check=True):
        return subprocess.run(["tmux", "-S", self.socket, *args], check=check, capture_output=True, text=True,
                              timeout=20)

    def window(self, name, command):
        """A window NAME (100x40) running `command` (a shell line); its exit code is echoed in it."""
        line = f"{command}; echo \"fcs_top exit=$?\"; sleep 600"
        if not self.started:
            subprocess.run([*self.prefix, "tmux", "-S", self.socket, "new-session", "-d", "-x", "100", "-y", "40",
                            "-s", "top", "-n", name, line], check=True, timeout=20)
            self.started = True
        else:
            self.tmux("new-window", "-d", "-t", "top", "-n", name, line)

    def capture(self, name, escapes=False):
        return self.tmux("capture-pane", "-p", *(["-e"] if escapes else []), "-t", f"top:{name}").stdout

    def keys(self, name, *keys):
        self.tmux("send-keys", "-t", f"top:{name}", *keys)

    def kill(self):
        if self.started:
            self.tmux("kill-server", check=False)


class TopTest(unittest.TestCase):
    def setUp(self):
        self.tmp = Path(tempfile.mkdtemp(prefix="fcs_top_"))
        self.shm_before = shm_files()
        self.ns = LoopbackNamespace("fcs_top_").__enter__()
        self.domain = 40 + os.getpid() % 40
        self.set = NodeSet(ARGS.bin_dir, self.tmp / "run", self.domain, mode="realtime")
        for node in NODES:
            self.set.start_node(node, "--duration", str(FLY_S), prefix=self.ns.prefix())
        self.set.start_node("plant", "--duration", str(FLY_S), "--expect", *[f"fcs_{n}_node" for n in NODES],
                            prefix=self.ns.prefix())

    def tearDown(self):
        self.doCleanups()  # (a tmux server first: its fcs_top must end before the leaked segments are removed)
        self.set.stop_all()
        self.ns.__exit__()
        remove_leaked_shm(self.shm_before)  # the SIGKILLed EKF's
        if not os.environ.get("FCS_KEEP_TEST_DIRS"):
            shutil.rmtree(self.tmp, ignore_errors=True)

    def top(self, *args):
        return [*self.ns.prefix(), str(Path(ARGS.bin_dir) / "fcs_top"), "--domain", str(self.domain), *args]

    def run_top(self, *args, timeout=30):
        return subprocess.run(self.top(*args), capture_output=True, text=True, timeout=timeout)

    def assertRates(self, topics, where):
        for t in TOPICS_200HZ:
            pubs, hz, state = topics[t][0], topics[t][1], topics[t][-1]
            self.assertEqual((pubs, state), (1, "live"), f"{t}: {where}")
            self.assertTrue(LOW * 200 <= hz <= HIGH * 200, f"{t} at {hz} Hz: {where}")
        pubs, hz = topics["fcs/health"][0], topics["fcs/health"][1]
        self.assertEqual(pubs, len(NODE_NAMES), where)
        self.assertTrue(LOW * 10 <= hz <= HIGH * 10, f"fcs/health at {hz} Hz per node: {where}")
        self.assertEqual(topics["fcs/noise/faults"][0], 0, where)


class Screen(TopTest):
    def test_the_screen_shows_the_set_sorts_sees_the_ekf_lost_and_quits(self):
        tmux = Tmux(self.tmp / "tmux.sock", self.ns.prefix())
        self.addCleanup(tmux.kill)
        top = " ".join(self.top())
        tmux.window("main", top)
        tmux.window("vt100", f"env TERM=vt100 {top}")
        tmux.window("nocolor", f"env NO_COLOR=1 {top}")
        tmux.window("dumb", f"env TERM=dumb {top} --duration 4")  # no cursor addressing: plain lines

        def every_node_running(text):
            nodes = parse_screen(text)[1]
            return sorted(nodes) == NODE_NAMES and all(s == "RUNNING" for s, _ in nodes.values())
        screen_when(tmux, "every node RUNNING on fcs_top's screen", every_node_running, 60)
        time.sleep(2.0)  # a full rate window (1 s) of the running set
        text = tmux.capture("main")
        topics, nodes = parse_screen(text)
        self.assertEqual(sorted(topics), sorted([*TOPICS_200HZ, "fcs/health", "fcs/noise/faults"]), text)
        self.assertRates(topics, text)
        self.assertEqual({n: s for n, (s, _) in nodes.items()}, {n: "RUNNING" for n in NODE_NAMES}, text)
        self.assertEqual(nodes["fcs_controller_node"][1], "NOMINAL", text)
        self.assertEqual({m for n, (_, m) in nodes.items() if n != "fcs_controller_node"}, {"-"}, text)
        self.assertIn("q quit", text)
        snapshot = "\n".join(line.rstrip() for line in text.rstrip().splitlines())

        # Colour where the terminal has it and NO_COLOR is unset; bold/reverse without.
        self.assertTrue(has_colour(tmux.capture("main", escapes=True)), "the default pane has colour")
        for plain in ("vt100", "nocolor"):
            escaped = tmux.capture(plain, escapes=True)
            self.assertIn("fcs_plant_node", escaped, plain)
            self.assertFalse(has_colour(escaped), f"{plain}: no colour\n{escaped!r}")
            self.assertIn("\x1b[7m", escaped, f"{plain}: the headers in reverse video")

        dumb = wait_for("TERM=dumb: fcs_top exit=0", lambda: (t := tmux.capture("dumb")) and "fcs_top exit=0" in t
                        and t, 20)
        self.assertIn("node=fcs_plant_node state=RUNNING", dumb)
        self.assertNotIn("TOPIC ", dumb, "no screen on a terminal that cannot place its cursor")

        # Sort keys: r by rate (the largest first), r again reversed, n back to names.
        def order(key, label):
            tmux.keys("main", key)
            text = screen_when(tmux, f"sort: {label}", lambda t: f"sort: {label}" in t, 5)
            return [row[1] for row in parse_screen(text)[0].values()], list(parse_screen(text)[0])
        rates, _ = order("r", "rate ")
        self.assertEqual(rates, sorted(rates, reverse=True))
        rates, _ = order("r", "rate (reversed)")
        self.assertEqual(rates, sorted(rates))
        _, names = order("n", "name ")
        self.assertEqual(names, sorted(names))

        # The EKF killed: LOST within the bound, its estimate stale, the controller degraded.
        ekf = self.set.procs["fcs_ekf_node"]
        ekf.send_signal(signal.SIGKILL)
        t0 = time.monotonic()
        ekf.wait(timeout=10)
        screen_when(tmux, "the EKF LOST", lambda t: parse_screen(t)[1]["fcs_ekf_node"][0] == "LOST", 5)
        lost_after_s = time.monotonic() - t0
        self.assertLessEqual(lost_after_s, LOST_BOUND_S, tmux.capture("main"))
        text = screen_when(tmux, "fcs/estimate stale", lambda t: parse_screen(t)[0]["fcs/estimate"][-1] == "stale", 5)
        self.assertEqual(parse_screen(text)[0]["fcs/estimate"][1], 0.0, text)
        text = screen_when(tmux, "the controller DEGRADED_RAW",
                           lambda t: parse_screen(t)[1]["fcs_controller_node"][1] == "DEGRADED_RAW", 5)
        topics, nodes = parse_screen(text)
        after_kill = "\n".join(line.rstrip() for line in text.rstrip().splitlines())
        self.assertEqual(sorted(nodes), NODE_NAMES, text)
        for n, (s, _) in nodes.items():
            if n not in ("fcs_ekf_node", "fcs_controller_node"):
                self.assertEqual(s, "RUNNING", f"{n}\n{text}")
        self.assertEqual(topics["fcs/sensors/measured"][-1], "live", text)

        # q quits, exit 0; so do the other two.
        for w in ("main", "vt100", "nocolor"):
            tmux.keys(w, "q")
        for w in ("main", "vt100", "nocolor"):
            wait_for(f"{w}: fcs_top exit=0", lambda: "fcs_top exit=0" in tmux.capture(w), 10)
        print(f"\nfcs_top showed the EKF LOST {lost_after_s:.2f} s after its SIGKILL (bound {LOST_BOUND_S} s)\n"
              f"the screen of the running set:\n{snapshot}\nand once the EKF is lost:\n{after_kill}", flush=True)


class Plain(TopTest):
    def wait_running(self):
        def running():
            lines = parse_plain(self.run_top("--once").stdout)
            states = {x["node"]: x["state"] for x in lines if "node" in x}
            return lines if sorted(states) == NODE_NAMES and set(states.values()) == {"RUNNING"} else None
        return wait_for("every node RUNNING in fcs_top --once", running, 60, poll_s=0.5)

    def test_once_prints_one_snapshot_of_every_topic_and_node(self):
        self.wait_running()
        r = self.run_top("--once")
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = parse_plain(r.stdout)
        self.assertEqual(len(lines), len(r.stdout.splitlines()), "nothing but key=value lines")
        topics = {x["topic"]: (int(x["pubs"]), float(x["rate_hz"]), int(x["gaps"]), x["age_ms"], x["bytes_per_s"],
                               x["state"]) for x in lines if "topic" in x}
        nodes = {x["node"]: x for x in lines if "node" in x}
        self.assertEqual(len(topics) + len(nodes), len(lines))
        self.assertEqual(sorted(topics), sorted([*TOPICS_200HZ, "fcs/health", "fcs/noise/faults"]))
        self.assertRates(topics, r.stdout)
        self.assertEqual(sorted(nodes), NODE_NAMES)
        self.assertEqual({x["state"] for x in nodes.values()}, {"RUNNING"}, r.stdout)
        self.assertEqual(nodes["fcs_controller_node"]["mode"], "NOMINAL")
        for t in TOPICS_200HZ:  # a sample of a few hundred bytes, 200 of them a second
            self.assertGreater(float(topics[t][4]), 0.75 * 200 * 50, f"{t}: {r.stdout}")
        self.assertEqual(len({x["t_s"] for x in lines}), 1, "one snapshot")
        self.assertGreaterEqual(float(lines[0]["t_s"]), 1.0, "after the 1 s window")

    def test_without_once_a_snapshot_comes_every_interval(self):
        self.wait_running()
        r = self.run_top("--interval", "0.5", "--duration", "2.2")
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = parse_plain(r.stdout)
        times = list(dict.fromkeys(float(x["t_s"]) for x in lines))  # in the order printed
        # at 0.5, 1.0, 1.5 and 2.0 s, and at the end of --duration
        self.assertEqual(len(times), 5, r.stdout)
        self.assertEqual(times, sorted(times), r.stdout)
        self.assertGreaterEqual(times[-1], 2.2, r.stdout)
        for t in times:
            self.assertEqual(len([x for x in lines if float(x["t_s"]) == t]), 10 + len(NODE_NAMES), r.stdout)


class Usage(unittest.TestCase):
    def test_bad_options_exit_2_naming_the_option(self):
        top = str(Path(ARGS.bin_dir) / "fcs_top")
        for args, words in ((["--interval", "0"], "--interval"), (["--sort", "speed"], "--sort"),
                            (["--vehicle", "*"], "fcs_top shows one vehicle's set")):
            r = subprocess.run([top, *args], capture_output=True, text=True, timeout=30)
            self.assertEqual(r.returncode, 2, f"{args}: {r.stderr}")
            self.assertIn(words, r.stderr, args)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin-dir", required=True)
    ARGS, rest = ap.parse_known_args()
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
