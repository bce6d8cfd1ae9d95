"""vibrosweep from Python: parameters, modes, sweeps, traces and maps of the impacting beam structure, computed by the
same C++ job code as the command-line program, with results as numpy arrays (docs/python.md)."""

import sys
import tomllib
from collections import namedtuple

import numpy as np

from . import _vibrosweep as _core

__all__ = ["Parameters", "Interrupted", "modes", "sweep", "trace", "map", "preset_names"]

preset_names = _core.preset_names


class Interrupted(KeyboardInterrupt):
    """KeyboardInterrupt during a sweep or map; `result` holds the lanes finished before it."""

    def __init__(self, result):
        super().__init__("interrupted; the finished lanes are in .result")
        self.result = result


class Parameters:
    """A validated parameter set: a preset (default paper2007), a TOML file, then section.key overrides in order,
    checked as the CLI checks --preset, --config and --set (ValueError naming the key, the value and the range)."""

    def __init__(self, source=None, *, preset="", config=""):
        """source: None, a preset name, a dict {"contact.k": 1.33e7, ...} of overrides, or a Parameters to copy."""
        if isinstance(source, Parameters):
            self._p = source._p._copy()
            return
        if isinstance(source, str):
            preset = source
        elif source is not None and not isinstance(source, dict):
            raise TypeError("Parameters: expected None, a preset name, a dict or a Parameters")
        if not isinstance(preset, str) or not isinstance(config, str):
            raise TypeError("Parameters: preset and config are strings")
        self._p = _core.Parameters(preset, str(config))
        for key, value in (source or {}).items() if isinstance(source, dict) else ():
            self.set(key, value)

    @classmethod
    def from_toml(cls, path, preset=""):
        """The preset (default paper2007) overridden by the TOML file at `path`."""
        return cls(preset=preset, config=str(path))

    def set(self, key, value):
        """Overrides section.key with a number (validated now); returns self."""
        if not isinstance(key, str):
            raise TypeError("Parameters.set: the key is a string 'section.key'")
        self._p.set(key, value)
        return self

    @property
    def preset(self):
        return self._p.preset

    @property
    def config(self):
        return self._p.config

    def to_toml(self):
        """The full parameter set as TOML text (what a sweep file records as params_toml)."""
        return self._p.to_toml()

    def to_dict(self):
        """Every value as {"section.key": value}."""
        return {f"{s}.{k}": v for s, table in tomllib.loads(self.to_toml()).items() for k, v in table.items()}

    def __getitem__(self, key):
        return self.to_dict()[key]

    def __repr__(self):
        sets = ", ".join(self._p.sets)
        return f"Parameters(preset={self.preset or 'paper2007'!r}, config={self.config!r}, sets=[{sets}])"


def _params(params):
    if params is None or isinstance(params, (str, dict)):
        params = Parameters(params)
    if not isinstance(params, Parameters):
        raise TypeError("params: expected a Parameters, a preset name, a dict of overrides or None")
    return params._p


def _interactive():
    return "ipykernel" in sys.modules or (hasattr(sys.stderr, "isatty") and sys.stderr.isatty())


class _Progress:
    """progress=None: a tqdm bar when tqdm is installed and stderr is a terminal or notebook; False: none; a callable:
    called as progress(done, total, seconds) every 0.1 s and at the end (raising stops the run)."""

    def __init__(self, progress, unit):
        self.bar = None
        self.callback = None
        if callable(progress):
            self.callback = progress
        elif progress is None or progress is True:
            try:
                from tqdm.auto import tqdm
            except ImportError:
                tqdm = None
            if tqdm is not None and (progress is True or _interactive()):
                self._tqdm, self._unit = tqdm, unit
                self.callback = self._update
        elif progress is not False:
            raise TypeError("progress: expected None, True, False or a callable(done, total, seconds)")

    def _update(self, done, total, seconds):
        if self.bar is None:
            self.bar = self._tqdm(total=total, unit=self._unit, smoothing=0)
        self.bar.n = done
        self.bar.refresh()

    def close(self):
        if self.bar is not None:
            self.bar.close()


_AUTO_OPTIONS = ("modes_tol", "modes_max", "modes_pilot")


def _check_auto_options(modes, precision, given):
    for name in _AUTO_OPTIONS:
        if given[name] is not None and modes != "auto":
            raise ValueError(f"{name} needs modes='auto'")
    if given["accuracy"] is not None and precision != "auto":
        raise ValueError("accuracy needs precision='auto'")


