#!/usr/bin/python3
"""archive_runs.py: save keeps the report's inputs and a thinned angle series, restore never
replaces a run of the build tree, archived runs are not archived again, bad input exits 2."""
import csv
import json
import os
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(os.path.dirname(HERE), "archive_runs.py")
FIGURES = os.path.join(os.path.dirname(os.path.dirname(HERE)), "figures")
sys.path.insert(0, FIGURES)
sys.path.insert(0, os.path.join(FIGURES, "tests"))
import fake_executables  # noqa: E402
import repro_common as rc  # noqa: E402
COLUMNS = ["t_s", "gamma_t", "phi_LA_rad", "phi_Mem_rad", "area_m2", "perimeter_m", "stretch_energy_J_per_m",
           "inner_particles_outside", "inner_density_mean_deviation", "inner_density_max_deviation",
           "transmural_pressure_Pa", "dt_s"]


def write_run(root, case, rows=25, summary=None, commit="abc1234", folder=("runs",), columns=COLUMNS):
    d = os.path.join(root, "full", *folder, case)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(summary or {"motion": "tank-treading", "gammaT_Mem": 61.5}, f)
    with open(os.path.join(d, "repro_case.json"), "w") as f:
        meta = {"case": case, "tier": "full", "wall_time_s": 700.0}
        if commit:
            meta["commit"] = commit
        json.dump(meta, f)
    with open(os.path.join(d, "run.log"), "w") as f:
        f.write("done\n")
    with open(os.path.join(d, "case.toml"), "w") as f:
        f.write("ca_b = 0.5\n")
    with open(os.path.join(d, "angles.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for k in range(rows):
            w.writerow([k * 4e-5, k * 0.04] + [k] * (len(columns) - 2))
    return d


def run(*args):
    return subprocess.run([sys.executable, SCRIPT] + list(args), capture_output=True, text=True)


class ArchiveRuns(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = os.path.join(self.tmp.name, "build")
        self.archive = os.path.join(self.tmp.name, "archive")

    def tearDown(self):
        self.tmp.cleanup()

    def test_save_thins_and_records_provenance(self):
        write_run(self.root, "alpha1_ca5", rows=25)
        r = run("save", "--root", self.root, "--dest", self.archive, "--every", "10")
        self.assertEqual(r.returncode, 0, r.stderr)
        d = os.path.join(self.archive, "alpha1_ca5")
        self.assertEqual(sorted(os.listdir(d)), ["angles.csv", "case.toml", "repro_case.json", "run.log", "summary.json"])
        with open(os.path.join(d, "angles.csv")) as f:
            rows = list(csv.reader(f))
        self.assertEqual(rows[0][:4], ["t_s", "gamma_t", "phi_LA_rad", "phi_Mem_rad"])
        self.assertNotIn("stretch_energy_J_per_m", rows[0])
        # rows 0, 10, 20 and the last one (24)
        self.assertEqual([float(r[1]) for r in rows[1:]], [0.0, 0.4, 0.8, 0.96])
        meta = json.load(open(os.path.join(d, "repro_case.json")))
        self.assertEqual(meta["archived"]["commit"], "abc1234")
        self.assertEqual(meta["archived"]["angles_every_nth_row"], 10)

    def test_the_deformation_column_is_kept_where_the_run_wrote_it(self):
        write_run(self.root, "alpha1_ca5", rows=5)
        write_run(self.root, "alpha1_ca1", rows=5, columns=COLUMNS + ["taylor_deformation"])
        r = run("save", "--root", self.root, "--dest", self.archive, "--every", "2")
        self.assertEqual(r.returncode, 0, r.stderr)
        for case, kept in (("alpha1_ca5", False), ("alpha1_ca1", True)):
            with open(os.path.join(self.archive, case, "angles.csv")) as f:
                rows = list(csv.reader(f))
            self.assertEqual("taylor_deformation" in rows[0], kept, case)
            self.assertTrue(all(len(row) == len(rows[0]) for row in rows), case)

    def test_last_row_not_duplicated_and_commit_fallback(self):
        write_run(self.root, "alpha1_ca5", rows=21, commit=None)
        r = run("save", "--root", self.root, "--dest", self.archive, "--every", "10", "--commit", "def5678")
        self.assertEqual(r.returncode, 0, r.stderr)
        d = os.path.join(self.archive, "alpha1_ca5")
        with open(os.path.join(d, "angles.csv")) as f:
            rows = list(csv.reader(f))
        self.assertEqual([float(r[1]) for r in rows[1:]], [0.0, 0.4, 0.8])
        self.assertEqual(json.load(open(os.path.join(d, "repro_case.json")))["archived"]["commit"], "def5678")

    def test_restore_leaves_unfinished_run_folders_alone(self):
        write_run(self.root, "alpha1_ca5")
        self.assertEqual(run("save", "--root", self.root, "--dest", self.archive).returncode, 0)
        fresh_root = os.path.join(self.tmp.name, "fresh")
        in_progress = os.path.join(fresh_root, "full", "runs", "alpha1_ca5")
        os.makedirs(in_progress)
        with open(os.path.join(in_progress, "checkpoint.bin"), "w") as f:
            f.write("state")
        r = run("restore", "--root", fresh_root, "--dest", self.archive)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(os.listdir(in_progress), ["checkpoint.bin"])
        os.remove(os.path.join(in_progress, "checkpoint.bin"))  # an empty folder is filled
        self.assertEqual(run("restore", "--root", fresh_root, "--dest", self.archive).returncode, 0)
        self.assertIn("summary.json", os.listdir(in_progress))

    def test_failed_save_keeps_the_archived_result(self):
        d = write_run(self.root, "alpha1_ca5")
        self.assertEqual(run("save", "--root", self.root, "--dest", self.archive).returncode, 0)
        archived = os.path.join(self.archive, "alpha1_ca5")
        before = {n: open(os.path.join(archived, n)).read() for n in os.listdir(archived)}
        with open(os.path.join(d, "summary.json"), "w") as f:
            json.dump({"motion": "tumbling"}, f)
        os.remove(os.path.join(d, "angles.csv"))
        r = run("save", "--root", self.root, "--dest", self.archive)
        self.assertEqual(r.returncode, 2)
        self.assertIn("angles.csv", r.stderr)
        after = {n: open(os.path.join(archived, n)).read() for n in os.listdir(archived)}
        self.assertEqual(before, after)

    def test_restore_keeps_fresh_runs_and_archived_runs_are_not_saved_again(self):
        write_run(self.root, "alpha1_ca5")
        write_run(self.root, "alpha1_ca1")
        self.assertEqual(run("save", "--root", self.root, "--dest", self.archive).returncode, 0)
        fresh_root = os.path.join(self.tmp.name, "fresh")
        fresh = write_run(fresh_root, "alpha1_ca5", summary={"motion": "tumbling"})
        r = run("restore", "--root", fresh_root, "--dest", self.archive)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(json.load(open(os.path.join(fresh, "summary.json")))["motion"], "tumbling")
        restored = os.path.join(fresh_root, "full", "runs", "alpha1_ca1")
        self.assertIn("archived", json.load(open(os.path.join(restored, "repro_case.json"))))
        second = os.path.join(self.tmp.name, "second")
        r = run("save", "--root", fresh_root, "--dest", second)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(os.listdir(second), ["alpha1_ca5"])

    def test_bisection_runs_are_archived_beside_the_cases(self):
        write_run(self.root, "alpha1_ca5")
        fig5 = ("figures", "fig5", "runs")
        write_run(self.root, "ca0.5_alpha0.1375", folder=fig5)
        r = run("save", "--root", self.root, "--dest", self.archive)
        self.assertEqual(r.returncode, 0, r.stderr)
        archived = os.path.join(self.tmp.name, "fig5_runs", "ca0.5_alpha0.1375")
        self.assertIn("archived", json.load(open(os.path.join(archived, "repro_case.json"))))
        fresh_root = os.path.join(self.tmp.name, "fresh")
        r = run("restore", "--root", fresh_root, "--dest", self.archive)
        self.assertEqual(r.returncode, 0, r.stderr)
        restored = os.path.join(fresh_root, "full", *fig5, "ca0.5_alpha0.1375")
        self.assertIn("summary.json", os.listdir(restored))
        os.makedirs(os.path.join(self.tmp.name, "fig5_runs", "alpha1_ca5"))  # a case name is not a bisection run
        r = run("restore", "--root", os.path.join(self.tmp.name, "third"), "--dest", self.archive)
        self.assertEqual(r.returncode, 2)
        self.assertIn("fig5_runs/alpha1_ca5", r.stderr)

    def test_study_runs_are_archived_once_finished_without_a_summary(self):
        write_run(self.root, "alpha1_ca5")
        study = write_run(self.root, "uniform_ca0.5_courant0.5", folder=("studies",))
        os.remove(os.path.join(study, "summary.json"))  # study runs are read with window_metrics.py
        unfinished = write_run(self.root, "interrupted", folder=("studies",))
        os.remove(os.path.join(unfinished, "repro_case.json"))
        r = run("save", "--root", self.root, "--dest", self.archive)
        self.assertEqual(r.returncode, 0, r.stderr)
        studies = os.path.join(self.tmp.name, "studies")
        self.assertEqual(os.listdir(studies), ["uniform_ca0.5_courant0.5"])
        fresh_root = os.path.join(self.tmp.name, "fresh")
        os.makedirs(os.path.join(fresh_root, "full", "runs"))
        r = run("restore", "--root", fresh_root, "--dest", self.archive)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("angles.csv", os.listdir(os.path.join(fresh_root, "full", "studies", "uniform_ca0.5_courant0.5")))

    def run_case(self, root, bin_dir, case, interrupt=False):
        env = dict(os.environ, FAKE_INTERRUPT="1") if interrupt else None
        return subprocess.run([sys.executable, os.path.join(FIGURES, "run_case.py"), "--root", root, "--bin-dir",
                               bin_dir, "--tier", "full", "--case", case], capture_output=True, text=True, env=env)

    def test_a_run_in_progress_is_resumed_on_another_machine_with_its_time_counted(self):
        case = "alpha1_ca0.5"
        write_run(self.root, case, summary={"motion": "tumbling", "note": "an older finished run"})
        self.assertEqual(run("save", "--root", self.root, "--dest", self.archive).returncode, 0)
        # Machine 1: the run is interrupted after a checkpoint written 100 s after it started.
        first, bin1 = fake_executables.fake_tree(os.path.join(self.tmp.name, "machine1"), case)
        self.assertEqual(self.run_case(first, bin1, case, interrupt=True).returncode, 143)
        d = rc.run_dir(first, "full", case)
        started = rc.read_json(os.path.join(d, "repro_case.partial.json"))["attempt_started"]
        os.utime(os.path.join(d, "checkpoint.bin"), (started + 100, started + 100))
        for name, text in (("angles.csv", ",".join(COLUMNS) + "\n" + ",".join(["0"] * len(COLUMNS)) + "\n"), ("membrane_00000.vtp", "m"), ("fluid_00000.vtu", "f")):
            with open(os.path.join(d, name), "w") as f:
                f.write(text)
        r = run("save", "--root", first, "--dest", self.archive)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("in progress", r.stdout)
        kept = os.path.join(self.tmp.name, "archive_in_progress", case)
        self.assertEqual(sorted(os.listdir(kept)), ["angles.csv.gz", "checkpoint.bin", "in_progress.json",
                                                    "membrane_00000.vtp", "repro_case.partial.json"])
        # A git checkout gives every file the time of the checkout.
        for name in os.listdir(kept):
            os.utime(os.path.join(kept, name))
        # Machine 2: restore puts the run in progress back, not the older finished run, and resumes it.
        second, bin2 = fake_executables.fake_tree(os.path.join(self.tmp.name, "machine2"), case)
        r = run("restore", "--root", second, "--dest", self.archive)
        self.assertEqual(r.returncode, 0, r.stderr)
        d2 = rc.run_dir(second, "full", case)
        self.assertNotIn("summary.json", os.listdir(d2))
        self.assertNotIn("in_progress.json", os.listdir(d2))
        with open(os.path.join(d, "angles.csv")) as a1, open(os.path.join(d2, "angles.csv")) as a2:
            self.assertEqual(a1.read(), a2.read())  # the whole series, unpacked
        self.assertAlmostEqual(os.path.getmtime(os.path.join(d2, "checkpoint.bin")), started + 100, places=3)
        r = self.run_case(second, bin2, case)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("resuming the interrupted run", r.stdout)
        meta = rc.read_json(os.path.join(d2, "repro_case.json"))
        self.assertAlmostEqual(meta["resumed"]["earlier_wall_time_s_to_last_checkpoint"], 100, places=2)
        self.assertEqual(meta["resumed"]["attempts"], 2)
        # Once finished (and analysed) and saved, the copy in progress is dropped.
        with open(os.path.join(d2, "summary.json"), "w") as f:
            json.dump({"motion": "rotational-oscillation"}, f)
        r = run("save", "--root", second, "--dest", self.archive)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertFalse(os.path.exists(kept))
        self.assertEqual(json.load(open(os.path.join(self.archive, case, "summary.json")))["motion"],
                         "rotational-oscillation")

    def test_a_folder_with_only_a_checkpoint_is_not_saved_as_in_progress(self):
        d = write_run(self.root, "alpha1_ca5")
        os.remove(os.path.join(d, "summary.json"))
        open(os.path.join(d, "checkpoint.bin"), "w").close()  # a finished run's repro_case.json, no partial record
        r = run("save", "--root", self.root, "--dest", self.archive)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp.name, "archive_in_progress")))
        with open(os.path.join(d, "repro_case.continuing.json"), "w") as f:
            json.dump({"attempts": 1, "attempt_started": time.time()}, f)
        os.remove(os.path.join(d, "angles.csv"))
        r = run("save", "--root", self.root, "--dest", self.archive)
        self.assertEqual(r.returncode, 2)
        self.assertIn("no angles.csv", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp.name, "archive_in_progress", "alpha1_ca5")))

    def test_bad_input_names_the_value(self):
        r = run("save", "--root", os.path.join(self.tmp.name, "nowhere"), "--dest", self.archive)
        self.assertEqual(r.returncode, 2)
        self.assertIn("nowhere", r.stderr)
        r = run("save", "--root", self.root, "--tier", "medium")
        self.assertEqual(r.returncode, 2)
        self.assertIn("medium", r.stderr)
        r = run("restore", "--root", self.root, "--dest", os.path.join(self.tmp.name, "no_archive"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("no_archive", r.stderr)
        os.makedirs(os.path.join(self.archive, "not_a_case"))
        r = run("restore", "--root", self.root, "--dest", self.archive)
        self.assertEqual(r.returncode, 2)
        self.assertIn("not_a_case", r.stderr)
        d = write_run(self.root, "alpha1_ca5")
        with open(os.path.join(d, "angles.csv"), "w") as f:
            f.write("t_s,gamma_t\n0,0\n")
        r = run("save", "--root", self.root, "--dest", self.archive)
        self.assertEqual(r.returncode, 2)
        self.assertIn("phi_LA_rad", r.stderr)


if __name__ == "__main__":
    unittest.main()
