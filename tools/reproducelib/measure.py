"""Every number the paper states, measured from the files the runs wrote (never typed in).

Each row: the figure, the quantity, the paper's statement, vibrosweep's measured value, how it was
measured (and from which file), and a verdict: `agrees` (within the rounding of the paper's digits),
`close` (within the stated tolerance, a few %), `differs`, or `qualitative` checks that hold / fail.
"""

import math
import os
from dataclasses import dataclass

import numpy as np

from . import data as D
from . import jobs as J


@dataclass
class Row:
    figure: str
    quantity: str
    paper: str
    measured: str
    verdict: str
    method: str
    source: str
    paper_value: float = float("nan")
    value: float = float("nan")


def _verdict(value, paper, agree, close=None):
    if value is None or not np.isfinite(value):
        return "not found"
    d = abs(value - paper)
    if d <= agree + 1e-12:
        return "agrees"
    if close is not None and d <= close:
        return "close"
    return "differs"


def _check(ok):
    return "holds" if ok else "does not hold"


class Table:
    def __init__(self, files):
        self.files = files
        self.rows = []
        self._cache = {}

    def src(self, *names):
        return ", ".join(os.path.basename(self.files[n]) for n in names)

    def lanes(self, name, chain=0, start=0):
        key = (name, chain, start)
        if key not in self._cache:
            self._cache[key] = D.read_lanes(self.files[name], chain, start)
        return self._cache[key]

    def starts(self, name, chain=0):
        return [self.lanes(name, chain, k) for k in range(D.start_count(self.files[name]))]

    def num(self, figure, quantity, paper_text, paper_value, value, fmt, agree, close, method,
            *sources):
        self.rows.append(Row(figure, quantity, paper_text, fmt.format(value) if np.isfinite(value)
                             else "not found", _verdict(value, paper_value, agree, close), method,
                             self.src(*sources), paper_value, value))

    def text(self, figure, quantity, paper_text, measured, verdict, method, *sources):
        self.rows.append(Row(figure, quantity, paper_text, measured, verdict, method,
                             self.src(*sources)))


def _peak_pair(ln, lo=1.55, hi=2.0, prominence=0.01):
    p = D.peaks(ln.omega, ln.imax, lo, hi, count=2, min_prominence=prominence)
    return p if len(p) == 2 else p + [(float("nan"), float("nan"))] * (2 - len(p))


def _first_after(ln, i0, test):
    for i in range(i0, ln.omega.size):
        if test(i):
            return i
    return None


def _onset(ln, lo, hi, before, after):
    """Boundary between the last lane satisfying before() and the next lane satisfying after(),
    scanning up from lo: (omega, half-gap) or (nan, nan)."""
    idx = np.flatnonzero((ln.omega >= lo) & (ln.omega <= hi))
    last = None
    for i in idx:
        if before(i):
            last = i
        elif last is not None and after(i):
            return D.boundary(ln, last, i)
    return float("nan"), float("nan")


def _complex(ln, i):
    return ln.code[i] in (D.PERIODIC, D.QUASI, D.CHAOTIC, D.UNRESOLVED)


def _is(code, period=None, ipc=None):
    def test(ln, i):
        return (ln.code[i] == code and (period is None or ln.period[i] == period)
                and (ipc is None or ln.ipc[i] == ipc))
    return test


def measure_all(files):
    t = Table(files)
    modal(t)
    fig6(t)
    fig7(t)
    fig8(t)
    fig9(t)
    fig10(t)
    fig11(t)
    fig13(t)
    fig14(t)
    return t.rows


# ------------------------------------------------------------------------------------------------