class Modes:
    """The modes of both contact states: arrays over (state, mode), T01 over (S1 mode, S0 mode), shapes on a grid."""

    def __init__(self, core):
        self._m = core
        states = [core._state(0), core._state(1)]
        for name in ("omega_rad_s", "omega_star", "gamma", "psi", "Y", "Theta", "excited"):
            setattr(self, name, np.stack([s[name] for s in states]))
        self.orthonormality_error = np.array([s["orthonormality_error"] for s in states])
        self.T01 = core._T01()
        self.x, self.shapes = core._shapes()
        self.omega1, self.k_b, self.L, self.count = core.omega1, core.k_b, core.L, core.count

    def to_hdf5(self, path):
        """Writes the modal file `vibrosweep modes --out PATH --grid G` writes (docs/modal-schema.md)."""
        self._m.to_hdf5(str(path))


def modes(params=None, *, modes=None, grid=401):
    """The modes of both states (`vibrosweep modes`); modes: a count per state (default: model.modes); grid: shape
    samples over [0, L]."""
    return Modes(_core._modes(_params(params), modes, grid))


Impacts = namedtuple("Impacts", "time_star impulse_star duration_star")


class SweepResult:
    """A sweep's finished lanes. Per-lane arrays have shape (chains, starts, frequencies) and are read-only views of
    the C++ results (no copies); impacts are CSR: lane l's are [offsets[l], offsets[l + 1]) of the flat arrays."""

    def __init__(self, core):
        self._r = core
        self._a = core._lanes()
        c0, c1 = core.columns
        self.omega_star = core.grid[c0:c1]
        self.chains, self.starts, self.complete, self.analyzed = core.chains, core.starts, core.complete, core.analyzed
        shape = (self.chains, self.starts, c1 - c0)
        for name, a in self._a.items():
            if name in ("offsets", "time_star", "impulse_star", "duration_star"):
                setattr(self, name, a)
            elif name == "label":
                self.label = np.array(a, dtype=object).reshape(shape)
            elif name == "attractor_count":
                self.attractor_count = a
            else:
                setattr(self, name, a.reshape(shape))

    lanes_done = property(lambda self: self._r.lanes_done, doc="lanes finished")
    seconds = property(lambda self: self._r.seconds, doc="seconds the run took")
    modes = property(lambda self: self._r.modes, doc="modes per state the sweep used (modes='auto': the chosen)")
    modes_auto = property(lambda self: self._r.modes_auto, doc="modes='auto': the choice and its evidence")
    chain_key = property(lambda self: self._r.chain_key)
    chain_values = property(lambda self: np.array(self._r.chain_values))
    params_toml = property(lambda self: self._r.params_toml)

    def lane(self, i, chain=0, start=0):
        """The flat lane index of frequency i (into the columns finished) of a chain value and start."""
        n = self.omega_star.size
        if not (0 <= chain < self.chains and 0 <= start < self.starts and -n <= i < n):
            raise IndexError(f"lane ({chain}, {start}, {i}) outside ({self.chains}, {self.starts}, {n})")
        return (chain * self.starts + start) * n + (i % n)

    def impacts(self, i, chain=0, start=0):
        """The recorded impacts of one lane: views of time_star, impulse_star and duration_star."""
        l = self.lane(i, chain, start)
        a, b = self.offsets[l], self.offsets[l + 1]
        return Impacts(self.time_star[a:b], self.impulse_star[a:b], self.duration_star[a:b])

    def impact_omega(self, chain=0, start=0):
        """omega* of each impact of a chain value and start, with its impulses: (omega*, I*) arrays for a spectrum."""
        n = self.omega_star.size
        l0 = (chain * self.starts + start) * n
        counts = np.diff(self.offsets[l0:l0 + n + 1])
        a, b = self.offsets[l0], self.offsets[l0 + n]
        return np.repeat(self.omega_star, counts), self.impulse_star[a:b]

    def to_xarray(self):
        """The per-lane arrays as an xarray Dataset over (chain, start, omega_star); impacts per lane as `impacts`."""
        import xarray as xr

        dims = ("chain", "start", "omega_star")
        coords = {"omega_star": self.omega_star, "start": np.arange(self.starts),
                  "chain": self.chain_values if self.chain_key else np.zeros(1)}
        skip = ("offsets", "time_star", "impulse_star", "duration_star", "attractor_count")
        data = {k: (dims, getattr(self, k)) for k in self._a if k not in skip}
        data["impacts"] = (dims, np.diff(self.offsets).reshape(self.lane_status.shape))
        ds = xr.Dataset(data, coords=coords)
        if "attractor_count" in self._a:
            ds["attractor_count"] = (("chain", "omega_star"), self.attractor_count)
        ds.attrs["chain_key"] = self.chain_key
        return ds

    def to_hdf5(self, path, compress=1):
        """Writes the sweep file `vibrosweep sweep --out PATH` writes for the same run (docs/sweep-schema.md)."""
        self._r.to_hdf5(str(path), compress)


def _interruptible(call, result_type, progress, unit):
    """Runs call(progress callback) under a progress bar counting `unit`s; the result_type of its core result, or
    Interrupted carrying it when the call was stopped."""
    bar = _Progress(progress, unit)
    try:
        core = call(bar.callback)
    finally:
        bar.close()
    result = result_type(core)
    if core.interrupted:
        raise Interrupted(result)
    return result


