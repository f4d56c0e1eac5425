#!/usr/bin/python3
"""Run one case of the manifest in one tier: rbc-run CASE.toml --shape --set ... --out DIR --force.

The case file is passed to rbc-run unchanged; the tier's resolution is applied with --set
(see repro_common.py for the rule that keeps the continuum moduli fixed). Writes
DIR/repro_case.json (case id, tier, the physical parameters and the --set list) after a
successful run, and the wall time, so verdicts and the report can read them back.

--continue extends an earlier run of the same case in DIR to a later end_gamma_t (e.g. after the
manifest's end was raised) from its final checkpoint, instead of starting again: rbc-run
--restart gives the same result as an uninterrupted run (verification/reliability). Every
--set value other than end_gamma_t must equal the earlier run's; the wall times are added. A
continuation that is interrupted is resumed by the same --continue call from its last checkpoint
(DIR/repro_case.continuing.json records it), and the time up to that checkpoint is counted too.

A run that was interrupted (killed, a session or a cluster job's time limit ended) is resumed from
its last checkpoint when run_case.py is called again for the same folder, instead of starting
again, if it was started with the same --set list from the same run sources (repro_common.
source_fingerprint); rbc-run --restart checks the case hash once more. --fresh starts afresh.
Before a run, DIR/repro_case.partial.json records what resuming needs; it becomes
repro_case.json when the run succeeds. The wall time of a resumed run counts each earlier
attempt up to its last checkpoint (the work after it was lost and is done again).

An interrupted run that may not be resumed (other settings or run sources) is never deleted: its
folder is moved aside to DIR.interrupted-K before the fresh start, because it may hold hours of
work (a x4 run, 2.5 h, was lost this way on 2026-12-20 after a comment-only commit). When the
difference in sources is known not to change a run (comments, documents), --resume-changed-sources
resumes it anyway and records both commits and fingerprints in repro_case.json.
"""
import argparse
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import repro_common as rc  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--root", required=True, help="reproduction output root in the build tree")
    p.add_argument("--bin-dir", required=True, help="folder with rbc-run")
    p.add_argument("--tier", required=True)
    p.add_argument("--case", required=True, help="case id from manifest.json")
    p.add_argument("--out", help="run directory (default: ROOT/TIER/runs/CASE)")
    p.add_argument("--set", action="append", default=[], help="extra key=value (e.g. alpha for the Fig. 5 bisection)")
    p.add_argument("--check", action="store_true",
                   help="only check that rbc-run accepts the case at this tier (rbc-run --check), writing nothing")
    p.add_argument("--continue", dest="extend", action="store_true",
                   help="continue the earlier run in DIR from its last checkpoint to this end_gamma_t")
    p.add_argument("--fresh", action="store_true",
                   help="start afresh even if DIR holds an interrupted run of the same settings (discarding it)")
    p.add_argument("--resume-changed-sources", action="store_true",
                   help="resume an interrupted run of the same settings even though the run sources changed since "
                        "it started (say, a comment-only commit); both commits are recorded")
    a = p.parse_args()
    if a.fresh and a.extend:
        sys.exit("run_case.py: --fresh and --continue exclude each other")
    if a.resume_changed_sources and (a.fresh or a.extend):
        sys.exit("run_case.py: --resume-changed-sources excludes --fresh and --continue")
    m = rc.load_manifest()
    if a.tier not in m["tiers"]:
        sys.exit("run_case.py: unknown --tier '%s' (known: %s)" % (a.tier, ", ".join(m["tiers"])))
    if a.case not in m["cases"]:
        sys.exit("run_case.py: unknown --case '%s' (not in %s)" % (a.case, rc.MANIFEST))
    try:
        extra = rc.parse_sets(a.set)
    except ValueError as e:
        p.error(str(e))
    try:
        sets, particles, physical = rc.run_settings(m, a.tier, a.case, extra)
    except ValueError as e:
        sys.exit("run_case.py: %s" % e)
    shape = rc.shape_path(a.root, a.tier, particles)
    if not os.path.exists(shape):
        sys.exit("run_case.py: shape file %s missing (run rbc-shape --n %d first)" % (shape, particles))
    cmd = [os.path.join(a.bin_dir, "rbc-run"), os.path.join(rc.CASES_DIR, m["cases"][a.case]["file"]),
           "--shape", shape, "--set", "progress_every_s=30"]
    for k, v in sets.items():
        cmd += ["--set", "%s=%s" % (k, rc.set_value_text(v))]
    if a.check:
        print(" ".join(cmd + ["--check"]), flush=True)
        sys.exit(subprocess.call(cmd + ["--check"]))
    out = a.out or rc.run_dir(a.root, a.tier, a.case)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    cmd += ["--out", out, "--force"]
    earlier = None
    if a.extend:
        earlier = rc.read_json(os.path.join(out, "repro_case.json"))
        if earlier is None or not os.path.exists(os.path.join(out, "checkpoint.bin")):
            sys.exit("run_case.py: --continue needs an earlier run with repro_case.json and checkpoint.bin in %s" % out)
        old_sets = dict(earlier.get("set", {}))
        for k in sorted(set(old_sets) | set(sets)):
            if k != "end_gamma_t" and old_sets.get(k) != sets.get(k):
                sys.exit("run_case.py: --continue: '%s' was %r in the earlier run in %s, now %r"
                         % (k, old_sets.get(k), out, sets.get(k)))
        file_end = float(rc.load_case_toml(m, a.case).get("end_gamma_t", 200.0))
        old_end = float(old_sets.get("end_gamma_t", file_end))
        new_end = float(sets.get("end_gamma_t", file_end))
        if old_end >= new_end:
            sys.exit("run_case.py: --continue: the earlier run in %s already reached end_gamma_t = %g (now %g)"
                     % (out, old_end, new_end))
        cmd += ["--restart", out]
        continuing = continuation_record(out, earlier)
    partial_path = os.path.join(out, "repro_case.partial.json")
    commit = rc.source_commit()  # before the run: a commit made while it runs is not its source
    partial = None if a.extend else {"case": a.case, "tier": a.tier, "set": sets,
                                     "source_fingerprint": rc.source_fingerprint(), "commit": commit,
                                     "earlier_wall_time_s": 0.0, "attempts": 1}
    interrupted = None if a.extend or a.fresh else resumable(out, partial, a.resume_changed_sources)
    if interrupted is not None:
        if interrupted.get("source_fingerprint") != partial["source_fingerprint"]:
            partial["source_changes"] = interrupted.get("source_changes", []) + [{
                "from_commit": interrupted.get("commit"), "from_fingerprint": interrupted.get("source_fingerprint"),
                "to_commit": commit, "to_fingerprint": partial["source_fingerprint"]}]
        elif "source_changes" in interrupted:
            partial["source_changes"] = interrupted["source_changes"]
        cmd += ["--restart", out]
        partial["earlier_wall_time_s"] = interrupted["earlier_wall_time_s"] + time_to_last_checkpoint(out, interrupted)
        partial["attempts"] = interrupted["attempts"] + 1
        print("run_case.py: resuming the interrupted run in %s from its last checkpoint (attempt %d)"
              % (out, partial["attempts"]), flush=True)
    print(" ".join(cmd), flush=True)
    # A rerun must not leave the previous run's results looking like its own (rbc-run --force
    # keeps files it does not write, and a failed analysis would leave the old summary).
    # (A continuation keeps repro_case.json until it succeeds, so a failed one can be retried.)
    # A fresh start also drops an old checkpoint, so that if it is interrupted before its first
    # one, no later call resumes from a checkpoint this run did not write.
    stale_files = ("summary.json",) if a.extend else ("summary.json", CONTINUING) if interrupted else (
        "summary.json", "repro_case.json", "checkpoint.bin", CONTINUING)
    for stale in stale_files:
        if os.path.exists(os.path.join(out, stale)):
            os.remove(os.path.join(out, stale))
    start = time.time()
    if a.extend:
        continuing["attempt_started"] = start
        rc.write_json_atomically(os.path.join(out, CONTINUING), continuing)
    if partial is not None:
        partial["attempt_started"] = start
        os.makedirs(out, exist_ok=True)
        rc.write_json_atomically(partial_path, partial)
    rc_code = subprocess.call(cmd)
    wall = time.time() - start
    if rc_code != 0:
        sys.exit(rc_code)
    meta = {"case": a.case, "tier": a.tier, "case_file": m["cases"][a.case]["file"],
            "set": sets, "physical": physical, "wall_time_s": wall, "commit": commit}
    if interrupted is not None:
        meta["wall_time_s"] = wall + partial["earlier_wall_time_s"]
        meta["resumed"] = {"attempts": partial["attempts"],
                           "earlier_wall_time_s_to_last_checkpoint": partial["earlier_wall_time_s"]}
        if "source_changes" in partial:
            meta["resumed"]["source_changes"] = partial["source_changes"]
    if earlier is not None:
        meta["wall_time_s"] = wall + float(earlier.get("wall_time_s", 0)) + continuing["earlier_wall_time_s"]
        meta["continued"] = {"from_end_gamma_t": old_end,
                             "earlier_commit": earlier.get("commit"), "earlier_wall_time_s": earlier.get("wall_time_s")}
        if continuing["attempts"] > 1:
            meta["continued"].update(attempts=continuing["attempts"],
                                     earlier_wall_time_s_to_last_checkpoint=continuing["earlier_wall_time_s"])
    rc.write_json_atomically(os.path.join(out, "repro_case.json"), meta)
    if partial is not None:
        os.remove(partial_path)
    if a.extend:
        os.remove(os.path.join(out, CONTINUING))
    print("run_case.py: %s (%s) done in %.1f s" % (a.case, a.tier, wall))


