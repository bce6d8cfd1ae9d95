"""Scaling curves of tools/perf-report: run time of the sweep against lanes, periods and modes N (BM_ScaleLanes,
BM_ScalePeriods, BM_ScaleModes of vibrosweep_bench), their log-log slopes, pictures and a markdown table."""

import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Curve name -> (benchmark family, argument that varies, axis label).
CURVES = {
    "lanes": ("BM_ScaleLanes", "lanes", "lanes"),
    "periods": ("BM_ScalePeriods", "periods", "periods per run"),
    "modes": ("BM_ScaleModes", "modes", "modes N per state"),
}
SECONDS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def curves(table):
    """{name: {"points": [(x, seconds per run, lane-periods/s)], "fixed": {arg: value}}} of the families present."""
    out = {}
    for name, (family, arg, _) in CURVES.items():
        pts, fixed = [], None
        for (fam, args), e in table.items():
            if fam != family:
                continue
            a = dict(args)
            pts.append((a[arg], e["real_time"] * SECONDS[e.get("time_unit", "ns")], e["lane_periods"]))
            fixed = {k: v for k, v in a.items() if k != arg}
        if len(pts) >= 2:
            out[name] = {"points": sorted(pts), "fixed": fixed}
    return out


def slope(points, first=0):
    """Least-squares slope of log(seconds) against log(x) over points[first:]."""
    xs = [math.log(p[0]) for p in points[first:]]
    ys = [math.log(p[1]) for p in points[first:]]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def affine(points):
    """(a, b) of seconds = a + b x, a fixed cost and a cost per unit of x, fitted to relative residuals (weights
    1 / seconds^2, so that the small sizes of a geometric range count as much as the large ones)."""
    w = [1 / p[1] ** 2 for p in points]
    sw = sum(w)
    mx = sum(wi * p[0] for wi, p in zip(w, points)) / sw
    my = sum(wi * p[1] for wi, p in zip(w, points)) / sw
    b = (sum(wi * (p[0] - mx) * (p[1] - my) for wi, p in zip(w, points))
         / sum(wi * (p[0] - mx) ** 2 for wi, p in zip(w, points)))
    return my - b * mx, b


def fits(cs):
    """Per curve: slope over all points, over the upper half, and the affine fit's fixed cost in units of x."""
    out = {}
    for name, c in cs.items():
        p = c["points"]
        a, b = affine(p)
        out[name] = {"slope": slope(p), "slope_upper": slope(p, len(p) // 2), "fixed_in_x": a / b if b else None,
                     "x_min": p[0][0], "x_max": p[-1][0]}
    return out


def kind_of(slope):
    """'sub-linear' below 0.9, 'linear within noise' up to 1.1, else 'faster than linear'."""
    return "sub-linear" if slope < 0.9 else "linear within noise" if slope <= 1.1 else "faster than linear"


def verdicts(fit):
    """One sentence per curve, from the slopes: is the cost linear in lanes and periods, at most linear in N?"""
    names = {"lanes": "Lanes", "periods": "Periods", "modes": "Modes N"}
    out = []
    for name, f in fit.items():
        text = (f"{names[name]}: over {f['x_min']} .. {f['x_max']} {kind_of(f['slope'])} (slope {f['slope']:.2f}), "
                f"in the upper half {kind_of(f['slope_upper'])} (slope {f['slope_upper']:.2f})")
        if name == "periods":
            text += (f"; the first periods from rest cost more than steady ones, like {f['fixed_in_x']:.3g} extra "
                     "periods")
        out.append(text + ".")
    return out


def fixed_text(fixed, kind):
    """'avx512 double, 1 thread, N = 8, 10 periods' from the fixed arguments."""
    parts = [kind, f"{fixed['threads']} thread{'s' if fixed['threads'] != 1 else ''}"]
    if "modes" in fixed:
        parts.append(f"N = {fixed['modes']}")
    if "lanes" in fixed:
        parts.append(f"{fixed['lanes']} lanes")
    if "periods" in fixed:
        parts.append(f"{fixed['periods']} periods")
    return ", ".join(parts)


def plot(cs, fit, out_dir, kind):
    """Writes out_dir/scaling-<curve>.png: run time (log-log, with the fit and a linear guide) and lane-periods/s."""
    os.makedirs(out_dir, exist_ok=True)
    paths = {}
    for name, c in cs.items():
        xs = [p[0] for p in c["points"]]
        ts = [p[1] for p in c["points"]]
        lp = [p[2] for p in c["points"]]
        f = fit[name]
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
        a1.loglog(xs, ts, "o", label="median of repetitions")
        mx = sum(math.log(x) for x in xs) / len(xs)
        my = sum(math.log(t) for t in ts) / len(ts)
        a1.loglog(xs, [math.exp(my + f["slope"] * (math.log(x) - mx)) for x in xs], "-",
                  label=f"log-log fit: slope {f['slope']:.2f}")
        a1.loglog(xs, [ts[0] * x / xs[0] for x in xs], ":", color="gray", label="linear (slope 1) from the first")
        a1.set_xlabel(CURVES[name][2])
        a1.set_ylabel("seconds per run")
        a1.legend(fontsize=8)
        a1.grid(True, which="major", linewidth=0.4, alpha=0.5)
        a2.semilogx(xs, lp, "o-")
        a2.set_ylim(0, max(lp) * 1.15)
        a2.set_xlabel(CURVES[name][2])
        a2.set_ylabel("lane-periods per second")
        a2.grid(True, which="major", linewidth=0.4, alpha=0.5)
        fig.suptitle(f"{CURVES[name][0]}: sweep cost against {CURVES[name][2]} ({fixed_text(c['fixed'], kind)})",
                     fontsize=10)
        fig.tight_layout()
        path = os.path.join(out_dir, f"scaling-{name}.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths[name] = path
    return paths


def markdown(cs, fit, kind, fmt):
    """The '### Scaling' part of the generated section (the pictures are linked from the doc's text)."""
    if not cs:
        return []
    L = ["### Scaling in lanes, periods and modes", "",
         "Run time of one sweep from rest against one size with the others fixed (" + kind + ", 1 thread; the same "
         "period count at every lane count, so the mix of start-from-rest and steady periods is the same along a "
         "curve, and 80 periods for the modes so that the start, whose cost grows with N, weighs little). "
         "Slope: least-squares slope of log(time) against log(size), over all points and over the upper half; "
         "1 is linear. Fixed cost: a / b of the straight-line fit time = a + b size (relative residuals), in units of "
         "the size: the extra cost of the first periods from rest shows up as a fixed cost in periods. Pictures: "
         "docs/perf/scaling-*.png.", "",
         "| Curve | Fixed | Range | Lane-periods/s (min .. max size) | Slope | Slope, upper half | Fixed cost |",
         "|---|---|---|---|---|---|---|"]
    for name, c in cs.items():
        f, p = fit[name], c["points"]
        L.append(f"| {CURVES[name][0]} | {fixed_text(c['fixed'], kind)} | {f['x_min']} .. {f['x_max']} | "
                 f"{fmt(p[0][2])} .. {fmt(p[-1][2])} | {f['slope']:.3f} | {f['slope_upper']:.3f} | "
                 f"{fmt(f['fixed_in_x'])} {CURVES[name][1]} |")
    L.append("")
    L += [f"- {v}" for v in verdicts(fit)]
    L.append("")
    return L