def antisymmetric_crossing(runner, iterations=24):
    """Bisects contact.k (log scale, 1.33e6 .. 1.33e7 N/m) for the stiffness above which the lowest S1
    mode is antisymmetric (zero participation factor). Keeps the two bracketing `modes --json` files;
    returns {'cross_lo': path, 'cross_hi': path}."""
    def antisym_lowest(path):
        d = D.read_modes_json(path)
        return abs(d["states"][1]["gamma"][0]) < 1e-9

    lo, hi = J.K_1E4, J.K_1E5
    p_lo = runner.modes_json(lo, "cross_lo")
    p_hi = runner.modes_json(hi, "cross_hi")
    if antisym_lowest(p_lo) or not antisym_lowest(p_hi):
        return {"cross_lo": p_lo, "cross_hi": p_hi}
    for _ in range(iterations):
        mid = math.sqrt(lo * hi)
        p = runner.modes_json(mid, "cross_mid")
        side = "cross_hi" if antisym_lowest(p) else "cross_lo"
        if side == "cross_hi":
            hi = mid
        else:
            lo = mid
        os.replace(p, runner.path(side, ".json"))
        os.replace(p + ".k", runner.path(side, ".json") + ".k")
    return {"cross_lo": runner.path("cross_lo", ".json"), "cross_hi": runner.path("cross_hi", ".json")}


def modal(t):
    m5 = D.read_modal(t.files["modes_k1e5"])
    m4 = D.read_modal(t.files["modes_k1e4"])
    for i, paper in enumerate((1.0, 3.46, 8.74, 11.11)):
        t.num("Fig. 2", f"S0 natural frequency omega*_{i + 1}", f"{paper:g}", paper, m5.omega[0][i],
              "{:.4f}", 0.005, 0.02 * paper, "modal file /state0/omega_star", "modes_k1e5")
    for i, paper in enumerate((3.46, 5.75, 9.14, 11.11)):
        t.num("Fig. 3", f"S1 natural frequency omega*_{i + 1} at k* = 1e5", f"{paper:g}", paper,
              m5.omega[1][i], "{:.4f}", 0.005, 0.02 * paper,
              "modal file /state1/omega_star, k = 1.33e7 N/m", "modes_k1e5")
    t.num("Sec. 5.2", "first S1 natural frequency at k* = 1e4", "2.12", 2.12, m4.omega[1][0],
          "{:.4f}", 0.005, 0.04, "modal file /state1/omega_star[0], k = 1.33e6 N/m", "modes_k1e4")
    w0, w1 = m4.omega[0][0], m4.omega[1][0]
    t.num("Fig. 7", "bilinear frequency 2 w0 w1/(w0 + w1) of the first modes (k* = 1e4)",
          "1.36 (n = 1 peak)", 1.36, 2 * w0 * w1 / (w0 + w1), "{:.4f}", 0.005, 0.02,
          "from /state0, /state1 omega_star[0] of the modal file", "modes_k1e4")
    # centroid deflection of the first symmetric mode: S1 (first mode with Y != 0) against S0
    sym1 = int(np.flatnonzero(np.abs(m5.Y[1]) > 1e-9 * np.max(np.abs(m5.Y[1])))[0])
    drop = 1 - abs(m5.Y[1][sym1]) / abs(m5.Y[0][0])
    t.num("Fig. 3", "centroid deflection drop of the first symmetric mode, S1 vs S0 (k* = 1e5)",
          "12.1%", 0.121, drop, "{:.2%}", 0.0005, 0.01,
          f"1 - |Y| of S1 mode {sym1 + 1} / |Y| of S0 mode 1 (mass-normalised, /stateS/Y)",
          "modes_k1e5")
    lo = D.read_modes_json(t.files["cross_lo"])
    k_cross = _cross_k(t.files)
    t.num("Fig. 3", "paper k* above which the antisymmetric mode is the lowest S1 mode",
          "3.3e4", 3.3e4, k_cross / J.PAPER_KSTAR_N_PER_M, "{:.3g}", 0.05e4, 0.15e4,
          f"bisection of contact.k on `modes --json` (S1 mode 1 with zero participation); "
          f"k = {k_cross:.4g} N/m = {k_cross / lo['k_b']:.4g} k_b", "cross_lo", "cross_hi")


def _cross_k(files):
    """Geometric mean of the two bracketing stiffnesses (their .k companions: the inputs)."""
    vals = []
    for name in ("cross_lo", "cross_hi"):
        with open(files[name] + ".k") as f:
            vals.append(float(f.read()))
    return math.sqrt(vals[0] * vals[1])


