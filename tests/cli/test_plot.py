#!/usr/bin/env python3
"""launch_scripts/plot.sh draws the paper's four figures from an fcs_sim run,
and refuses a directory that holds no run (exit 2, naming what is missing)."""
import argparse
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
ARGS = None
FIGURES = ("attitude_tracking", "ekf_estimates", "beta_error", "surfaces")


def has_matplotlib():
    return subprocess.run(["/usr/bin/python3", "-c", "import matplotlib"], capture_output=True).returncode == 0


@unittest.skipUnless(has_matplotlib(), "python3-matplotlib is not installed (launch_scripts/install_deps.sh installs it)")
class Plot(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="fcs_plot_"))
        subprocess.run([ARGS.fcs_sim, "run", "--ekf", "both", "--duration", "6", "--out", str(cls.tmp / "run")],
                       check=True, stdout=subprocess.DEVNULL, timeout=120)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_every_figure_is_drawn(self):
        r = subprocess.run([str(REPO / "launch_scripts" / "plot.sh"), str(self.tmp / "run")], capture_output=True,
                           text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in FIGURES:
            png = self.tmp / "run" / "plots" / f"{name}.png"
            self.assertTrue(png.is_file(), png)
            self.assertEqual(png.read_bytes()[:8], b"\x89PNG\r\n\x1a\n", png)
            self.assertGreater(png.stat().st_size, 20000, f"{png} looks empty")

    def test_a_directory_without_a_run_is_refused(self):
        empty = self.tmp / "empty"
        empty.mkdir()
        r = subprocess.run([str(REPO / "launch_scripts" / "plot.sh"), str(empty)], capture_output=True, text=True,
                           timeout=60)
        self.assertEqual(r.returncode, 2)
        self.assertIn("trace_ekf_in.csv", r.stderr)

    def test_a_file_that_is_not_a_trace_is_refused(self):
        bad = self.tmp / "bad"
        bad.mkdir()
        for n in ("trace_ekf_in.csv", "trace_ekf_out.csv"):
            (bad / n).write_text("a,b\n1,2\n")
        r = subprocess.run([str(REPO / "launch_scripts" / "plot.sh"), str(bad)], capture_output=True, text=True,
                           timeout=60)
        self.assertEqual(r.returncode, 2)
        self.assertIn("not an fcs_sim trace", r.stderr)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--fcs-sim", required=True)
    ARGS, rest = parser.parse_known_args()
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
