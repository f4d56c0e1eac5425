#!/usr/bin/python3
"""bisect_transition.py with stand-in executables (a fake rbc-run that records its --set values and a
fake rbc-analyze that classes a run as tumbling above a threshold alpha): the bracket comes from the
transition lines, halves towards the threshold, an undetermined run stops it with the reason, and
a second bisection reuses the finished runs whose settings match (and only those), adding only the
mode census to a reused run that lacks one."""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(os.path.dirname(HERE), "bisect_transition.py")
sys.path.insert(0, os.path.dirname(HERE))
import repro_common as rc  # noqa: E402
sys.path.insert(0, HERE)
import fake_executables  # noqa: E402


class BisectTransition(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root, self.bin = fake_executables.fake_tree(self.tmp.name, "alpha1_ca1")
        lines = os.path.join(rc.figure_dir(self.root, "full", "fig5"), "lines", "transition_lines.csv")
        os.makedirs(os.path.dirname(lines))
        with open(lines, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["Ca_B", "alpha_F1.17", "alpha_F1.33"])
            w.writerows([[0.05, 0.04, 0.05], [5.0, 0.4, 0.5]])  # alpha(0.5) = 0.22 and 0.275 (log-linear)

    def tearDown(self):
        self.tmp.cleanup()

    def bisect(self, threshold, undetermined_above=1e9, extra=()):
        env = dict(os.environ, FAKE_THRESHOLD=str(threshold), FAKE_UNDETERMINED=str(undetermined_above))
        r = subprocess.run([sys.executable, SCRIPT, "--root", self.root, "--bin-dir", self.bin, "--tier", "full",
                            "--ca-b", "0.5"] + list(extra), capture_output=True, text=True, env=env)
        result = rc.read_json(os.path.join(rc.figure_dir(self.root, "full", "fig5"), "bisection_ca0.5.json"))
        return r, result

    def calls(self):
        return fake_executables.calls(rc.figure_dir(self.root, "full", "fig5"))

    def test_bracket_halves_towards_the_threshold_and_runs_to_the_manifest_end(self):
        r, result = self.bisect(threshold=0.3)
        self.assertEqual(r.returncode, 0, r.stderr)
        lo, hi = result["start_bracket"]
        self.assertAlmostEqual(lo, 0.5 * 0.22, places=9)
        self.assertAlmostEqual(hi, 2.0 * 0.275, places=9)
        lo_end, hi_end = result["final_bracket"]
        self.assertLessEqual(lo_end, 0.3)
        self.assertGreater(hi_end, 0.3)
        self.assertAlmostEqual(hi_end - lo_end, (hi - lo) / 8, places=12)
        self.assertEqual(len(result["runs"]), 5)
        self.assertFalse(any(run["reused_earlier_run"] for run in result["runs"]))
        end = rc.load_manifest()["figures"]["fig5"]["bisection"]["end_gamma_t"]
        sets = rc.read_json(os.path.join(result["runs"][0]["run_dir"], "fake_sets.json"))
        self.assertEqual(float(sets["end_gamma_t"]), end)

    def test_second_bisection_reuses_matching_runs_only(self):
        self.assertEqual(self.bisect(threshold=0.3)[0].returncode, 0)
        self.assertEqual(len(self.calls()), 5)
        r, result = self.bisect(threshold=0.3)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(len(self.calls()), 5)  # nothing run again
        self.assertTrue(all(run["reused_earlier_run"] for run in result["runs"]))
        # A different end time is a different run: nothing is reused.
        r, result = self.bisect(threshold=0.3, extra=["--set", "end_gamma_t=20"])
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(len(self.calls()), 10)
        self.assertFalse(any(run["reused_earlier_run"] for run in result["runs"]))

    def test_reused_run_without_a_census_gets_only_the_census(self):
        # A run analysed before the mode census existed (e.g. restored from the archive).
        self.assertEqual(self.bisect(threshold=0.3)[0].returncode, 0)
        runs = rc.read_json(os.path.join(rc.figure_dir(self.root, "full", "fig5"), "bisection_ca0.5.json"))["runs"]
        for run in runs:
            os.remove(os.path.join(run["run_dir"], "motion_segments.json"))
            rc.write_json_atomically(os.path.join(run["run_dir"], "summary.json"), {"motion": rc.read_json(
                os.path.join(run["run_dir"], "summary.json"))["motion"], "archived_summary": True})
        r, result = self.bisect(threshold=0.3)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(len(self.calls()), 5)  # nothing run again
        for run in result["runs"]:
            census = rc.read_json(os.path.join(run["run_dir"], "motion_segments.json"))
            self.assertTrue(census["census_only"])
            self.assertTrue(rc.read_json(os.path.join(run["run_dir"], "summary.json"))["archived_summary"])

    def test_undetermined_run_stops_with_the_reason(self):
        r, result = self.bisect(threshold=0.3, undetermined_above=0.32)
        self.assertEqual(r.returncode, 1)
        self.assertIsNone(result["alpha_transition"])
        self.assertIn("undetermined", result["reason"])

    def test_bracket_ends_on_one_side_is_reported(self):
        r, result = self.bisect(threshold=10.0)
        self.assertEqual(r.returncode, 1)
        self.assertIn("bracket ends not on both sides", result["reason"])
        self.assertEqual(len(result["runs"]), 2)


class RunSettings(unittest.TestCase):
    def test_explicit_end_wins_over_the_tiers_end(self):
        m = rc.load_manifest()
        self.assertEqual(m["cases"]["alpha1_ca0.5"]["full"]["end_gamma_t"], 300)
        self.assertEqual(rc.run_settings(m, "full", "alpha1_ca0.5")[0]["end_gamma_t"], 300)
        self.assertEqual(rc.run_settings(m, "full", "alpha1_ca0.5", {"end_gamma_t": 2.0})[0]["end_gamma_t"], 2.0)

    def test_the_tiers_model_settings_go_to_every_run_unless_set_explicitly(self):
        m = rc.load_manifest()
        self.assertEqual(m["tiers"]["full"]["set"], {"shifting_beta": 0, "packing_shifting_beta": 0.1})
        for case in ("alpha1_ca0.5", "uniform_theta0_0_ca5", "particles_x4_ca1"):
            sets = rc.run_settings(m, "full", case)[0]
            self.assertEqual((sets["shifting_beta"], sets["packing_shifting_beta"]), (0, 0.1))
        self.assertEqual(rc.run_settings(m, "full", "alpha1_ca0.5", {"shifting_beta": 0.1})[0]["shifting_beta"], 0.1)
        self.assertEqual(rc.run_settings(m, "quick", "alpha1_ca0.5")[0]["shifting_beta"], 0)
        # A case file that sets a key the tier sets would be overridden without a word: refused.
        m["tiers"]["full"]["set"] = {"alpha": 2.0}
        with self.assertRaisesRegex(ValueError, "alpha1_ca0.5 sets 'alpha'"):
            rc.run_settings(m, "full", "alpha1_ca0.5")

    def test_a_tiers_own_spacing_replaces_the_scaled_one_and_rescales_the_springs(self):
        m = rc.load_manifest()
        # Fig. 8's x1.8 in the quick tier: 2 x 0.2985 um does not fit the 20 um channel a whole
        # number of times, so the manifest gives 20 um / 34.
        sets, n, phys = rc.run_settings(m, "quick", "particles_x1.8_ca5")
        self.assertAlmostEqual(sets["d0_m"], 20e-6 / 34, delta=1e-20)
        self.assertEqual(n, 33)  # round(48 * 0.4 / 0.588)
        self.assertAlmostEqual(sets["ca_b"], 5.0 * 48 / 33)
        self.assertAlmostEqual(sets["kl_over_kb"], 10.0 * (48 / 33) ** 2)
        self.assertAlmostEqual(phys["particles_factor"], (0.8e-6 / (20e-6 / 34)) ** 2)  # against the tier's x1
        self.assertEqual(rc.particles_needed(m, "quick", ["particles_x1.8_ca5"]), [33])
        # Without the tier's own d0_m: the case's spacing times the tier's scale.
        sets, n, phys = rc.run_settings(m, "full", "particles_x1.8_ca5")
        self.assertAlmostEqual(sets["d0_m"], 20e-6 / 67, delta=1e-20)
        self.assertEqual(n, 64)
        self.assertAlmostEqual(phys["particles_factor"], (67 / 50) ** 2)
        # An explicit --set d0_m is the case's spacing, scaled by the tier as for any case.
        sets, n, _ = rc.run_settings(m, "quick", "particles_x1.8_ca5", {"d0_m": 2e-7})
        self.assertAlmostEqual(sets["d0_m"], 4e-7, delta=1e-20)
        self.assertEqual(n, 48)
        sets, n, _ = rc.run_settings(m, "quick", "alpha1_ca5")
        self.assertAlmostEqual(sets["d0_m"], 0.8e-6, delta=1e-20)
        self.assertEqual(n, 24)


if __name__ == "__main__":
    unittest.main()
