#!/usr/bin/python3
"""Angle plot (Figs. 2-3 style) and membrane snapshots with the marker for one run directory.

usage: plot_motion.py RUN_DIR [SUMMARY_JSON]
Writes RUN_DIR/angles.png (with a second panel of the Taylor deformation D where angles.csv has
the taylor_deformation column) and, if RUN_DIR/membrane.pvd exists, RUN_DIR/membrane_snapshots.png.
Called by `rbc-analyze RUN_DIR` after summary.json is written; runs with Debian's /usr/bin/python3.
"""
import json
import os
import sys
import xml.etree.ElementTree as ET

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_angles(path):
    """t_s, gamma_t, phi_LA, phi_Mem and D (None if the run did not write taylor_deformation)."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    if header[:4] != ["t_s", "gamma_t", "phi_LA_rad", "phi_Mem_rad"]:
        raise SystemExit(f"{path}: unexpected header {header[:4]}")
    columns = [0, 1, 2, 3] + ([header.index("taylor_deformation")] if "taylor_deformation" in header else [])
    data = np.genfromtxt(path, delimiter=",", skip_header=1, usecols=columns, ndmin=2)
    return data[:, 0], data[:, 1], data[:, 2], data[:, 3], (data[:, 4] if len(columns) > 4 else None)


def broken_at_wraps(y, jump=0.5):
    """y/pi with NaN inserted where the (-1/2, 1/2] angle wraps, so no vertical lines are drawn."""
    y = np.asarray(y, dtype=float)
    out = y.copy()
    out[1:][np.abs(np.diff(y)) > jump] = np.nan
    return out


def angle_plot(run_dir, summary):
    t_s, gt, la, mem, deformation = read_angles(os.path.join(run_dir, "angles.csv"))
    if deformation is None:
        fig, ax = plt.subplots(figsize=(8, 3.2))
    else:
        fig, (ax, ax_d) = plt.subplots(2, 1, figsize=(8, 4.8), sharex=True, height_ratios=[2, 1])
        ax_d.plot(gt, deformation, color="tab:blue", lw=1.0)
        ax_d.set_ylabel("D = (a-b)/(a+b)")
        ax_d.grid(alpha=0.3)
    ax.plot(gt, broken_at_wraps(la / np.pi), color="k", lw=1.2, label=r"$\varphi_{LA}/\pi$")
    ax.plot(gt, broken_at_wraps(mem / np.pi), color="tab:red", lw=1.0, label=r"$\varphi_{Mem}/\pi$")
    (ax if deformation is None else ax_d).set_xlabel(r"$\dot\gamma t$")
    ax.set_ylabel(r"$\varphi/\pi$")
    ax.set_ylim(-0.55, 0.55)
    ax.set_yticks([-0.5, -0.25, 0, 0.25, 0.5])
    ax.grid(alpha=0.3)
    title = os.path.basename(os.path.normpath(run_dir))
    if summary:
        start = summary.get("transient_discarded_gamma_t")
        if start:
            ax.axvspan(gt[0], start, color="0.9", zorder=0, label="discarded")
            if deformation is not None:
                ax_d.axvspan(gt[0], start, color="0.9", zorder=0)
        parts = [summary.get("motion", "?")]
        for key, fmt in (("gammaT_Mem", "{:.1f}"), ("gammaT_LA", "{:.1f}"), ("Phi_LA_over_pi", "{:.3f}"),
                         ("Phi_OA_over_pi", "{:.3f}")):
            if summary.get(key) is not None:
                parts.append(key + " = " + fmt.format(summary[key]))
        if summary.get("motion") == "undetermined" and summary.get("reason"):
            parts.append(summary["reason"][:110])
        title += "\n" + ", ".join(parts)
    ax.set_title(title, fontsize=9)
    ax.legend(loc="upper right", fontsize=8, ncol=3)
    fig.tight_layout()
    out = os.path.join(run_dir, "angles.png")
    fig.savefig(out, dpi=130)
    plt.close(fig)
    print("wrote", out)
    return t_s, gt


def read_pvd(path):
    root = ET.parse(path).getroot()
    frames = []
    for ds in root.iter("DataSet"):
        frames.append((float(ds.get("timestep", "0")), os.path.join(os.path.dirname(path), ds.get("file"))))
    return sorted(frames)


def snapshot_plot(run_dir, t_s, gt, count=8):
    pvd = os.path.join(run_dir, "membrane.pvd")
    if not os.path.exists(pvd):
        print("skipped membrane snapshots: no membrane.pvd in", run_dir)
        return
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    frames = read_pvd(pvd)
    if not frames:
        raise SystemExit(f"{pvd}: no DataSet entries")
    picks = sorted(set(np.linspace(0, len(frames) - 1, min(count, len(frames))).round().astype(int)))
    rate = gt[-1] / t_s[-1] if len(t_s) and t_s[-1] > 0 else None
    fig, ax = plt.subplots(figsize=(1.6 * len(picks) + 1, 2.4))
    spacing = None
    for n, k in enumerate(picks):
        t, path = frames[k]
        reader = vtk.vtkXMLPolyDataReader()
        reader.SetFileName(path)
        reader.Update()
        poly = reader.GetOutput()
        if poly.GetNumberOfPoints() == 0:
            raise SystemExit(f"{path}: no points")
        xy = vtk_to_numpy(poly.GetPoints().GetData())[:, :2] * 1e6
        xy = xy - xy.mean(axis=0)
        if spacing is None:
            spacing = 1.25 * (xy[:, 0].max() - xy[:, 0].min() + 1e-9)
        closed = np.vstack([xy, xy[:1]])
        ax.plot(closed[:, 0] + n * spacing, closed[:, 1], color="k", lw=1)
        pd = poly.GetPointData()
        for a in range(pd.GetNumberOfArrays()):
            name = pd.GetArrayName(a) or ""
            if "marker" in name.lower():
                flag = vtk_to_numpy(pd.GetArray(a)).reshape(len(xy), -1)[:, 0]
                m = np.nonzero(flag > 0.5)[0]
                ax.plot(xy[m, 0] + n * spacing, xy[m, 1], "o", color="tab:red", ms=5)
        label = f"$\\dot\\gamma t$ = {t * rate:.1f}" if rate else f"t = {t:.3g} s"
        ax.text(n * spacing, xy[:, 1].min() - 0.8, label, ha="center", va="top", fontsize=7)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title("membrane snapshots (red: marker for $\\varphi_{Mem}$)", fontsize=9)
    fig.tight_layout()
    out = os.path.join(run_dir, "membrane_snapshots.png")
    fig.savefig(out, dpi=130)
    plt.close(fig)
    print("wrote", out)


def main():
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    run_dir = sys.argv[1]
    summary = None
    if len(sys.argv) > 2 and os.path.exists(sys.argv[2]):
        with open(sys.argv[2]) as f:
            summary = json.load(f)
    t_s, gt = angle_plot(run_dir, summary)
    snapshot_plot(run_dir, t_s, gt)


if __name__ == "__main__":
    main()
