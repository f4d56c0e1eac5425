#!/usr/bin/python3
"""Run one case of the manifest in one tier: rbc-run CASE.toml --shape --set ... --out DIR --force.

The case file is passed to rbc-run unchanged; the tier's resolution is applied with --set
(see repro_common.py for the rule that keeps the continuum moduli fixed). Writes
DIR/repro_case.json (case id, tier, the physical parameters and the --set list) after a
successful run, and the wall time, so verdicts and the report can read them back.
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
    a = p.parse_args()
    m = rc.load_manifest()
    if a.tier not in m["tiers"]:
        sys.exit("run_case.py: unknown --tier '%s' (known: %s)" % (a.tier, ", ".join(m["tiers"])))
    if a.case not in m["cases"]:
        sys.exit("run_case.py: unknown --case '%s' (not in %s)" % (a.case, rc.MANIFEST))
    extra = {}
    for kv in a.set:
        k, _, v = kv.partition("=")
        extra[k] = float(v)
    sets, particles, physical = rc.run_settings(m, a.tier, a.case, extra)
    shape = rc.shape_path(a.root, a.tier, particles)
    if not os.path.exists(shape):
        sys.exit("run_case.py: shape file %s missing (run rbc-shape --n %d first)" % (shape, particles))
    out = a.out or rc.run_dir(a.root, a.tier, a.case)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    cmd = [os.path.join(a.bin_dir, "rbc-run"), os.path.join(rc.CASES_DIR, m["cases"][a.case]["file"]),
           "--shape", shape, "--out", out, "--force", "--set", "progress_every_s=30"]
    for k, v in sets.items():
        cmd += ["--set", "%s=%r" % (k, v)]
    print(" ".join(cmd), flush=True)
    # A rerun must not leave the previous run's results looking like its own (rbc-run --force
    # keeps files it does not write, and a failed analysis would leave the old summary).
    for stale in ("summary.json", "repro_case.json"):
        if os.path.exists(os.path.join(out, stale)):
            os.remove(os.path.join(out, stale))
    commit = rc.source_commit()  # before the run: a commit made while it runs is not its source
    start = time.time()
    rc_code = subprocess.call(cmd)
    wall = time.time() - start
    if rc_code != 0:
        sys.exit(rc_code)
    rc.write_json_atomically(os.path.join(out, "repro_case.json"),
                             {"case": a.case, "tier": a.tier, "case_file": m["cases"][a.case]["file"],
                              "set": sets, "physical": physical, "wall_time_s": wall, "commit": commit})
    print("run_case.py: %s (%s) done in %.1f s" % (a.case, a.tier, wall))


if __name__ == "__main__":
    main()
