"""`vsplot spectrum`: the repetitive impact frequency response function (paper Fig. 7).

Every recorded impact of every lane is one point (omega*, I*). A periodic lane shows as a few
points stacked above its frequency (P-n: n points), an apparently chaotic lane as a vertical smear.
"""

import sys

import numpy as np
import matplotlib
from matplotlib import colors as mcolors
from matplotlib.cm import ScalarMappable
from matplotlib import patches as mpatches
from matplotlib.lines import Line2D

from . import common
from .h5schema import LANE_NOT_RUN, read_sweep

HELP = "impact impulse I* of every recorded impact against omega* (sweep file)"

COLOR_BY = {"period": "period", "lyapunov": "lyapunov_max"}  # option value -> dataset
MAX_PERIOD_CLASS = 8  # periods above this share one colour


def add_arguments(p):
    common.add_output_options(p, size=(10.0, 4.0))
    axis = p.add_mutually_exclusive_group()
    axis.add_argument("--log", dest="log", action="store_true", default=True,
                      help="logarithmic I* axis (default)")
    axis.add_argument("--linear", dest="log", action="store_false", help="linear I* axis")
    p.add_argument("--xlim", nargs=2, type=float, metavar=("MIN", "MAX"),
                   help="omega* range shown (lanes outside it are not drawn)")
    p.add_argument("--ylim", nargs=2, type=float, metavar=("MIN", "MAX"), help="I* range shown")
    p.add_argument("--color-by", choices=sorted(COLOR_BY),
                   help="colour each lane by its /period or /lyapunov_max (analysis datasets)")
    p.add_argument("--marker-size", type=float, default=None,
                   help="marker size in points (default: from the number of impacts)")
    p.add_argument("--alpha", type=float, default=None,
                   help="marker opacity 0..1 (default: from the number of impacts)")


def _thin(y, lane, ylim, log, cols=4000):
    """Drops impacts that would land on the same spot of the same lane (periodic lanes repeat one
    impulse every period), quantising I* to 1/cols of the shown axis. Returns an index array."""
    if log:
        v = np.log10(y)
        lo, hi = np.log10(ylim[0]), np.log10(ylim[1])
    else:
        v = y
        lo, hi = ylim
    q = np.floor((v - lo) / max(hi - lo, 1e-300) * cols).astype(np.int64)
    key = lane.astype(np.int64) * (cols + 3) + (np.clip(q, -1, cols + 1) + 1)
    _, idx = np.unique(key, return_index=True)
    return np.sort(idx)


def _lanes(sel):
    n = int(np.count_nonzero(sel))
    return f"{n} lane" if n == 1 else f"{n} lanes"


def _default_style(count):
    if count <= 20_000:
        return 2.0, 0.9
    if count <= 200_000:
        return 1.2, 0.7
    if count <= 2_000_000:
        return 0.8, 0.55
    return 0.6, 0.45


