#!/usr/bin/python3
"""Fig. 7(a) of Ervin & Wickert (2007) from Python: the impulse I* of every recorded impact against omega*, paper
k* = 1e4 (k = 1.33e6 N/m), xi 1%/1%, 4000 frequencies in 1.0-3.2, 1000 + 64 periods from rest (the run of
tools/reproduce-paper). Writes fig7a.png into the current directory and prints the two peaks the paper names
(n = 1 at 1.36, n = 2 at 2.72 with 20% of its impulse). About 10 s on 2 cores."""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

try:
    import vibrosweep as vs
except ImportError:  # not installed: the build tree next to this script
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "build", "python"))
    import vibrosweep as vs

params = vs.Parameters("paper2007").set("contact.k", 1.33e6).set("damping.xi0", 0.01).set("damping.xi1", 0.01)
r = vs.sweep(params, omega=(1.0, 3.2, 4000), transient=1000, record=64, analyze=True)
omega, impulse = r.impact_omega()
period = np.repeat(r.period[0, 0], np.diff(r.offsets))  # each impact's lane period (0: none found)

fig, ax = plt.subplots(figsize=(10, 4.5))
for p in (1, 2, 3, 4):
    ax.plot(omega[period == p], impulse[period == p], "o", ms=1.5, mew=0, label=f"P-{p}")
other = (period < 1) | (period > 4)
ax.plot(omega[other], impulse[other], "o", ms=1.5, mew=0, color="0.5", label="no period found")
ax.set(yscale="log", xlim=(1.0, 3.2), xlabel="excitation frequency $\\omega^*$", ylabel="impulse $I^*$",
       title="Fig. 7(a): k = 1.33e6 N/m (paper k* = 1e4), $\\xi$ 1%/1%, N = 8, 1000 + 64 periods from rest")
ax.legend(loc="upper right", markerscale=4)
fig.savefig("fig7a.png", dpi=150, bbox_inches="tight")

for name, lo, hi in (("n = 1", 1.2, 1.6), ("n = 2", 2.5, 3.0)):
    inside = (omega >= lo) & (omega <= hi)
    k = np.argmax(np.where(inside, impulse, -np.inf))
    print(f"{name} peak: omega* = {omega[k]:.4f}, I* = {impulse[k]:.4e}")
