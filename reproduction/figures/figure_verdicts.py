#!/usr/bin/python3
"""One figure of Tsubota & Wada (2010) in one tier: its data as CSV, a PNG with ours and the
paper's values overlaid, and a verdict per reference value (data_ref/figures.json checks).

Reads only files: the run directories' summary.json / repro_case.json (rbc-analyze,
run_case.py), the Fig. 6 elastic-force JSON/CSV, the Fig. 5 transition lines and bisection
results. Writes ROOT/TIER/figures/FIG/{FIG.csv, FIG.png, verdicts.json} and exits 1 if any
verdict fails or has no result (a missing run is a failure, never a pass).
"""
import argparse
import csv
import glob
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import repro_common as rc  # noqa: E402


def load_references():
    refs = {}
    for path in glob.glob(os.path.join(rc.DATA_REF, "*.json")):
        doc = rc.read_json(path) or {}
        for e in doc.get("entries", []):
            e = dict(e)
            e["_file"] = os.path.basename(path)
            refs[e["id"]] = e
    return refs


def dig(d, dotted):
    for part in dotted.split("."):
        if not isinstance(d, dict) or part not in d:
            return None
        d = d[part]
    return d


def tol_of(tolerance, value):
    if not tolerance:
        return 0.0
    if "abs" in tolerance:
        return float(tolerance["abs"])
    if "rel" in tolerance:
        return float(tolerance["rel"]) * abs(float(value))
    return 0.0


