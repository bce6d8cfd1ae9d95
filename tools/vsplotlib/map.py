"""`vsplot map`: a 2-D chart over (omega*, parameter) of a `vibrosweep map` file.

Each cell is one lane of one row: its period (discrete colours), impacts per cycle (discrete), largest
Lyapunov exponent (diverging colours, white at 0) or largest recorded impulse I* (log colours).
Rows an interrupted run never reached are hatched.
"""

import sys
from dataclasses import dataclass, field

import numpy as np
import matplotlib
from matplotlib import colors as mcolors
from matplotlib import patches as mpatches
from matplotlib import ticker as mticker

from . import common
from .h5schema import InputError, attr, check_schema, dataset, open_h5, parse_params

HELP = "2-D chart of period, impacts, Lyapunov exponent or impulse over (omega*, parameter) (map file)"

MAP_SCHEMA = "vibrosweep-map-1"
QUANTITIES = {"period": "period", "impacts": "impacts_per_cycle", "lyapunov": "lyapunov_max",
              "impulse": "impulse_max"}

# The y parameters of `vibrosweep map` (docs/analysis.md): axis label with units, and a value scale.
Y_LABELS = {
    "contact.k": ("contact stiffness $k$ (N/m)", 1.0),
    "contact.kstar": (r"contact stiffness $k^* = k/k_b$ (dimensionless)", 1.0),
    "damping.xi1": (r"damping in contact $\xi^{(1)}$ (%)", 100.0),
    "contact.a": ("contact location $a$ (mm)", 1e3),
    "beam1.h": ("beam 1 height $h_1$ (mm)", 1e3),
    "excitation.accel": ("base acceleration amplitude $A$ (m/s$^2$)", 1.0),
    "excitation.disp": (r"base displacement amplitude $e_0$ ($\mu$m)", 1e6),
    "contact.c": (r"clearance $c$ ($\mu$m)", 1e6),
}

# label_code values (docs/analysis.md)
NO_CONTACT, HARMONIC, FRACTIONAL, PERIODIC, QUASI, CHAOTIC, UNRESOLVED, FAILED = range(8)

MAX_PERIOD_CLASS = 8
# The same colours as `vsplot spectrum --color-by period` (P-1 .. P-8, P > 8, none).
PERIOD_PALETTE = ["#1f77b4", "#2ca02c", "#d62728", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2",
                  "#17becf", "#bcbd22"]
NO_CONTACT_COLOR = "#f2f2f2"
NO_PERIOD_COLOR = "0.35"
FAILED_COLOR = "#000000"


@dataclass
class MapData:
    path: str
    x: np.ndarray  # [nx] omega*
    y: np.ndarray  # [ny] parameter value (SI)
    y_key: str
    rows_done: int
    complete: bool
    fields: dict  # name -> [ny][nx]
    attrs: dict = field(default_factory=dict)
    params: dict = field(default_factory=dict)


def read_map(path):
    """Reads and validates a map file (schema vibrosweep-map-1, docs/analysis.md)."""
    with open_h5(path) as f:
        check_schema(f, path, MAP_SCHEMA)
        x = dataset(f, path, "x", "f", 1)
        y = dataset(f, path, "y", "f", 1)
        if x.size == 0 or y.size == 0:
            raise InputError(f"{path}: dataset '{'x' if x.size == 0 else 'y'}' is empty")
        for name, a in (("x", x), ("y", y)):
            if not np.all(np.isfinite(a)):
                raise InputError(f"{path}: dataset '{name}' holds non-finite values")
        fields = {}
        for name in ("period", "impacts_per_cycle", "label_code", "lyapunov_max", "impulse_max"):
            kind = "i" if name in ("period", "impacts_per_cycle", "label_code") else "f"
            a = dataset(f, path, name, kind, 2, y.size)
            if a.shape[1] != x.size:
                raise InputError(f"{path}: dataset '{name}' is {list(a.shape)}, expected "
                                 f"[{y.size}][{x.size}] (rows of /y x columns of /x)")
            fields[name] = a
        y_key = attr(f, path, "y_key", "str", required=False, default="parameter")
        rows_done = attr(f, path, "rows_done", "int", required=False, default=y.size)
        complete = attr(f, path, "complete", "int", required=False, default=1)
        attrs = {k: attr(f, path, k, "int", required=False) for k in ("transient", "record",
                                                                      "analysis_pmax")}
        params = parse_params(f, path)
    rows_done = max(0, min(int(rows_done), y.size))
    return MapData(path, x, y, y_key, rows_done, bool(complete), fields, attrs, params)


