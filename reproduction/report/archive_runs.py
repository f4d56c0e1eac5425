#!/usr/bin/python3
"""Keep the small results of full-tier runs in the repository, so that a tier which takes
longer than one working session can be completed over several, and its report rebuilt.

  save    copies, for every case of the tier with a summary.json under ROOT/TIER/runs, the
          files the report reads (summary.json, motion_segments.json, repro_case.json), the effective case.toml,
          the run log, and angles.csv thinned to every --every-th row and to the columns the
          plots and the conservation checks use, into DEST/CASE/; and the same for every Fig. 5
          bisection run under ROOT/TIER/figures/fig5/runs, into fig5_runs/RUN/ beside DEST, and
          for every finished numerical-study run under ROOT/TIER/studies, into studies/RUN/. The
          run's provenance (the commit run_case.py recorded, else --commit; the time the run
          ended) is added to the archived repro_case.json.
          A run still in progress or interrupted (a checkpoint.bin and run_case.py's
          repro_case.partial.json or repro_case.continuing.json, no finished result) is saved
          whole enough to be resumed on another machine, into DEST_in_progress/NAME/ (and
          fig5_runs_in_progress, studies_in_progress): its checkpoint, its full angles.csv (gzipped;
          a resumed run must be analysed on the whole series), run.log, case.toml, run_case.py's
          records and the membrane series (membrane_*.vtp); not the fluid series, which is too
          large to keep (a resumed run's fluid.pvd then names fluid_*.vtu files that only the
          machine it started on had). in_progress.json records when the checkpoint was written,
          because a git checkout does not keep file times and run_case.py counts an interrupted
          attempt's time up to its checkpoint's. Once the run has finished and is saved, its
          in-progress copy is removed.
  restore copies the archive back into ROOT/TIER/runs/CASE/ (and fig5_runs into
          ROOT/TIER/figures/fig5/runs/RUN/, studies into ROOT/TIER/studies/RUN/) for every run
          whose folder is missing or empty, so
          nothing of the build tree (a finished run, one in progress, a checkpoint) is ever
          replaced by an archived result; restored repro_case.json files keep their "archived"
          record, which the report lists. bisect_transition.py reuses a restored bisection run
          whose settings match instead of running it again, so Fig. 5 too can be completed over
          several sessions. Saved runs in progress are restored first, with their checkpoint's
          time set back, so that calling the same ctest test or run_case.py resumes them; a
          finished archived run of the same name is then not restored over it.

Both write a complete folder under a temporary name and then rename it, so an interrupted
save or restore leaves the old result or the new one, never a mixture.

The thinned angles.csv is for plots only; rbc-analyze's results are the archived summary.json
(re-analysing a thinned series would give different periods). Exit status: 0 on success, 2 on
bad input (a missing root or archive, an unknown tier), naming the path or value.
"""
import argparse
import csv
import datetime
import gzip
import os
import re
import shutil
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "figures"))
import repro_common as rc  # noqa: E402

KEPT_COLUMNS = ["t_s", "gamma_t", "phi_LA_rad", "phi_Mem_rad", "area_m2", "perimeter_m",
                "inner_particles_outside", "inner_density_mean_deviation", "inner_density_max_deviation",
                "transmural_pressure_Pa"]
# Kept where the run wrote them (rbc-run added taylor_deformation on 2026-12-21).
OPTIONAL_COLUMNS = ["taylor_deformation"]
COPIED = ["summary.json", "motion_segments.json", "case.toml", "run.log"]
# What resuming a run needs, checkpoint first: the files after it only grow past what it records
# (rbc-run --restart truncates angles.csv back to the checkpoint's length).
IN_PROGRESS_COPIED = ["checkpoint.bin", "repro_case.partial.json", "repro_case.continuing.json", "repro_case.json",
                      "case.toml", "run.log", "angles.csv"]
GZIPPED = "angles.csv"  # a x4 run's full series is ~3 MB at gamma_t 300; gzip -9 makes it a third
IN_PROGRESS_RECORD = "in_progress.json"
MEMBRANE_FRAME = re.compile(r"^membrane_[0-9]+\.vtp$")


