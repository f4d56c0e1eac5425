#!/usr/bin/python3
"""Configure-time helper: turn reproduction/cases/manifest.json into CMake lists (one file),
so CMakeLists.txt declares exactly the cases the Snakefile runs."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import repro_common as rc  # noqa: E402


def main():
    out = sys.argv[1]
    m = rc.load_manifest()
    lines = ["# generated from %s by %s" % (rc.MANIFEST, os.path.basename(__file__))]
    lines.append("set(REPRO_TIERS %s)" % " ".join(m["tiers"]))
    lines.append("set(REPRO_FIGURES %s)" % " ".join(m["figures"]))
    figures_json = os.path.join(rc.DATA_REF, "figures.json")
    figdoc = rc.read_json(figures_json)
    if not figdoc or "checks" not in figdoc:
        sys.exit("manifest_to_cmake.py: %s is missing, not JSON, or has no 'checks'" % figures_json)
    checks = figdoc["checks"]
    for tier, t in m["tiers"].items():
        # fig5.no_intermittency reads the mode census of Fig. 4's alpha = 1 runs: only a tier
        # that has the check makes the Fig. 5 verdict wait for them (the Snakefile does the same).
        census = any(c["kind"] == "no_intermittency" and tier in c["tiers"] for c in checks)
        lines.append("set(REPRO_%s_FIG5_READS_FIG4 %s)" % (tier, "TRUE" if census else "FALSE"))
        cases = []
        for fig, spec in m["figures"].items():
            fc = spec["runs"].get(tier, [])
            lines.append("set(REPRO_%s_%s_CASES %s)" % (tier, fig, " ".join(fc)))
            for c in fc:
                if c not in cases:
                    cases.append(c)
        bis = m["figures"]["fig5"]["bisection"]
        bis_ca = [repr(float(x)).rstrip("0").rstrip(".") for x in bis["ca_b"]] if tier in bis["tiers"] else []
        lines.append("set(REPRO_%s_BISECT_CA_B %s)" % (tier, " ".join(bis_ca)))
        shapes = set(rc.particles_needed(m, tier, cases)) | {m["reference_resolution"]["membrane_particles"]}
        if bis_ca:
            base = bis["base_case"][:-5].replace("/", "_")
            shapes |= set(rc.particles_needed(m, tier, [base]))
            lines.append("set(REPRO_%s_BISECT_SHAPE %d)" % (tier, rc.particles_needed(m, tier, [base])[0]))
        lines.append("set(REPRO_%s_CASES %s)" % (tier, " ".join(cases)))
        lines.append("set(REPRO_%s_SHAPES %s)" % (tier, " ".join(str(n) for n in sorted(shapes))))
        lines.append("set(REPRO_%s_LABEL %s)" % (tier, t["label"]))
        lines.append("set(REPRO_%s_TIMEOUT %d)" % (tier, t["run_timeout_s"]))
        lines.append("set(REPRO_%s_ANALYZE_ARGS %s)" % (tier, " ".join(t["analyze_args"])))
        for c in cases:
            n = rc.particles_needed(m, tier, [c])[0]
            figs = [f for f, s in m["figures"].items() if c in s["runs"].get(tier, [])]
            lines.append("set(REPRO_%s_%s_SHAPE %d)" % (tier, c, n))
            lines.append("set(REPRO_%s_%s_FIGS %s)" % (tier, c, " ".join(figs)))
    ef = m["figures"]["fig6"]["elastic_force"]
    lines.append("set(REPRO_EF_IDS %s)" % " ".join(e["id"] for e in ef))
    for e in ef:
        lines.append("set(REPRO_EF_%s_ARGS --ca-b %r --alpha %r)" % (e["id"], float(e["ca_b"]), float(e["alpha"])))
    text = "\n".join(lines) + "\n"
    if not os.path.exists(out) or open(out).read() != text:
        with open(out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
