#!/usr/bin/python3
"""Fig. 5: the transition alpha at one Ca_B, by bisection on the motion class (Sec. III C).

Not a brute grid: the bracket starts at [lo_factor * alpha(F*=1.17), hi_factor * alpha(F*=1.33)]
from the Sec. III D transition lines (rbc-analyze transition-lines), both ends are run and
classified, and the bracket is halved `steps` times. A run counts as "tumbling" when
rbc-analyze says so and as "tank-treading side" when it says tank-treading or
rotational-oscillation; "undetermined" stops the bisection with the reason (never a guess).
Each run is run_case.py on the manifest's base case with --set ca_b, alpha and the bisection's
end_gamma_t, then rbc-analyze; a finished run with the same settings already in its folder (e.g.
restored by archive_runs.py from an earlier session) is reused instead of being run again.
Writes FIGDIR/bisection_ca<Ca_B>.json with every run, the final bracket and its midpoint.
"""
import argparse
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import repro_common as rc  # noqa: E402
from figure_verdicts import interp_lines, read_lines  # noqa: E402


def reused_summary(m, tier, base_id, run, sets_list):
    """The summary of an earlier, finished run in `run` made with exactly these settings (from this
    build tree or restored by archive_runs.py), or None. Matching is on run_case.py's full --set
    list, so a changed resolution, end time or transition line (hence alpha) never reuses it."""
    meta = rc.read_json(os.path.join(run, "repro_case.json"))
    summary = rc.read_json(os.path.join(run, "summary.json"))
    if meta is None or summary is None or meta.get("case") != base_id or meta.get("tier") != tier:
        return None
    return summary if meta.get("set") == rc.run_settings(m, tier, base_id, rc.parse_sets(sets_list))[0] else None


def classify(a, m, base_id, alpha, analyze_args, end_gamma_t):
    run = os.path.join(rc.figure_dir(a.root, a.tier, "fig5"), "runs", "ca%g_alpha%.6g" % (a.ca_b, alpha))
    sets_list = ["ca_b=%r" % a.ca_b, "alpha=%r" % alpha, "end_gamma_t=%r" % end_gamma_t] + a.set
    s = reused_summary(m, a.tier, base_id, run, sets_list)
    reused = s is not None
    if not reused:
        cmd = [sys.executable, os.path.join(rc.HERE, "run_case.py"), "--root", a.root, "--bin-dir", a.bin_dir,
               "--tier", a.tier, "--case", base_id, "--out", run]
        for kv in sets_list:
            cmd += ["--set", kv]
        if subprocess.call(cmd) != 0:
            return "error", run, reused
        if subprocess.call([os.path.join(a.bin_dir, "rbc-analyze"), run] + analyze_args) != 0:
            return "error", run, reused
        s = rc.read_json(os.path.join(run, "summary.json")) or {}
    else:
        print("bisect_transition.py: reusing the finished run %s (same settings)" % run, flush=True)
        if not os.path.exists(os.path.join(run, "motion_segments.json")):
            # A run analysed before the mode census existed: add only the census (summary.json
            # stays, a restored run's thinned angles.csv would change its periods).
            transient = [x for k, x in zip(analyze_args, analyze_args[1:]) if k == "--transient-gamma-t"]
            if subprocess.call([os.path.join(a.bin_dir, "rbc-analyze"), "segments", run] +
                               (["--transient-gamma-t", transient[0]] if transient else [])) != 0:
                return "error", run, reused
    motion = s.get("motion", "undetermined")
    cls = ("tumbling" if motion == "tumbling" else
           "tank-treading side" if motion in ("tank-treading", "rotational-oscillation") else motion)
    return cls, run, reused


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--root", required=True)
    p.add_argument("--bin-dir", required=True)
    p.add_argument("--tier", required=True)
    p.add_argument("--ca-b", type=float, required=True)
    p.add_argument("--set", action="append", default=[], help="extra key=value for every run (e.g. a short end_gamma_t for a smoke test)")
    a = p.parse_args()
    m = rc.load_manifest()
    spec = m["figures"]["fig5"]["bisection"]
    base_id = spec["base_case"][:-5].replace("/", "_")
    lines = read_lines(a.root, a.tier)
    if lines is None:
        sys.exit("bisect_transition.py: transition lines missing (run rbc-analyze transition-lines first)")
    a117, a133 = interp_lines(lines, a.ca_b)
    lo, hi = spec["bracket_from_lines"][0] * a117, spec["bracket_from_lines"][1] * a133
    analyze_args = m["tiers"][a.tier]["analyze_args"]
    runs = []
    result = {"ca_b": a.ca_b, "tier": a.tier, "start_bracket": [lo, hi], "alpha_lines": [a117, a133], "runs": runs,
              "alpha_transition": None, "bracket_half_width": None}
    out = os.path.join(rc.figure_dir(a.root, a.tier, "fig5"), "bisection_ca%g.json" % a.ca_b)
    os.makedirs(os.path.dirname(out), exist_ok=True)

    def run(alpha):
        cls, d, reused = classify(a, m, base_id, alpha, analyze_args, spec["end_gamma_t"])
        runs.append({"alpha": alpha, "class": cls, "run_dir": d, "reused_earlier_run": reused})
        rc.write_json_atomically(out, result)
        return cls

    c_lo, c_hi = run(lo), run(hi)
    if c_lo != "tank-treading side" or c_hi != "tumbling":
        result["reason"] = "bracket ends not on both sides: alpha %g -> %s, alpha %g -> %s" % (lo, c_lo, hi, c_hi)
    else:
        for _ in range(spec["steps"]):
            mid = 0.5 * (lo + hi)
            c = run(mid)
            if c == "tumbling":
                hi = mid
            elif c == "tank-treading side":
                lo = mid
            else:
                result["reason"] = "alpha %g: %s" % (mid, c)
                break
        else:
            result.update(alpha_transition=0.5 * (lo + hi), bracket_half_width=0.5 * (hi - lo), final_bracket=[lo, hi])
    rc.write_json_atomically(out, result)
    print("Ca_B %g: transition alpha %s (bracket %s) %s" % (a.ca_b, result["alpha_transition"], result.get("final_bracket"),
                                                           result.get("reason", "")))
    sys.exit(0 if result["alpha_transition"] is not None else 1)


if __name__ == "__main__":
    main()