CONTINUING = "repro_case.continuing.json"


def time_to_last_checkpoint(out, attempt):
    """Seconds an interrupted attempt (its record's attempt_started) ran until its last checkpoint in `out`:
    the work after that checkpoint is lost and done again, so it is not counted."""
    return max(0.0, os.path.getmtime(os.path.join(out, "checkpoint.bin")) - attempt["attempt_started"])


def continuation_record(out, earlier):
    """The record of this --continue attempt: the earlier continuation of the same finished run that was
    interrupted, if any (rbc-run --restart then resumes from its last checkpoint), with the time it had spent
    up to that checkpoint counted; otherwise a first attempt."""
    record = {"of_run": {"commit": earlier.get("commit"), "wall_time_s": earlier.get("wall_time_s")},
              "earlier_wall_time_s": 0.0, "attempts": 1}
    before = rc.read_json(os.path.join(out, CONTINUING))
    if before is None or before.get("of_run") != record["of_run"]:
        return record  # none, or left by a continuation of another run that this folder held before
    record.update(earlier_wall_time_s=before["earlier_wall_time_s"] + time_to_last_checkpoint(out, before),
                  attempts=before["attempts"] + 1)
    print("run_case.py: resuming the interrupted continuation in %s from its last checkpoint (attempt %d)"
          % (out, record["attempts"]), flush=True)
    return record


