"""The vibrosweep runs behind every figure and number, and the runner that executes them.

Paper parameters (MODEL.md): Table 1 with J = 2.786e-6 kg m^2 (the `paper2007` preset), and the paper's
k* = 1e4, 1e5, 3e5 realised as k = k* x 133 N/m = 1.33e6, 1.33e7, 3.99e7 N/m. Every sweep starts each
lane at rest, runs TRANSIENT excitation periods (1000: 1% damping needs ~1000 periods for a clean
spectrum) and records RECORD periods.
"""

import os
import shlex
import subprocess
import sys
import time
from dataclasses import dataclass, field

PAPER_KSTAR_N_PER_M = 133.0  # MODEL.md: paper k* x 133 N/m = k
K_1E4, K_1E5, K_3E5 = 1.33e6, 1.33e7, 3.99e7
TRANSIENT = 1000
RECORD = 64
FIG8_OMEGAS = (1.36, 2.04, 2.30, 2.39, 2.395)  # the paper's four, and one just past our grazing
STARTS = 8  # rest plus 7 seeded random initial states (coexisting attractors)
H1 = 3.02e-3  # Table 1
LM = 2.54e-2


def omega_tag(w):
    """2.30 -> '2.30', 2.395 -> '2.395' (names and labels of the Fig. 8 frequencies)."""
    return f"{w:.2f}" if abs(round(w, 2) - w) < 1e-12 else f"{w:g}"


def paper_kstar(k):
    return k / PAPER_KSTAR_N_PER_M


@dataclass
class Job:
    name: str
    command: str  # modes | sweep | trace | map
    args: list
    lane_periods: int = 0  # cost estimate (lanes x periods) for the log
    what: str = ""
    out: str = ""  # filled in by the runner
    seconds: float = 0.0
    reused: bool = False
    stdout: str = ""
    extra: dict = field(default_factory=dict)


def _sets(**kv):
    out = []
    for key, value in kv.items():
        out.append(f"{key.replace('__', '.')}={value:.12g}")
    return ["--set", *out] if out else []


def _sweep(name, what, k, xi1, omega, lanes, modes=None, record=RECORD, chain=None, more=None,
           xi0=0.01, starts=1):
    sets = dict(contact__k=k, damping__xi0=xi0, damping__xi1=xi1)
    sets.update(more or {})
    args = ["--preset", "paper2007", *_sets(**sets), "--omega", f"{omega[0]:g}:{omega[1]:g}:{lanes}",
            "--transient", str(TRANSIENT), "--record", str(record), "--analyze", "--quiet"]
    if modes:
        args += ["--modes", str(modes)]
    if starts > 1:
        args += ["--starts", str(starts)]
    chains = starts
    if chain:
        args += ["--chain", chain]
        chains *= chain.count(",") + 1
    return Job(name, "sweep", args, lanes * chains * (TRANSIENT + record), what)


def _trace(name, what, k, xi1, omega, record, spp=128, modes=None, xi0=0.01):
    args = ["--preset", "paper2007", *_sets(contact__k=k, damping__xi0=xi0, damping__xi1=xi1),
            "--omega", f"{omega:g}", "--transient", str(TRANSIENT), "--record", str(record),
            "--samples-per-period", str(spp)]
    if modes:
        args += ["--modes", str(modes)]
    return Job(name, "trace", args, TRANSIENT + record, what)


