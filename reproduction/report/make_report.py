#!/usr/bin/python3
"""REPORT.md of one tier: per figure the side-by-side table paper vs ours, the plot, the
verdicts; then the paper's internal inconsistencies (data_ref/inconsistencies.json).

Built only from files that exist (summaries, verdicts); it first refreshes each figure's
verdicts.json with figure_verdicts.py (whose non-zero exit for a failed verdict is expected
here and reported, not hidden). Writes ROOT/TIER/REPORT.md with the PNGs copied beside it.
Exits 0 when the report was written: the pass/fail of the figures is their verdict tests' job.
"""
import argparse
import datetime
import glob
import json
import os
import shutil
import subprocess
import sys
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "figures"))
import repro_common as rc  # noqa: E402
from figure_verdicts import load_references  # noqa: E402
from window_metrics import window_metrics  # noqa: E402
import archive_runs  # noqa: E402  (its definition of a run in progress)

STUDY_WINDOW = (30.0, 80.0)  # gamma_t window of the study table (every study run covers it)


def fmt(v):
    if v is None:
        return "—"
    if isinstance(v, float):
        return "%.4g" % v
    if isinstance(v, list):
        return "[" + ", ".join(fmt(x) for x in v) + "]"
    if isinstance(v, tuple):
        return "(" + ", ".join(fmt(x) for x in v) + ")"
    return str(v)


def effective_case(run):
    """The keys of a run's effective case file (rbc-run's case.toml), {} if it has none."""
    path = os.path.join(run, "case.toml")
    if not os.path.isfile(path):
        return {}
    with open(path, "rb") as f:
        return tomllib.load(f)


def case_file_changes(study, reference, already):
    """Keys whose value in the study run's effective case file differs from the reference run's,
    other than those in `already` (its --set list): a binary with other defaults changes a run
    without any --set. A key the reference's case file lacks (an older binary) is marked so."""
    out = []
    for k, v in sorted(study.items()):
        if k in already:
            continue
        if k not in reference:
            out.append("%s = %s (not in the tier run's case.toml)" % (k, fmt(v)))
        elif reference[k] != v:
            out.append("%s = %s" % (k, fmt(v)))
    return out


def study_section(a, m):
    """Numerical-study runs (ROOT/TIER/studies/NAME: a manifest case with --set overrides, run by
    run_case.py --out), with what they change and their window metrics; [] if there are none."""
    folder = os.path.join(rc.tier_dir(a.root, a.tier), "studies")
    studies = {}
    for name in sorted(os.listdir(folder)) if os.path.isdir(folder) else []:
        meta = rc.read_json(os.path.join(folder, name, "repro_case.json"))
        if meta is not None:  # finished
            studies.setdefault(meta["case"], []).append((name, os.path.join(folder, name), meta))
    if not studies:
        return []
    rows = []
    for case, runs in sorted(studies.items()):
        base, _, _ = rc.run_settings(m, a.tier, case)
        tier_run = rc.run_dir(a.root, a.tier, case)
        tier_meta = rc.read_json(os.path.join(tier_run, "repro_case.json"))
        if tier_meta is not None:  # the reference: the tier's own run of the case
            runs = [("*tier run*", tier_run, tier_meta)] + runs
        tier_case = effective_case(tier_run)
        for name, run, meta in runs:
            changed = ["%s = %s" % (k, fmt(v)) for k, v in sorted(meta["set"].items()) if base.get(k) != v]
            if run != tier_run and tier_case:
                changed += case_file_changes(effective_case(run), tier_case, meta["set"])
            changed = ", ".join(changed)
            try:
                phi, std, period, _ = window_metrics(os.path.join(run, "angles.csv"), *STUDY_WINDOW)
                metrics = "%.4f | %.4f | %.2f" % (phi, std, period)
            except ValueError as e:
                metrics = "— | — | — (%s)" % str(e).replace("|", "/")
            summary = rc.read_json(os.path.join(run, "summary.json")) or {}
            rows.append("| %s | %s | %s | %s | %s | %s |" % (name, case, changed or "none", metrics,
                                                              summary.get("motion", "not analysed"), fmt(meta.get("wall_time_s"))))
    return ["## Numerical sensitivity studies", "",
            "Runs of a tier case with numerical settings changed (`%s`), to see how far the discretisation "
            "moves the results. Window metrics by `reproduction/report/window_metrics.py` over γ̇t %g–%g: "
            "Φ_LA/π mean (paper frame) and its standard deviation, and γ̇T_Mem from the mean rate of φ_Mem. "
            "'changed' lists the --set values and every other key whose value in the run's effective case.toml "
            "differs from the tier run's (a binary with other defaults). "
            "The first row of each case is the tier's own run of it (its whole run is in the figure tables above)."
            % (os.path.relpath(folder, a.root), STUDY_WINDOW[0], STUDY_WINDOW[1]), "",
            "| study run | case | changed from the tier | Φ_LA/π | std/π | γ̇T_Mem | motion (rbc-analyze) | wall time s |",
            "|---|---|---|---|---|---|---|---|"] + rows + [""]