def sweep(params=None, omega=None, *, transient=100, record=50, precision="double", target="best", threads=0,
          steps_per_period=32, modal=None, all_modes=False, modes=None, analyze=False, pmax=64, period_tol=1e-6,
          starts=1, seed=1, spread=3.0, continuation=None, chain=None, lanes=None, modes_tol=None, modes_max=None,
          modes_pilot=None, accuracy=None, backend="cpu", progress=None):
    """The impact response over a grid of omega* (`vibrosweep sweep`). omega: (min, max, count), "MIN:MAX:COUNT" or a
    1-d float64 array; chain: (key, values); lanes: (first, last) of the grid. KeyboardInterrupt stops it within one
    block of lanes and raises Interrupted, whose .result keeps the finished lanes."""
    if omega is None:
        raise TypeError("sweep: omega is required: (min, max, count), 'MIN:MAX:COUNT' or an array of omega*")
    given = dict(modes_tol=modes_tol, modes_max=modes_max, modes_pilot=modes_pilot, accuracy=accuracy)
    _check_auto_options(modes, precision, given)
    if lanes is not None:
        if not (isinstance(lanes, tuple) and len(lanes) == 2 and all(isinstance(v, int) for v in lanes)):
            raise TypeError("lanes: expected (first, last), integers")
        lanes = f"{lanes[0]}:{lanes[1]}"
    kw = dict(transient=transient, record=record, precision=precision, target=target, threads=threads,
              steps_per_period=steps_per_period, modal=None if modal is None else str(modal), all_modes=all_modes,
              modes=modes, analyze=analyze, pmax=pmax, period_tol=period_tol, starts=starts, seed=seed, spread=spread,
              continuation=continuation, chain=chain, lanes=lanes, backend=backend, **given)
    return _interruptible(lambda cb: _core._sweep(_params(params), omega, kw, cb), SweepResult, progress, "lane")


class TraceResult:
    """One frequency's time history (read-only views): samples, switches and impacts, as the trace file has them."""

    def __init__(self, core):
        self._t = core
        for name, a in core._arrays().items():
            setattr(self, name, a)
        self.omega_star, self.modes, self.seconds = core.omega_star, core.modes, core.seconds

    def to_hdf5(self, path):
        """Writes the trace file `vibrosweep trace --out PATH` writes."""
        self._t.to_hdf5(str(path))


def trace(params=None, omega=None, *, transient=100, record=50, samples_per_period=64, precision="double",
          target="best", modal=None, modes=None):
    """One frequency's time history and exact event times (`vibrosweep trace`)."""
    kw = dict(transient=transient, record=record, samples_per_period=samples_per_period, precision=precision,
              target=target, modal=None if modal is None else str(modal), modes=modes)
    return TraceResult(_core._trace(_params(params), omega, kw))


class MapResult:
    """A map's cells over (y, x): period, impacts per cycle, class, Lyapunov exponent, largest Floquet multiplier and
    largest impulse (cells not run: class 7, zeros)."""

    def __init__(self, core):
        self._m = core
        for name, a in core._cells().items():
            setattr(self, name, a)
        self.x, self.y, self.y_key = np.array(core.x), np.array(core.y), core.y_key
        self.complete, self.seconds = core.complete, core.seconds

    def to_xarray(self):
        """The cells as an xarray Dataset over (y, omega_star)."""
        import xarray as xr

        names = ("period", "impacts_per_cycle", "label_code", "lyapunov_max", "floquet_max", "impulse_max")
        ds = xr.Dataset({k: ((self.y_key, "omega_star"), getattr(self, k)) for k in names},
                        coords={"omega_star": self.x, self.y_key: self.y})
        return ds

    def to_hdf5(self, path):
        """Writes the map file `vibrosweep map --out PATH` writes."""
        self._m.to_hdf5(str(path))


def map(params=None, x=None, y=None, *, transient=100, record=50, pmax=64, precision="double", target="best",
        threads=0, steps_per_period=32, modal=None, all_modes=False, modes=None, progress=None):
    """Period, impacts and Lyapunov exponent over (omega*, one parameter) (`vibrosweep map`). x: (min, max, count) of
    omega*; y: (key, min, max, count). KeyboardInterrupt raises Interrupted with the finished cells in .result."""
    if not isinstance(x, tuple) or not isinstance(y, tuple):
        raise TypeError("map: x = (min, max, count) of omega* and y = (key, min, max, count) are required")
    kw = dict(transient=transient, record=record, pmax=pmax, precision=precision, target=target, threads=threads,
              steps_per_period=steps_per_period, modal=None if modal is None else str(modal), all_modes=all_modes,
              modes=modes)
    return _interruptible(lambda cb: _core._map(_params(params), x, y, kw, cb), MapResult, progress, "cell")