def plan(quick=False):
    """Every run, in order. ``quick`` divides the frequency grids by 3 (same figures, same
    table, coarser)."""

    def n(full, least=60):
        return max(least, full // 3) if quick else full

    jobs = [
        Job("modes_k1e5", "modes", ["--preset", "paper2007", *_sets(contact__k=K_1E5), "--grid", "401"],
            0, "modes of both states at k = 1.33e7 N/m (paper k* = 1e5): Figs. 2, 3"),
        Job("modes_k1e4", "modes", ["--preset", "paper2007", *_sets(contact__k=K_1E4)], 0,
            "modes at k = 1.33e6 N/m (paper k* = 1e4)"),
    ]
    for N in (2, 4, 6):
        jobs.append(_sweep(f"fig06_N{N}", f"Fig. 6: N = {N}, k* = 3e5, xi 1%/5%", K_3E5, 0.05,
                           (1.0, 4.0), n(2000), modes=N))
    jobs += [
        _sweep("fig07a", "Fig. 7(a): k* = 1e4, xi 1%/1%", K_1E4, 0.01, (1.0, 3.2), n(4000)),
        _sweep("fig07b", "Fig. 7(b): fractional harmonics, rest + 7 random starts", K_1E4, 0.01,
               (1.65, 2.10), n(1200), starts=STARTS),
        _sweep("fig07c", "Fig. 7(c): P-1 -> P-2 flip and grazing", K_1E4, 0.01, (2.20, 2.45),
               n(2500)),
    ]
    for w in FIG8_OMEGAS:
        tag = omega_tag(w)
        jobs.append(_trace(f"fig08_{tag}", f"Fig. 8: y*(t) at omega* = {tag}", K_1E4, 0.01, w, 6))
    jobs += [
        _sweep("fig09", "Fig. 9: xi1 = 2% and 15% (xi0 = 1%), k* = 1e4", K_1E4, 0.01, (1.0, 3.2),
               n(3000), chain="damping.xi1=0.02,0.15"),
        _sweep("fig09b", "Fig. 9 (detail): fractional harmonics at xi1 = 2%, 15%, 8 starts", K_1E4,
               0.01, (1.65, 2.10), n(640), chain="damping.xi1=0.02,0.15", starts=STARTS),
        _sweep("fig09c", "Fig. 9 (detail): flip and grazing at xi1 = 2% and 15%", K_1E4, 0.01,
               (2.15, 2.45), n(1500), chain="damping.xi1=0.02,0.15"),
    ]
    for tag, k in (("a", K_1E4), ("b", K_1E5), ("c", K_3E5)):
        jobs.append(_sweep(f"fig10{tag}", f"Fig. 10({tag}): k* = {paper_kstar(k):.0e}, xi 1%/5%", k,
                           0.05, (1.0, 4.0), n(3000)))
    jobs.append(_sweep("starts_xi5", "Figs. 5, 14(b): k* = 1e4, xi 1%/5%, 8 starts", K_1E4, 0.05,
                       (1.62, 2.12), n(500), starts=STARTS))
    rows = 30 if quick else 59  # paper k* = 1e4 .. 3e5 in steps of 5e3 (quick: 1e4)
    cols = n(160, 40)
    jobs += [
        Job("map_k", "map", ["--preset", "paper2007", *_sets(damping__xi1=0.05),
                             "--x", f"omega:1.2:2.0:{cols}",
                             "--y", f"contact.k:{K_1E4:g}:{K_3E5:g}:{rows}",
                             "--transient", str(TRANSIENT), "--record", "32", "--quiet"],
            cols * rows * (TRANSIENT + 32),
            "peak structure against k (paper k* = 1e4 .. 3e5), xi 1%/5%"),
        _sweep("fig11", "Fig. 11: complex region, k* = 3e5, xi 1%/5%", K_3E5, 0.05, (2.0, 3.3),
               n(4000), record=128),
        _trace("fig12", "Fig. 12: y*(t) at omega* = 2.70, k* = 3e5", K_3E5, 0.05, 2.70, 40, spp=64),
    ]
    for tag, a in (("a", LM / 2), ("b", LM / 4), ("c", 0.0)):
        jobs.append(_sweep(f"fig13{tag}", f"Fig. 13({tag}): a = {a * 1e3:.3g} mm, N = 12, xi 1%/5%",
                           K_1E4, 0.05, (1.0, 3.2), n(3000), modes=12, more={"contact__a": a}))
    for tag, h in (("a", H1 / 2), ("b", H1), ("c", 2 * H1)):
        jobs.append(_sweep(f"fig14{tag}", f"Fig. 14({tag}): h1 = {h * 1e3:.3g} mm, xi 1%/5%", K_1E4,
                           0.05, (1.0, 3.4), n(3000), more={"beam1__h": h}))
    return jobs


# ------------------------------------------------------------------------------------------------


class RunError(Exception):
    pass


def find_binary(explicit, root):
    """--vibrosweep, else $VIBROSWEEP, else build/vibrosweep; a named binary must exist."""
    for name, cand in (("--vibrosweep", explicit), ("$VIBROSWEEP", os.environ.get("VIBROSWEEP"))):
        if cand:
            if os.path.isfile(cand) and os.access(cand, os.X_OK):
                return os.path.abspath(cand)
            raise RunError(f"{name} = {cand}: no such executable")
    cand = os.path.join(root, "build", "vibrosweep")
    if os.path.isfile(cand) and os.access(cand, os.X_OK):
        return cand
    raise RunError("no vibrosweep binary: build it (cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "
                   "&& cmake --build build -j) or pass --vibrosweep PATH")


class Runner:
    def __init__(self, binary, data_dir, threads=None, reuse=False, log=print):
        self.binary = binary
        self.data = data_dir
        self.threads = threads
        self.reuse = reuse
        self.log = log
        os.makedirs(data_dir, exist_ok=True)

    def path(self, name, ext=".h5"):
        return os.path.join(self.data, name + ext)

    def command(self, job):
        cmd = [self.binary, job.command, *job.args]
        if job.command in ("sweep", "trace", "map") and self.threads:
            cmd += ["--threads", str(self.threads)]
        return cmd

    def run(self, job):
        job.out = self.path(job.name)
        cmd = self.command(job) + ["--out", job.out]
        text = shlex.join(cmd)
        stamp = job.out + ".cmd"
        if self.reuse and os.path.exists(job.out) and os.path.exists(stamp):
            with open(stamp) as f:
                if f.read().strip() == text:
                    job.reused = True
                    with open(job.out + ".log") as g:
                        job.stdout = g.read()
                    self.log(f"  reuse {job.name:12s} ({job.what})")
                    return job
        t0 = time.monotonic()
        try:
            r = subprocess.run(cmd, capture_output=True, text=True)
        except OSError as exc:
            raise RunError(f"{job.name}: cannot run {self.binary} ({exc})") from None
        job.seconds = time.monotonic() - t0
        if r.returncode != 0:
            raise RunError(f"{job.name}: vibrosweep exited {r.returncode}: "
                           f"{(r.stderr or r.stdout).strip().splitlines()[-1:] or ''}\n  {text}")
        job.stdout = r.stdout
        with open(job.out + ".log", "w") as f:
            f.write(r.stdout)
        with open(stamp, "w") as f:
            f.write(text + "\n")
        rate = job.lane_periods / job.seconds if job.seconds > 0 and job.lane_periods else 0
        self.log(f"  {job.seconds:6.1f} s {job.name:12s} {job.what}"
                 + (f"  [{rate / 1e3:.0f}k lane-periods/s]" if rate else ""))
        sys.stdout.flush()
        return job

    def modes_json(self, k, name):
        """`vibrosweep modes --json` at contact.k = k, saved as DATA/name.json; returns the path."""
        cmd = [self.binary, "modes", "--preset", "paper2007", "--set", f"contact.k={k:.12g}",
               "--modes", "4", "--json"]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise RunError(f"modes --json at k = {k:g}: exit {r.returncode}: {r.stderr.strip()}")
        path = self.path(name, ".json")
        with open(path, "w") as f:
            f.write(r.stdout)
        with open(path + ".k", "w") as f:  # the input stiffness (modes --json does not repeat it)
            f.write(f"{k:.17g}\n")
        return path