def run(args):
    xlim = common.limits(args.xlim, "--xlim")
    ylim = common.limits(args.ylim, "--ylim")
    if ylim and args.log and ylim[0] <= 0:
        raise common.UsageError(f"--ylim {ylim[0]:g} {ylim[1]:g}: a log axis needs MIN > 0 "
                                "(or use --linear)")
    if args.alpha is not None and not 0 < args.alpha <= 1:
        raise common.UsageError(f"--alpha {args.alpha:g}: must be in (0, 1]")
    if args.marker_size is not None and not args.marker_size > 0:
        raise common.UsageError(f"--marker-size {args.marker_size:g}: must be > 0")
    want = (COLOR_BY[args.color_by],) if args.color_by else ()
    sw = read_sweep(args.file, want=want)

    lane = sw.impact_lane()
    x = sw.omega[lane]
    y = sw.impulse
    status = sw.lane_status
    ok_lane = status == 0
    keep = ok_lane[lane] & np.isfinite(y)
    if xlim:
        keep &= (x >= xlim[0]) & (x <= xlim[1])
    nonpos = int(np.count_nonzero(keep & (y <= 0))) if args.log else 0
    if args.log:
        keep &= y > 0
    x, y, lane = x[keep], y[keep], lane[keep]
    total_shown = x.size

    # Axis limits before thinning, so that thinning can quantise to the shown axis.
    if xlim is None:
        lo, hi = float(sw.omega.min()), float(sw.omega.max())
        pad = 0.01 * (hi - lo) if hi > lo else 0.05 * max(abs(lo), 1.0)
        xlim = (lo - pad, hi + pad)
    hidden_low = 0
    if ylim is None:
        if y.size == 0:
            ylim = (1e-8, 1e-3) if args.log else (0.0, 1.0)
        elif args.log:
            top = float(y.max())
            floor = top * 1e-7  # grazing contacts reach 1e-13; keep 7 decades visible
            bottom = max(float(y.min()), floor)
            ylim = (10 ** (np.floor(np.log10(bottom / 1.5) * 2) / 2),
                    10 ** (np.ceil(np.log10(top * 1.2) * 4) / 4))
            hidden_low = int(np.count_nonzero(y < ylim[0]))
        else:
            ylim = (0.0, float(y.max()) * 1.05 or 1.0)
    inside = (y >= ylim[0]) & (y <= ylim[1])  # what lies outside would be clipped anyway
    x, y, lane = x[inside], y[inside], lane[inside]
    if x.size > 200_000:
        idx = _thin(y, lane, ylim, args.log)
        x, y, lane = x[idx], y[idx], lane[idx]

    ms, alpha = _default_style(total_shown)
    if args.marker_size is not None:
        ms = args.marker_size
    if args.alpha is not None:
        alpha = args.alpha

    fig = common.figure(args)
    ax = fig.add_subplot(1, 1, 1)
    point = dict(linestyle="none", marker="o", markersize=ms, markeredgewidth=0, alpha=alpha,
                 rasterized=True)
    handles = []
    if args.color_by == "period":
        handles = _plot_by_period(ax, x, y, sw.extra["period"][lane], point)
    elif args.color_by == "lyapunov":
        _plot_by_lyapunov(fig, ax, x, y, sw.extra["lyapunov_max"][lane], point)
    else:
        ax.plot(x, y, color="#14325c", **point)

    # Lanes that did not finish cleanly: a rug along the bottom, one tick per lane.
    short = {1: "non-finite", 2: "too many impacts", 3: "chatter", 5: "diverged"}
    for code, colour in ((1, "#d62728"), (2, "#ff7f0e"), (3, "#9467bd"), (5, "#8c564b")):
        sel = (status == code)
        sel &= (sw.omega >= xlim[0]) & (sw.omega <= xlim[1])
        if np.any(sel):
            ax.plot(sw.omega[sel], np.zeros(np.count_nonzero(sel)),
                    transform=ax.get_xaxis_transform(), linestyle="none", marker="|",
                    markersize=8, color=colour, clip_on=False)
            handles.append(Line2D([], [], linestyle="none", marker="|", markersize=8, color=colour,
                                  label=f"status {code}: {short[code]} ({_lanes(sel)})"))
    # Lanes an interrupted run never reached: shaded.
    not_run = status == LANE_NOT_RUN
    if np.any(not_run):
        order = np.argsort(sw.omega)
        flags = not_run[order]
        edges = np.flatnonzero(np.diff(np.concatenate(([0], flags.astype(np.int8), [0]))))
        for a, b in zip(edges[::2], edges[1::2]):
            ax.axvspan(sw.omega[order[a]], sw.omega[order[b - 1]], color="0.5", alpha=0.15,
                       hatch="//", linewidth=0, zorder=0)
        handles.append(mpatches.Patch(color="0.5", alpha=0.25, hatch="//",
                                      label=f"not run ({_lanes(not_run)})"))

    ax.set_xlim(*xlim)
    ax.set_yscale("log" if args.log else "linear")
    ax.set_ylim(*ylim)
    ax.set_xlabel(r"excitation frequency $\omega^* = \omega/\omega_1$ (dimensionless)")
    ax.set_ylabel(r"impulse $I^* = I\,\omega_1/(k_b L)$ (dimensionless)")
    if not args.log:
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3), useMathText=True)

    notes = [f"{sw.lanes} lanes, {sw.impulse.size:,} impacts"]
    if sw.attrs.get("record"):
        notes[0] += f" in {sw.attrs['record']} recorded periods"
    if hidden_low:
        notes.append(f"{hidden_low:,} impacts with I* < {ylim[0]:.1e} (grazing) below the axis")
    if nonpos:
        notes.append(f"{nonpos:,} impacts with I* <= 0 not shown on the log axis")
    if not sw.complete:
        done = int(np.count_nonzero(status != LANE_NOT_RUN))
        notes.append(f"INTERRUPTED RUN: {done} of {sw.lanes} lanes ran")
        print(f"vsplot: warning: {sw.path}: run was interrupted (complete = 0); "
              f"plotting the {done} lanes that ran", file=sys.stderr)
    ax.text(0.995, 0.985, "\n".join(notes), transform=ax.transAxes, ha="right", va="top",
            fontsize=7.5, color="0.3", bbox=dict(boxstyle="round,pad=0.25", fc="white", ec="none",
                                                alpha=0.8))
    if handles:  # outside the axes, to the right: the spectrum fills the whole frame
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.005, 1.0), borderaxespad=0,
                  framealpha=0.9, handletextpad=0.3, fontsize=8)
    title = args.title
    if title is None:
        desc = common.describe_params(sw.params, sw.attrs)
        title = "Repetitive impact frequency response" + (f" ({desc})" if desc else "")
    if title:
        ax.set_title(title)
    common.save(fig, args)