def edges(centres):
    """Cell edges around sorted or unsorted centres (midpoints; a single centre gets +-0.5 or 5%)."""
    c = np.asarray(centres, float)
    if c.size == 1:
        half = 0.05 * abs(c[0]) or 0.5
        return np.array([c[0] - half, c[0] + half])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate(([c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]))


def y_axis(key):
    """(label, scale) of the y parameter; unknown keys keep their name and SI value."""
    return Y_LABELS.get(key, (f"{key} (SI units)", 1.0))


def period_classes(period, code, done=None):
    """Class index per cell and the (label, colour) of each class, for the discrete period chart
    (rows not done, ``done`` False, get no class)."""
    cls = np.full(period.shape, -1, np.int64)
    if done is not None:
        cls[~done] = -2
    labels = []
    colors = []

    def add(label, colour, sel):
        if np.any(sel & (cls < 0)):
            cls[sel & (cls < 0)] = len(labels)
            labels.append(label)
            colors.append(colour)

    add("failed lane", FAILED_COLOR, code == FAILED)
    add("no contact", NO_CONTACT_COLOR, code == NO_CONTACT)
    for p in range(1, MAX_PERIOD_CLASS + 1):
        add(f"P-{p}", PERIOD_PALETTE[p - 1], period == p)
    add(f"P > {MAX_PERIOD_CLASS}", PERIOD_PALETTE[MAX_PERIOD_CLASS], period > MAX_PERIOD_CLASS)
    add("no period (quasi-periodic,\nchaotic or unresolved)", NO_PERIOD_COLOR, period <= 0)
    return cls, labels, colors


def impacts_classes(ipc, period, code, done=None):
    cls = np.full(ipc.shape, -1, np.int64)
    if done is not None:
        cls[~done] = -2
    labels, colors = [], []
    cmap = matplotlib.colormaps["viridis"]

    def add(label, colour, sel):
        if np.any(sel & (cls < 0)):
            cls[sel & (cls < 0)] = len(labels)
            labels.append(label)
            colors.append(colour)

    add("failed lane", FAILED_COLOR, code == FAILED)
    add("no period", NO_PERIOD_COLOR, (period <= 0) | (ipc < 0))
    top = 8
    for q in range(0, top + 1):
        add(f"{q} per cycle" if q < top else f">= {top} per cycle",
            NO_CONTACT_COLOR if q == 0 else cmap((q - 1) / (top - 1)),
            (ipc == q) if q < top else (ipc >= top))
    return cls, labels, colors


