"""The pictures: one PNG per panel of the paper's figures (1500 px wide, at most 900 px tall).

vsplot's modules draw what they fit (modes, trace, bands, map); the spectra that compare runs or mark
measured values are drawn here with vsplot's colours (spectrum.py's period classes).
"""

import os
import types

import h5py
import numpy as np

from vsplotlib import cli as vcli
from vsplotlib import common, spectrum
from vsplotlib import map as vmap

from . import data as D
from . import jobs as J

DPI = 150
WIDE = (10.0, 3.6)  # 1500 x 540 px


def _kdesc(k):
    return f"k = {k:.3g} N/m (paper k* = {J.paper_kstar(k):.0e})".replace("e+0", "e")


def _params(path):
    with h5py.File(path, "r") as f:
        a = dict(f.attrs)
    import tomllib

    p = tomllib.loads(a["params_toml"].decode() if isinstance(a["params_toml"], bytes)
                      else a["params_toml"])
    return a, p


def describe(path, chain_value=None, chain_key=None):
    a, p = _params(path)
    xi0, xi1 = p["damping"]["xi0"], p["damping"]["xi1"]
    if chain_key == "damping.xi1" and chain_value is not None:
        xi1 = chain_value
    bits = [_kdesc(p["contact"]["k"]), f"ξ⁽⁰⁾ = {xi0:.0%}, ξ⁽¹⁾ = {xi1:.0%}",
            f"N = {p['model']['modes']}"]
    return ", ".join(bits), a, p


def _impacts(path, lanes_sel=None, xlim=None):
    """(omega, I*, period, impacts-per-cycle, lane) of every recorded impact of the selected lanes."""
    with h5py.File(path, "r") as f:
        omega = f["omega_star"][()]
        off = f["impacts/offsets"][()]
        imp = f["impacts/impulse_star"][()]
        status = f["lane_status"][()]
        period = f["period"][()] if "period" in f else np.zeros(omega.size, np.int32)
        ipc = f["impacts_per_cycle"][()] if "impacts_per_cycle" in f else np.zeros(omega.size)
        chain = f["lanes/chain_index"][()] if "lanes/chain_index" in f else np.zeros(omega.size)
        start = f["lanes/start_index"][()] if "lanes/start_index" in f else np.zeros(omega.size)
    lane = np.repeat(np.arange(omega.size), np.diff(off))
    keep = (status[lane] == 0) & (imp > 0) & np.isfinite(imp)
    if lanes_sel is not None:
        keep &= lanes_sel(chain, start)[lane]
    if xlim is not None:
        keep &= (omega[lane] >= xlim[0]) & (omega[lane] <= xlim[1])
    lane = lane[keep]
    return omega[lane], imp[keep], period[lane], ipc[lane], lane


def _thin(x, y, lane):
    if x.size <= 150_000:
        return np.arange(x.size)
    lo, hi = np.log10(y.min()), np.log10(y.max())
    return spectrum._thin(y, lane, (10 ** lo, 10 ** hi), True, cols=1500)


def _ylim(y):
    top = float(y.max())
    bottom = max(float(y.min()), top * 2e-4)
    return 10 ** (np.floor(np.log10(bottom / 1.3) * 4) / 4), 10 ** (np.ceil(np.log10(top * 1.3) * 4) / 4)


def _axes_labels(ax):
    ax.set_xlabel(r"excitation frequency $\omega^* = \omega/\omega_1$ (dimensionless)")
    ax.set_ylabel(r"impulse $I^* = I\omega_1/(k_b L)$ (dimensionless)")


def _note(ax, text):
    ax.text(0.995, 0.015, text, transform=ax.transAxes, ha="right", va="bottom", fontsize=7.5,
            color="0.3", bbox=dict(boxstyle="round,pad=0.25", fc="white", ec="none", alpha=0.85))


