"""Reading and validating the vibrosweep HDF5 files (docs/sweep-schema.md, docs/modal-schema.md).

Every problem with an input file is raised as ``InputError`` with a one-line message that names the
file and, where there is one, the HDF5 object; the command line turns it into exit code 2.
"""

import os
import tomllib
from dataclasses import dataclass, field

import numpy as np

try:
    import h5py
except ImportError as exc:  # pragma: no cover - environment problem, not a user error
    raise SystemExit("vsplot: h5py is missing (Debian: apt-get install python3-h5py); "
                     "run vsplot with /usr/bin/python3") from exc

SWEEP_SCHEMA = "vibrosweep-sweep-1"
TRACE_SCHEMA = "vibrosweep-trace-1"
MODAL_SCHEMA = "vibrosweep-modal-1"

LANE_NOT_RUN = 4  # lane_status of a lane an interrupted sweep never ran
LANE_STATUS_TEXT = {
    0: "ok",
    1: "non-finite state",
    2: "impact-recording capacity exceeded",
    3: "chatter (>1024 switches or an unresolved crossing in one step)",
    4: "not run (interrupted)",
    5: "diverged (switch maps gained energy)",
}


class InputError(Exception):
    """A user-facing problem with an input file (exit code 2)."""


# --------------------------------------------------------------------------------------------
# low-level helpers


def open_h5(path):
    """Opens an existing HDF5 file read-only, or raises InputError naming the file."""
    if not os.path.exists(path):
        raise InputError(f"{path}: no such file")
    if os.path.isdir(path):
        raise InputError(f"{path}: is a directory, not an HDF5 file")
    try:
        if not h5py.is_hdf5(path):
            raise InputError(f"{path}: not an HDF5 file")
        return h5py.File(path, "r")
    except InputError:
        raise
    except OSError as exc:
        raise InputError(f"{path}: cannot open as HDF5 ({_short(exc)})") from None


def _short(exc):
    text = str(exc).strip().splitlines()
    return text[0] if text else type(exc).__name__


def _as_str(value):
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray) and value.shape == ():
        return _as_str(value[()])
    if isinstance(value, np.ndarray) and value.size == 1:
        return _as_str(value.reshape(-1)[0])
    return value


def attr(f, path, name, kind=None, required=True, default=None):
    """Root attribute ``name``; kind is 'str', 'int', 'float' or None (as stored)."""
    if name not in f.attrs:
        if required:
            raise InputError(f"{path}: missing root attribute '{name}'")
        return default
    try:
        value = _as_str(f.attrs[name])
    except (OSError, TypeError) as exc:
        raise InputError(f"{path}: cannot read root attribute '{name}' ({_short(exc)})") from None
    if isinstance(value, np.ndarray) and value.size == 1:
        value = value.reshape(-1)[0]
    if kind == "str":
        if not isinstance(value, str):
            raise InputError(f"{path}: root attribute '{name}' is not a string")
        return value
    if kind == "int":
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
            raise InputError(f"{path}: root attribute '{name}' is not an integer")
        return int(value)
    if kind == "float":
        if isinstance(value, str) or not isinstance(value, (int, float, np.integer, np.floating)):
            raise InputError(f"{path}: root attribute '{name}' is not a number")
        return float(value)
    return value


def check_schema(f, path, expected):
    schema = attr(f, path, "schema", "str", required=False)
    if schema is None:
        raise InputError(f"{path}: no root attribute 'schema' (expected '{expected}'); "
                         "not a vibrosweep file?")
    if schema != expected:
        raise InputError(f"{path}: schema is '{schema}', expected '{expected}'")


def dataset(f, path, name, kind, ndim, length=None, required=True):
    """Reads dataset ``name`` as a numpy array of float64 (kind 'f') or int64 (kind 'i')."""
    if name not in f:
        if required:
            raise InputError(f"{path}: missing dataset '{name}'")
        return None
    obj = f[name]
    if not isinstance(obj, h5py.Dataset):
        raise InputError(f"{path}: '{name}' is a group, expected a dataset")
    dt = obj.dtype
    if kind == "f":
        if dt.kind != "f" or dt.itemsize > 8:
            raise InputError(f"{path}: dataset '{name}' has type {dt}, expected float64")
    elif kind == "i":
        if dt.kind not in "iu":
            raise InputError(f"{path}: dataset '{name}' has type {dt}, expected an integer type")
    if obj.ndim != ndim:
        raise InputError(f"{path}: dataset '{name}' has rank {obj.ndim} (shape {obj.shape}), "
                         f"expected rank {ndim}")
    if length is not None and obj.shape[0] != length:
        raise InputError(f"{path}: dataset '{name}' has {obj.shape[0]} rows, expected {length}")
    try:
        data = obj[()]
    except (OSError, TypeError, ValueError) as exc:
        raise InputError(f"{path}: cannot read dataset '{name}' ({_short(exc)})") from None
    return np.asarray(data, dtype=np.float64 if kind == "f" else np.int64)


