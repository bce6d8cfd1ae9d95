"""`vsplot bands`: the response bands of an analyzed sweep (`sweep --analyze`, /bands/*) as coloured
intervals along omega*, optionally under the spectrum.

Two strips share the omega* axis: the class of each band (n-th harmonic, m/(m-1) fractional harmonic,
other periodic, quasi-periodic, chaotic, unresolved, no contact, failed), with a short tag inside every
band wide enough to hold one, and its period (the colours of `vsplot spectrum --color-by period`).
A band covers its lanes and half the grid step to each neighbour, so a band of one lane is visible.
"""

import sys
from dataclasses import dataclass

import numpy as np
from matplotlib import patches as mpatches
from matplotlib.lines import Line2D

from . import common
from .h5schema import InputError, dataset, open_h5, read_sweep

HELP = "response bands (class and period) of an analyzed sweep along omega* (sweep --analyze file)"

NO_CONTACT, HARMONIC, FRACTIONAL, PERIODIC, QUASI, CHAOTIC, UNRESOLVED, FAILED = range(8)

CLASS_STYLE = {  # label_code -> (legend text, colour); light fills, apart from the period strip's
    NO_CONTACT: ("no contact", "#f0f0f0"),
    HARMONIC: ("P-n, 1 impact: n-th harmonic", "#9ecae1"),
    FRACTIONAL: ("P-m, m-1 impacts: m/(m-1) fractional", "#fdae6b"),
    PERIODIC: ("other periodic (P-p, q impacts)", "#a1d99b"),
    QUASI: ("quasi-periodic", "#bcbddc"),
    CHAOTIC: ("chaotic", "#de2d26"),
    UNRESOLVED: ("unresolved (no period <= pmax)", "#636363"),
    FAILED: ("failed lane", "#000000"),
}
DARK_CLASSES = (CHAOTIC, UNRESOLVED, FAILED)  # white tags on these
MAX_PERIOD_CLASS = 8
PERIOD_PALETTE = ["#1f77b4", "#2ca02c", "#d62728", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2",
                  "#17becf", "#bcbd22"]
NO_PERIOD_COLOR = "0.6"


@dataclass
class Bands:
    lo: np.ndarray
    hi: np.ndarray
    code: np.ndarray
    period: np.ndarray
    impacts: np.ndarray
    lanes: np.ndarray
    label: list


def read_bands(path):
    """/bands/* of an analyzed sweep file (InputError when the run was not analyzed)."""
    with open_h5(path) as f:
        if "bands" not in f:
            raise InputError(f"{path}: missing group '/bands' (written by sweep --analyze)")
        lo = dataset(f, path, "bands/omega_lo", "f", 1)
        n = lo.size
        hi = dataset(f, path, "bands/omega_hi", "f", 1, n)
        code = dataset(f, path, "bands/label_code", "i", 1, n)
        period = dataset(f, path, "bands/period", "i", 1, n)
        impacts = dataset(f, path, "bands/impacts_per_cycle", "i", 1, n)
        lanes = dataset(f, path, "bands/lanes", "i", 1, n, required=False)
        labels = []
        if "bands/label" in f:
            try:
                raw = f["bands/label"][()]
                labels = [v.decode("utf-8", "replace") if isinstance(v, bytes) else str(v)
                          for v in np.atleast_1d(raw)]
            except (OSError, TypeError, ValueError):
                labels = []
        if len(labels) != n:
            labels = [short_tag(c, p, q) for c, p, q in zip(code, period, impacts)]
        if n and (not np.all(np.isfinite(lo)) or not np.all(np.isfinite(hi)) or np.any(hi < lo)):
            raise InputError(f"{path}: datasets 'bands/omega_lo' and 'bands/omega_hi' are not "
                             "finite intervals with omega_lo <= omega_hi")
    if lanes is None:
        lanes = np.ones(n, np.int64)
    return Bands(lo, hi, code, period, impacts, lanes, labels)


def first_chain_grid(sw, path):
    """The frequencies of chain 0, start 0 (the lanes the bands are built from), ascending."""
    omega = sw.omega
    with open_h5(path) as f:
        sel = np.ones(omega.size, bool)
        for name in ("lanes/chain_index", "lanes/start_index"):
            idx = dataset(f, path, name, "i", 1, omega.size, required=False)
            if idx is not None:
                sel &= idx == 0
    return np.flatnonzero(sel), np.unique(omega[sel])