def resumable(out, partial, across_source_change=False):
    """The record of an interrupted run in `out` that may be resumed with these settings, or None.
    An interrupted run that may not be resumed is moved aside (see the module doc), saying why."""
    earlier = rc.read_json(os.path.join(out, "repro_case.partial.json"))
    if earlier is None:
        return None
    if not os.path.exists(os.path.join(out, "checkpoint.bin")):
        return None  # interrupted before its first checkpoint: nothing to resume
    if os.path.exists(os.path.join(out, "repro_case.json")):
        return None  # a finished run's folder (its partial record is stale): rerun afresh
    why, hint = None, "with the --set list it was started with"
    if any(earlier.get(k) != partial[k] for k in ("case", "tier", "set")):
        why = "it was started with other settings (%r)" % (earlier.get("set"),)
    elif partial["source_fingerprint"] is None:
        why = "this checkout's run sources cannot be fingerprinted (no git)"
        hint = "from a git checkout of its start commit"
    elif earlier.get("source_fingerprint") != partial["source_fingerprint"] and not across_source_change:
        why = "its run sources differ from this checkout's (fingerprint %s, now %s%s)" % (
            earlier.get("source_fingerprint"), partial["source_fingerprint"], changed_sources(earlier.get("commit")))
        hint = "from a checkout of its start commit, or here with --resume-changed-sources if the change cannot alter a run"
    if why is None:
        return earlier
    aside = moved_aside(out)
    print("run_case.py: not resuming the interrupted run in %s: %s; it is kept in %s, and this run starts afresh "
          "(to finish that one, call run_case.py with --out %s %s)" % (out, why, aside, aside, hint), flush=True)
    return None


def changed_sources(commit):
    """', started from COMMIT; run sources changed since: A, B' when the run's start commit was clean."""
    if not commit or commit.endswith("+dirty") or commit == "unknown":
        return ", started from %s" % commit if commit else ""
    try:
        names = subprocess.check_output(["git", "-C", rc.SOURCE_ROOT, "diff", "--name-only", commit, "--"]
                                        + rc.RUN_SOURCES, text=True, stderr=subprocess.DEVNULL).split()
    except (OSError, subprocess.CalledProcessError):
        return ", started from %s" % commit
    return ", started from %s; run sources changed since: %s" % (commit, ", ".join(names) or "none tracked by git")


def moved_aside(out):
    """Rename the folder `out` to the first free `out.interrupted-K` and return that name."""
    k = 1
    while os.path.exists("%s.interrupted-%d" % (out, k)):
        k += 1
    aside = "%s.interrupted-%d" % (out, k)
    os.rename(out, aside)
    return aside


if __name__ == "__main__":
    main()
