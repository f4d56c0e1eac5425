#!/usr/bin/python3
"""Drift curves of issue 9: enclosed area and inner-fluid mean number density against time,
next to the paper's constant-area assumption (Tsubota & Wada 2010, Sec. II C: "the number of
computed particles of the inner fluid is always constant, ensuring a constant area").

usage: plot_drift.py OUT.png RUN_DIR[=LABEL] ...
Each RUN_DIR holds an rbc-run angles.csv. Area drift is A/A(0) - 1; the density drift is
relative to the first step's value (step 0 is written before any number density exists)."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

# The bounds of test_coupled_conservation.cpp: mean inner density at rest within 0.5 %; local
# inner |n - n0|/n0 below w(d0)/n0 of the r_e = 2.1 d0 kernel (there computed from the kernel).
REST_MEAN_DENSITY_BOUND_PERCENT = 0.5
LOCAL_DENSITY_BOUND = 0.168


def read(run_dir):
    with open(f"{run_dir}/angles.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    if len(rows) < 3:
        sys.exit(f"plot_drift.py: {run_dir}/angles.csv has {len(rows)} rows; need at least 3")
    t = [float(r["t_s"]) for r in rows]
    area = [float(r["area_m2"]) for r in rows]
    mean = [float(r["inner_density_mean_deviation"]) for r in rows]
    local = [float(r["inner_density_max_deviation"]) for r in rows]
    return t, area, mean, local


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out = sys.argv[1]
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=False)
    for arg in sys.argv[2:]:
        run_dir, _, label = arg.partition("=")
        t, area, mean, local = read(run_dir)
        label = label or run_dir
        t_ms = [1e3 * x for x in t]
        axes[0].plot(t_ms, [100 * (a / area[0] - 1) for a in area], label=label, lw=0.8)
        axes[1].plot(t_ms[1:], [100 * ((1 + m) / (1 + mean[1]) - 1) for m in mean[1:]], label=label, lw=0.8)
        axes[2].plot(t_ms[1:], local[1:], label=label, lw=0.8)
    axes[0].axhline(0, color="k", ls="--", lw=1, label="paper: constant area")
    axes[0].set_ylabel("area drift A/A0 - 1 [%]")
    axes[1].axhline(0, color="k", ls="--", lw=1)
    for b in (-REST_MEAN_DENSITY_BOUND_PERCENT, REST_MEAN_DENSITY_BOUND_PERCENT):
        axes[1].axhline(b, color="r", ls=":", lw=1, label="bound at rest" if b > 0 else None)
    axes[1].set_ylabel("inner mean n drift [%]")
    axes[2].set_ylabel("inner max |n - n0|/n0 [1]")
    axes[2].axhline(LOCAL_DENSITY_BOUND, color="r", ls=":", lw=1, label="bound w(d0)/n0")
    for ax in axes:
        ax.set_xlabel("t [ms]")
        ax.grid(alpha=0.3)
    for ax in axes:
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main()