def _fig(size=WIDE):
    args = types.SimpleNamespace(size=size, dpi=DPI)
    fig = common.figure(args)
    return fig, args


def _save(fig, args, out):
    args.out = out
    common.save(fig, args)


def _mark(ax, marks, ylim):
    lo, hi = ax.get_xlim()
    for k, (w, text) in enumerate(marks):
        if np.isfinite(w):
            right = (w - lo) / (hi - lo) > 0.8  # label to the left of the line near the right edge
            ax.axvline(w, color="0.2", linewidth=0.7, linestyle=":", zorder=0)
            ax.annotate(f"{text}: {w:.3f}", (w, 1.0), xycoords=("data", "axes fraction"),
                        xytext=(-2 if right else 2, -2 - 11 * (k % 2)), textcoords="offset points",
                        fontsize=7.5, va="top", ha="right" if right else "left", color="0.1",
                        bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8))


def spectrum_png(path, out, title, xlim, marks=(), boxes=(), lanes_sel=None, note=None,
                 size=WIDE, by="period"):
    x, y, per, ipc, lane = _impacts(path, lanes_sel, xlim)
    fig, args = _fig(size)
    ax = fig.add_subplot(1, 1, 1)
    ylim = _ylim(y) if y.size else (1e-8, 1e-3)
    idx = _thin(x, y, lane)
    ms, alpha = spectrum._default_style(x.size)
    point = dict(linestyle="none", marker="o", markersize=max(ms, 1.4), markeredgewidth=0,
                 alpha=alpha, rasterized=True)
    if by == "class":
        handles = _plot_by_class(ax, x[idx], y[idx], per[idx], ipc[idx], point)
    else:
        handles = spectrum._plot_by_period(ax, x[idx], y[idx], per[idx], point)
    ax.set_yscale("log")
    ax.set_ylim(*ylim)
    ax.set_xlim(*xlim)
    for lo, hi, label in boxes:
        ax.axvspan(lo, hi, facecolor="none", edgecolor="0.3", linestyle="--", linewidth=1.0)
        ax.annotate(f"magnified in {label}", (lo, 1.0), xycoords=("data", "axes fraction"),
                    xytext=(3, -3), textcoords="offset points", fontsize=8, color="0.2", va="top")
    _mark(ax, marks, ylim)
    _axes_labels(ax)
    if note:
        _note(ax, note)
    if handles:
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.005, 1.0), borderaxespad=0,
                  framealpha=0.9, handletextpad=0.3, fontsize=7.5)
    ax.set_title(title, fontsize=10)
    _save(fig, args, out)


CLASS_COLOURS = {  # (period, impacts) -> colour for the fractional-harmonic pictures
    (1, 1): "#1f77b4", (3, 2): "#d62728", (3, 3): "#ff9896", (4, 3): "#2ca02c", (4, 4): "#98df8a",
    (5, 4): "#9467bd", (5, 5): "#c5b0d5", (2, 2): "#ff7f0e", (2, 1): "#ffbb78",
}


def _plot_by_class(ax, x, y, per, ipc, point):
    from matplotlib.lines import Line2D

    handles = []
    keys = sorted(set(zip(per.tolist(), ipc.tolist())), key=lambda k: (k[0] <= 0, k))
    for p, q in keys:
        sel = (per == p) & (ipc == q)
        colour = CLASS_COLOURS.get((p, q), "0.55" if p <= 0 else "#8c564b")
        if p <= 0:
            label = "no period"
        else:
            label = f"P-{p}, {q} impact{'s' if q != 1 else ''}"
            if q == 1:
                label += f" (n = {p})"
            elif q == p - 1:
                label += f" ({p}/{p - 1})"
        ax.plot(x[sel], y[sel], color=colour, **point)
        handles.append(Line2D([], [], linestyle="none", marker="o", markersize=5, color=colour,
                              label=f"{label}"))
    return handles