MODES_LEGEND = ("*modes*: rbc-analyze's mode census (`motion_segments.json`), one letter per half membrane cycle "
                "after the transient: T the long axis turned with the membrane (tumbling), B it stayed bounded, "
                "m in between (reproduction/analysis/CLASSIFICATION.md, 'Mode census').")


def bisection_section(a, m, fdir):
    """Fig. 5 side by side: per bisected Ca_B the alpha on our F*_Max lines, every run with its class
    and modes, our transition alpha and the paper's where it gives one."""
    refs = load_references()
    rows = []
    for path in sorted(glob.glob(os.path.join(fdir, "bisection_ca*.json")),
                       key=lambda p: (rc.read_json(p) or {}).get("ca_b", 0.0)):
        b = rc.read_json(path) or {}
        runs = []
        for r in sorted(b.get("runs", []), key=lambda r: r["alpha"]):
            census = rc.read_json(os.path.join(r["run_dir"], "motion_segments.json")) or {}
            modes = census.get("modes") if census.get("determined") else None
            runs.append("%.4g %s%s" % (r["alpha"], "tumbles" if r["class"] == "tumbling" else
                                       "bounded" if r["class"] == "tank-treading side" else r["class"],
                                       " (%s)" % modes if modes else ""))
        paper = refs.get("motion.transition.alpha_at_Ca_B_%g" % b.get("ca_b", float("nan")), {}).get("value")
        transition = ("%.4g ± %.2g" % (b["alpha_transition"], b["bracket_half_width"])
                      if b.get("alpha_transition") is not None else "— (%s)" % b.get("reason", "bisection not finished"))
        stale = [os.path.basename(r["run_dir"]) for r in b.get("runs", []) if rc.bisection_run_mismatch(m, a.tier, r["run_dir"])]
        if stale:
            transition = "stale, not judged: %s (runs %s made with settings other than the tier's)" % (
                transition, ", ".join(stale))
        rows.append("| %s | %s | %s | %s | %s |" % (fmt(b.get("ca_b")), fmt(b.get("alpha_lines")), "; ".join(runs),
                                                   transition, fmt(paper)))
    if not rows:
        return []
    return ["Bisections (`figures/fig5/bisection_ca*.json`): the bracket starts from our F*_Max = 1.17 / 1.33 lines "
            "and is halved on the motion class of each run (bounded = tank-treading or rotational oscillation).", "",
            "| Ca_B | alpha on F*_Max = 1.17 / 1.33 (ours) | runs: alpha, class (modes) | transition alpha (ours) | paper |",
            "|---|---|---|---|---|"] + rows + ["", MODES_LEGEND, ""]