def parse_params(f, path):
    """The parameter set from the optional ``params_toml`` attribute, as a dict ({} if absent)."""
    text = attr(f, path, "params_toml", "str", required=False)
    if not text:
        return {}
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError:
        return {}  # informational only: a foreign writer's odd TOML must not stop the plot


def param(params, section, key, default=None):
    try:
        value = params[section][key]
    except (KeyError, TypeError):
        return default
    return value if isinstance(value, (int, float)) else default


# --------------------------------------------------------------------------------------------
# sweep files


@dataclass
class Sweep:
    path: str
    omega: np.ndarray  # [n]
    offsets: np.ndarray  # [n+1]
    time: np.ndarray  # [total]
    impulse: np.ndarray  # [total]
    duration: np.ndarray  # [total]
    lane_status: np.ndarray  # [n]
    complete: bool
    lanes_done: int
    attrs: dict = field(default_factory=dict)
    params: dict = field(default_factory=dict)
    extra: dict = field(default_factory=dict)  # optional per-lane analysis datasets

    @property
    def lanes(self):
        return self.omega.shape[0]

    def impact_lane(self):
        """Lane index of every impact, [total]."""
        return np.repeat(np.arange(self.lanes), np.diff(self.offsets))


# Optional per-lane datasets written by later analysis features: name -> kind.
SWEEP_OPTIONAL = {"period": "i", "lyapunov_max": "f"}


def read_sweep(path, want=()):
    """Reads and validates a sweep file; ``want`` names optional per-lane datasets that must exist."""
    with open_h5(path) as f:
        check_schema(f, path, SWEEP_SCHEMA)
        omega = dataset(f, path, "omega_star", "f", 1)
        n = omega.shape[0]
        if n == 0:
            raise InputError(f"{path}: dataset 'omega_star' is empty")
        offsets = dataset(f, path, "impacts/offsets", "i", 1, n + 1)
        time = dataset(f, path, "impacts/time_star", "f", 1)
        total = time.shape[0]
        impulse = dataset(f, path, "impacts/impulse_star", "f", 1, total)
        duration = dataset(f, path, "impacts/duration_star", "f", 1, total)
        status = dataset(f, path, "lane_status", "i", 1, n)
        if offsets[0] != 0 or offsets[-1] != total or np.any(np.diff(offsets) < 0):
            raise InputError(f"{path}: dataset 'impacts/offsets' is not a CSR index "
                             f"0 <= ... <= {total} (first {offsets[0]}, last {offsets[-1]})")
        if not np.all(np.isfinite(omega)):
            raise InputError(f"{path}: dataset 'omega_star' holds non-finite values")
        complete = attr(f, path, "complete", "int", required=False, default=1)
        lanes_done = attr(f, path, "lanes_done", "int", required=False, default=n)
        attrs = {}
        for key in ("omega1_rad_s", "k_b", "L", "contact_k"):
            attrs[key] = attr(f, path, key, "float", required=False)
        for key in ("modes", "transient", "record", "steps_per_period"):
            attrs[key] = attr(f, path, key, "int", required=False)
        for key in ("precision", "target", "modal_source", "program_version"):
            attrs[key] = attr(f, path, key, "str", required=False)
        params = parse_params(f, path)
        extra = {}
        for name in want:
            if name not in f:
                raise InputError(f"{path}: missing dataset '/{name}' (per-lane analysis result, "
                                 "not written by this run)")
            extra[name] = dataset(f, path, name, SWEEP_OPTIONAL[name], 1, n)
    return Sweep(path, omega, offsets, time, impulse, duration, status, bool(complete),
                 lanes_done, attrs, params, extra)


# --------------------------------------------------------------------------------------------
# trace files


@dataclass
class Trace:
    path: str
    time: np.ndarray  # [s]
    y: np.ndarray  # [s]
    theta: np.ndarray
    gap: np.ndarray
    base: np.ndarray
    state: np.ndarray  # [s] 0/1
    eta: np.ndarray  # [s][N]
    eta_dot: np.ndarray  # [s][N]
    event_time: np.ndarray  # [e]
    event_to: np.ndarray  # [e]
    impact_time: np.ndarray
    impact_impulse: np.ndarray
    impact_duration: np.ndarray
    omega_star: float
    modes: int
    samples_per_period: int
    lane_status: int
    complete: bool
    attrs: dict = field(default_factory=dict)
    params: dict = field(default_factory=dict)


