"""
A study of one's own, through the ``Study`` contract
====================================================

A study is a value of :class:`studies.study.Study`: a name, a function that measures one point
and returns one row, the table's columns, the unit convention, the grid of points (a full one
and a quick one), a summary and a claims table. ``Study.run`` does the rest: the sweep, on this
process, a local pool or a Dask cluster, cached point by point when given a cache folder (a
sweep started again runs only what it has not measured).

The study here checks the exact scaling of a uniform chain (docs/model.md §2): a striker at
speed ``v0`` gives the same motion at every speed in units ``L = (v0 √(m/a))^(2/n)`` and
``T = L/v0``, so the solitary wave's speed goes exactly as ``v0^((n − 2)/n)``. Each point
strikes a chain of 60 steel beads (the dissertation's SI convention, docs/model.md §2) at one
speed and measures the wave's speed between beads 20 and 50 (m/s).
"""

import tempfile

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import quasiparticle as qp
import sim
from studies.claims import COLUMNS as CLAIM_COLUMNS
from studies.study import Study

CONVENTION = sim.DISSERTATION_SI
COLUMNS = ("n", "v0", "speed", "v_peak", "energy_error", "status")


def run_point(n, v0):
    """One row: the wave's speed (m/s) and peak velocity in a chain of exponent ``n`` struck at
    ``v0`` (m/s). A study's points run anywhere: keep this a module-level function."""
    chain, state = CONVENTION.with_striker(v0).scene("uniform", exponent=n, n_beads=60)
    run = sim.simulate(chain, state, rtol=1e-10, stop=sim.PulseReaches(55))
    wave = qp.wave_speed(run, 20, 50)
    return {"n": n, "v0": v0, "speed": wave["speed"], "v_peak": wave["v_last"],
            "energy_error": run.energy_error, "status": run.status.value}


def default_grid(quick=False):
    """Three exponents at four striker speeds over 1.5 decades; quick: two at three."""
    exponents, speeds = ((2.5, 3.0), (0.01, 0.05, 0.3)) if quick else \
        ((2.5, 3.0, 4.0), (0.01, 0.03, 0.1, 0.3))
    return [{"n": n, "v0": v0} for n in exponents for v0 in speeds]


def exponents(table):
    """The fitted power of the speed in v0 for each n, with its standard error."""
    rows = []
    for n, group in table.groupby("n"):
        x, y = np.log(group["v0"].to_numpy()), np.log(group["speed"].to_numpy())
        power, offset = np.polyfit(x, y, 1)
        residual = y - (power * x + offset)
        error = np.sqrt(np.sum(residual**2) / (len(x) - 2) / np.sum((x - x.mean()) ** 2))
        rows.append({"n": n, "power": power, "error": error, "expected": (n - 2) / n})
    return pd.DataFrame(rows)


def summarize(table):
    lines = ["wave speed ~ v0^k:"]
    for fit in exponents(table).itertuples():
        lines.append(f"  n = {fit.n}: k = {fit.power:.9f} +- {fit.error:.1e}, "
                     f"(n - 2)/n = {fit.expected:.9f}")
    return "\n".join(lines)


def claims(table):
    """One row per exponent: the fitted power against (n - 2)/n, in the programme's claims
    columns. A study of one's own answers its own claims, so the rows are written here (the
    programme's ``claim_row`` takes only the ids of the dissertation's claims)."""
    rows = []
    for fit in exponents(table).itertuples():
        held = abs(fit.power - fit.expected) < 1e-6
        rows.append({"claim": f"own.{fit.n}", "study": "speed_scaling", "section": "docs/model.md §2",
                     "statement": "the wave speed goes exactly as v0^((n - 2)/n)",
                     "quantity": f"power k of the wave speed in v0 at n = {fit.n}",
                     "definition": "least squares of ln(speed) on ln(v0) over the grid's speeds",
                     "value": fit.power, "low": fit.power - 2 * fit.error,
                     "high": fit.power + 2 * fit.error, "expected": f"{fit.expected:.9f}",
                     "verdict": "reproduced" if held else "refuted",
                     "note": f"k - (n - 2)/n = {fit.power - fit.expected:.1e}"})
    return pd.DataFrame(rows, columns=list(CLAIM_COLUMNS))


STUDY = Study("speed_scaling", run_point, COLUMNS, CONVENTION.name, default_grid, summarize,
              claims)

# %%
# The quick grid first, with a cache in a temporary folder. ``workers=1`` runs the points in
# this process; ``table.attrs["counts"]`` says how many were run and how many came from the
# cache.
cache = tempfile.TemporaryDirectory()
quick = STUDY.run(quick=True, workers=1, cache_dir=cache.name)
print(quick.attrs["counts"])
print(quick.to_string(index=False, float_format=lambda x: f"{x:.6g}"))

# %%
# Then the full grid: the points it shares with the quick one (n = 2.5 and 3.0 at 0.01 and
# 0.3 m/s) come from the cache, the rest are measured.
table = STUDY.run(workers=1, cache_dir=cache.name)
print(table.attrs["counts"])
print(STUDY.summarize(table))

# %%
# The claims table, in the same columns as the programme's (:mod:`studies.claims`):
answers = STUDY.claims(table)
print(answers[["claim", "quantity", "value", "expected", "verdict", "note"]]
      .to_string(index=False, float_format=lambda x: f"{x:.9f}"))
cache.cleanup()

# %%
# The speeds on log-log axes, each exponent's line of slope ``(n − 2)/n`` through its middle
# point: a tenfold harder strike makes a wave some 1.6 times faster at n = 2.5 and 3.2 times
# at n = 4.
fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
for k, (n, group) in enumerate(table.groupby("n")):
    v0 = group["v0"].to_numpy()
    ax.loglog(v0, group["speed"], "o", color=f"C{k}", label=f"n = {n}")
    middle = np.sqrt(v0[0] * v0[-1])
    anchor = np.exp(np.interp(np.log(middle), np.log(v0), np.log(group["speed"])))
    ax.loglog(v0, anchor * (v0 / middle) ** ((n - 2) / n), "-", color=f"C{k}", lw=0.8)
ax.set(xlabel="striker speed v0 (m/s)", ylabel="wave speed (m/s)",
       title="60 steel beads: dots measured, lines of slope (n − 2)/n")
ax.legend(frameon=False)
plt.show()
