"""`vsplot trace`: time history y*(t*) of one lane (paper Fig. 8), optionally with the modal phase
portrait of one mode (paper Figs. 4-5).

Samples in S0 are dots, samples in S1 crosses; the base motion e/L is dashed. In the phase portrait
each sample's eta is in its own state basis, so the path jumps where the state switches: those
jumps (the maps T01 at impact, T10 at rebound) are drawn as arrows from the last sample before the
switch to the first one after it.
"""

import math
import sys

import numpy as np
from matplotlib.lines import Line2D

from . import common
from .common import BASE_COLOR, STATE_COLOR, STATE_MARKER, STATE_NAME
from .h5schema import LANE_STATUS_TEXT, read_trace

HELP = "time history y*(t*) of one lane, S0/S1 marked, with the base motion (trace file)"


def add_arguments(p):
    common.add_output_options(p, size=(10.0, 4.0))
    p.add_argument("--absolute", action="store_true",
                   help="plot the absolute centroid motion y* + e/L (default: y* relative to the base)")
    p.add_argument("--phase", type=int, metavar="I", default=None,
                   help="add the phase portrait eta_I vs d(eta_I)/dt* of mode I (1-based)")
    p.add_argument("--no-base", action="store_true", help="do not draw the base motion")
    p.add_argument("--xlim", nargs=2, type=float, metavar=("MIN", "MAX"), help="t* range shown")


def _runs(state):
    """(start, stop) index ranges of constant state."""
    cut = np.flatnonzero(np.diff(state) != 0) + 1
    edges = np.concatenate(([0], cut, [state.size]))
    return list(zip(edges[:-1], edges[1:]))


def run(args):
    xlim = common.limits(args.xlim, "--xlim")
    tr = read_trace(args.file)
    if args.phase is not None and not 1 <= args.phase <= tr.modes:
        raise common.UsageError(f"--phase {args.phase}: mode index must be in 1..{tr.modes} "
                                f"({args.file} has {tr.modes} modes per state)")
    t = tr.time
    sel = np.ones(t.size, bool)
    if xlim:
        sel = (t >= xlim[0]) & (t <= xlim[1])
        if not np.any(sel):
            raise common.UsageError(f"--xlim {xlim[0]:g} {xlim[1]:g}: no samples in that range "
                                    f"(the trace covers t* = {t[0]:.6g} .. {t[-1]:.6g})")

    fig = common.figure(args)
    if args.phase is not None:
        gs = fig.add_gridspec(1, 2, width_ratios=(1.85, 1.0))
        ax = fig.add_subplot(gs[0, 0])
        axp = fig.add_subplot(gs[0, 1])
    else:
        ax = fig.add_subplot(1, 1, 1)
        axp = None

    y = tr.y + tr.base if args.absolute else tr.y
    _time_panel(ax, tr, t[sel], y[sel], tr.state[sel], tr.base[sel], args, wide=axp is None)
    if xlim:
        ax.set_xlim(*xlim)
    else:
        ax.set_xlim(t[0], t[-1])
    _period_axis(ax, tr.omega_star)
    if axp is not None:
        _phase_panel(axp, tr, args.phase - 1, sel)

    title = args.title
    if title is None:
        desc = common.describe_params(tr.params, {"modes": tr.modes})
        title = f"Time history at $\\omega^*$ = {tr.omega_star:g}" + (f" ({desc})" if desc else "")
    if title:
        fig.suptitle(title)
    if tr.lane_status != 0:
        text = LANE_STATUS_TEXT.get(tr.lane_status, "unknown")
        ax.text(0.5, 0.5, f"lane_status {tr.lane_status}: {text}", transform=ax.transAxes,
                ha="center", va="center", color="#c00000", fontsize=11, alpha=0.8)
        print(f"vsplot: warning: {tr.path}: lane_status is {tr.lane_status} ({text})",
              file=sys.stderr)
    if not tr.complete:
        print(f"vsplot: warning: {tr.path}: run was interrupted (complete = 0)", file=sys.stderr)
    common.save(fig, args)