def _vsplot(*argv):
    rc = vcli.main([str(a) for a in argv])
    if rc != 0:
        raise RuntimeError(f"vsplot {' '.join(map(str, argv))} failed ({rc})")


def _row(rows, figure, quantity_start):
    for r in rows:
        if r.figure.startswith(figure) and r.quantity.startswith(quantity_start):
            return r.value
    return float("nan")


def _grid_note(path, starts=False):
    a, _ = _params(path)
    n = int(a.get("frequencies", 0))
    with h5py.File(path, "r") as f:
        w = f["omega_star"][()]
    step = (w.max() - w.min()) / max(n - 1, 1)
    text = (f"{n} frequencies in {w.min():g} - {w.max():g} (step {step:.1e}), "
            f"{int(a['transient'])} + {int(a['record'])} periods")
    k = int(a.get("starts", 1))
    text += f", {k} starts per frequency" if k > 1 else ", each from rest"
    return text


# ------------------------------------------------------------------------------------------------


def make_all(files, out, rows, log=print):
    made = []

    def png(name):
        path = os.path.join(out, name)
        made.append(path)
        return path

    # Figs. 2-3 ------------------------------------------------------------------------------
    _vsplot("modes", files["modes_k1e5"], "-o", png("fig02-03-modes.png"), "--size", "10,4",
            "--title", "Figs. 2 and 3: first four modes of S0 (left, Fig. 2) and of S1 at "
            f"{_kdesc(J.K_1E5)} (right, Fig. 3), a = Lm/2")

    # Fig. 6 ---------------------------------------------------------------------------------
    for tag, N in (("a", 2), ("b", 4), ("c", 6)):
        f = files[f"fig06_N{N}"]
        desc, _, _ = describe(f)
        marks = []
        if N == 2:
            marks = [(_row(rows, "Fig. 6(a)", "N = 2: first"), "peak"),
                     (_row(rows, "Fig. 6(a)", "N = 2: second"), "peak")]
        else:
            marks = [(_row(rows, f"Fig. 6({tag})", f"N = {N}: split first peak, lower"), "1st"),
                     (_row(rows, f"Fig. 6({tag})", f"N = {N}: split first peak, upper"), "2nd")]
        spectrum_png(f, png(f"fig06{tag}-N{N}.png"),
                     f"Fig. 6({tag}): relative convergence, N = {N} modes per state; {desc}",
                     (1.0, 4.0), marks=marks, note=_grid_note(f))

    # Fig. 7 ---------------------------------------------------------------------------------
    f = files["fig07a"]
    desc, _, _ = describe(f)
    spectrum_png(f, png("fig07a.png"), f"Fig. 7(a): {desc}", (1.0, 3.2),
                 boxes=[(1.65, 2.10, "(b)"), (2.20, 2.45, "(c)")],
                 marks=[(_row(rows, "Fig. 7(a)", "n = 1 peak"), "n = 1"),
                        (_row(rows, "Fig. 7(a)", "n = 2 peak"), "n = 2")],
                 note=_grid_note(f))
    f = files["fig07b"]
    n1 = _row(rows, "Fig. 7(a)", "n = 1 peak")
    spectrum_png(f, png("fig07b.png"), f"Fig. 7(b): fractional harmonics, all starts; {desc}",
                 (1.65, 2.10), by="class", note=_grid_note(f),
                 marks=[(n1 * m / (m - 1), f"{m}/{m - 1} × n=1 peak") for m in (5, 4, 3)])
    f = files["fig07c"]
    spectrum_png(f, png("fig07c.png"), f"Fig. 7(c): P-1 → P-2 flip and grazing; {desc}",
                 (2.20, 2.45), by="class", note=_grid_note(f),
                 marks=[(_row(rows, "Fig. 7(c)", "P-1 -> P-2 flip (onset"), "P-2 onset"),
                        (_row(rows, "Fig. 7(c)", "grazing"), "grazing")])

    # Fig. 8 ---------------------------------------------------------------------------------
    letters = "abcde"
    for i, w in enumerate(J.FIG8_OMEGAS):
        f = files[f"fig08_{J.omega_tag(w)}"]
        extra = " (just past vibrosweep's grazing at 2.391; not in the paper)" if i == 4 else ""
        _vsplot("trace", f, "-o", png(f"fig08{letters[i]}-{J.omega_tag(w)}.png"), "--absolute",
                "--size", "10,3.4", "--title",
                f"Fig. 8({letters[i]}): absolute motion at ω* = {J.omega_tag(w)}"
                f"{extra}; {_kdesc(J.K_1E4)}, ξ 1%/1%, N = 8")

    # Fig. 9 ---------------------------------------------------------------------------------
    _fig9(files, png("fig09.png"), (1.0, 3.2), "fig09",
          "Fig. 9: ξ⁽¹⁾ = 2% (×) and 15% (·), ξ⁽⁰⁾ = 1%; " + _kdesc(J.K_1E4) + ", N = 8")
    _fig9(files, png("fig09-detail.png"), (2.15, 2.45), "fig09c",
          "Fig. 9 (detail): P-1 → P-2 branches and grazing, ξ⁽¹⁾ = 2% (×) and 15% (·)")

    # Fig. 10 --------------------------------------------------------------------------------
    for tag in "abc":
        f = files[f"fig10{tag}"]
        desc, _, _ = describe(f)
        if tag == "a":
            marks = [(_row(rows, "Fig. 10(a)", "k* = 1e4: n = 1"), "n = 1"),
                     (_row(rows, "Fig. 10(a)", "k* = 1e4: second"), "n = 2")]
        else:
            marks = [(_row(rows, f"Fig. 10({tag})", "k* = 1e5: lower" if tag == "b"
                           else "k* = 3e5: lower"), "1st"),
                     (_row(rows, f"Fig. 10({tag})", "k* = 1e5: upper" if tag == "b"
                           else "k* = 3e5: upper"), "2nd")]
        spectrum_png(f, png(f"fig10{tag}.png"), f"Fig. 10({tag}): {desc}", (1.0, 4.0), marks=marks,
                     note=_grid_note(f))
    _map_k(files["map_k"], png("fig10-map.png"), rows)

    # Figs. 11-12 ----------------------------------------------------------------------------
    f = files["fig11"]
    desc, _, _ = describe(f)
    _vsplot("bands", f, "-o", png("fig11.png"), "--spectrum", "--size", "10,6", "--title",
            f"Fig. 11: complex region; {desc}")
    _vsplot("trace", files["fig12"], "-o", png("fig12.png"), "--absolute",
            "--size", "10,3.6", "--title",
            f"Fig. 12: apparently chaotic motion at ω* = 2.70; {_kdesc(J.K_3E5)}, ξ 1%/5%, N = 8")

    # Fig. 13 --------------------------------------------------------------------------------
    for tag, label in (("a", "a = Lm/2"), ("b", "a = Lm/4"), ("c", "a = 0")):
        f = files[f"fig13{tag}"]
        desc, _, _ = describe(f)
        spectrum_png(f, png(f"fig13{tag}.png"), f"Fig. 13({tag}): contact offset {label}; {desc}",
                     (1.70, 2.44), note=_grid_note(f))

    # Fig. 14 --------------------------------------------------------------------------------
    for tag, label in (("a", "h1 = half (1.51 mm)"), ("b", "h1 = nominal (3.02 mm)"),
                       ("c", "h1 = twice (6.04 mm)")):
        f = files[f"fig14{tag}"]
        desc, _, _ = describe(f)
        spectrum_png(f, png(f"fig14{tag}.png"), f"Fig. 14({tag}): {label}; {desc}", (1.0, 3.4),
                     note=_grid_note(f) + "; ω* with this structure's own ω₁")
    for p in made:
        log(f"    {os.path.basename(p)}  {os.path.getsize(p) / 1024:.0f} kB")
    return made


