"""PNG of one figure: ours (lines/markers) with the paper's stated values overlaid (grey bands).

Called by figure_verdicts.py. Angles are shown in the paper's frame (clockwise, Phi_LA > 0):
a counter-clockwise run (our walls follow the paper's stated sense) is mirrored, phi -> -phi.
"""
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import repro_common as rc  # noqa: E402


def _angles(run):
    t, la, mem = [], [], []
    path = os.path.join(run, "angles.csv")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        r = csv.reader(f)
        next(r)
        for row in r:
            t.append(float(row[1]))
            la.append(float(row[2]) / math.pi)
            mem.append(float(row[3]) / math.pi)
    s = rc.read_json(os.path.join(run, "summary.json")) or {}
    sign = -1.0 if (s.get("paper_frame") or {}).get("mirrored") else 1.0
    return t, [sign * x for x in la], [sign * x for x in mem]


def _time_series(f, rows, ax_list, band):
    for ax, row in zip(ax_list, rows):
        data = _angles(rc.run_dir(f.root, f.tier, row["case"]))
        if data is None:
            ax.set_title(row["case"] + ": no run")
            continue
        t, la, mem = data
        ax.plot(t, mem, lw=0.6, color="tab:blue", label=r"$\varphi_{Mem}/\pi$")
        ax.plot(t, la, lw=1.2, color="tab:red", label=r"$\varphi_{LA}/\pi$")
        if band:
            ax.axhspan(band[0], band[1], color="grey", alpha=0.3, label=r"paper $\Phi_{LA}/\pi$")
        ax.set_ylim(-0.55, 0.55)
        ax.set_title("%s: %s" % (row["case"], row.get("motion")), fontsize=8)
        ax.set_xlabel(r"$\dot\gamma t$")
    ax_list[0].legend(fontsize=7, loc="lower right")


def _sweep(f, rows, verdicts, group_key):
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    groups = {}
    for row in rows:
        if row.get("Ca_B") is None:
            continue
        groups.setdefault(row.get(group_key) if group_key else "ours", []).append(row)
    for g, rs in sorted(groups.items(), key=lambda kv: str(kv[0])):
        rs = sorted(rs, key=lambda r: r["Ca_B"])
        if isinstance(g, float):
            g = "%.3g" % g  # (67/50)^2 = 1.7956 reads 1.8, not 1.7956000000000003
        x = [r["Ca_B"] for r in rs]
        for key, mk in (("gammaT_Mem", "o-"), ("gammaT_LA", "s--")):
            axes[0].plot(x, [r[key] if r[key] is not None else float("nan") for r in rs], mk, ms=4, label="%s %s=%s" % (key, group_key or "", g))
        axes[1].plot(x, [r["Phi_LA_over_pi_paper_frame"] if r["Phi_LA_over_pi_paper_frame"] is not None else float("nan") for r in rs], "o-", ms=4, label="Phi_LA %s" % g)
        axes[1].plot(x, [r["Phi_OA_over_pi"] if r["Phi_OA_over_pi"] is not None else float("nan") for r in rs], "s--", ms=4, label="Phi_OA %s" % g)
    for ax in axes:
        ax.set_xscale("log")
        ax.axvline(1.0, color="grey", ls=":", label="paper: transition at Ca_B ~ 1")
        ax.set_xlabel("Ca_B")
        ax.legend(fontsize=6)
    axes[0].set_ylabel(r"$\dot\gamma T$")
    axes[1].set_ylabel(r"$\Phi/\pi$ (paper frame)")
    return fig


def plot(f, rows, verdicts):
    png = os.path.join(f.out, f.fig + ".png")
    if f.fig in ("fig2", "fig3"):
        n = max(1, len(rows))
        fig, axes = plt.subplots(1, n, figsize=(4 * n, 3.2), squeeze=False)
        band = (0.105, 0.115) if f.fig == "fig2" else None
        if rows:
            _time_series(f, rows, list(axes[0]), band)
    elif f.fig == "fig4":
        fig = _sweep(f, rows, verdicts, None)
    elif f.fig == "fig7":
        fig = _sweep(f, [dict(r, group="Re=%g mu'=%g" % (r["reynolds"] or 0, r["viscosity_ratio"] or 0)) for r in rows], verdicts, "group")
    elif f.fig == "fig8":
        fig = _sweep(f, rows, verdicts, "particles_factor")
    elif f.fig == "fig5":
        fig, ax = plt.subplots(figsize=(5, 4))
        from figure_verdicts import read_lines
        lines = read_lines(f.root, f.tier)
        if lines:
            ax.plot([r[0] for r in lines], [r[1] for r in lines], "k--", label="F*_Max = 1.17 (ours)")
            ax.plot([r[0] for r in lines], [r[2] for r in lines], "k:", label="F*_Max = 1.33 (ours)")
        ax.plot([5, 0.5, 0.05], [3.5, 0.5, 0.05], "o", mfc="none", mec="tab:red", ms=8, label="paper transitions (text)")
        pts = [(v["ours"], f.refs[v["ref"]]) for v in verdicts if v["kind"] == "bisection" and v.get("ours") is not None]
        bis = [rc.read_json(p) for p in sorted(__import__("glob").glob(os.path.join(f.out, "bisection_ca*.json")))]
        bis = [b for b in bis if b and b.get("alpha_transition") is not None]
        if bis:
            ax.errorbar([b["ca_b"] for b in bis], [b["alpha_transition"] for b in bis],
                        yerr=[b["bracket_half_width"] for b in bis], fmt="s", color="tab:blue", label="ours (bisection)")
        del pts
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("Ca_B")
        ax.set_ylabel(r"$\alpha$")
        ax.legend(fontsize=7)
    elif f.fig == "fig6":
        fig, ax = plt.subplots(figsize=(5, 4))
        for e, ls in zip(f.spec["elastic_force"], ("-", ":", "-.")):
            path = os.path.join(f.out, e["id"], "elastic_force.csv")
            if os.path.exists(path):
                with open(path) as fh:
                    data = list(csv.reader(fh))[1:]
                ax.plot([float(r[0]) for r in data], [float(r[4]) for r in data], ls, label="ours (Ca_B, alpha) = (%g, %g)" % (e["ca_b"], e["alpha"]))
        ax.axhspan(1.17, 1.33, color="grey", alpha=0.3, label="paper F*_Max 1.17-1.33")
        ax.set_xlabel("L* = L / L_P")
        ax.set_ylabel("F_Mem / F_Fld")
        ax.legend(fontsize=7)
    else:
        return
    verdict_line = "%d pass, %d fail" % (sum(v["status"] == "pass" for v in verdicts), sum(v["status"] != "pass" for v in verdicts))
    import textwrap
    fig.suptitle("\n".join(textwrap.wrap("%s (%s tier): %s" % (f.spec["title"], f.tier, verdict_line), 70)), fontsize=8)
    fig.tight_layout()
    fig.savefig(png + ".tmp.png", dpi=110)
    plt.close(fig)
    os.replace(png + ".tmp.png", png)