class Figure:
    def __init__(self, root, tier, fig):
        self.root, self.tier, self.fig = root, tier, fig
        self.manifest = rc.load_manifest()
        self.spec = self.manifest["figures"][fig]
        self.out = rc.figure_dir(root, tier, fig)
        os.makedirs(self.out, exist_ok=True)
        self.refs = load_references()
        self.figdoc = rc.read_json(os.path.join(rc.DATA_REF, "figures.json"))

    def summary(self, case):
        """(summary.json, repro_case.json) of the case's run; no summary for a run made with settings other
        than the tier's (rc.settings_mismatch), which is judged as not run (self.missing says why)."""
        d = rc.run_dir(self.root, self.tier, case)
        s, meta = rc.read_json(os.path.join(d, "summary.json")), rc.read_json(os.path.join(d, "repro_case.json"))
        return (None, meta) if self.stale(case) else (s, meta)

    def stale(self, case):
        """Why the case's run is not one of this tier (made with other settings, rc.settings_mismatch),
        or None: also for a case without a run, or with a run that has no repro_case.json."""
        why = rc.case_run_mismatch(self.manifest, self.tier, case, rc.run_dir(self.root, self.tier, case))
        return None if why is None else "stale run of %s, not judged: %s" % (case, why)

    def missing(self, case):
        """Why the case has no summary to judge."""
        return self.stale(case) or "no summary.json for %s (run or analysis missing)" % case

    def bisection(self, path):
        """A Fig. 5 bisection result and None, or None and why it cannot be judged (missing, or one of its
        runs made with settings other than the tier's)."""
        b = rc.read_json(path)
        if b is None:
            return None, "no bisection result %s" % os.path.basename(path)
        for run in b.get("runs", []):
            why = rc.bisection_run_mismatch(self.manifest, self.tier, run["run_dir"])
            if why is not None:
                return None, "stale bisection at Ca_B = %g, not judged: run %s %s" % (
                    b.get("ca_b"), os.path.basename(run["run_dir"]), why)
        return b, None

    def quantity(self, case, name):
        s, _ = self.summary(case)
        if s is None:
            return None, self.missing(case)
        v = dig(s, name)
        if v is None:
            return None, "%s: %s is null (motion %s: %s)" % (case, name, s.get("motion"), s.get("reason", ""))
        return v, None

    # ---- the check kinds of data_ref/figures.json ----
    def judge(self, chk):
        ref = self.refs.get(chk["ref"])
        if ref is None:
            return {"status": "fail", "detail": "reference entry %s not found in data_ref" % chk["ref"]}
        tolerance = chk.get("quick_tolerance") if self.tier == "quick" and "quick_tolerance" in chk else ref.get("tolerance", {})
        kind = chk["kind"]
        r = {"tolerance": tolerance, "ref_file": ref["_file"]}
        if kind == "class":
            v, err = self.quantity(chk["cases"][0], "motion")
            want = ref.get("text")
            r.update(paper=want, ours=v)
            if err:
                return dict(r, status="fail", detail=err)
            s, _ = self.summary(chk["cases"][0])
            return dict(r, status="pass" if v == want else "fail", detail=s.get("reason", ""))
        if kind in ("value", "range", "ratio"):
            if kind == "ratio":
                a, e1 = self.quantity(chk["cases"][0], chk["quantity"])
                b, e2 = self.quantity(chk["cases"][1], chk["quantity"])
                v, err = (a / b if a is not None and b not in (None, 0) else None), (e1 or e2)
            else:
                v, err = self.quantity(chk["cases"][0], chk["quantity"])
            if "value" in ref:
                lo = hi = float(ref["value"])
                paper = ref["value"]
            else:
                lo, hi = float(ref["min"]), float(ref["max"])
                paper = "%g-%g" % (lo, hi)
            t = tol_of(tolerance, (lo + hi) / 2)
            r.update(paper=paper, allowed=[lo - t, hi + t], ours=v)
            if err or v is None:
                return dict(r, status="fail", detail=err or "no value")
            return dict(r, status="pass" if lo - t <= v <= hi + t else "fail")
        if kind == "spread":
            vals = [self.quantity(c, chk["quantity"]) for c in chk["cases"]]
            errs = [e for _, e in vals if e]
            if errs:
                return dict(r, status="fail", paper="spread <= %g" % ref["max"], ours=None, detail="; ".join(errs))
            xs = [v for v, _ in vals]
            sp = max(xs) - min(xs)
            return dict(r, paper="spread <= %g" % ref["max"], ours=sp, status="pass" if sp <= float(ref["max"]) else "fail")
        if kind == "F_star":
            ef = rc.read_json(os.path.join(rc.figure_dir(self.root, self.tier, "fig6"), chk["elastic_force"], "elastic_force.json"))
            lo, hi = float(ref["min"]), float(ref["max"])
            t = tol_of(tolerance, (lo + hi) / 2)
            r.update(paper="%g-%g" % (lo, hi), allowed=[lo - t, hi + t])
            if ef is None:
                return dict(r, status="fail", ours=None, detail="no elastic_force.json")
            v = ef["F_star_max"]
            return dict(r, ours=v, status="pass" if lo - t <= v <= hi + t else "fail",
                        detail="mapping %s, interpolation sensitivity %.3g" % (ef.get("mapping"), dig(ef, "sensitivity.relative_spread") or float("nan")))
        if kind == "F_star_trend":
            vals = [dig(rc.read_json(os.path.join(rc.figure_dir(self.root, self.tier, "fig6"), e, "elastic_force.json")) or {}, "F_star_max")
                    for e in chk["elastic_force"]]
            r.update(paper=ref.get("text"), ours=vals)
            if None in vals:
                return dict(r, status="fail", detail="elastic_force.json missing")
            return dict(r, status="pass" if vals[0] < vals[1] else "fail", detail=chk["how"])
        if kind == "line_trend":
            lines = read_lines(self.root, self.tier)
            if lines is None:
                return dict(r, status="fail", ours=None, detail="no transition_lines.csv")
            ok = all(p[0] < q[0] and p[1] < q[1] and p[2] < q[2] for p, q in zip(lines, lines[1:]))
            r.update(paper=ref.get("text"), ours="alpha(1.17) %.3g..%.3g, alpha(1.33) %.3g..%.3g over Ca_B %.3g..%.3g" % (
                lines[0][1], lines[-1][1], lines[0][2], lines[-1][2], lines[0][0], lines[-1][0]))
            return dict(r, status="pass" if ok else "fail", detail=chk["how"])
        if kind == "line_bracket":
            lines = read_lines(self.root, self.tier)
            if lines is None:
                return dict(r, status="fail", ours=None, detail="no transition_lines.csv")
            a17, a133 = interp_lines(lines, chk["ca_b"])
            t = tol_of(tolerance, ref["value"])
            r.update(paper=ref["value"], ours=[a17, a133], allowed=[a17 - t, a133 + t])
            return dict(r, status="pass" if a17 - t <= float(ref["value"]) <= a133 + t else "fail",
                        detail="alpha on the F*=1.17 / 1.33 lines at Ca_B = %g" % chk["ca_b"])
        if kind == "bisection":
            b, why = self.bisection(os.path.join(self.out, "bisection_ca%g.json" % chk["ca_b"]))
            if b is None or b.get("alpha_transition") is None:
                return dict(r, status="fail", paper=ref["value"], ours=None, detail=why or b.get("reason", "no transition"))
            t = tol_of(tolerance, ref["value"]) + b["bracket_half_width"]
            v = b["alpha_transition"]
            return dict(r, paper=ref["value"], ours=v, allowed=[ref["value"] - t, ref["value"] + t],
                        status="pass" if abs(v - ref["value"]) <= t else "fail")
        if kind == "bisection_trend":
            pts = []
            for path in glob.glob(os.path.join(self.out, "bisection_ca*.json")):
                b, _ = self.bisection(path)
                if b and b.get("alpha_transition") is not None:
                    pts.append((b["ca_b"], b["alpha_transition"]))
            pts.sort()
            n = len(self.spec["bisection"]["ca_b"])
            ok = len(pts) == n and all(p[1] < q[1] for p, q in zip(pts, pts[1:]))
            return dict(r, paper=ref.get("text"), ours=pts, status="pass" if ok else "fail",
                        detail="%d of %d Ca_B values bisected" % (len(pts), n))
        if kind == "no_intermittency":
            return self.judge_no_intermittency(chk, ref, r)
        if kind == "trend":
            pts = []
            for c in chk["cases"]:
                s, meta = self.summary(c)
                if s is None:
                    return dict(r, status="fail", paper=ref.get("text"), ours=None, detail=self.missing(c))
                if chk["among"] == "any" or s.get("motion") == chk["among"]:
                    pts.append((meta["physical"]["Ca_B"], [dig(s, q) for q in [chk["quantity"]] + chk.get("also", [])]))
            pts.sort()
            direction = chk.get("direction", "decreasing_with_Ca_B")
            if direction not in ("decreasing_with_Ca_B", "increasing_with_Ca_B"):
                return dict(r, status="fail", paper=ref.get("text"), ours=None,
                            detail="check %s: unknown direction '%s'" % (chk["id"], direction))
            if any(v is None for _, vals in pts for v in vals):
                return dict(r, status="fail", paper=ref.get("text"), ours=pts,
                            detail="a quantity is null (run without it, or not measured for its motion)")
            up = direction == "increasing_with_Ca_B"
            ok = len(pts) >= 2 and all(all((b > a) if up else (a > b) for a, b in zip(p[1], q[1]))
                                       for p, q in zip(pts, pts[1:]))
            return dict(r, paper=ref.get("text"), ours=pts, status="pass" if ok else "fail",
                        detail="%d cases %s, %s" % (len(pts), "in all" if chk["among"] == "any" else "classified " + chk["among"],
                                                    direction.replace("_", " ")))
        return {"status": "fail", "detail": "unknown check kind " + kind}

    def judge_no_intermittency(self, chk, ref, r):
        """Passes if no run of the listed cases (and, with bisection_runs, of every Fig. 5 bisection)
        alternates between the two modes: at least two switches between turning and bounded half
        membrane cycles in its mode census (rbc-analyze's motion_segments.json; CLASSIFICATION.md),
        i.e. T..B..T or B..T..B, "the two modes occur alternately" (Sec. IV). A single switch is
        listed but not counted: it may be the cell settling (e.g. one start-up tumble and then
        oscillation) or the start of an alternation that a longer run would show. A run without a
        census fails the check: nothing is assumed about it."""
        dirs = [rc.run_dir(self.root, self.tier, c) for c in chk["cases"]]
        stale = [why for why in map(self.stale, chk["cases"]) if why]
        if chk.get("bisection_runs"):
            for path in sorted(glob.glob(os.path.join(rc.figure_dir(self.root, self.tier, "fig5"), "bisection_ca*.json"))):
                b, why = self.bisection(path)
                if why is not None:
                    stale.append(why)
                dirs += [run["run_dir"] for run in (b or {}).get("runs", [])]
        if stale:
            return dict(r, status="fail", paper=ref.get("text"), ours=None, detail="; ".join(stale))
        missing, alternating, one_switch, undetermined = [], [], [], []
        for d in dirs:
            census = rc.read_json(os.path.join(d, "motion_segments.json"))
            name = os.path.basename(d)
            if census is None:
                missing.append(name)
            elif not census.get("determined"):
                undetermined.append("%s (%s)" % (name, census.get("reason")))
            elif census.get("mode_switches", 0) >= 2:
                alternating.append("%s: %s" % (name, census.get("modes")))
            elif census.get("mode_switches", 0) == 1:
                one_switch.append("%s: %s" % (name, census.get("modes")))
        judged = len(dirs) - len(missing) - len(undetermined)
        r.update(paper=ref.get("text"), ours=alternating or "none of %d runs" % judged)
        detail = "%d runs; alternating (>= 2 switches) in %d; one switch in %d%s; census undetermined for %d%s" % (
            len(dirs), len(alternating), len(one_switch), (" (" + "; ".join(one_switch) + ")") if one_switch else "",
            len(undetermined), (": " + "; ".join(undetermined)) if undetermined else "")
        if missing:
            return dict(r, status="fail", detail="no motion_segments.json for %s (run rbc-analyze segments RUN_DIR); %s" % (
                ", ".join(missing), detail))
        return dict(r, status="pass" if not alternating else "fail", detail=detail)

    def verdicts(self):
        out = []
        for chk in self.figdoc["checks"]:
            if chk["figure"] != self.fig or self.tier not in chk["tiers"]:
                continue
            v = self.judge(chk)
            v.update(id=chk["id"], ref=chk["ref"], kind=chk["kind"], cases=chk["cases"])
            out.append(v)
        return out

    def table(self):
        rows = []
        for c in self.spec["runs"].get(self.tier, []):
            s, meta = self.summary(c)
            phys = (meta or {}).get("physical", {})
            row = {"case": c, "Ca_B": phys.get("Ca_B"), "alpha": phys.get("alpha"),
                   "natural_state": phys.get("natural_state"), "theta0_uniform_over_pi": phys.get("theta0_uniform_over_pi"),
                   "reynolds": phys.get("reynolds"), "viscosity_ratio": phys.get("viscosity_ratio"),
                   "particles_factor": phys.get("particles_factor"), "d0_m": phys.get("d0_m"),
                   "membrane_particles": phys.get("membrane_particles"), "wall_time_s": (meta or {}).get("wall_time_s")}
            s = s or {}
            for k in ["motion", "gammaT_Mem", "gammaT_Mem_spread", "gammaT_LA", "gammaT_LA_spread",
                      "Phi_OA_over_pi", "T_LA_over_T_Mem", "cycles_Mem", "membrane_sense"]:
                row[k] = s.get(k)
            row["Phi_LA_over_pi_paper_frame"] = dig(s, "paper_frame.Phi_LA_over_pi")
            if self.stale(c):
                row["motion"] = "stale: other settings than the tier's"
            census = (rc.read_json(os.path.join(rc.run_dir(self.root, self.tier, c), "motion_segments.json")) or {}) if s else {}
            row["modes_per_half_cycle"] = census.get("modes") if census.get("determined") else None
            rows.append(row)
        return rows