def band_edges(b, grid):
    """Each band widened by half the grid step to its neighbours (so one lane has a width)."""
    if grid.size < 2:
        half = 0.01 * max(abs(grid[0]), 1.0) if grid.size else 0.01
        return b.lo - half, b.hi + half
    step = np.diff(grid)
    i_lo = np.clip(np.searchsorted(grid, b.lo, side="left"), 0, grid.size - 1)
    i_hi = np.clip(np.searchsorted(grid, b.hi, side="right") - 1, 0, grid.size - 1)
    left = np.where(i_lo > 0, 0.5 * step[np.maximum(i_lo - 1, 0)], 0.5 * step[0])
    right = np.where(i_hi < grid.size - 1, 0.5 * step[np.minimum(i_hi, step.size - 1)],
                     0.5 * step[-1])
    return b.lo - left, b.hi + right


def short_tag(code, period, impacts):
    if code == HARMONIC:
        return f"n={period}"
    if code == FRACTIONAL:
        return f"{period}/{period - 1}"
    if code == PERIODIC:
        return f"P{period}:{impacts}"
    return {NO_CONTACT: "free", QUASI: "QP", CHAOTIC: "chaos", UNRESOLVED: "?",
            FAILED: "fail"}.get(int(code), "?")


def period_colour(p):
    if p <= 0:
        return NO_PERIOD_COLOR
    return PERIOD_PALETTE[min(p, MAX_PERIOD_CLASS + 1) - 1]


def draw_strips(ax, b, lo, hi, xlim, tags=True):
    """Class strip (upper row) and period strip (lower row) on one axes with y in [0, 2]."""
    width = xlim[1] - xlim[0]
    for i in range(b.lo.size):
        if hi[i] < xlim[0] or lo[i] > xlim[1]:
            continue
        c = int(b.code[i])
        colour = CLASS_STYLE.get(c, CLASS_STYLE[UNRESOLVED])[1]
        ax.add_patch(mpatches.Rectangle((lo[i], 1.05), hi[i] - lo[i], 0.9, facecolor=colour,
                                        edgecolor="none", linewidth=0))
        ax.add_patch(mpatches.Rectangle((lo[i], 0.05), hi[i] - lo[i], 0.9,
                                        facecolor=period_colour(int(b.period[i])),
                                        edgecolor="none", linewidth=0))
        if tags:
            tag = short_tag(c, int(b.period[i]), int(b.impacts[i]))
            shown = min(hi[i], xlim[1]) - max(lo[i], xlim[0])
            if shown > width * 0.0095 * (len(tag) + 1):
                mid = 0.5 * (max(lo[i], xlim[0]) + min(hi[i], xlim[1]))
                dark = c in DARK_CLASSES
                ax.text(mid, 1.5, tag, ha="center", va="center", fontsize=7,
                        color="white" if dark else "black", clip_on=True)
                ptag = f"P-{int(b.period[i])}" if b.period[i] > 0 else "-"
                ax.text(mid, 0.5, ptag, ha="center", va="center", fontsize=7,
                        color="white" if b.period[i] > 0 else "black", clip_on=True)
    ax.set_ylim(0, 2)
    ax.set_yticks([0.5, 1.5])
    ax.set_yticklabels(["period", "class"])
    ax.tick_params(axis="y", length=0)
    ax.grid(False)
    ax.set_xlim(*xlim)


def legend_handles(b, lo, hi, xlim):
    """(class handles, period handles) of the bands inside xlim."""
    inside = (hi >= xlim[0]) & (lo <= xlim[1])
    classes = []
    for c, (text, colour) in CLASS_STYLE.items():
        if np.any(inside & (b.code == c)):
            classes.append(mpatches.Patch(facecolor=colour, edgecolor="0.6", linewidth=0.4,
                                          label=text))
    periods = []
    for p in sorted({min(int(p), MAX_PERIOD_CLASS + 1) if p > 0 else 0 for p in b.period[inside]}):
        if p == 0:
            label = "no period"
        elif p > MAX_PERIOD_CLASS:
            label = f"P > {MAX_PERIOD_CLASS}"
        else:
            label = f"P-{p}"
        periods.append(mpatches.Patch(facecolor=period_colour(p), edgecolor="0.6", linewidth=0.4,
                                      label=label))
    return classes, periods


def draw_legends(ax, classes, periods):
    """Both legends side by side on an axes of their own (no frame, no ticks)."""
    ax.axis("off")
    style = dict(fontsize=7.5, title_fontsize=8, framealpha=0.95, handlelength=1.4,
                 columnspacing=1.0, borderaxespad=0.0)
    first = ax.legend(handles=classes, loc="center right", bbox_to_anchor=(0.49, 0.5),
                      ncol=2 if len(classes) > 2 else 1, title="band class (upper strip)", **style)
    ax.add_artist(first)
    ax.legend(handles=periods, loc="center left", bbox_to_anchor=(0.51, 0.5),
              ncol=min(len(periods), 5) or 1, title="period (lower strip)", **style)


