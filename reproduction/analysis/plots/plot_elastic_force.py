#!/usr/bin/python3
"""F_Mem/F_Fld against L* (Fig. 6) for one or more `rbc-analyze elastic-force` output folders.

usage: plot_elastic_force.py OUT_PNG DIR [DIR ...]
Each DIR holds elastic_force.csv and elastic_force.json.
"""
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    if len(sys.argv) < 3:
        raise SystemExit(__doc__)
    out_png, dirs = sys.argv[1], sys.argv[2:]
    fig, ax = plt.subplots(figsize=(6, 4.2))
    styles = ["-", ":", "--", "-."]
    for n, d in enumerate(dirs):
        data = np.genfromtxt(os.path.join(d, "elastic_force.csv"), delimiter=",", names=True)
        with open(os.path.join(d, "elastic_force.json")) as f:
            meta = json.load(f)
        label = (f"(Ca_B, α) = ({meta['ca_b']:g}, {meta['alpha']:g}): "
                 f"F*_Max = {meta['F_star_max']:.3f} [{meta['mapping']}, {meta['interpolation']}]")
        ax.plot(data["L_star"], data["F_star"], styles[n % len(styles)], color="k", lw=1.2, label=label)
    for level in (1.17, 1.33):
        ax.axhline(level, color="tab:red", lw=0.8, ls="--")
    ax.text(1.0, 1.33, " 1.17–1.33 (paper)", color="tab:red", fontsize=7, va="bottom", ha="right")
    ax.axhline(0, color="0.5", lw=0.5)
    ax.set_xlim(0, 1)
    ax.set_xlabel(r"$L^* = L/L_P$")
    ax.set_ylabel(r"$F_{Mem}/F_{Fld}$")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.2))
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out_png, dpi=130)
    print("wrote", out_png)


if __name__ == "__main__":
    main()
