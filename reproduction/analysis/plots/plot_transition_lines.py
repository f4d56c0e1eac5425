#!/usr/bin/python3
"""The F*_Max = const lines of Fig. 5 with the paper's simulated transitions.

usage: plot_transition_lines.py DIR   (DIR holds transition_lines.csv/.json; writes transition_lines.png)
"""
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# Transitions quoted in Sec. III C (the other four of Fig. 5's seven circles are not quoted).
PAPER_TRANSITIONS = [(5.0, 3.5), (0.5, 0.5), (0.05, 0.05)]


def main():
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    d = sys.argv[1]
    path = os.path.join(d, "transition_lines.csv")
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.genfromtxt(path, delimiter=",", skip_header=1, ndmin=2)
    with open(os.path.join(d, "transition_lines.json")) as f:
        meta = json.load(f)
    fig, ax = plt.subplots(figsize=(5, 4))
    styles = ["--", ":", "-.", "-"]
    for n, name in enumerate(header[1:]):
        ax.plot(np.log10(data[:, 0]), data[:, n + 1], styles[n % len(styles)], color="k",
                label=name.replace("alpha_at_F_star_", "F*_Max = "))
    ca, alpha = zip(*PAPER_TRANSITIONS)
    ax.plot(np.log10(ca), alpha, "o", mfc="none", mec="tab:red", label="paper transitions (Sec. III C)")
    ax.set_xlabel(r"$\log_{10} Ca_B$")
    ax.set_ylabel(r"$\alpha$")
    ax.set_title(f"Ca_B→k_B mapping: {meta['mapping']}, {meta['interpolation']}", fontsize=8)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    out = os.path.join(d, "transition_lines.png")
    fig.savefig(out, dpi=130)
    print("wrote", out)


if __name__ == "__main__":
    main()