def read_lines(root, tier):
    path = os.path.join(rc.figure_dir(root, tier, "fig5"), "lines", "transition_lines.csv")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return [[float(x) for x in r] for r in list(csv.reader(f))[1:]]


def interp_lines(lines, ca):
    """alpha on both lines at Ca_B = ca, linear in log Ca_B."""
    x = [math.log(r[0]) for r in lines]
    lc = math.log(ca)
    for i in range(len(x) - 1):
        if x[i] - 1e-12 <= lc <= x[i + 1] + 1e-12:
            w = (lc - x[i]) / (x[i + 1] - x[i])
            return tuple(lines[i][j] + w * (lines[i + 1][j] - lines[i][j]) for j in (1, 2))
    raise ValueError("Ca_B %g outside the transition lines" % ca)


def write_csv(path, rows):
    if not rows:
        return
    with open(path + ".tmp", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    os.replace(path + ".tmp", path)


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--root", required=True)
    p.add_argument("--tier", required=True)
    p.add_argument("--figure", required=True)
    p.add_argument("--no-plot", action="store_true")
    a = p.parse_args()
    f = Figure(a.root, a.tier, a.figure)
    rows = f.table()
    write_csv(os.path.join(f.out, a.figure + ".csv"), rows)
    verdicts = f.verdicts()
    plot_status = "skipped"
    if not a.no_plot:
        try:
            import figure_plots
            figure_plots.plot(f, rows, verdicts)
            plot_status = "written"
        except Exception as e:  # a plot failure is reported, it does not hide the verdicts
            plot_status = "failed: %s" % e
    # Known failures (data_ref/figures.json "known_failures", strict): a verdict listed there for
    # this tier still shows FAIL everywhere; the test fails on any other failure, and also when a
    # known failure starts to pass (so the list cannot go stale).
    known = {k["id"]: k for k in f.figdoc.get("known_failures", []) if k["tier"] == a.tier}
    for v in verdicts:
        if v["id"] in known:
            v["known_failure"] = known[v["id"]]["evidence"]
            if v["status"] == "pass":
                v["status"] = "unexpected-pass"
    n_fail = sum(v["status"] != "pass" for v in verdicts)
    n_gate = sum(v["status"] != "pass" and "known_failure" not in v or v["status"] == "unexpected-pass" for v in verdicts)
    rc.write_json_atomically(os.path.join(f.out, "verdicts.json"),
                             {"figure": a.figure, "tier": a.tier, "title": f.spec["title"], "rows": rows,
                              "verdicts": verdicts, "passed": len(verdicts) - n_fail, "failed": n_fail,
                             "failed_not_known": n_gate,
                              "plot": plot_status})
    for v in verdicts:
        print("%-4s %-45s paper %-14s ours %s %s" % (v["status"].upper() + (" (known)" if "known_failure" in v else ""), v["id"], v.get("paper"),
                                                   json.dumps(v.get("ours")), v.get("detail", "")))
    print("%s (%s): %d verdicts, %d passed, %d failed (%d of them listed as known failures); plot %s" % (
        a.figure, a.tier, len(verdicts), len(verdicts) - n_fail, n_fail, n_fail - n_gate, plot_status))
    # The figure's PNG is one of its results: a plot that failed fails the test too (after the
    # verdicts and their JSON are written, so the numbers are not lost with it).
    if plot_status.startswith("failed"):
        print("figure_verdicts.py: %s plot %s" % (a.figure, plot_status), file=sys.stderr)
    sys.exit(1 if n_gate or plot_status.startswith("failed") else 0)


if __name__ == "__main__":
    main()
