#!/usr/bin/python3
"""window_metrics.py: on a synthetic tank-treading series it returns the mean inclination (sign
flipped for a counter-clockwise membrane, as the paper frame) and the membrane period from the
unwrapped phi_Mem; a window the run does not cover, or a bad argument, exits non-zero naming it."""
import csv
import math
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(os.path.dirname(HERE), "window_metrics.py")


def wrap_half_pi(x):
    """Into (-pi/2, pi/2], as rbc-run writes phi_Mem."""
    return -((-x + math.pi / 2) % math.pi - math.pi / 2)


def write_run(folder, phi_la, period, sense, end=100.0):
    os.makedirs(folder)
    with open(os.path.join(folder, "angles.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t_s", "gamma_t", "phi_LA_rad", "phi_Mem_rad"])
        for g in np.arange(0.0, end, 0.04):
            w.writerow([g * 1e-3, g, phi_la + 0.01 * math.sin(g), wrap_half_pi(sense * 2 * math.pi * g / period)])


class WindowMetrics(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def call(self, *args):
        return subprocess.run([sys.executable, SCRIPT] + list(args), capture_output=True, text=True)

    def test_inclination_and_period_in_the_paper_frame(self):
        ccw, cw = os.path.join(self.tmp.name, "ccw"), os.path.join(self.tmp.name, "cw")
        write_run(ccw, -0.3, 62.0, +1)
        write_run(cw, 0.3, 66.0, -1)
        out = os.path.join(self.tmp.name, "t.csv")
        r = self.call("--from", "30", "--to", "80", "--csv", out, "ccw=" + ccw, "cw=" + cw)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(out) as f:
            rows = {row["run"]: row for row in csv.DictReader(f)}
        for label, period in (("ccw", 62.0), ("cw", 66.0)):
            self.assertAlmostEqual(float(rows[label]["Phi_LA_over_pi_paper_frame"]), 0.3 / math.pi, delta=0.002)
            self.assertAlmostEqual(float(rows[label]["gammaT_Mem"]), period, delta=0.01 * period)
        self.assertIn("| ccw |", r.stdout)

    def test_refusals_name_the_problem(self):
        short = os.path.join(self.tmp.name, "short")
        write_run(short, 0.3, 62.0, -1, end=50.0)
        r = self.call("--to", "80", "s=" + short)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("of the window [30, 80]", r.stderr)
        r = self.call("s=" + os.path.join(self.tmp.name, "missing"))
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("missing: no angles.csv there", r.stderr)
        r = self.call(short)
        self.assertIn("is not LABEL=RUN_DIR", r.stderr)
        r = self.call("--from", "50", "--to", "40", "s=" + short)
        self.assertIn("need 0 <= --from < --to", r.stderr)


if __name__ == "__main__":
    unittest.main()