def add_arguments(p):
    common.add_output_options(p, size=(10.0, 3.0))
    p.set_defaults(size=None)
    p.add_argument("--spectrum", action="store_true",
                   help="draw the spectrum (I* of every impact, coloured by period) above the "
                        "strips (default size 10,6 then)")
    p.add_argument("--xlim", nargs=2, type=float, metavar=("MIN", "MAX"), help="omega* range shown")
    p.add_argument("--linear", action="store_true", help="linear I* axis of --spectrum")
    p.add_argument("--no-tags", action="store_true", help="no text inside the bands")


def run(args):
    xlim = common.limits(args.xlim, "--xlim")
    sw = read_sweep(args.file)
    b = read_bands(args.file)
    lanes0, grid = first_chain_grid(sw, args.file)
    if b.lo.size == 0:
        raise InputError(f"{args.file}: '/bands' holds no band")
    lo, hi = band_edges(b, grid)
    if xlim is None:
        xlim = (float(lo.min()), float(hi.max()))
    if args.size is None:
        args.size = (10.0, 6.0) if args.spectrum else (10.0, 3.0)
    fig = common.figure(args)
    if args.spectrum:
        gs = fig.add_gridspec(3, 1, height_ratios=(3.2, 1.0, 0.62))
        axs = fig.add_subplot(gs[0, 0])
        ax = fig.add_subplot(gs[1, 0], sharex=axs)
        _spectrum(axs, sw, lanes0, xlim, not args.linear)
        axs.tick_params(labelbottom=False)
    else:
        gs = fig.add_gridspec(2, 1, height_ratios=(1.0, 0.42))
        ax = fig.add_subplot(gs[0, 0])
        axs = None
    axl = fig.add_subplot(gs[-1, 0])
    draw_strips(ax, b, lo, hi, xlim, tags=not args.no_tags)
    ax.set_xlabel(r"excitation frequency $\omega^* = \omega/\omega_1$ (dimensionless)")
    draw_legends(axl, *legend_handles(b, lo, hi, xlim))
    title = args.title
    if title is None:
        desc = common.describe_params(sw.params, sw.attrs)
        n = int(np.count_nonzero((hi >= xlim[0]) & (lo <= xlim[1])))
        title = f"Response bands ({n} bands" + (f"; {desc})" if desc else ")")
    if title:
        (axs or ax).set_title(title)
    if not sw.complete:
        print(f"vsplot: warning: {sw.path}: run was interrupted (complete = 0); bands cover "
              "the lanes that ran", file=sys.stderr)
    common.save(fig, args)


def _spectrum(ax, sw, lanes0, xlim, log):
    lane = sw.impact_lane()
    keep = np.isin(lane, lanes0) & (sw.lane_status[lane] == 0) & np.isfinite(sw.impulse)
    x, y = sw.omega[lane], sw.impulse
    keep &= (x >= xlim[0]) & (x <= xlim[1])
    if log:
        keep &= y > 0
    x, y, lane = x[keep], y[keep], lane[keep]
    with open_h5(sw.path) as f:
        period = dataset(f, sw.path, "period", "i", 1, sw.lanes, required=False)
    point = dict(linestyle="none", marker="o", markersize=1.6, markeredgewidth=0, alpha=0.8,
                 rasterized=True)
    if period is None:
        ax.plot(x, y, color="#14325c", **point)
    else:
        p = period[lane]
        for value in np.unique(np.where(p > MAX_PERIOD_CLASS, MAX_PERIOD_CLASS + 1,
                                        np.maximum(p, 0))):
            sel = (np.where(p > MAX_PERIOD_CLASS, MAX_PERIOD_CLASS + 1, np.maximum(p, 0))
                   == value)
            ax.plot(x[sel], y[sel], color=period_colour(int(value)), **point)
    if log and y.size:
        top = float(y.max())
        ax.set_yscale("log")
        # grazing contacts reach 1e-13: the axis keeps the bulk (all but the lowest 0.5%)
        bottom = max(float(np.percentile(y, 0.5)), top * 1e-6) / 1.5
        ax.set_ylim(bottom, top * 1.5)
        below = int(np.count_nonzero(y < bottom))
        if below:
            ax.text(0.005, 0.015, f"{below:,} impacts with smaller I* (grazing) below the axis",
                    transform=ax.transAxes, fontsize=7.5, color="0.3", va="bottom")
    ax.set_ylabel(r"impulse $I^*$ (dimensionless)")
    ax.set_xlim(*xlim)
    ax.legend(handles=[Line2D([], [], linestyle="none", marker="o", markersize=4,
                              color="#1f77b4", label="impacts, coloured by period")],
              loc="upper right", fontsize=7.5, framealpha=0.85)
