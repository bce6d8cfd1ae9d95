"""Figure set-up, shared command-line options and saving, for every plot kind."""

import os

import matplotlib

matplotlib.use("Agg")  # files only; never needs a display
import matplotlib.pyplot as plt  # noqa: E402

from .h5schema import InputError  # noqa: E402

# Colours and markers of the two contact states, used by every plot (paper: S0 dots, S1 crosses).
STATE_COLOR = {0: "#1f5fa8", 1: "#c8321e"}
STATE_MARKER = {0: ".", 1: "x"}
STATE_NAME = {0: "S0 (free)", 1: "S1 (in contact)"}
BASE_COLOR = "0.25"

STYLE = {
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "legend.fontsize": 8.5,
    "xtick.labelsize": 9,
    "ytick.labelsize": 9,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.6,
    "axes.axisbelow": True,
    "savefig.dpi": 150,
}


class UsageError(InputError):
    """A bad option value (exit code 2, like a bad input file)."""


def _size(text):
    try:
        w, h = (float(v) for v in text.lower().replace("x", ",").split(","))
    except ValueError:
        raise ValueError(text) from None
    if not (0.5 <= w <= 100 and 0.5 <= h <= 100):
        raise ValueError(text)
    return (w, h)


_size.__name__ = "size W,H in inches"


def _dpi(text):
    value = int(text)
    if not 20 <= value <= 1200:
        raise ValueError(text)
    return value


_dpi.__name__ = "dpi (20..1200)"


def add_output_options(p, size):
    """Options every plot command has: input file, -o, --size, --dpi, --title."""
    p.add_argument("file", metavar="FILE.h5", help="input HDF5 file written by vibrosweep")
    p.add_argument("-o", "--out", required=True, metavar="FILE.png",
                   help="output image (format from the extension: png, pdf, svg)")
    p.add_argument("--size", type=_size, default=size, metavar="W,H",
                   help=f"figure size in inches (default {size[0]:g},{size[1]:g})")
    p.add_argument("--dpi", type=_dpi, default=150,
                   help="resolution of raster output, 20..1200 (default 150)")
    p.add_argument("--title", default=None, help="figure title (default: built from the file)")


def limits(text_pair, name):
    """Validates an (lo, hi) pair from nargs=2 options."""
    if text_pair is None:
        return None
    lo, hi = text_pair
    if not lo < hi:
        raise UsageError(f"{name} {lo:g} {hi:g}: the lower limit must be below the upper")
    return (lo, hi)


def figure(args, **kw):
    plt.rcParams.update(STYLE)
    kw.setdefault("layout", "constrained")
    return plt.figure(figsize=args.size, dpi=args.dpi, **kw)


def save(fig, args):
    out = args.out
    parent = os.path.dirname(os.path.abspath(out))
    if not os.path.isdir(parent):
        raise UsageError(f"{out}: cannot write, directory {parent} does not exist")
    ext = os.path.splitext(out)[1].lower().lstrip(".")
    supported = fig.canvas.get_supported_filetypes()
    if ext not in supported:
        raise UsageError(f"{out}: unknown image format '.{ext}' "
                         f"(use one of: {', '.join(sorted(supported))})")
    tmp = f"{out}.partial-{os.getpid()}.{ext}"
    try:
        fig.savefig(tmp, dpi=args.dpi, format=ext)
        os.replace(tmp, out)
    except OSError as exc:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise UsageError(f"{out}: cannot write ({exc.strerror or exc})") from None
    finally:
        plt.close(fig)


def pct(v):
    return f"{100 * v:.3g}%"


def describe_params(params, attrs=None):
    """Short run description for titles: contact stiffness, damping, modes."""
    attrs = attrs or {}
    bits = []
    k = (params.get("contact") or {}).get("k") if isinstance(params, dict) else None
    if k is None:
        k = attrs.get("contact_k")
    if isinstance(k, (int, float)):
        bits.append(f"k = {k:.3g} N/m")
    damping = params.get("damping") if isinstance(params, dict) else None
    if isinstance(damping, dict):
        xi0, xi1 = damping.get("xi0"), damping.get("xi1")
        if isinstance(xi0, (int, float)) and isinstance(xi1, (int, float)):
            bits.append(f"ξ⁽⁰⁾ = {pct(xi0)}, ξ⁽¹⁾ = {pct(xi1)}")
    modes = attrs.get("modes")
    if modes is None and isinstance(params, dict):
        modes = (params.get("model") or {}).get("modes")
    if isinstance(modes, int):
        bits.append(f"N = {modes}")
    return ", ".join(bits)


def power_of_ten(*arrays):
    """Exponent p such that data / 10**p is O(1..1000) (0 when no scaling is needed)."""
    import numpy as np

    peak = max((float(np.nanmax(np.abs(a))) for a in arrays if np.size(a)), default=0.0)
    if not np.isfinite(peak) or peak == 0.0:
        return 0
    p = int(np.floor(np.log10(peak)))
    return 0 if -2 <= p <= 3 else p


def scaled_label(label, p, unit=None):
    """Axis label with the scale folded in: 'y* (x10^-5, dimensionless)'."""
    scale = rf"$\times 10^{{{p}}}$" if p else ""
    unit = unit or "dimensionless"
    return f"{label} ({scale + ', ' if scale else ''}{unit})"