# ------------------------------------------------------------------------------------------------


def fig6(t):
    n2 = t.lanes("fig06_N2")
    w, _ = D.argmax_in(n2.omega, n2.imax, 1.4, 2.4)
    t.num("Fig. 6(a)", "N = 2: first peak", "near 1.8", 1.8, w, "{:.3f}", 0.05, 0.1,
          "omega* of the largest I* in [1.4, 2.4]", "fig06_N2")
    w, _ = D.argmax_in(n2.omega, n2.imax, 3.0, 4.0)
    t.num("Fig. 6(a)", "N = 2: second peak", "near 3.6", 3.6, w, "{:.3f}", 0.05, 0.1,
          "omega* of the largest I* in [3.0, 4.0]", "fig06_N2")
    for name, N in (("fig06_N4", 4), ("fig06_N6", 6), ("fig10c", 8)):
        ln = t.lanes(name)
        (a, _), (b, _) = _peak_pair(ln)
        t.num(f"Fig. 6({'bc'[N // 2 - 2] if N < 8 else '-'})" if N < 8 else "Fig. 6 / 10(c)",
              f"N = {N}: split first peak, lower", "1.70", 1.70, a, "{:.3f}", 0.005, 0.02,
              "the two most prominent local maxima of the largest I* per lane in [1.55, 2.0]", name)
        t.num(f"Fig. 6({'bc'[N // 2 - 2]})" if N < 8 else "Fig. 6 / 10(c)",
              f"N = {N}: split first peak, upper", "1.84", 1.84, b, "{:.3f}", 0.005, 0.02,
              "as above", name)
    for name, N, paper, lo_p, hi_p in (("fig06_N2", 2, "2.55 - 3.25", 2.55, 3.25),
                                        ("fig06_N4", 4, "2.08 - 3.25", 2.08, 3.25),
                                        ("fig06_N6", 6, "(as N = 4)", 2.08, 3.25)):
        ln = t.lanes(name)
        idx = np.flatnonzero((ln.omega > 1.9) & (ln.omega < 3.6) & (ln.period <= 0))
        if idx.size:
            a, b = ln.omega[idx[0]], ln.omega[idx[-1]]
            ok = abs(a - lo_p) <= 0.02 and abs(b - hi_p) <= 0.05
            text = f"{a:.3f} - {b:.3f} ({idx.size} lanes)"
        else:
            ok, text = False, "none"
        t.text(f"Fig. 6({'abc'[N // 2 - 1]})", f"N = {N}: region of complex dynamics", paper, text,
               "agrees" if ok else "differs",
               "first and last lane in (1.9, 3.6) without a period (quasi-periodic, chaotic or "
               "unresolved)", name)
    ln = t.lanes("fig06_N4")
    rs = [r for r in D.runs(ln, 1.9, 3.6)]
    start = next((k for k, r in enumerate(rs) if r[2][0] in (D.QUASI, D.CHAOTIC, D.PERIODIC)), None)
    if start is not None:
        end = start
        for k in range(start, len(rs)):
            a, b, key = rs[k]
            if key[0] == D.HARMONIC and D.width(ln, a, b) >= 0.01:
                break
            end = k
        lo_w, hi_w = ln.omega[rs[start][0]], ln.omega[rs[end][1]]
        t.text("Fig. 6(b)", "N = 4: loop structure (first complex region)", "2.08 - 2.18",
               f"{lo_w:.3f} - {hi_w:.3f}",
               "agrees" if abs(lo_w - 2.08) <= 0.01 and abs(hi_w - 2.18) <= 0.01 else "differs",
               "from the first complex band above 1.9 to the next P-1 band wider than 0.01",
               "fig06_N4")


