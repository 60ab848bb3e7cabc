#!/usr/bin/python3
"""Plots of `alight envelope`'s CSV, in the manner of the paper's figure 6.

    plot_envelope.py ENVELOPE.csv OUT_DIR

envelope_position.png: horizontal and vertical RMS position error against
range, for a few elevations, paper method (dashed) and end-to-end on rendered
frames (solid); envelope_attitude.png: attitude RMS error and the detection
rate likewise. Each point is the RMS over the azimuths (weighted by the
detections at each).
"""

import csv
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            rows.append({
                "method": r["method"],
                "range": float(r["range_m"]),
                "elevation": float(r["elevation_deg"]),
                "n": int(r["n"]),
                "detected": int(r["detected"]),
                "h": float(r["horiz_rms_m"]),
                "v": float(r["vert_rms_m"]),
                "a": float(r["att_rms_deg"]),
            })
    return rows


def curves(rows, method, elevation, key):
    """range -> RMS over azimuths of `key` (None where nothing was detected)."""
    acc = defaultdict(lambda: [0.0, 0, 0])  # sum of squares × detections, detections, n
    for r in rows:
        if r["method"] != method or r["elevation"] != elevation:
            continue
        a = acc[r["range"]]
        a[2] += r["n"]
        if r["detected"] > 0 and key != "rate":
            a[0] += r[key] ** 2 * r["detected"]
        if r["detected"] > 0:
            a[1] += r["detected"]
    xs = sorted(acc)
    if key == "rate":
        return xs, [acc[x][1] / acc[x][2] if acc[x][2] else math.nan for x in xs]
    return xs, [math.sqrt(acc[x][0] / acc[x][1]) if acc[x][1] else math.nan for x in xs]


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: plot_envelope.py ENVELOPE.csv OUT_DIR")
    rows = load(sys.argv[1])
    out = sys.argv[2]
    all_el = sorted({r["elevation"] for r in rows})
    wanted = [e for e in (15, 25, 45, 90) if e in all_el] or all_el
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    styles = {"paper": ("--", "o", "paper method"), "rendered": ("-", "s", "rendered frames")}

    def panel(ax, key, scale, ylabel, log=True):
        for i, el in enumerate(wanted):
            for method, (ls, marker, label) in styles.items():
                xs, ys = curves(rows, method, el, key)
                ax.plot(xs, [y * scale for y in ys], ls, marker=marker, ms=3,
                        color=colours[i % len(colours)], label=f"{label}, {el:g}°")
        ax.set_xlabel("range [m]")
        ax.set_ylabel(ylabel)
        if log:
            ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    panel(axes[0], "h", 100, "horizontal RMS error [cm]")
    panel(axes[1], "v", 100, "vertical RMS error [cm]")
    axes[0].set_title("horizontal position")
    axes[1].set_title("vertical position")
    axes[1].legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "envelope_position.png"), dpi=90)

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    panel(axes[0], "a", 1, "attitude RMS error [deg]")
    panel(axes[1], "rate", 100, "poses per sample / frame [%]", log=False)
    axes[0].set_title("attitude")
    axes[1].set_title("detection")
    axes[1].set_ylim(-5, 105)
    axes[1].legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "envelope_attitude.png"), dpi=90)


if __name__ == "__main__":
    main()
