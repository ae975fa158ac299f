"""Exponent dimers (PHYSICS.md §7.8): the leading pulse's decay against dn, and its minima.

Each point strikes a chain whose contact exponents alternate ``n_a, n_b`` (``dn = n_b -
n_a``), in the dissertation's SI convention, and fits the exponential decay of the leading
pulse's energy along it (:mod:`studies.decay`, on the windowed Blanes-Moan scheme at
``PER_BEAD`` steps per transit of the stiffer exponent): ``gamma`` per bead with its
standard error, up to where the trail overtakes the pulse (``x_overtake``).
:func:`minima` locates the local minima of gamma(dn) for each ``n_a`` (where stable,
periodically changing waves travel) with an uncertainty from the errors of gamma.
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd

import sim
from studies.decay import local_minima, measure_decay
from studies.interface import transit
from studies.sweep import run_sweep

GRID_NA = (2.5, 4.0)
#: dn: fine where the decay changes fastest (|dn| <= 0.5 in the SI convention), coarse beyond
GRID_DN = tuple(np.round(np.r_[-1.0, -0.75, np.arange(-0.5, 0.51, 0.05), 0.75, 1.0], 3))
QUICK = [{"n_a": 2.5, "n_b": b} for b in (2.2, 2.5, 3.0)]
N_BEADS = 200
#: Blanes-Moan steps per bead transit of the uniform chain of the stiffer exponent.
PER_BEAD = 40
#: How many combined standard errors a minimum of gamma must lie below both neighbours.
SIGNIFICANCE = 2.0
COLUMNS = ("n_a", "n_b", "dn", "n_beads", "convention", "gamma", "gamma_err", "E0", "points",
           "x_overtake", "E_first", "E_last", "energy_error", "status", "wall_time")
#: The unit convention of every row (PHYSICS.md §2).
CONVENTION = sim.DISSERTATION_SI.name


def run_point(*, n_a, n_b, n_beads=N_BEADS) -> dict:
    """One dimer: the leading pulse's energy decay rate per bead; one row."""
    for name, value in (("n_a", n_a), ("n_b", n_b)):
        if not value > 2:
            raise ValueError(f"{name} must be > 2 (a solitary wave needs n > 2); got {value}")
    conv = sim.DISSERTATION_SI
    chain = conv.chain("dimer", n_a=float(n_a), n_b=float(n_b), n_beads=int(n_beads))
    started = time.perf_counter()
    # the step resolves the stiffer contact; the pilot run finds how long the pulse takes
    decay = measure_decay(chain, conv.striker(chain),
                          dt=min(transit(conv, n_a), transit(conv, n_b)) / PER_BEAD)
    return {"n_a": float(n_a), "n_b": float(n_b), "dn": float(n_b) - float(n_a),
            "n_beads": int(n_beads), "convention": conv.name, **decay,
            "wall_time": time.perf_counter() - started}


def default_grid(*, quick=False) -> list[dict]:
    if quick:
        return [dict(p) for p in QUICK]
    return [{"n_a": a, "n_b": round(a + dn, 4)} for a in GRID_NA for dn in GRID_DN
            if a + dn > 2.05]


def run(grid=None, *, quick=False, executor=None, cache_dir=None, workers=None,
        scheduler=None) -> pd.DataFrame:
    """The dimer scan: one row per (n_a, n_b) (:func:`run_point`), through a sweep."""
    points = default_grid(quick=quick) if grid is None else list(grid)
    return run_sweep("dimer", run_point, points, columns=COLUMNS, executor=executor,
                     cache_dir=cache_dir, workers=workers, scheduler=scheduler)


def minima(table: pd.DataFrame) -> pd.DataFrame:
    """The local minima of gamma(dn) for each n_a: ``n_a, dn_min, dn_err, gamma_min``.

    The uniform chain (dn = 0, no decay at all) separates the two branches dn < 0 and
    dn > 0, searched apart; a minimum must stand out from both neighbours by two combined
    standard errors (``SIGNIFICANCE``).
    """
    rows = []
    ok = table[(table["status"] == "success") & np.isfinite(table["gamma"])
               & (table["dn"] != 0)]
    for (n_a, _), group in ok.groupby(["n_a", np.sign(ok["dn"])]):
        for m in local_minima(group["dn"], group["gamma"], group["gamma_err"],
                              significance=SIGNIFICANCE):
            rows.append({"n_a": n_a, "dn_min": m["x_min"], "dn_err": m["x_err"],
                         "gamma_min": m["y_min"]})
    return pd.DataFrame(rows, columns=["n_a", "dn_min", "dn_err", "gamma_min"])


def summarize(table: pd.DataFrame) -> str:
    lines = ["leading-pulse decay gamma per bead against dn = n_b - n_a:"]
    shown = table[["n_a", "dn", "gamma", "gamma_err", "status"]]
    lines.append(shown.to_string(index=False, float_format=lambda x: f"{x:.4g}"))
    found = minima(table)
    if found.empty:
        lines.append("no local minimum of gamma(dn) on this grid")
    for r in found.itertuples():
        lines.append(f"n_a = {r.n_a:g}: local minimum of gamma at dn = {r.dn_min:+.3f} +- "
                     f"{r.dn_err:.3f} (gamma = {r.gamma_min:.3g} per bead)")
    return "\n".join(lines)