def fig7(t):
    a = t.lanes("fig07a")
    w1, i1 = D.argmax_in(a.omega, a.imax, 1.2, 1.6)
    w2, i2 = D.argmax_in(a.omega, a.imax, 2.5, 3.0)
    t.num("Fig. 7(a)", "n = 1 peak", "1.36", 1.36, w1, "{:.4f}", 0.005, 0.02,
          "omega* of the largest I* in [1.2, 1.6]", "fig07a")
    t.num("Fig. 7(a)", "n = 2 peak", "2.72", 2.72, w2, "{:.4f}", 0.005, 0.02,
          "omega* of the largest I* in [2.5, 3.0]", "fig07a")
    t.num("Fig. 7(a)", "n = 2 peak / n = 1 peak frequency", "exactly 2", 2.0, w2 / w1, "{:.4f}",
          2 * a.step / w1, 0.01, "ratio of the two measured peak frequencies (grid step "
          f"{a.step:.1e})", "fig07a")
    t.num("Fig. 7(a)", "n = 2 peak amplitude relative to n = 1", "20%", 0.20, i2 / i1, "{:.1%}",
          0.005, 0.03, "ratio of the largest I* of the two peaks", "fig07a")

    starts = t.starts("fig07b")
    b = starts[0]
    orders = D.fractional_orders(starts)
    rest = D.fractional_orders(starts[:1])
    t.text("Fig. 7(b)", "fractional harmonics m/(m-1) present at 1% damping", "m = 3, 4, 5",
           f"m = {', '.join(map(str, sorted(orders))) or 'none'} (from rest: "
           f"{', '.join(map(str, sorted(rest))) or 'none'})",
           "agrees" if sorted(orders) == [3, 4, 5] else "differs",
           f"orders m of lanes labelled P-m with m-1 impacts, any of {len(starts)} starts "
           "(rest + seeded random states), omega* 1.65 - 2.10", "fig07b")
    step = b.step
    if 3 in orders and 4 in orders:
        ratio = orders[4] / orders[3]
        t.num("Fig. 7(b)", "width of the 4/3 region relative to the 3/2 region", "about 30%", 0.30,
              ratio, "{:.0%}", 0.05, 0.1,
              f"number of frequencies (step {step:.1e}) where some start is the 4/3 resp. 3/2 "
              f"harmonic: {orders[4]} / {orders[3]}"
              + (f"; from rest {rest.get(4, 0)} / {rest.get(3, 0)}" if rest else ""), "fig07b")
    # 3/2 peak: largest impulse among fractional m = 3 lanes (any start)
    best = (float("nan"), -1.0)
    for ln in starts:
        sel = (ln.code == D.FRACTIONAL) & (ln.period == 3)
        if np.any(sel):
            i = np.flatnonzero(sel)[np.argmax(ln.imax[sel])]
            if ln.imax[i] > best[1]:
                best = (float(ln.omega[i]), float(ln.imax[i]))
    t.num("Fig. 7(b)/8(b)", "3/2 fractional harmonic peak", "2.04", 2.04, best[0], "{:.4f}", 0.005,
          0.02, "omega* of the largest I* among lanes labelled P-3 with 2 impacts", "fig07b")
    w, h = _onset(b, 1.90, 2.0, lambda i: b.code[i] == D.HARMONIC and b.period[i] == 1,
                  lambda i: b.period[i] == 3)
    t.num("Sec. 5.5", "P-3 branches generate from the P-1 branch", "1.944", 1.944, w, "{:.4f}",
          0.0005 + h, 0.005, f"from rest: boundary between the last P-1 lane and the first P-3 lane "
          f"above 1.90 (+-{h:.1e})", "fig07b")
    w, h = _onset(b, 1.90, 2.0, lambda i: b.period[i] == 3 and b.ipc[i] == 3,
                  lambda i: b.period[i] == 3 and b.ipc[i] == 2)
    t.num("Sec. 5.5", "P-3 branches coalesce to two by grazing", "1.973", 1.973, w, "{:.4f}",
          0.0005 + h, 0.005, f"from rest: boundary between P-3 with 3 impacts and P-3 with 2 "
          f"impacts (+-{h:.1e})", "fig07b")

    c = t.lanes("fig07c")
    w, h = _onset(c, 2.2, 2.45, lambda i: c.period[i] == 1, lambda i: c.period[i] == 2)
    t.num("Fig. 7(c)", "P-1 -> P-2 flip (onset of period 2)", "near 2.30", 2.30, w, "{:.4f}", 0.005,
          0.02, f"boundary between the last P-1 lane and the first P-2 lane (+-{h:.1e})",
          "fig07c")
    wf = _flip_from_floquet(c, 2.2, 2.45)
    t.num("Fig. 7(c)", "P-1 -> P-2 flip (Floquet multiplier through -1)", "near 2.30", 2.30, wf,
          "{:.4f}", 0.005, 0.02, "line through |mu| of the last 3 P-1 lanes whose largest "
          "multiplier is real negative, extrapolated to |mu| = 1 (not found: the grid does not "
          "resolve it)", "fig07c")
    w, h = _onset(c, 2.2, 2.45, lambda i: c.period[i] == 2 and c.ipc[i] == 2,
                  lambda i: c.period[i] == 2 and c.ipc[i] == 1)
    t.num("Fig. 7(c)", "grazing discontinuity (P-2 two impacts -> one impact)", "2.39", 2.39, w,
          "{:.4f}", 0.005, 0.02, f"boundary between P-2 with 2 and with 1 impacts (+-{h:.1e})",
          "fig07c")


