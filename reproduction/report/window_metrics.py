#!/usr/bin/python3
"""Tank-treading metrics of runs over one common gamma_t window, for sensitivity studies (time
step, resolution, numerical options) made with runs shorter than a figure case.

rbc-analyze needs whole cycles and decides the motion class; a study of how the numerics move
Phi_LA and the membrane period needs neither, only the same window in every run. Over
[--from, --to] in gamma_t this prints, per run directory (angles.csv from rbc-run; a thinned
archived copy works too):
  - Phi_LA/pi: the mean of phi_LA, in the paper's clockwise frame (sign flipped when the membrane
    turns counter-clockwise, as rbc-analyze's paper_frame), and its standard deviation;
  - gammaT_Mem: 2 pi over the least-squares slope of the unwrapped phi_Mem against gamma_t
    (phi_Mem lives in (-pi/2, pi/2], so it is unwrapped at period pi).
Tsubota & Wada, PRE 81, 011910 (2010): the paper gives Phi_LA = 0.11 pi and gammaT_Mem = 66-68
for the uniform natural state (Sec. III A).

    window_metrics.py [--from 30] [--to 80] [--csv OUT.csv] LABEL=RUN_DIR...
"""
import argparse
import csv
import math
import os
import sys

import numpy as np


def window_metrics(angles_csv, lo, hi):
    """(Phi_LA/pi in the paper frame, its std/pi, gammaT_Mem, samples) over lo <= gamma_t <= hi."""
    d = np.genfromtxt(angles_csv, delimiter=",", names=True)
    if d.size == 0 or "gamma_t" not in d.dtype.names:
        raise ValueError("%s: no angles rows with a gamma_t column" % angles_csv)
    g = np.atleast_1d(d["gamma_t"])
    m = (g >= lo) & (g <= hi)
    if m.sum() < 3:
        raise ValueError("%s: %d rows in gamma_t [%g, %g] (the run ends at %g)" % (angles_csv, m.sum(), lo, hi, g.max()))
    if g[m].max() - g[m].min() < 0.9 * (hi - lo):
        raise ValueError("%s: the rows cover gamma_t %g-%g of the window [%g, %g]"
                         % (angles_csv, g[m].min(), g[m].max(), lo, hi))
    mem = np.unwrap(2.0 * np.atleast_1d(d["phi_Mem_rad"])[m]) / 2.0
    slope = np.polyfit(g[m], mem, 1)[0]
    if slope == 0.0:
        raise ValueError("%s: phi_Mem does not turn in the window" % angles_csv)
    sign = -1.0 if slope > 0 else 1.0  # counter-clockwise runs are the paper's mirror image
    la = np.atleast_1d(d["phi_LA_rad"])[m] / math.pi
    return sign * la.mean(), la.std(), 2.0 * math.pi / abs(slope), int(m.sum())


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--from", dest="lo", type=float, default=30.0, help="window start, gamma_t [-]")
    p.add_argument("--to", dest="hi", type=float, default=80.0, help="window end, gamma_t [-]")
    p.add_argument("--csv", help="also write the table as CSV here")
    p.add_argument("runs", nargs="+", metavar="LABEL=RUN_DIR")
    a = p.parse_args()
    if not a.hi > a.lo >= 0:
        sys.exit("window_metrics.py: need 0 <= --from < --to (got %g, %g)" % (a.lo, a.hi))
    rows = []
    for item in a.runs:
        label, sep, run = item.partition("=")
        if not sep or not label or not run:
            sys.exit("window_metrics.py: '%s' is not LABEL=RUN_DIR" % item)
        path = os.path.join(run, "angles.csv")
        if not os.path.isfile(path):
            sys.exit("window_metrics.py: %s: no angles.csv there" % run)
        try:
            rows.append((label,) + window_metrics(path, a.lo, a.hi))
        except ValueError as e:
            sys.exit("window_metrics.py: %s" % e)
    print("gamma_t window [%g, %g]" % (a.lo, a.hi))
    print("| run | Phi_LA/pi (paper frame) | std/pi | gammaT_Mem | rows |")
    print("|---|---|---|---|---|")
    for label, phi, std, period, n in rows:
        print("| %s | %.4f | %.4f | %.2f | %d |" % (label, phi, std, period, n))
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["run", "Phi_LA_over_pi_paper_frame", "phi_LA_std_over_pi", "gammaT_Mem", "rows",
                        "window_from_gamma_t", "window_to_gamma_t"])
            for r in rows:
                w.writerow(list(r) + [a.lo, a.hi])


if __name__ == "__main__":
    main()
