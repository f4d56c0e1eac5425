#!/usr/bin/python3
"""la_spectrum.py: a phi_LA swinging at T_Mem/2 puts nearly all its power in the band, an
aperiodic wander almost none; tumbling runs are skipped; a missing file exits 2 naming it."""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(os.path.dirname(HERE), "la_spectrum.py")


def write_run(folder, phi_of_gamma_t, motion="rotational-oscillation", period=60.0):
    os.makedirs(folder)
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump({"motion": motion, "gammaT_Mem": period}, f)
    with open(os.path.join(folder, "angles.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t_s", "gamma_t", "phi_LA_rad", "phi_Mem_rad"])
        for g in np.arange(0.0, 300.0, 0.4):
            w.writerow([g * 1e-3, g, phi_of_gamma_t(g), 0.0])


class LaSpectrum(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def rows(self, *runs):
        r = subprocess.run([sys.executable, SCRIPT] + list(runs), capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        return {line.split("|")[1].strip(): [c.strip() for c in line.split("|")[2:-1]]
                for line in r.stdout.splitlines()[2:] if line}

    def test_oscillation_and_wander_are_told_apart(self):
        osc = os.path.join(self.tmp.name, "osc")
        write_run(osc, lambda g: 0.05 * math.pi * math.sin(2 * math.pi * g / 30.0))  # T_Mem/2 = 30
        rng = np.random.default_rng(1)
        walk = np.cumsum(rng.normal(0, 0.002, 750))
        wander = os.path.join(self.tmp.name, "wander")
        write_run(wander, lambda g: walk[int(round(g / 0.4))])
        tumble = os.path.join(self.tmp.name, "tumble")
        write_run(tumble, lambda g: g, motion="tumbling")
        rows = self.rows(osc, wander, tumble)
        self.assertGreater(float(rows["osc"][3]), 0.95)
        self.assertAlmostEqual(float(rows["osc"][4]), 30.0, delta=30.0 ** 2 / 260)  # one frequency bin of the 260 gamma_t window
        self.assertLess(float(rows["wander"][3]), 0.1)
        self.assertNotIn("tumble", rows)

    def test_missing_file_names_it(self):
        r = subprocess.run([sys.executable, SCRIPT, os.path.join(self.tmp.name, "nowhere")], capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("nowhere", r.stderr)
        self.assertEqual(r.stdout, "")


if __name__ == "__main__":
    unittest.main()
