#!/usr/bin/python3
"""make_report.py's study table names every key a study run's effective case file changes, not
only its --set list: a run made by a binary with other defaults (session 11's pressure-gauge
studies) must not read as the tier's settings."""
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


if __name__ == "__main__":
    unittest.main()
