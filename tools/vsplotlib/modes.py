"""`vsplot modes`: the first K mode shapes of both contact states (paper Figs. 2 and 3)."""

import numpy as np

from . import common
from .h5schema import param, read_modal

HELP = "first K mode shapes of S0 and S1 over x* = x/L (modal file)"

LINESTYLES = ["-", "--", "-.", ":", (0, (5, 1.5, 1, 1.5, 1, 1.5)), (0, (1, 1))]
COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2",
          "#17becf", "#7f7f7f", "#bcbd22"]


def add_arguments(p):
    common.add_output_options(p, size=(10.0, 4.0))
    p.add_argument("-k", "--count", type=int, default=4, metavar="K",
                   help="number of modes per state (default 4)")
    p.add_argument("--normalize", choices=("mass", "max"), default="mass",
                   help="mass: the stored mass-orthonormal shapes (kg^-1/2, default); "
                        "max: each shape scaled to max |phi| = 1")
    p.add_argument("--raw-signs", action="store_true",
                   help="keep the stored sign of every mode (default: the first large excursion "
                        "from x* = 0 is drawn positive)")


def _sign(phi):
    big = np.flatnonzero(np.abs(phi) >= 0.5 * np.max(np.abs(phi)))
    return -1.0 if big.size and phi[big[0]] < 0 else 1.0


def run(args):
    if args.count < 1:
        raise common.UsageError(f"--count {args.count}: must be >= 1")
    md = read_modal(args.file)
    k = min(args.count, md.modes)
    xs = md.x / md.L

    fig = common.figure(args)
    axes = fig.subplots(1, 2, sharey=True)
    L1 = param(md.params, "beam1", "L")
    Lm = param(md.params, "body", "Lm")
    for s, ax in enumerate(axes):
        st = md.states[s]
        if L1 is not None and Lm is not None:
            x0, x1 = L1 / md.L, (L1 + Lm) / md.L
            ax.axvspan(x0, x1, color="0.85", alpha=0.6, zorder=0, linewidth=0)
            ax.text(0.5 * (x0 + x1), 0.98, "rigid body", transform=ax.get_xaxis_transform(),
                    ha="center", va="top", fontsize=7.5, color="0.35")
            if s == 1:
                xc = (L1 + 0.5 * Lm + md.contact_d) / md.L
                ax.plot([xc], [0.0], marker="^", markersize=8, color="k",
                        transform=ax.get_xaxis_transform(), clip_on=False, zorder=5)
                ax.annotate("contact", (xc, 0.0), xycoords=("data", "axes fraction"),
                            xytext=(7, 3), textcoords="offset points", fontsize=7.5, color="0.2")
        for i in range(k):
            phi = st.shapes[i].copy()
            if args.normalize == "max":
                peak = np.max(np.abs(phi))
                if peak > 0:
                    phi /= peak
            if not args.raw_signs:
                phi *= _sign(phi)
            ax.plot(xs, phi, color=COLORS[i % len(COLORS)],
                    linestyle=LINESTYLES[i % len(LINESTYLES)], linewidth=1.6,
                    label=rf"mode {i + 1}: $\omega^*_{{{i + 1}}}$ = {st.omega_star[i]:.3f}")
        ax.axhline(0.0, color="0.2", linewidth=0.6)
        ax.set_xlim(xs[0], xs[-1])
        ax.set_xlabel(r"position $x^* = x/L$ (dimensionless)")
        name = "S$^{(0)}$: free" if s == 0 else "S$^{(1)}$: in contact"
        ax.set_title(f"{name}, first {k} modes", fontsize=10)
        ax.legend(loc="lower left", fontsize=7.8, framealpha=0.9)
    if args.normalize == "max":
        axes[0].set_ylabel(r"mode shape $\phi_i/\max|\phi_i|$ (dimensionless)")
    else:
        axes[0].set_ylabel(r"mode shape $\phi_i$ (kg$^{-1/2}$, mass-normalised)")
    ymin, ymax = axes[0].get_ylim()
    span = ymax - ymin
    axes[0].set_ylim(ymin - 0.42 * span, ymax + 0.1 * span)  # room for the legends below

    title = args.title
    if title is None:
        k_contact = param(md.params, "contact", "k")
        title = "Mode shapes" + (f" (k = {k_contact:.3g} N/m)" if k_contact else "")
    if title:
        fig.suptitle(title)
    common.save(fig, args)