def fail(message):
    print("archive_runs.py: " + message, file=sys.stderr)
    sys.exit(2)


def thin_angles(src, dst, every):
    with open(src, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        fail("%s is empty" % src)
    header = rows[0]
    missing = [c for c in KEPT_COLUMNS if c not in header]
    if missing:
        fail("%s lacks the column(s) %s" % (src, ", ".join(missing)))
    columns = KEPT_COLUMNS + [c for c in OPTIONAL_COLUMNS if c in header]
    idx = [header.index(c) for c in columns]
    body = rows[1:]
    kept = body[::every]
    if body and kept[-1] is not body[-1]:
        kept.append(body[-1])  # the last record, so the plot ends where the run ended
    with open(dst, "w", newline="") as f:  # dst is inside the staged folder
        w = csv.writer(f)
        w.writerow(columns)
        for r in kept:
            w.writerow([r[i] for i in idx])


def replace_dir(staged, final):
    """Puts the complete folder `staged` at `final` (removing what was there), so an interrupted
    save or restore never leaves a mixture of old and new files under the final name."""
    if os.path.exists(final):
        old = final + ".old"
        shutil.rmtree(old, ignore_errors=True)
        os.replace(final, old)
        os.replace(staged, final)
        shutil.rmtree(old)
    else:
        os.replace(staged, final)


BISECTION_RUN = re.compile(r"^ca[0-9.e+-]+_alpha[0-9.e+-]+$")  # bisect_transition.py's run folder names
STUDY_RUN = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$")  # any plain folder name


def collections(a, m):
    """(what, build-tree folder, archive folder, accepts(name), file that marks a finished run) for
    the tier's case runs, its Fig. 5 bisection runs and its numerical-study runs (run_case.py
    --out ROOT/TIER/studies/NAME: finished once run_case.py wrote repro_case.json; they are read
    with window_metrics.py, not analysed)."""
    beside = os.path.dirname(os.path.abspath(a.dest))
    return [("case", os.path.join(rc.tier_dir(a.root, a.tier), "runs"), a.dest, lambda name: name in m["cases"],
             "summary.json"),
            ("Fig. 5 bisection run", os.path.join(rc.figure_dir(a.root, a.tier, "fig5"), "runs"),
             os.path.join(beside, "fig5_runs"), BISECTION_RUN.match, "summary.json"),
            ("study run", os.path.join(rc.tier_dir(a.root, a.tier), "studies"), os.path.join(beside, "studies"),
             STUDY_RUN.match, "repro_case.json")]


def save_run(a, src, dst):
    """Archives one finished run; False for a run that was itself restored from the archive."""
    meta = rc.read_json(os.path.join(src, "repro_case.json"))
    if meta is None:
        fail("%s has no readable repro_case.json" % src)
    if "archived" in meta:
        return False  # restored from the archive, not a run of this build
    if not os.path.exists(os.path.join(src, "angles.csv")):
        fail("%s has no angles.csv" % src)
    staged = dst + ".tmp"
    shutil.rmtree(staged, ignore_errors=True)
    os.makedirs(staged)
    for name in COPIED:
        if os.path.exists(os.path.join(src, name)):
            shutil.copyfile(os.path.join(src, name), os.path.join(staged, name))
    thin_angles(os.path.join(src, "angles.csv"), os.path.join(staged, "angles.csv"), a.every)
    # run_case.py writes repro_case.json as soon as rbc-run returns: its time is the run's end.
    finished = datetime.datetime.fromtimestamp(os.path.getmtime(os.path.join(src, "repro_case.json")),
                                               datetime.timezone.utc)
    commit = meta.get("commit")
    if not commit or commit.startswith("unknown"):
        commit = a.commit or "unknown (HEAD when archived: %s)" % rc.source_commit()
    meta["archived"] = {"commit": commit, "run_finished_utc": finished.strftime("%Y-%m-%d %H:%M"),
                        "angles_every_nth_row": a.every}
    rc.write_json_atomically(os.path.join(staged, "repro_case.json"), meta)
    replace_dir(staged, dst)
    return True


def in_progress_dir(archive):
    """Where the runs in progress of the archive folder `archive` are kept (runs -> runs_in_progress)."""
    return archive.rstrip(os.sep) + "_in_progress"


def is_in_progress(src, finished):
    """True for a run folder with a checkpoint and run_case.py's record of a run or continuation that has
    not finished (no `finished` marker, and no repro_case.json beside a run's partial record)."""
    def has(name):
        return os.path.exists(os.path.join(src, name))
    if not has("checkpoint.bin") or has(finished):
        return False
    return (has("repro_case.partial.json") and not has("repro_case.json")) or has("repro_case.continuing.json")


def save_in_progress(src, dst):
    """Archives what resuming the run in `src` on another machine needs (module doc)."""
    staged = dst + ".tmp"
    shutil.rmtree(staged, ignore_errors=True)
    os.makedirs(staged)
    # The time of the checkpoint that is copied, read from the same open file (rbc-run replaces
    # checkpoint.bin by a rename, so a newer one may appear while this runs).
    with open(os.path.join(src, "checkpoint.bin"), "rb") as f, open(os.path.join(staged, "checkpoint.bin"), "wb") as g:
        checkpoint_time = os.fstat(f.fileno()).st_mtime
        shutil.copyfileobj(f, g)
    for name in IN_PROGRESS_COPIED[1:]:
        if not os.path.exists(os.path.join(src, name)):
            continue
        if name == GZIPPED:
            with open(os.path.join(src, name), "rb") as f, gzip.open(os.path.join(staged, name + ".gz"), "wb", 9) as g:
                shutil.copyfileobj(f, g)
        else:
            shutil.copyfile(os.path.join(src, name), os.path.join(staged, name))
    if not os.path.exists(os.path.join(staged, GZIPPED + ".gz")):
        shutil.rmtree(staged)
        fail("%s is in progress (it has a checkpoint) but has no angles.csv" % src)
    frames = sorted(n for n in os.listdir(src) if MEMBRANE_FRAME.match(n))
    for name in frames:
        shutil.copyfile(os.path.join(src, name), os.path.join(staged, name))
    utc = datetime.timezone.utc
    rc.write_json_atomically(os.path.join(staged, IN_PROGRESS_RECORD), {
        "checkpoint_mtime_s": checkpoint_time,
        "checkpoint_written_utc": datetime.datetime.fromtimestamp(checkpoint_time, utc).strftime("%Y-%m-%d %H:%M:%S"),
        "saved_utc": datetime.datetime.now(utc).strftime("%Y-%m-%d %H:%M:%S"),
        "head_when_saved": rc.source_commit(), "membrane_frames": len(frames),
        "not_kept": "the fluid series (fluid_*.vtu): fluid.pvd of the resumed run names files saved only "
                    "on the machine where the run started"})
    replace_dir(staged, dst)


def restore_in_progress(src, dst):
    """Puts a saved run in progress back into the empty or missing folder `dst`, with its checkpoint's time."""
    record = rc.read_json(os.path.join(src, IN_PROGRESS_RECORD))
    if record is None or "checkpoint_mtime_s" not in record:
        fail("%s has no readable %s (save it again from the machine it runs on)" % (src, IN_PROGRESS_RECORD))
    staged = dst + ".tmp"
    shutil.rmtree(staged, ignore_errors=True)
    shutil.copytree(src, staged)
    os.remove(os.path.join(staged, IN_PROGRESS_RECORD))
    packed = os.path.join(staged, GZIPPED + ".gz")
    with gzip.open(packed, "rb") as f, open(os.path.join(staged, GZIPPED), "wb") as g:
        shutil.copyfileobj(f, g)
    os.remove(packed)
    t = float(record["checkpoint_mtime_s"])
    os.utime(os.path.join(staged, "checkpoint.bin"), (t, t))
    replace_dir(staged, dst)


def save(a, m):
    runs = os.path.join(rc.tier_dir(a.root, a.tier), "runs")
    if not os.path.isdir(runs):
        fail("no run directory %s (run the tier first)" % runs)
    for what, build, archive, accepts, finished in collections(a, m):
        saved, in_progress = [], []
        names = sorted(os.listdir(build)) if os.path.isdir(build) else []
        for name in names:
            src = os.path.join(build, name)
            if not accepts(name):
                continue
            if os.path.exists(os.path.join(src, finished)):
                os.makedirs(archive, exist_ok=True)
                if save_run(a, src, os.path.join(archive, name)):
                    saved.append(name)
                    shutil.rmtree(os.path.join(in_progress_dir(archive), name), ignore_errors=True)  # superseded
            elif is_in_progress(src, finished):
                os.makedirs(in_progress_dir(archive), exist_ok=True)
                save_in_progress(src, os.path.join(in_progress_dir(archive), name))
                in_progress.append(name)
        print("archive_runs.py: saved %d %s(s) to %s: %s" % (len(saved), what, archive, ", ".join(saved) or "none"))
        if in_progress:
            print("archive_runs.py: saved %d %s(s) in progress to %s, to be resumed: %s"
                  % (len(in_progress), what, in_progress_dir(archive), ", ".join(in_progress)))


def restore(a, m):
    if not os.path.isdir(a.dest):
        fail("no archive %s" % a.dest)
    for what, build, archive, accepts, _ in collections(a, m):
        # Runs in progress first: they are newer than a finished run of the same name (a continuation
        # of it, or a rerun), and the finished one is then not restored over them.
        resumable, _ = restore_folders(what, in_progress_dir(archive), build, accepts, restore_in_progress,
                                       " in progress")
        if resumable:
            print("archive_runs.py: resume them with the ctest test or run_case.py call that started them")
        restore_folders(what, archive, build, accepts, lambda src, dst: (shutil.copytree(src, dst + ".tmp"),
                                                                       replace_dir(dst + ".tmp", dst)))


def restore_folders(what, archive, build, accepts, put, kind=""):
    """put(src, dst) for every archived folder of `archive` whose run folder under `build` is missing or
    empty; returns the names restored and those left alone."""
    if not os.path.isdir(archive):
        return [], []  # nothing of this kind archived yet
    restored, kept = [], []
    for name in sorted(os.listdir(archive)):
        src = os.path.join(archive, name)
        if not os.path.isdir(src) or name.endswith((".tmp", ".old")):
            continue
        if not accepts(name):
            fail("archived %s '%s' (%s) is not one of the tier's (%s)" % (what, name, src, rc.MANIFEST))
        dst = os.path.join(build, name)
        # Anything in the build tree's run folder (a finished run not yet analysed, a run in
        # progress, a checkpoint to restart from) is newer than the archive: leave it alone.
        if os.path.isdir(dst) and os.listdir(dst):
            kept.append(name)
            continue
        os.makedirs(build, exist_ok=True)
        shutil.rmtree(dst + ".tmp", ignore_errors=True)
        put(src, dst)
        restored.append(name)
    if restored or not kind:
        print("archive_runs.py: restored %d %s(s)%s into %s: %s" % (len(restored), what, kind, build,
                                                                 ", ".join(restored) or "none"))
    if kept:
        print("archive_runs.py: left %d %s(s)%s whose run folder is not empty: %s" % (len(kept), what, kind,
                                                                                   ", ".join(kept)))
    return restored, kept


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("action", choices=["save", "restore"])
    p.add_argument("--root", required=True, help="reproduction output root in the build tree")
    p.add_argument("--tier", default="full")
    p.add_argument("--dest", help="archive folder (default reproduction/report/TIER/runs)")
    p.add_argument("--every", type=int, default=10, help="keep every n-th row of angles.csv (save)")
    p.add_argument("--commit", help="commit the runs were made with, for runs whose repro_case.json does not "
                   "record it (save)")
    a = p.parse_args()
    m = rc.load_manifest()
    if a.tier not in m["tiers"]:
        fail("unknown --tier '%s' (known: %s)" % (a.tier, ", ".join(m["tiers"])))
    if a.every < 1:
        fail("--every must be >= 1, got %d" % a.every)
    a.dest = a.dest or os.path.join(HERE, a.tier, "runs")
    save(a, m) if a.action == "save" else restore(a, m)


if __name__ == "__main__":
    main()
