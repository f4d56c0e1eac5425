#!/usr/bin/python3
"""make_report.py's study table names every key a study run's effective case file changes, not
only its --set list: a run made by a binary with other defaults (session 11's pressure-gauge
studies) must not read as the tier's settings. A run in progress is reported with how far it got."""
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import make_report  # noqa: E402


def write_case(folder, text):
    os.makedirs(folder)
    with open(os.path.join(folder, "case.toml"), "w") as f:
        f.write(text)
    return folder


class CaseFileChanges(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def test_names_changed_and_new_keys_but_not_the_set_list(self):
        tier = write_case(os.path.join(self.tmp.name, "tier"),
                          '# effective case\nca_b = 5\nalpha = 1\nend_gamma_t = 200\nstabiliser_tau_over_dt = 0.004\n')
        study = write_case(os.path.join(self.tmp.name, "study"),
                           'ca_b = 5\nalpha = 1\nend_gamma_t = 80\npressure_gauge_compressibility = 1e-08\n'
                           'pressure_gradient = "difference"\n')
        changes = make_report.case_file_changes(make_report.effective_case(study), make_report.effective_case(tier),
                                                {"end_gamma_t": 80.0})
        self.assertEqual(changes, ["pressure_gauge_compressibility = 1e-08 (not in the tier run's case.toml)",
                                   "pressure_gradient = difference (not in the tier run's case.toml)"])

    def test_a_changed_value_and_no_case_file(self):
        tier = write_case(os.path.join(self.tmp.name, "tier"), "ca_b = 5\nshifting_beta = 0.1\n")
        study = write_case(os.path.join(self.tmp.name, "study"), "ca_b = 5\nshifting_beta = 0.0\n")
        self.assertEqual(make_report.case_file_changes(make_report.effective_case(study),
                                                       make_report.effective_case(tier), {}),
                         ["shifting_beta = 0"])
        self.assertEqual(make_report.effective_case(os.path.join(self.tmp.name, "none")), {})


class Progress(unittest.TestCase):
    def test_a_run_in_progress_reports_its_last_whole_row_and_end(self):
        with tempfile.TemporaryDirectory() as tmp:
            run = os.path.join(tmp, "run")
            os.makedirs(run)
            self.assertIsNone(make_report.progress_of(run))
            with open(os.path.join(run, "angles.csv"), "w") as f:
                f.write("t_s,gamma_t,phi_LA_rad\n0.1,100.5,0.2\n0.2,201.25,0.3\n0.3,30")  # last row half-written
            open(os.path.join(run, "checkpoint.bin"), "w").close()
            self.assertIsNone(make_report.progress_of(run))  # no run_case.py record: not a run in progress
            with open(os.path.join(run, "repro_case.partial.json"), "w") as f:
                f.write('{"set": {"end_gamma_t": 300}}')
            self.assertRegex(make_report.progress_of(run), r"^gamma_t 201.2 of 300 \(checkpoint of 20")
            with open(os.path.join(run, "repro_case.partial.json"), "w") as f:  # the end from the case file
                f.write('{"case": "uniform_theta0_0_ca0.5", "set": {"d0_m": 4e-07}}')
            self.assertRegex(make_report.progress_of(run), r"^gamma_t 201.2 of 200.0 \(checkpoint of 20")


if __name__ == "__main__":
    unittest.main()