def _flip_from_floquet(ln, lo, hi, count=3):
    """Where the largest Floquet multiplier of the P-1 branch reaches -1: a line through the last
    ``count`` P-1 lanes below the first P-2 lane whose largest multiplier is real and negative
    (nan when fewer than two such lanes resolve it)."""
    p2 = np.flatnonzero((ln.omega >= lo) & (ln.omega <= hi) & (ln.period == 2))
    if p2.size == 0:
        return float("nan")
    idx = np.flatnonzero((ln.omega >= lo) & (ln.omega < ln.omega[p2[0]]) & (ln.period == 1))
    idx = idx[np.abs(np.abs(ln.farg[idx]) - np.pi) < 1e-6][-count:]
    if idx.size < 2:
        return float("nan")
    c1, c0 = np.polyfit(ln.omega[idx], ln.fmax[idx], 1)
    return float((1.0 - c0) / c1) if c1 > 0 else float("nan")


def fig8(t):
    lanes = t.lanes("fig07a")
    c = t.lanes("fig07c")
    expect = {1.36: (1, 1), 2.04: (3, 2), 2.30: (2, 2), 2.39: (2, 1), 2.395: (2, 1)}
    paper = {1.36: "P-1, one impact per cycle", 2.04: "P-3 (3 base cycles), 2 impacts",
             2.30: "P-2, two impacts", 2.39: "P-2, one impact (after grazing)",
             2.395: "(not in the paper) P-2, one impact"}
    for w, (p_exp, q_exp) in expect.items():
        ln = c if c.omega[0] <= w <= c.omega[-1] else lanes
        i = int(np.argmin(np.abs(ln.omega - w)))
        per, q = int(ln.period[i]), int(ln.ipc[i])
        ok = per == p_exp and q == q_exp
        t.text("Fig. 8" if w != 2.395 else "Fig. 8(e)", f"response at omega* = {J.omega_tag(w)}",
               paper[w],
               f"P-{per}, {q} impact{'s' if q != 1 else ''} per {per} period{'s' if per > 1 else ''}",
               "agrees" if ok else "differs",
               f"period and impacts per cycle of the nearest lane ({ln.omega[i]:.4f}) of "
               f"{os.path.basename(ln.path)[:-3]} (the trace fig08_{J.omega_tag(w)} shows it)",
               os.path.basename(ln.path)[:-3])


