#!/usr/bin/python3
"""figure_verdicts.py's no_intermittency check on hand-written mode censuses: it passes only if
every run has a census and none alternates (two or more switches between T and B); it names the
runs that do, lists those with a single switch, and fails on a run without a census. And the trend
check on hand-written summaries: strict monotony in the stated direction over the cases of the
stated class, a null quantity failing it. A run or bisection made with settings other than the
tier's (repro_common.settings_mismatch) is not judged."""
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import repro_common as rc  # noqa: E402
from figure_verdicts import Figure  # noqa: E402

CHECK = {"id": "test.no_intermittency", "figure": "fig5", "kind": "no_intermittency", "ref": "motion.no_intermittency",
         "cases": ["alpha1_ca1", "alpha1_ca0.7"], "bisection_runs": True, "tiers": ["full"]}


class NoIntermittency(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = self.tmp.name
        self.fig = Figure(self.root, "full", "fig5")
        self.bisection_run = os.path.join(rc.figure_dir(self.root, "full", "fig5"), "runs", "ca1_alpha1.2")
        rc.write_json_atomically(os.path.join(rc.figure_dir(self.root, "full", "fig5"), "bisection_ca1.json"),
                                 {"ca_b": 1.0, "runs": [{"alpha": 1.2, "run_dir": self.bisection_run}]})

    def tearDown(self):
        self.tmp.cleanup()

    def census(self, run_dir, modes, determined=True):
        os.makedirs(run_dir, exist_ok=True)
        letters = [c for c in modes if c != "m"]
        rc.write_json_atomically(os.path.join(run_dir, "motion_segments.json"),
                                 {"determined": determined, "modes": modes, "reason": "test",
                                  "both_modes": determined and "T" in modes and "B" in modes,
                                  "mode_switches": sum(a != b for a, b in zip(letters, letters[1:]))})

    def judge(self):
        return self.fig.judge(CHECK)

    def test_single_mode_runs_pass(self):
        self.census(rc.run_dir(self.root, "full", "alpha1_ca1"), "BBBB")
        self.census(rc.run_dir(self.root, "full", "alpha1_ca0.7"), "TTTT")
        self.census(self.bisection_run, "TmTT")
        v = self.judge()
        self.assertEqual(v["status"], "pass", v)
        self.assertEqual(v["ours"], "none of 3 runs")

    def test_alternating_runs_fail_and_are_named(self):
        self.census(rc.run_dir(self.root, "full", "alpha1_ca1"), "BBBB")
        self.census(rc.run_dir(self.root, "full", "alpha1_ca0.7"), "TBTTT")
        self.census(self.bisection_run, "BBmBTmB")
        v = self.judge()
        self.assertEqual(v["status"], "fail", v)
        self.assertEqual(v["ours"], ["alpha1_ca0.7: TBTTT", "ca1_alpha1.2: BBmBTmB"])

    def test_a_single_switch_is_listed_but_does_not_fail(self):
        self.census(rc.run_dir(self.root, "full", "alpha1_ca1"), "BBBB")
        self.census(rc.run_dir(self.root, "full", "alpha1_ca0.7"), "TBBBB")  # one start-up tumble
        self.census(self.bisection_run, "TTmTB")
        v = self.judge()
        self.assertEqual(v["status"], "pass", v)
        self.assertIn("one switch in 2 (alpha1_ca0.7: TBBBB; ca1_alpha1.2: TTmTB)", v["detail"])

    def test_a_stale_run_or_bisection_fails_the_check(self):
        self.census(rc.run_dir(self.root, "full", "alpha1_ca1"), "BBBB")
        self.census(rc.run_dir(self.root, "full", "alpha1_ca0.7"), "TTTT")
        self.census(self.bisection_run, "TmTT")
        self.assertEqual(self.judge()["status"], "pass")
        sets = rc.run_settings(rc.load_manifest(), "full", "alpha1_ca1",
                               {"ca_b": 1.0, "alpha": 1.2, "end_gamma_t": 300})[0]
        meta = {"physical": {"Ca_B": 1.0, "alpha": 1.2}, "set": dict(sets, shifting_beta=0.1)}
        rc.write_json_atomically(os.path.join(self.bisection_run, "repro_case.json"), meta)
        v = self.judge()
        self.assertEqual(v["status"], "fail", v)
        self.assertIn("stale bisection at Ca_B = 1, not judged: run ca1_alpha1.2", v["detail"])
        bisection, why = self.fig.bisection(os.path.join(rc.figure_dir(self.root, "full", "fig5"), "bisection_ca1.json"))
        self.assertIsNone(bisection)
        meta["set"] = sets  # the tier's settings: judged again
        rc.write_json_atomically(os.path.join(self.bisection_run, "repro_case.json"), meta)
        self.assertEqual(self.judge()["status"], "pass")

    def test_a_missing_census_fails_and_an_undetermined_one_is_listed(self):
        self.census(rc.run_dir(self.root, "full", "alpha1_ca1"), "T", determined=False)
        self.census(self.bisection_run, "BBBB")
        v = self.judge()
        self.assertEqual(v["status"], "fail", v)
        self.assertIn("no motion_segments.json for alpha1_ca0.7", v["detail"])
        self.assertIn("undetermined for 1: alpha1_ca1", v["detail"])


TREND = {"id": "test.trend", "figure": "fig3", "kind": "trend", "ref": "motion.alpha1.deformation_decreases_with_Ca_B",
         "cases": ["alpha1_ca0.05", "alpha1_ca0.5", "alpha1_ca0.95", "alpha1_ca1"], "tiers": ["full"],
         "quantity": "taylor_deformation.range", "among": "tumbling", "direction": "increasing_with_Ca_B"}


class Trend(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = self.tmp.name
        self.fig = Figure(self.root, "full", "fig3")

    def tearDown(self):
        self.tmp.cleanup()

    def run_with(self, case, ca_b, motion, deformation_range):
        d = rc.run_dir(self.root, "full", case)
        os.makedirs(d, exist_ok=True)
        rc.write_json_atomically(os.path.join(d, "summary.json"), {
            "motion": motion, "taylor_deformation": None if deformation_range is None else {"range": deformation_range}})
        rc.write_json_atomically(os.path.join(d, "repro_case.json"), {
            "physical": {"Ca_B": ca_b}, "set": rc.run_settings(rc.load_manifest(), "full", case)[0]})

    def judge(self, **change):
        return self.fig.judge(dict(TREND, **change))

    def test_rising_with_Ca_B_passes_only_the_increasing_direction(self):
        self.run_with("alpha1_ca0.05", 0.05, "tumbling", 0.01)
        self.run_with("alpha1_ca0.5", 0.5, "tumbling", 0.05)
        self.run_with("alpha1_ca0.95", 0.95, "tumbling", 0.09)
        self.run_with("alpha1_ca1", 1.0, "rotational-oscillation", 0.0)  # another class: left out
        v = self.judge()
        self.assertEqual(v["status"], "pass", v)
        self.assertIn("3 cases classified tumbling", v["detail"])
        self.assertEqual(self.judge(direction="decreasing_with_Ca_B")["status"], "fail")
        self.assertEqual(self.judge(direction="sideways")["status"], "fail")
        self.assertEqual(self.judge(among="any")["status"], "fail")  # the oscillating case's 0.0 breaks the rise
        self.assertIn("4 cases in all", self.judge(among="any")["detail"])

    def test_a_non_monotonic_or_null_series_fails(self):
        self.run_with("alpha1_ca0.05", 0.05, "tumbling", 0.01)
        self.run_with("alpha1_ca0.5", 0.5, "tumbling", 0.10)
        self.run_with("alpha1_ca0.95", 0.95, "tumbling", 0.09)
        self.run_with("alpha1_ca1", 1.0, "tumbling", None)
        self.assertEqual(self.judge(cases=TREND["cases"][:3])["status"], "fail")
        self.run_with("alpha1_ca0.5", 0.5, "tumbling", 0.05)
        self.assertEqual(self.judge(cases=TREND["cases"][:3])["status"], "pass")
        v = self.judge()
        self.assertEqual(v["status"], "fail", v)
        self.assertIn("null", v["detail"])

    def test_a_run_made_with_other_settings_than_the_tiers_is_not_judged(self):
        for case, ca_b, d in (("alpha1_ca0.05", 0.05, 0.01), ("alpha1_ca0.5", 0.5, 0.05), ("alpha1_ca0.95", 0.95, 0.09)):
            self.run_with(case, ca_b, "tumbling", d)
        self.assertEqual(self.judge(cases=TREND["cases"][:3])["status"], "pass")
        # The same run as the tier made it before its model settings changed (no shifting_beta in its --set list).
        meta_path = os.path.join(rc.run_dir(self.root, "full", "alpha1_ca0.5"), "repro_case.json")
        meta = rc.read_json(meta_path)
        del meta["set"]["shifting_beta"]
        rc.write_json_atomically(meta_path, meta)
        v = self.judge(cases=TREND["cases"][:3])
        self.assertEqual(v["status"], "fail", v)
        self.assertIn("stale run of alpha1_ca0.5, not judged", v["detail"])
        self.assertIn("shifting_beta = unset (rbc-run's default when it ran), the tier's 0", v["detail"])
        self.assertEqual(self.fig.summary("alpha1_ca0.5")[0], None)
        row = [r for r in Figure(self.root, "full", "fig4").table() if r["case"] == "alpha1_ca0.5"][0]
        self.assertEqual(row["motion"], "stale: other settings than the tier's")
        self.assertIsNone(row["gammaT_Mem"])


if __name__ == "__main__":
    unittest.main()