def _fig9(files, out, xlim, name, title):
    from matplotlib.lines import Line2D

    f = files[name]
    fig, args = _fig((10.0, 4.0))
    ax = fig.add_subplot(1, 1, 1)
    handles = []
    ys = []
    for chain, colour, marker, label in ((1, "#1f5fa8", ".", "ξ⁽¹⁾ = 15%"),
                                        (0, "#c8321e", "x", "ξ⁽¹⁾ = 2%")):
        x, y, _, _, lane = _impacts(f, lambda c, s, ch=chain: (c == ch) & (s == 0), xlim)
        idx = _thin(x, y, lane)
        ax.plot(x[idx], y[idx], linestyle="none", marker=marker, markersize=2.2 if marker == "x"
                else 2.6, markeredgewidth=0.5, color=colour, alpha=0.8, rasterized=True)
        handles.append(Line2D([], [], linestyle="none", marker=marker, markersize=6, color=colour,
                              label=label))
        ys.append(y)
    y = np.concatenate(ys)
    ax.set_yscale("log")
    ax.set_ylim(*_ylim(y))
    ax.set_xlim(*xlim)
    _axes_labels(ax)
    _note(ax, _grid_note(f))
    ax.legend(handles=handles[::-1], loc="upper left", bbox_to_anchor=(1.005, 1.0), borderaxespad=0,
              fontsize=8)
    ax.set_title(title, fontsize=10)
    _save(fig, args, out)