def read_trace(path):
    with open_h5(path) as f:
        check_schema(f, path, TRACE_SCHEMA)
        time = dataset(f, path, "time_star", "f", 1)
        s = time.shape[0]
        if s == 0:
            raise InputError(f"{path}: dataset 'time_star' is empty")
        cols = {name: dataset(f, path, name, "f", 1, s)
                for name in ("y_star", "theta", "gap_star", "base_star")}
        state = dataset(f, path, "state", "i", 1, s)
        eta = dataset(f, path, "eta", "f", 2, s)
        eta_dot = dataset(f, path, "eta_dot", "f", 2, s)
        if eta_dot.shape != eta.shape:
            raise InputError(f"{path}: dataset 'eta_dot' has shape {eta_dot.shape}, "
                             f"expected {eta.shape} like 'eta'")
        ev_t = dataset(f, path, "events/time_star", "f", 1)
        ev_to = dataset(f, path, "events/to_state", "i", 1, ev_t.shape[0])
        im_t = dataset(f, path, "impacts/time_star", "f", 1)
        im_i = dataset(f, path, "impacts/impulse_star", "f", 1, im_t.shape[0])
        im_d = dataset(f, path, "impacts/duration_star", "f", 1, im_t.shape[0])
        if np.any((state != 0) & (state != 1)):
            raise InputError(f"{path}: dataset 'state' holds values other than 0 and 1")
        omega_star = attr(f, path, "omega_star", "float")
        modes = attr(f, path, "modes", "int", required=False, default=eta.shape[1])
        if modes != eta.shape[1]:
            raise InputError(f"{path}: dataset 'eta' has {eta.shape[1]} columns, "
                             f"root attribute 'modes' is {modes}")
        spp = attr(f, path, "samples_per_period", "int", required=False, default=0)
        lane_status = attr(f, path, "lane_status", "int", required=False, default=0)
        complete = attr(f, path, "complete", "int", required=False, default=1)
        attrs = {key: attr(f, path, key, "float", required=False)
                 for key in ("omega1_rad_s", "k_b", "L")}
        for key in ("transient", "record"):
            attrs[key] = attr(f, path, key, "int", required=False)
        params = parse_params(f, path)
    return Trace(path, time, cols["y_star"], cols["theta"], cols["gap_star"], cols["base_star"],
                 state, eta, eta_dot, ev_t, ev_to, im_t, im_i, im_d, omega_star, modes, spp,
                 lane_status, bool(complete), attrs, params)


# --------------------------------------------------------------------------------------------
# modal files


@dataclass
class ModalState:
    omega_rad_s: np.ndarray
    omega_star: np.ndarray
    shapes: np.ndarray  # [N][G]
    Y: np.ndarray
    Theta: np.ndarray


@dataclass
class Modal:
    path: str
    x: np.ndarray  # [G] (m)
    L: float
    modes: int
    omega1_rad_s: float
    contact_d: float
    states: list  # [ModalState, ModalState]
    params: dict = field(default_factory=dict)


def _finite(path, name, a):
    if not np.all(np.isfinite(a)):
        raise InputError(f"{path}: dataset '{name}' holds non-finite values")


def read_modal(path):
    with open_h5(path) as f:
        check_schema(f, path, MODAL_SCHEMA)
        n = attr(f, path, "modes", "int")
        if n < 1:
            raise InputError(f"{path}: root attribute 'modes' is {n}, expected >= 1")
        omega1 = attr(f, path, "omega1_rad_s", "float")
        L = attr(f, path, "L", "float")
        for key in ("k_b", "contact_k"):
            if attr(f, path, key, "float") <= 0:
                raise InputError(f"{path}: root attribute '{key}' is not > 0")
        attr(f, path, "contact_c", "float")
        d = attr(f, path, "contact_d", "float")
        if omega1 <= 0 or L <= 0:
            raise InputError(f"{path}: root attributes 'omega1_rad_s' and 'L' must be > 0")
        x = dataset(f, path, "x", "f", 1)
        g = x.shape[0]
        _finite(path, "x", x)
        if g < 2 or np.any(np.diff(x) <= 0):
            raise InputError(f"{path}: dataset 'x' must hold >= 2 strictly ascending points")
        states = []
        for s in (0, 1):
            grp = f"state{s}"
            if grp not in f:
                raise InputError(f"{path}: missing group '{grp}'")
            vals = {}
            for name in ("omega_rad_s", "omega_star", "gamma", "psi", "Y", "Theta"):
                vals[name] = dataset(f, path, f"{grp}/{name}", "f", 1, n)
                _finite(path, f"{grp}/{name}", vals[name])
            shapes = dataset(f, path, f"{grp}/shapes", "f", 2, n)
            if shapes.shape[1] != g:
                raise InputError(f"{path}: dataset '{grp}/shapes' is {list(shapes.shape)}, "
                                 f"expected [{n}][{g}] (modes x points of /x)")
            _finite(path, f"{grp}/shapes", shapes)
            w = vals["omega_rad_s"]
            if np.any(w <= 0) or np.any(np.diff(w) < 0):
                raise InputError(f"{path}: dataset '{grp}/omega_rad_s' is not positive ascending")
            states.append(ModalState(w, vals["omega_star"], shapes, vals["Y"], vals["Theta"]))
        t01 = dataset(f, path, "T01", "f", 2, n)
        if t01.shape[1] != n:
            raise InputError(f"{path}: dataset 'T01' is {list(t01.shape)}, expected [{n}][{n}]")
        params = parse_params(f, path)
    return Modal(path, x, L, n, omega1, d, states, params)
