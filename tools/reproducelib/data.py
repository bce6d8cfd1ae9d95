"""Reading the run outputs (sweep, trace, map, modal HDF5; modes JSON) into plain numpy arrays, and
the elementary measurements on them (peaks, bands, onsets)."""

import json
from dataclasses import dataclass, field

import h5py
import numpy as np

NO_CONTACT, HARMONIC, FRACTIONAL, PERIODIC, QUASI, CHAOTIC, UNRESOLVED, FAILED = range(8)


@dataclass
class Lanes:
    """One chain (and start 0) of an analyzed sweep, in ascending omega*."""
    path: str
    omega: np.ndarray
    period: np.ndarray
    ipc: np.ndarray
    code: np.ndarray
    lyap: np.ndarray
    fmax: np.ndarray
    farg: np.ndarray
    graze: np.ndarray
    imax: np.ndarray  # largest recorded I* per lane (0 without impacts)
    imin: np.ndarray
    impulses: list  # per lane, the recorded I* values
    chain_value: float = float("nan")
    attrs: dict = field(default_factory=dict)

    @property
    def step(self):
        return float(np.median(np.diff(self.omega))) if self.omega.size > 1 else 0.0


def read_lanes(path, chain=0, start=0):
    with h5py.File(path, "r") as f:
        omega = f["omega_star"][()]
        sel = np.ones(omega.size, bool)
        value = float("nan")
        if "lanes/chain_index" in f:
            sel &= f["lanes/chain_index"][()] == chain
            if "lanes/chain_values" in f:
                value = float(f["lanes/chain_values"][()][chain])
        if "lanes/start_index" in f:
            sel &= f["lanes/start_index"][()] == start
        idx = np.flatnonzero(sel)
        order = idx[np.argsort(omega[idx], kind="stable")]
        off = f["impacts/offsets"][()]
        imp = f["impacts/impulse_star"][()]
        status = f["lane_status"][()]

        def get(name, default=0):
            return f[name][()][order] if name in f else np.full(order.size, default)

        impulses = [imp[off[i]:off[i + 1]] if status[i] == 0 else imp[:0] for i in order]
        imax = np.array([v.max() if v.size else 0.0 for v in impulses])
        imin = np.array([v.min() if v.size else 0.0 for v in impulses])
        attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
        return Lanes(path, omega[order], get("period"), get("impacts_per_cycle"),
                     get("label_code", UNRESOLVED), get("lyapunov_max", np.nan),
                     get("floquet_max", np.nan), get("floquet_arg", np.nan),
                     get("grazing_flag"), imax, imin, impulses, value, attrs)


def chain_count(path):
    with h5py.File(path, "r") as f:
        return int(f.attrs.get("chains", 1))


def start_count(path):
    with h5py.File(path, "r") as f:
        return int(f.attrs.get("starts", 1))


def read_all_starts(path, chain=0):
    """[Lanes of start 0, start 1, ...] of one chain (all on the same frequency grid)."""
    return [read_lanes(path, chain, k) for k in range(start_count(path))]


def any_start(starts, test):
    """Per frequency: True where test(Lanes) holds for at least one start."""
    out = np.zeros(starts[0].omega.size, bool)
    for ln in starts:
        out |= test(ln)
    return out


def fractional_orders(starts, lo=None, hi=None):
    """{m: number of frequencies where some start is the m/(m-1) fractional harmonic}."""
    w = starts[0].omega
    sel = np.ones(w.size, bool)
    if lo is not None:
        sel &= (w >= lo) & (w <= hi)
    found = {}
    for m in range(3, 40):
        hit = any_start(starts, lambda ln: (ln.code == FRACTIONAL) & (ln.period == m)) & sel
        if np.any(hit):
            found[m] = int(np.count_nonzero(hit))
    return found