def _map_k(path, out, rows):
    md = vmap.read_map(path)
    fig, args = _fig((10.0, 4.4))
    ax = fig.add_subplot(1, 1, 1)
    mappable = vmap.draw(fig, ax, md, "impulse", colorbar=False)
    m = D.read_map(path)
    xs, ys = [], []
    for r in range(m.y.size):
        for w, _ in D.peaks(m.x, m.imax[r], 1.55, 2.0, count=2, min_prominence=0.002):
            xs.append(w)
            ys.append(m.y[r])
    ax.plot(xs, ys, linestyle="none", marker="o", markersize=3, markerfacecolor="none",
            markeredgecolor="white", markeredgewidth=0.8, label="local maxima of I* (1.55 - 2.0)")
    for q, text in (("paper k* above which the n = 1 peak pairs", "pair appears"),
                    ("paper k* above which the second peak", "2nd > 1st")):
        v = next((r.value for r in rows if r.quantity.startswith(q)), float("nan"))
        if np.isfinite(v):
            ax.axhline(v * J.PAPER_KSTAR_N_PER_M, color="white", linestyle="--", linewidth=0.8)
            ax.annotate(f"{text}: paper k* = {v:.3g}", (1.21, v * J.PAPER_KSTAR_N_PER_M),
                        xytext=(0, 3), textcoords="offset points", color="white", fontsize=8)
    sec = ax.secondary_yaxis("right", functions=(lambda k: k / J.PAPER_KSTAR_N_PER_M,
                                                 lambda s: s * J.PAPER_KSTAR_N_PER_M))
    sec.set_ylabel("paper k* = k / (133 N/m) (dimensionless)")
    from matplotlib import ticker as mticker

    fmt = mticker.ScalarFormatter(useMathText=True)
    fmt.set_powerlimits((-3, 3))
    sec.yaxis.set_major_formatter(fmt)
    cb = fig.colorbar(mappable, ax=ax, pad=0.02, fraction=0.05)
    cb.set_label(r"largest impulse $I^*$ (dimensionless)")
    ax.legend(loc="lower right", fontsize=8, framealpha=0.8)
    fig.suptitle("Peak structure against contact stiffness (Sec. 5.2, Fig. 10): largest impulse, "
                 "ξ⁽⁰⁾ = 1%, ξ⁽¹⁾ = 5%, N = 8", fontsize=10)
    _save(fig, args, out)
