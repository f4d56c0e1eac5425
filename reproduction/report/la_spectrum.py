#!/usr/bin/python3
"""Where the long-axis wobble of a non-tumbling run sits in frequency: a diagnostic beside
rbc-analyze's class, not a verdict (the classification rules in data_ref stay as fixed).

A rotational oscillation (Sec. III B) swings phi_LA with T_LA = T_Mem/2, so most of the
variance of phi_LA lies near the frequency 2/T_Mem. Tank-treading with a slow, aperiodic wander
has its variance elsewhere. For each run folder (angles.csv and summary.json, full or thinned by
archive_runs.py) this prints the standard deviation of phi_LA after gamma_t = --from (linear trend
removed), the share of its spectral power (Hann window) within +-25 % of 2/T_Mem, and the strongest period.
Tumbling runs and runs without gammaT_Mem are skipped. Exit status 2 on a missing or unreadable
file, naming it.
"""
import argparse
import csv
import json
import math
import os
import sys

import numpy as np


def fail(message):
    print("la_spectrum.py: " + message, file=sys.stderr)
    sys.exit(2)


def read_run(run):
    try:
        with open(os.path.join(run, "summary.json")) as f:
            summary = json.load(f)
        with open(os.path.join(run, "angles.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        g = np.array([float(r["gamma_t"]) for r in rows])
        phi = np.array([float(r["phi_LA_rad"]) for r in rows])
    except (OSError, ValueError, KeyError) as e:
        fail("%s: %s" % (run, e))
    return summary, g, phi


def wobble(g, phi, period_mem, start):
    keep = g > start
    if keep.sum() < 16:
        return None
    g, phi = g[keep], phi[keep]
    x = phi - np.polyval(np.polyfit(g, phi, 1), g)
    step = np.median(np.diff(g))  # archived series are uniform in gamma_t (every n-th step)
    f = np.fft.rfftfreq(len(x), d=step)
    power = np.abs(np.fft.rfft(x * np.hanning(len(x)))) ** 2  # Hann: little leakage out of the band
    power[0] = 0.0
    # +-25 %: T_LA/T_Mem from 0.4 to 0.67, wider than the Hann main lobe (+-2 bins) of a window
    # of 160 gamma_t or more
    band = (f > 0.75 * 2 / period_mem) & (f < 1.25 * 2 / period_mem)
    return x.std() / math.pi, power[band].sum() / power.sum(), 1 / f[np.argmax(power)]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("runs", nargs="+", help="run folders (with angles.csv and summary.json)")
    p.add_argument("--from", dest="start", type=float, default=40.0, help="skip the start-up before this gamma_t")
    a = p.parse_args()
    rows = []
    for run in a.runs:  # every file read before anything is printed
        summary, g, phi = read_run(run)
        period = summary.get("gammaT_Mem")
        if summary.get("motion") == "tumbling" or not period:
            continue
        name = os.path.basename(run.rstrip("/"))
        w = wobble(g, phi, period, a.start)
        if w is None:
            rows.append("| %s | %s | %.1f | too short after gamma_t = %g | | |" % (name, summary.get("motion"), period, a.start))
        else:
            rows.append("| %s | %s | %.1f | %.4f | %.2f | %.1f |" % ((name, summary.get("motion"), period) + w))
    print("| run | motion | γ̇T_Mem | std φ_LA /π | share of φ_LA power at T_Mem/2 ± 25 % | strongest period γ̇t |")
    print("|---|---|---|---|---|---|")
    print("\n".join(rows))

if __name__ == "__main__":
    main()