def runs(ln, lo=None, hi=None):
    """Bands (first, last) lane index of equal (class, period, impacts) within [lo, hi]."""
    sel = np.ones(ln.omega.size, bool)
    if lo is not None:
        sel &= ln.omega >= lo
    if hi is not None:
        sel &= ln.omega <= hi
    idx = np.flatnonzero(sel)
    out = []
    start = None
    for j, i in enumerate(idx):
        key = (ln.code[i], ln.period[i], ln.ipc[i])
        if start is None:
            start, cur = i, key
        elif key != cur or i != idx[j - 1] + 1:
            out.append((start, idx[j - 1], cur))
            start, cur = i, key
    if start is not None:
        out.append((start, idx[-1], cur))
    return out


def width(ln, first, last):
    """Frequency width of the lanes first..last (their count times the grid step)."""
    return (last - first + 1) * ln.step


def boundary(ln, i_before, i_after):
    """(midpoint, half-gap) between two lanes: where a transition between them is located."""
    a, b = ln.omega[i_before], ln.omega[i_after]
    return 0.5 * (a + b), 0.5 * (b - a)


def peaks(omega, value, lo, hi, count=2, min_prominence=0.03, log=True):
    """The ``count`` most prominent local maxima of value in [lo, hi], ascending in omega.

    Prominence in decades (log) or relative units: the height above the higher of the two minima
    that separate the peak from higher ground (or the window ends). Returns [(omega, value)]."""
    sel = (omega >= lo) & (omega <= hi) & (value > 0)
    w, v = omega[sel], value[sel]
    if w.size < 3:
        return []
    u = np.log10(v) if log else v / v.max()
    cand = []
    for i in range(w.size):
        left = u[i - 1] if i > 0 else -np.inf
        right = u[i + 1] if i < w.size - 1 else -np.inf
        if u[i] >= left and u[i] >= right and (i > 0 and i < w.size - 1):
            j = i
            lmin = u[i]
            while j > 0 and u[j - 1] <= u[i]:
                j -= 1
                lmin = min(lmin, u[j])
            k = i
            rmin = u[i]
            while k < w.size - 1 and u[k + 1] <= u[i]:
                k += 1
                rmin = min(rmin, u[k])
            prom = u[i] - max(lmin if j > 0 else lmin, rmin if k < w.size - 1 else rmin)
            if j == 0 and k == w.size - 1:
                prom = u[i] - min(lmin, rmin)
            elif j == 0:
                prom = u[i] - rmin
            elif k == w.size - 1:
                prom = u[i] - lmin
            cand.append((prom, i))
    cand = [c for c in cand if c[0] >= min_prominence]
    cand.sort(reverse=True)
    best = sorted(i for _, i in cand[:count])
    return [(float(w[i]), float(v[i])) for i in best]


def argmax_in(omega, value, lo, hi):
    sel = np.flatnonzero((omega >= lo) & (omega <= hi))
    if sel.size == 0:
        return float("nan"), float("nan")
    i = sel[np.argmax(value[sel])]
    return float(omega[i]), float(value[i])


@dataclass
class Modal:
    omega: list  # [state] -> array of omega*
    Y: list
    Theta: list
    gamma: list
    x: np.ndarray
    shapes: list
    k: float


def read_modal(path):
    with h5py.File(path, "r") as f:
        return Modal([f[f"state{s}/omega_star"][()] for s in (0, 1)],
                     [f[f"state{s}/Y"][()] for s in (0, 1)],
                     [f[f"state{s}/Theta"][()] for s in (0, 1)],
                     [f[f"state{s}/gamma"][()] for s in (0, 1)],
                     f["x"][()], [f[f"state{s}/shapes"][()] for s in (0, 1)],
                     float(f.attrs["contact_k"]))


def read_modes_json(path):
    with open(path) as f:
        return json.load(f)


@dataclass
class MapData:
    x: np.ndarray
    y: np.ndarray
    period: np.ndarray
    code: np.ndarray
    imax: np.ndarray


def read_map(path):
    with h5py.File(path, "r") as f:
        return MapData(f["x"][()], f["y"][()], f["period"][()], f["label_code"][()],
                       f["impulse_max"][()])