def _plot_by_period(ax, x, y, period, point):
    handles = []
    classes = []
    for p in range(1, MAX_PERIOD_CLASS + 1):
        classes.append((f"P-{p}", period == p))
    classes.append((f"P > {MAX_PERIOD_CLASS}", period > MAX_PERIOD_CLASS))
    classes.append(("no period found", period <= 0))
    palette = ["#1f77b4", "#2ca02c", "#d62728", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2",
               "#17becf", "#bcbd22", "0.6"]
    for (label, sel), colour in zip(classes, palette):
        if np.any(sel):
            ax.plot(x[sel], y[sel], color=colour, **point)
            handles.append(Line2D([], [], linestyle="none", marker="o", markersize=5,
                                  color=colour, label=label))
    return handles


def _plot_by_lyapunov(fig, ax, x, y, lam, point, levels=64):
    finite = np.isfinite(lam)
    if np.any(~finite):
        ax.plot(x[~finite], y[~finite], color="0.6", **point)
    if not np.any(finite):
        return
    v = lam[finite]
    span = float(np.max(np.abs(v))) or 1.0
    norm = mcolors.Normalize(vmin=-span, vmax=span)  # white at 0: blue stable, red chaotic
    cmap = matplotlib.colormaps["coolwarm"]
    # One plot() per colour level: much faster than scatter() for millions of points.
    u = np.clip(norm(v), 0, 1)
    level = np.minimum((u * levels).astype(int), levels - 1)
    xf, yf = x[finite], y[finite]
    for k in np.unique(level):
        sel = level == k
        ax.plot(xf[sel], yf[sel], color=cmap((k + 0.5) / levels), **point)
    sm = ScalarMappable(norm=norm, cmap=cmap)
    cb = fig.colorbar(sm, ax=ax, pad=0.01, fraction=0.04)
    cb.set_label(r"largest Lyapunov exponent $\lambda_{\max}$ (per unit $t^*$)")
