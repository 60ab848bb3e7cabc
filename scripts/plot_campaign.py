#!/usr/bin/python3
"""Plots of an `alight campaign` folder: the touch-down scatter, the time
histories of one landing with its control modes (the paper's figure 9), and the
altitude estimate while vision is lost (figure 8).

    /usr/bin/python3 scripts/plot_campaign.py CAMPAIGN_DIR
"""

import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# The modes are named in history.csv as the controller names them; each gets the
# next colour in the order the landing first enters it.
MODE_COLOURS = ["#eeeeee", "#dde8f5", "#c6dbef", "#fdd0a2", "#c7e9c0", "#a1d99b", "#fcbba1", "#ef3b2c", "#777777"]


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def column(rows, key):
    out = []
    for r in rows:
        try:
            out.append(float(r[key]))
        except (ValueError, KeyError):
            out.append(math.nan)
    return out


def mode_colours(modes):
    colours = {}
    for m in modes:
        if m and m not in colours:
            colours[m] = MODE_COLOURS[len(colours) % len(MODE_COLOURS)]
    return colours


def shade_modes(ax, t, modes, colours):
    start = 0
    for i in range(1, len(t) + 1):
        if i == len(t) or modes[i] != modes[start]:
            if modes[start] in colours:
                ax.axvspan(t[start], t[i - 1], color=colours[modes[start]], alpha=0.6, lw=0)
            start = i


def mode_legend(ax, colours):
    handles = [plt.Rectangle((0, 0), 1, 1, color=c, alpha=0.6) for c in colours.values()]
    ax.legend(handles, list(colours), loc="upper right", fontsize=7, ncol=2)


def scatter(folder):
    rows = read_csv(os.path.join(folder, "runs.csv"))
    e = [v for v in column(rows, "td_e_cm")]
    n = [v for v in column(rows, "td_n_cm")]
    wind = column(rows, "wind_kmh")
    ok = column(rows, "success")
    fig, ax = plt.subplots(figsize=(6, 5.5))
    for radius, label in [(10, "10 cm"), (25, "25 cm"), (42, "42 cm (paper, mean)")]:
        ax.add_patch(plt.Circle((0, 0), radius, fill=False, ls="--", lw=0.8, color="grey"))
        ax.annotate(label, (radius * 0.72, radius * 0.72), fontsize=7, color="grey")
    sc = ax.scatter(e, n, c=wind, cmap="viridis", s=18, vmin=0, vmax=30,
                    edgecolors=["none" if s == 1 else "red" for s in ok])
    fig.colorbar(sc, ax=ax, label="mean wind [km/h]")
    ax.plot([0], [0], "k+", ms=12)
    lim = max(50.0, max([abs(x) for x in e + n if not math.isnan(x)] + [0]) * 1.1)
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    ax.set_xlabel("east of target [cm]")
    ax.set_ylabel("north of target [cm]")
    good = [(a, b) for a, b in zip(e, n) if not math.isnan(a)]
    errs = sorted(math.hypot(a, b) for a, b in good)
    if errs:
        ax.set_title("Touch-down points, %d landings: mean %.1f cm, max %.1f cm" %
                     (len(errs), sum(errs) / len(errs), errs[-1]), fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "touchdown_scatter.png"), dpi=120)
    plt.close(fig)