def fig9(t):
    for chain, xi, paper, want in ((0, "2%", "m = 3 and 4 only", [3, 4]), (1, "15%", "none", [])):
        starts = t.starts("fig09b", chain)
        orders = D.fractional_orders(starts)
        rest = D.fractional_orders(starts[:1])
        full = D.fractional_orders([t.lanes("fig09", chain)])
        t.text("Fig. 9", f"fractional harmonics at xi1 = {xi}", paper,
               f"m = {', '.join(map(str, sorted(orders))) or 'none'} (from rest: "
               f"{', '.join(map(str, sorted(rest))) or 'none'}; full range from rest: "
               f"{', '.join(map(str, sorted(full))) or 'none'})",
               "agrees" if sorted(orders) == want and all(m in want for m in full) else "differs",
               f"orders m of lanes labelled P-m with m-1 impacts over {len(starts)} starts in "
               "1.65 - 2.10, and from rest over 1.0 - 3.2", "fig09b", "fig09")
    onsets, seps, graze = [], [], []
    for chain in (0, 1):
        ln = t.lanes("fig09c", chain)
        w, _ = _onset(ln, 2.15, 2.45, lambda i: ln.period[i] == 1, lambda i: ln.period[i] == 2)
        onsets.append(w)
        g, _ = _onset(ln, 2.15, 2.45, lambda i: ln.period[i] == 2 and ln.ipc[i] == 2,
                      lambda i: ln.period[i] == 2 and ln.ipc[i] == 1)
        graze.append(g)
        before = np.flatnonzero((ln.omega < g) & (ln.period == 2) & (ln.ipc == 2))
        seps.append(float(ln.imax[before[-1]] - ln.imin[before[-1]]) if before.size else np.nan)
    t.num("Sec. 5.3", "branch-point frequency increase, xi = 2% -> 15%", "0.45%", 0.0045,
          onsets[1] / onsets[0] - 1, "{:.2%}", 0.0005, 0.002,
          f"P-2 onsets {onsets[0]:.4f} (2%) and {onsets[1]:.4f} (15%), fig09c chains", "fig09c")
    t.num("Sec. 5.3", "branch separation just before grazing, 15% vs 2%", "365% greater", 3.65,
          seps[1] / seps[0] - 1, "{:.0%}", 0.05, 0.5,
          f"max - min I* of the last P-2/2-impact lane before grazing ({graze[0]:.4f}, "
          f"{graze[1]:.4f}): {seps[0]:.3g} (2%), {seps[1]:.3g} (15%)", "fig09c")