def draw(fig, ax, md, quantity, legend=True, colorbar=True):
    """Draws the chart of ``quantity`` on ``ax``; returns the mappable or the legend handles."""
    label, scale = y_axis(md.y_key)
    xe = edges(md.x)
    ye = edges(md.y * scale)
    done = np.zeros((md.y.size, md.x.size), bool)
    done[:md.rows_done] = True
    code = md.fields["label_code"]
    result = None
    if quantity in ("period", "impacts"):
        if quantity == "period":
            cls, labels, colours = period_classes(md.fields["period"], code, done)
        else:
            cls, labels, colours = impacts_classes(md.fields["impacts_per_cycle"],
                                                   md.fields["period"], code, done)
        data = np.ma.masked_array(cls, mask=~done | (cls < 0))
        cmap = mcolors.ListedColormap(colours or ["white"])
        norm = mcolors.BoundaryNorm(np.arange(-0.5, max(len(colours), 1) + 0.5), cmap.N)
        ax.pcolormesh(xe, ye, data, cmap=cmap, norm=norm, shading="flat", rasterized=True)
        handles = [mpatches.Patch(facecolor=c, edgecolor="0.6", linewidth=0.5, label=t)
                   for t, c in zip(labels, colours)]
        if legend and handles:
            title = "period" if quantity == "period" else "impacts per cycle"
            ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                      borderaxespad=0, fontsize=8, title=title, title_fontsize=8.5,
                      framealpha=0.95)
        result = handles
    elif quantity == "lyapunov":
        lam = md.fields["lyapunov_max"].copy()
        bad = ~np.isfinite(lam) | (code == FAILED)
        data = np.ma.masked_array(lam, mask=~done | bad)
        finite = data.compressed()
        span = float(np.max(np.abs(finite))) if finite.size else 1.0
        span = span or 1.0
        norm = mcolors.Normalize(vmin=-span, vmax=span)  # white at 0: blue stable, red chaotic
        cmap = matplotlib.colormaps["RdBu_r"].copy()
        cmap.set_bad("0.6")
        result = ax.pcolormesh(xe, ye, data, cmap=cmap, norm=norm, shading="flat",
                               rasterized=True)
        if colorbar:
            cb = fig.colorbar(result, ax=ax, pad=0.01, fraction=0.05)
            cb.set_label(r"largest Lyapunov exponent $\lambda_{\max}$ (per unit $t^*$)")
            fmt = mticker.ScalarFormatter(useMathText=True)
            fmt.set_powerlimits((-2, 3))
            cb.ax.yaxis.set_major_formatter(fmt)
    else:  # impulse
        imax = md.fields["impulse_max"]
        data = np.ma.masked_array(imax, mask=~done | ~(imax > 0) | ~np.isfinite(imax))
        cmap = matplotlib.colormaps["viridis"].copy()
        cmap.set_bad(NO_CONTACT_COLOR)
        pos = data.compressed()
        if pos.size:
            hi = float(pos.max())
            lo = max(float(pos.min()), hi * 1e-5)
            norm = mcolors.LogNorm(vmin=lo, vmax=hi if hi > lo else lo * 10)
        else:
            norm = mcolors.LogNorm(vmin=1e-8, vmax=1e-3)
        result = ax.pcolormesh(xe, ye, np.ma.clip(data, norm.vmin, norm.vmax), cmap=cmap,
                               norm=norm, shading="flat", rasterized=True)
        if colorbar:
            cb = fig.colorbar(result, ax=ax, pad=0.01, fraction=0.05)
            cb.set_label(r"largest impulse $I^*$ (dimensionless; light: no impact)")
    if md.rows_done < md.y.size:
        lo_edge = ye[md.rows_done] if md.y.size > 1 else ye[0]
        ax.add_patch(mpatches.Rectangle((xe[0], min(lo_edge, ye[-1])), xe[-1] - xe[0],
                                        abs(ye[-1] - lo_edge), facecolor="0.85", hatch="//",
                                        edgecolor="0.5", linewidth=0, zorder=2))
        ax.text(0.5 * (xe[0] + xe[-1]), 0.5 * (lo_edge + ye[-1]),
                f"not run (interrupted after {md.rows_done} of {md.y.size} rows)",
                ha="center", va="center", fontsize=8, color="0.2", zorder=3)
    ax.set_xlim(min(xe[0], xe[-1]), max(xe[0], xe[-1]))
    ax.set_ylim(min(ye[0], ye[-1]), max(ye[0], ye[-1]))
    ax.set_xlabel(r"excitation frequency $\omega^* = \omega/\omega_1$ (dimensionless)")
    ax.set_ylabel(label)
    ax.grid(False)
    if md.y_key == "contact.k":
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3), useMathText=True)
    return result


def describe(md):
    """The fixed parameters of the map for its title (the varied one left out)."""
    params = {k: dict(v) if isinstance(v, dict) else v for k, v in md.params.items()}
    if md.y_key in ("contact.k", "contact.kstar"):
        params.get("contact", {}).pop("k", None)
    text = common.describe_params(params, {})
    if md.y_key == "damping.xi1":
        xi0 = (params.get("damping") or {}).get("xi0")
        text = ", ".join(b for b in text.split(", ") if "ξ" not in b)
        if isinstance(xi0, (int, float)):
            text = ", ".join(filter(None, [f"ξ⁽⁰⁾ = {common.pct(xi0)}", text]))
    return text


QUANTITY_TITLE = {"period": "Period", "impacts": "Impacts per cycle",
                  "lyapunov": "Largest Lyapunov exponent", "impulse": "Largest impulse"}


def add_arguments(p):
    common.add_output_options(p, size=(10.0, 4.0))
    p.add_argument("--quantity", choices=sorted(QUANTITIES), default="period",
                   help="what colours the cells (default period)")


def run(args):
    md = read_map(args.file)
    fig = common.figure(args)
    ax = fig.add_subplot(1, 1, 1)
    draw(fig, ax, md, args.quantity)
    title = args.title
    if title is None:
        desc = describe(md)
        title = (f"{QUANTITY_TITLE[args.quantity]} over ($\\omega^*$, {md.y_key})"
                 + (f" ({desc})" if desc else ""))
    if title:
        ax.set_title(title)
    if not md.complete:
        print(f"vsplot: warning: {md.path}: run was interrupted (complete = 0); "
              f"{md.rows_done} of {md.y.size} rows ran", file=sys.stderr)
    common.save(fig, args)