def history(folder):
    path = os.path.join(folder, "history.csv")
    if not os.path.exists(path):
        return
    rows = read_csv(path)
    t = column(rows, "t_s")
    modes = [r.get("mode", "") for r in rows]
    colours = mode_colours(modes)
    h_true = [-x for x in column(rows, "true_d")]
    h_nav = [-x if v == 1 else math.nan for x, v in zip(column(rows, "nav_d"), column(rows, "nav_valid"))]
    dist_true = [math.hypot(a, b) for a, b in zip(column(rows, "true_n"), column(rows, "true_e"))]
    vz = [-x for x in column(rows, "true_vd")]
    vhor = [math.hypot(a, b) for a, b in zip(column(rows, "true_vn"), column(rows, "true_ve"))]
    yaw = column(rows, "true_yaw_deg")
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    for ax in axes:
        shade_modes(ax, t, modes, colours)
    axes[0].plot(t, h_true, "k", lw=1.2, label="true")
    axes[0].plot(t, h_nav, "C3--", lw=1, label="filter")
    axes[0].set_ylabel("height [m]")
    axes[0].legend(loc="center right", fontsize=8)
    mode_legend(axes[0], colours)
    axes[1].plot(t, dist_true, "k", lw=1.2)
    axes[1].set_ylabel("distance to pad [m]")
    axes[2].plot(t, vz, "C0", lw=1, label="vertical (up)")
    axes[2].plot(t, vhor, "C1", lw=1, label="horizontal")
    axes[2].set_ylabel("speed [m/s]")
    axes[2].legend(loc="upper right", fontsize=8)
    axes[3].plot(t, yaw, "k", lw=1)
    axes[3].set_ylabel("heading [deg]")
    axes[3].set_xlabel("time [s]")
    fig.suptitle("One landing and its control modes (cf. the paper's figure 9)", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "landing_history.png"), dpi=120)
    plt.close(fig)


def blackout(folder):
    path = os.path.join(folder, "blackout.csv")
    if not os.path.exists(path):
        return
    rows = read_csv(path)
    t = column(rows, "t_s")
    vision = column(rows, "vision")
    h_true = [-x for x in column(rows, "true_d")]
    h_nav = [-x if v == 1 else math.nan for x, v in zip(column(rows, "nav_d"), column(rows, "nav_valid"))]
    sigma = column(rows, "nav_sigma_d")
    h_vis = [-x for x in column(rows, "vision_d")]
    # The black-out: the longest run of frames without a vision pose after the first one.
    first = next((i for i, v in enumerate(vision) if v == 1), 0)
    best, start = (0, 0), None
    for i in range(first, len(t)):
        if vision[i] == 0 and start is None:
            start = i
        if (vision[i] == 1 or i == len(t) - 1) and start is not None:
            if t[i] - t[start] > t[best[1]] - t[best[0]]:
                best = (start, i)
            start = None
    a, b = best
    lo, hi = max(0, a - 200), min(len(t) - 1, b + 200)
    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax[0].axvspan(t[a], t[b], color="#fdd0a2", alpha=0.7, lw=0, label="no vision")
    ax[0].plot(t[lo:hi], h_true[lo:hi], "k", lw=1.2, label="true")
    ax[0].plot(t[lo:hi], h_nav[lo:hi], "C3--", lw=1, label="filter")
    ax[0].plot(t[lo:hi], h_vis[lo:hi], "C0.", ms=2, label="vision")
    ax[0].set_ylabel("height [m]")
    ax[0].legend(fontsize=8)
    err = [(n - tr) * 100 for n, tr in zip(h_nav, h_true)]
    ax[1].axvspan(t[a], t[b], color="#fdd0a2", alpha=0.7, lw=0)
    ax[1].plot(t[lo:hi], err[lo:hi], "C3", lw=1, label="filter − true")
    ax[1].plot(t[lo:hi], [3 * s * 100 for s in sigma[lo:hi]], "grey", lw=0.8, ls=":", label="±3σ")
    ax[1].plot(t[lo:hi], [-3 * s * 100 for s in sigma[lo:hi]], "grey", lw=0.8, ls=":")
    ax[1].set_ylabel("height error [cm]")
    ax[1].set_xlabel("time [s]")
    ax[1].legend(fontsize=8)
    # At the black-out's last sample: at b the first fix after it has been fused.
    end_err = err[b - 1] if b > a else math.nan
    fig.suptitle("Height estimate through %.1f s without vision: %.1f cm off at the end (cf. figure 8)" %
                 (t[b] - t[a], end_err), fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "blackout_altitude.png"), dpi=120)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    folder = sys.argv[1]
    scatter(folder)
    history(folder)
    blackout(folder)
    return 0


if __name__ == "__main__":
    sys.exit(main())