def fig10(t):
    a = t.lanes("fig10a")
    w1, _ = D.argmax_in(a.omega, a.imax, 1.2, 1.6)
    w2, _ = D.argmax_in(a.omega, a.imax, 2.5, 3.0)
    t.num("Fig. 10(a)", "k* = 1e4: n = 1 peak", "1.36", 1.36, w1, "{:.4f}", 0.005, 0.02,
          "omega* of the largest I* in [1.2, 1.6]", "fig10a")
    t.num("Fig. 4", "k* = 1e4, xi 1%/5%: n = 1 peak", "1.355", 1.355, w1, "{:.4f}", 0.0005 + a.step,
          0.01, "as above", "fig10a")
    t.num("Fig. 10(a)", "k* = 1e4: second harmonic", "2.72", 2.72, w2, "{:.4f}", 0.005, 0.02,
          "omega* of the largest I* in [2.5, 3.0]", "fig10a")
    for name, k, pa, pb in (("fig10b", "1e5", 1.68, 1.79), ("fig10c", "3e5", 1.70, 1.84)):
        ln = t.lanes(name)
        (wa, ia), (wb, ib) = _peak_pair(ln)
        t.num(f"Fig. 10({name[-1]})", f"k* = {k}: lower peak of the pair", f"{pa:.2f}", pa, wa,
              "{:.3f}", 0.005, 0.02, "two most prominent local maxima of the largest I* per lane "
              "in [1.55, 2.0]", name)
        t.num(f"Fig. 10({name[-1]})", f"k* = {k}: upper peak of the pair", f"{pb:.2f}", pb, wb,
              "{:.3f}", 0.005, 0.02, "as above", name)
        if name == "fig10c":
            t.num("Fig. 10(c)", "k* = 3e5: upper peak larger than the lower by", "52%", 0.52,
                  ib / ia - 1, "{:.1%}", 0.005, 0.05, "ratio of the largest I* of the two peaks",
                  name)
    m = D.read_map(t.files["map_k"])
    kstar = m.y / J.PAPER_KSTAR_N_PER_M
    pairs = []
    for r in range(m.y.size):
        p = D.peaks(m.x, m.imax[r], 1.55, 2.0, count=2, min_prominence=0.002)
        pairs.append(p)
    two = [len(p) == 2 for p in pairs]
    first_two = next((r for r in range(len(two)) if two[r] and all(two[r:])), None)
    if first_two:
        k_pair = 0.5 * (kstar[first_two - 1] + kstar[first_two])
        t.num("Sec. 5.2", "paper k* above which the n = 1 peak pairs with a second", "6e4", 6e4,
              k_pair, "{:.3g}", 0.5e4, 1.5e4,
              f"map rows (k* step {kstar[1] - kstar[0]:.2g}): first row from which the largest I* "
              "has two local maxima (prominence >= 0.002 decade) in [1.55, 2.0]", "map_k")
    larger = [len(p) == 2 and p[1][1] > p[0][1] for p in pairs]
    first_big = next((r for r in range(len(larger)) if larger[r] and all(larger[r:])), None)
    if first_big:
        k_big = 0.5 * (kstar[first_big - 1] + kstar[first_big])
        t.num("Sec. 5.2", "paper k* above which the second peak of the pair is the larger",
              "1.7e5", 1.7e5, k_big, "{:.3g}", 0.5e4, 1.5e4,
              "map rows: first row from which the upper local maximum exceeds the lower", "map_k")
    s = t.starts("starts_xi5")
    i = int(np.argmin(np.abs(s[0].omega - 2.0)))
    found = sorted({(int(ln.period[i]), int(ln.ipc[i])) for ln in s})
    has_p3 = any(p == 3 for p, _ in found)
    t.text("Fig. 5", "k* = 1e4, xi 1%/5%, omega* = 2: P-3 response", "P-3",
           f"from rest: P-{s[0].period[i]}; over {len(s)} starts: "
           + ", ".join(f"P-{p}/{q} impacts" for p, q in found),
           "agrees" if has_p3 and s[0].period[i] == 3 else
           ("other start" if has_p3 else "differs"),
           f"period of the lane nearest 2.0 ({s[0].omega[i]:.4f}) for each start", "starts_xi5")


def fig11(t):
    ln = t.lanes("fig11")
    i = int(np.argmin(np.abs(ln.omega - 2.70)))
    label = {D.CHAOTIC: "chaotic", D.QUASI: "quasi-periodic", D.UNRESOLVED: "unresolved"}.get(
        int(ln.code[i]), f"P-{ln.period[i]}")
    near = np.abs(ln.omega - 2.70) <= 0.01
    frac = np.count_nonzero(ln.code[near] == D.CHAOTIC) / max(1, np.count_nonzero(near))
    t.text("Fig. 11/12", "k* = 3e5, xi 1%/5%: response at omega* = 2.70", "apparently chaotic",
           f"nearest lane {ln.omega[i]:.4f}: {label}, lambda_max = {ln.lyap[i]:.3g} per t*; "
           f"{frac:.0%} of the lanes within +-0.01 chaotic",
           "agrees" if frac >= 0.5 and ln.lyap[i] > 0 else "differs",
           "label and largest Lyapunov exponent of the lanes of fig11 near 2.70 (chaotic: "
           "lambda > 5 standard errors and > 1e-4)", "fig11")
    rs = [r for r in D.runs(ln) if r[2][0] == D.CHAOTIC]
    if rs:
        lo, hi = ln.omega[rs[0][0]], ln.omega[rs[-1][1]]
        t.text("Fig. 11", "bounded bands of apparently chaotic response", "present (2.08 - 3.25)",
               f"{len(rs)} chaotic bands, {sum(b - a + 1 for a, b, _ in rs)} lanes, "
               f"between {lo:.3f} and {hi:.3f}", "agrees",
               "bands of lanes labelled chaotic (lambda > 5 err and > 1e-4)", "fig11")