def progress_of(run):
    """'gamma_t G of E (checkpoint of YYYY-MM-DD HH:MM UTC)' for a run folder in progress or interrupted (a
    checkpoint and run_case.py's record of it), else None. G is the last whole row of angles.csv, which
    may be ahead of the checkpoint that a resumed run restarts from."""
    checkpoint, angles = os.path.join(run, "checkpoint.bin"), os.path.join(run, "angles.csv")
    if not archive_runs.is_in_progress(run, "summary.json") or not os.path.exists(angles):
        return None
    record = rc.read_json(os.path.join(run, "repro_case.partial.json")) or rc.read_json(
        os.path.join(run, "repro_case.continuing.json")) or {}
    with open(angles, "rb") as f:
        f.seek(max(0, os.path.getsize(angles) - 4096))
        tail = f.read().decode("utf-8", "replace")
    lines = tail.splitlines()
    if lines and not tail.endswith("\n"):
        lines.pop()  # half-written
    with open(angles) as f:
        header = f.readline().strip().split(",")
    gamma_t = "?"
    for line in reversed(lines if "gamma_t" in header else []):
        fields = line.split(",")
        if len(fields) == len(header):
            try:
                gamma_t = "%.1f" % float(fields[header.index("gamma_t")])
            except ValueError:
                continue
            break
    end = (record.get("set") or {}).get("end_gamma_t")
    if end is None and record.get("case") in rc.load_manifest()["cases"]:  # the case file's own end
        end = rc.load_case_toml(rc.load_manifest(), record["case"]).get("end_gamma_t", "?")
    written = datetime.datetime.fromtimestamp(os.path.getmtime(checkpoint), datetime.timezone.utc)
    return "gamma_t %s of %s (checkpoint of %s UTC)" % (gamma_t, end, written.strftime("%Y-%m-%d %H:%M"))


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--root", required=True)
    p.add_argument("--tier", required=True)
    p.add_argument("--out", help="REPORT.md path (default ROOT/TIER/REPORT.md)")
    p.add_argument("--note", help="a paragraph put under the title (e.g. how much of the tier was run)")
    a = p.parse_args()
    m = rc.load_manifest()
    tier = m["tiers"][a.tier]
    out = a.out or os.path.join(rc.tier_dir(a.root, a.tier), "REPORT.md")
    out_dir = os.path.dirname(os.path.abspath(out))
    os.makedirs(out_dir, exist_ok=True)
    L = []
    L.append("# Reproduction report — Tsubota & Wada, Phys. Rev. E 81, 011910 (2010)")
    L.append("")
    L.append("Tier **%s** (CTest label `%s`): %s. Generated %s by `reproduction/report/make_report.py` "
             "from the files in `%s`." % (a.tier, tier["label"], tier["why"],
                                          datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
                                          rc.tier_dir(a.root, a.tier)))
    L.append("")
    if a.note:
        L.append("**Note:** " + a.note)
        L.append("")
    runs = [c for f in m["figures"].values() for c in f["runs"].get(a.tier, [])]
    with_summary = sorted({c for c in runs if os.path.exists(os.path.join(rc.run_dir(a.root, a.tier, c), "summary.json"))})
    stale = [c for c in with_summary if rc.case_run_mismatch(m, a.tier, c, rc.run_dir(a.root, a.tier, c))]
    done = [c for c in with_summary if c not in stale]
    L.append("Runs with a summary: %d of the tier's %d cases%s." % (len(done), len(set(runs)), (" (" + ", ".join(done) + ")") if done else ""))
    L.append("")
    if stale:
        L.append("Stale, not judged (their verdicts fail as not run): %d runs made with settings other than the tier's "
                 "(`repro_common.settings_mismatch`, e.g. before the tier's model settings changed): %s."
                 % (len(stale), ", ".join(stale)))
        L.append("")
    going = [(c, progress_of(rc.run_dir(a.root, a.tier, c))) for c in sorted(set(runs) - set(done))]
    going = ["%s at %s" % (c, g) for c, g in going if g]
    if going:
        L.append("In progress or interrupted, to be resumed (`archive_runs.py` carries them between machines): %s."
                 % "; ".join(going))
        L.append("")
    archived = []
    for c in done:
        meta = rc.read_json(os.path.join(rc.run_dir(a.root, a.tier, c), "repro_case.json")) or {}
        if "archived" in meta:
            arc = meta["archived"]
            archived.append("%s (commit %s, finished %s UTC)" % (c, arc.get("commit") or "not recorded",
                                                                  arc.get("run_finished_utc") or "not recorded"))
    if archived:
        L.append("Of these, %d were not run in this build but restored from the committed archive "
                 "(`reproduction/report/archive_runs.py restore`; angle series thinned for the plots): %s."
                 % (len(archived), "; ".join(archived)))
        L.append("")
    L.append("Angles are compared in the paper's frame (`paper_frame` of summary.json): our walls follow the paper's "
             "stated sense, so our cell turns counter-clockwise, the mirror image of the paper's clockwise figures; "
             "see the inconsistencies below. Reference values, tolerances and how they were read: `data_ref/*.json` "
             "(tolerances fixed before the results).")
    L.append("")
    totals = [0, 0]
    summary_rows = []
    body = []
    for fig, spec in m["figures"].items():
        fdir = rc.figure_dir(a.root, a.tier, fig)
        cmd = [sys.executable, os.path.join(os.path.dirname(HERE), "figures", "figure_verdicts.py"),
               "--root", a.root, "--tier", a.tier, "--figure", fig]
        has_inputs = spec["runs"].get(a.tier) or fig in ("fig5", "fig6")
        if has_inputs:
            subprocess.call(cmd, stdout=subprocess.DEVNULL)
        v = rc.read_json(os.path.join(fdir, "verdicts.json")) if has_inputs else None
        body.append("## %s" % spec["title"])
        body.append("")
        if v is None:
            body.append("Not in this tier: no case of this tier supports the figure's claims (see reproduction/cases/README.md).")
            body.append("")
            summary_rows.append("| %s | not in this tier | | |" % fig)
            continue
        totals[0] += v["passed"]
        totals[1] += v["failed"]
        summary_rows.append("| %s | %d | %d | %s |" % (fig, v["passed"], v["failed"], v.get("plot")))
        png = os.path.join(fdir, fig + ".png")
        if os.path.exists(png):
            shutil.copyfile(png, os.path.join(out_dir, "%s_%s.png" % (a.tier, fig)))
            body.append("![%s](%s_%s.png)" % (fig, a.tier, fig))
            body.append("")
        if v["rows"]:
            body.append("Our runs (`%s/%s.csv`):" % (os.path.relpath(fdir, rc.tier_dir(a.root, a.tier)), fig))
            body.append("")
            body.append("| case | Ca_B | alpha | motion | γ̇T_Mem | γ̇T_LA | Φ_LA/π (paper frame) | Φ_OA/π | T_LA/T_Mem | cycles | modes | wall time s |")
            body.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
            for r in v["rows"]:
                body.append("| %s | %s | %s | %s | %s ± %s | %s | %s | %s | %s | %s | %s | %s |" % (
                    r["case"], fmt(r["Ca_B"]), fmt(r["alpha"]), fmt(r["motion"]), fmt(r["gammaT_Mem"]),
                    fmt(r["gammaT_Mem_spread"]), fmt(r["gammaT_LA"]), fmt(r["Phi_LA_over_pi_paper_frame"]),
                    fmt(r["Phi_OA_over_pi"]), fmt(r["T_LA_over_T_Mem"]), fmt(r["cycles_Mem"]),
                    fmt(r.get("modes_per_half_cycle")), fmt(r["wall_time_s"])))
            body.append("")
            body.append(MODES_LEGEND)
            body.append("")
        if fig == "fig5":
            body.extend(bisection_section(a, m, fdir))
        body.append("Verdicts, paper vs ours:")
        body.append("")
        body.append("| verdict | check | reference (data_ref) | paper | ours | allowed | note |")
        body.append("|---|---|---|---|---|---|---|")
        for x in v["verdicts"]:
            body.append("| **%s** | %s | %s | %s | %s | %s | %s |" % (
                x["status"].upper() + (" (known)" if "known_failure" in x else ""), x["id"], x["ref"], fmt(x.get("paper")), fmt(x.get("ours")), fmt(x.get("allowed")),
                ((x.get("detail") or "") + ("; known failure: " + x["known_failure"] if "known_failure" in x else "")).replace("|", "/")))
        body.append("")
    L.append("| figure | passed | failed | plot |")
    L.append("|---|---|---|---|")
    L.extend(summary_rows)
    L.append("")
    L.append("Total: %d verdicts passed, %d failed." % tuple(totals))
    L.append("")
    L.extend(body)
    L.extend(study_section(a, m))
    inc = rc.read_json(os.path.join(rc.DATA_REF, "inconsistencies.json")) or {"entries": []}
    L.append("## Inconsistencies in the paper found by the suite")
    L.append("")
    for e in inc["entries"]:
        L.append("### %s (%s)" % (e["title"], e["where"]))
        L.append("")
        L.append(e["statement"])
        L.append("")
        L.append("*Arithmetic:* " + e["arithmetic"])
        L.append("")
        L.append("*Shown by:* " + ", ".join(e["shown_by"]) + ". *Suite uses:* " + e["suite_uses"])
        L.append("")
    with open(out + ".tmp", "w") as f:
        f.write("\n".join(L) + "\n")
    os.replace(out + ".tmp", out)
    print("wrote %s: %d passed, %d failed" % (out, totals[0], totals[1]))


if __name__ == "__main__":
    main()