def _time_panel(ax, tr, t, y, state, base, args, wide):
    p = common.power_of_ten(y, [] if args.no_base else base)
    y, base = y / 10.0 ** p, base / 10.0 ** p
    ax.plot(t, y, color="0.55", linewidth=0.7, zorder=1)
    for s in (0, 1):
        m = state == s
        if np.any(m):
            ax.plot(t[m], y[m], linestyle="none", marker=STATE_MARKER[s], color=STATE_COLOR[s],
                    markersize=4.0 if s == 0 else 3.6, markeredgewidth=0.9, zorder=3,
                    label=STATE_NAME[s])
    if not args.no_base:
        ax.plot(t, base, linestyle="--", color=BASE_COLOR, linewidth=1.0, zorder=2,
                label="base $e/L$")
    # Switch instants inside the shown window.
    lo, hi = t[0], t[-1]
    for te, to in zip(tr.event_time, tr.event_to):
        if lo <= te <= hi:
            ax.axvline(te, color=STATE_COLOR[int(to)], linewidth=0.6, alpha=0.35, zorder=0)
    ax.axhline(0.0, color="0.2", linewidth=0.6, alpha=0.6, zorder=0)
    ax.set_xlabel(r"time $t^* = \omega_1 t$ (dimensionless)")
    if args.absolute:
        ax.set_ylabel(common.scaled_label(r"absolute $(y + e)/L$", p))
    else:
        ax.set_ylabel(common.scaled_label(r"displacement $y^* = y/L$", p))
    handles, labels = ax.get_legend_handles_labels()
    handles.append(Line2D([], [], color="0.5", linewidth=0.8, alpha=0.6))
    labels.append("switch (impact / rebound)")
    ncol = 4 if wide else 2
    ax.legend(handles, labels, loc="upper right", ncol=ncol, framealpha=0.85, fontsize=8,
              handletextpad=0.4, columnspacing=1.0, borderaxespad=0.3)
    ymin, ymax = ax.get_ylim()
    room = 0.14 if wide else 0.26
    ax.set_ylim(ymin, ymax + room * (ymax - ymin))  # headroom for the legend


def _period_axis(ax, omega_star):
    if not omega_star > 0:
        return
    scale = omega_star / (2 * math.pi)
    top = ax.secondary_xaxis("top", functions=(lambda v: v * scale, lambda v: v / scale))
    top.set_xlabel(r"excitation periods $\omega t / 2\pi$", fontsize=8.5, labelpad=2)
    top.tick_params(labelsize=8)


def _phase_panel(ax, tr, i, sel):
    eta = tr.eta[:, i]
    deta = tr.eta_dot[:, i]
    idx = np.flatnonzero(sel)
    state = tr.state[idx]
    p = common.power_of_ten(eta[idx], deta[idx])
    e, d = eta[idx] / 10.0 ** p, deta[idx] / 10.0 ** p
    for a, b in _runs(state):
        s = int(state[a])
        ax.plot(e[a:b], d[a:b], color=STATE_COLOR[s], linewidth=0.7, alpha=0.6, zorder=1)
        ax.plot(e[a:b], d[a:b], linestyle="none", marker=STATE_MARKER[s], color=STATE_COLOR[s],
                markersize=3.6 if s == 0 else 3.2, markeredgewidth=0.8, zorder=2)
    jumps = 0
    labelled = []
    span = max(np.ptp(e), 1e-300), max(np.ptp(d), 1e-300)
    for a, _ in _runs(state)[1:]:
        to = int(state[a])
        ax.annotate("", xy=(e[a], d[a]), xytext=(e[a - 1], d[a - 1]),
                    arrowprops=dict(arrowstyle="-|>", color="k", linewidth=1.0, shrinkA=0,
                                    shrinkB=0, mutation_scale=10), zorder=4)
        ax.plot([e[a]], [d[a]], linestyle="none", marker="o", markersize=6.5, markerfacecolor="none",
                markeredgecolor="k", markeredgewidth=0.9, zorder=5)
        # One label per place: a periodic orbit switches at the same spot every cycle.
        mx, my = 0.5 * (e[a] + e[a - 1]), 0.5 * (d[a] + d[a - 1])
        if all(abs(mx - lx) > 0.06 * span[0] or abs(my - ly) > 0.06 * span[1]
               for lx, ly in labelled):
            label = "$T^{(01)}$" if to == 1 else "$T^{(10)}$"
            ax.annotate(label, (mx, my), xytext=(6, -2 if to == 1 else 4),
                        textcoords="offset points", fontsize=8.5, color="k",
                        va="top" if to == 1 else "bottom")
            labelled.append((mx, my))
        jumps += 1
    ax.axhline(0.0, color="0.2", linewidth=0.5, alpha=0.5)
    ax.axvline(0.0, color="0.2", linewidth=0.5, alpha=0.5)
    n = i + 1
    ax.set_xlabel(common.scaled_label(rf"modal coordinate $\eta_{{{n}}}$", p, r"kg$^{1/2}$ m"))
    ax.set_ylabel(common.scaled_label(rf"$d\eta_{{{n}}}/dt^*$", p, r"kg$^{1/2}$ m"))
    handles = [Line2D([], [], linestyle="-", marker=STATE_MARKER[s], color=STATE_COLOR[s],
                      linewidth=0.7, markersize=4, label=rf"$\eta^{{({s})}}_{{{n}}}$ (S{s})")
               for s in (0, 1) if np.any(state == s)]
    if jumps:
        handles.append(Line2D([], [], linestyle="-", marker="o", markerfacecolor="none",
                              color="k", linewidth=1.0, markersize=6,
                              label="switch"))
    # Above the panel (beside the time panel's period axis): the portrait fills its frame.
    ax.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, 1.01), ncol=len(handles),
              fontsize=7.5, frameon=False, handletextpad=0.3, columnspacing=0.8,
              borderaxespad=0.0, title=f"phase portrait of mode {n}", title_fontsize=8.5)