def fig13(t):
    names = ("fig13a", "fig13b", "fig13c")
    w1, w2, amp, nb, nonper = [], [], [], [], []
    for name in names:
        ln = t.lanes(name)
        w, i = D.argmax_in(ln.omega, ln.imax, 1.2, 1.6)
        w1.append(w)
        amp.append(i)
        w2.append(D.argmax_in(ln.omega, ln.imax, 2.4, 3.0)[0])
        nb.append(len(D.runs(ln, 1.70, 2.44)))
        sel = (ln.omega >= 1.70) & (ln.omega <= 2.44)
        nonper.append(int(np.count_nonzero(sel & (ln.period <= 0))))
    spread = max(w1) - min(w1)
    t.text("Fig. 13", "n = 1 peak identically located for a = Lm/2, Lm/4, 0", "identical",
           ", ".join(f"{w:.4f}" for w in w1), "agrees" if spread <= 0.005 else "differs",
           "omega* of the largest I* in [1.2, 1.6], N = 12, xi 1%/5%, k* = 1e4 (assumed)", *names)
    spread = max(w2) - min(w2)
    t.text("Fig. 13", "second harmonic identically located", "identical",
           ", ".join(f"{w:.4f}" for w in w2), "agrees" if spread <= 0.01 else "differs",
           "omega* of the largest I* in [2.4, 3.0]", *names)
    dec = amp[0] > amp[1] > amp[2]
    t.text("Fig. 13", "peak amplitudes decrease as a -> 0", "decrease",
           ", ".join(f"{v:.3g}" for v in amp), _check(dec), "largest I* of the n = 1 peak", *names)
    inc = nb[0] <= nb[1] <= nb[2] and nb[2] > nb[0]
    t.text("Fig. 13", "complexity in 1.70 - 2.44 increases as a -> 0", "increases",
           f"bands {nb[0]}, {nb[1]}, {nb[2]}; non-periodic lanes {nonper[0]}, {nonper[1]}, "
           f"{nonper[2]}", _check(inc), "number of response bands and of lanes without a period",
           *names)


def fig14(t):
    a = t.lanes("fig14a")
    fr = [r for r in D.runs(a, 1.9, 2.6) if r[2][0] == D.FRACTIONAL and r[2][1] == 3]
    p2 = _onset(a, 2.0, 2.6, lambda i: a.period[i] != 2, lambda i: a.period[i] == 2)[0]
    if fr:
        lo, hi = a.omega[fr[0][0]], a.omega[fr[-1][1]]
        ok = abs(hi - 2.38) <= 0.01 and abs(p2 - hi) <= 0.005
        t.text("Fig. 14(a)", "h1 half: 3/2 region grows to meet the bifurcation region near 2.38",
               "coalescence near 2.38", f"3/2 region {lo:.3f} - {hi:.3f}; P-2 from {p2:.4f}",
               "agrees" if ok else "differs",
               "extent of lanes labelled P-3 with 2 impacts, and the next P-2 onset (from rest)",
               "fig14a")
    b = t.starts("starts_xi5")
    orders_b = D.fractional_orders(b)
    rest_b = D.fractional_orders([t.lanes("fig14b")])
    t.text("Fig. 14(b)", "h1 equal (xi 1%/5%): 3/2 fractional harmonic present", "present",
           f"over {len(b)} starts: m = {', '.join(map(str, sorted(orders_b))) or 'none'}; "
           f"from rest (1.0 - 3.4): m = {', '.join(map(str, sorted(rest_b))) or 'none'}",
           "agrees" if 3 in rest_b else ("other start" if 3 in orders_b else "differs"),
           "orders of fractional lanes", "starts_xi5", "fig14b")
    c = t.lanes("fig14c")
    orders_c = D.fractional_orders([c])
    t.text("Fig. 14(c)", "h1 twice: no fractional harmonics", "none",
           f"m = {', '.join(map(str, sorted(orders_c))) or 'none'}",
           "agrees" if not orders_c else "differs", "orders of fractional lanes (from rest)",
           "fig14c")
