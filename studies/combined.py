"""Combined mass and exponent interface (PHYSICS.md §7.6): where the reflection vanishes.

Left of bead ``at`` the chain has exponent n1 = 3.0 and beads of mass m1; to its right
exponent ``n1 + dn`` and beads of mass ``mass_ratio * m1``, in the dissertation's SI
convention. Each point measures the reflected energy fraction as
:func:`studies.interface.run_point` does, and the effective mass of the right-hand side that
the two-body formula reads back from it: a bead of mass m1 bouncing off a heavier one at
rest keeps ``r**2`` of its energy with ``r = (M - m1) / (M + m1)``, so
``m_eff = M / m1 = (1 + r) / (1 - r)`` with ``r = sqrt(E_refl_frac)`` (1 when nothing is
reflected; a lighter right-hand side reflects nothing, so this reads the heavier branch).

The boundary between reflection and none is where the right-hand quasi-particle's mass
equals m1: :func:`balance` finds, for each dn, the mass ratio at which the reflection sets
in (rises through ``ONSET``, 1% of the incoming energy), and the quasi-particle's size in
right-hand beads that this implies.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

import sim
from studies import interface
from studies.sweep import run_sweep

N1 = 3.0
#: Reflected energy share at which reflection counts as set in (:func:`balance`).
ONSET = 0.01
GRID_DN = tuple(np.round(np.arange(-0.5, 0.51, 0.1), 2))
GRID_RATIO = tuple(float(r) for r in 2.0 ** np.arange(-3, 4))
QUICK = [{"dn": -0.5, "mass_ratio": r} for r in (0.5, 1.0, 2.0)]
COLUMNS = ("dn", "mass_ratio", "n1", "n2", "convention", "E_refl_frac", "E_trans_frac",
           "m_eff", "energy_error", "status", "wall_time")
#: The unit convention of every row (PHYSICS.md §2).
CONVENTION = sim.DISSERTATION_SI.name


def run_point(*, dn, mass_ratio) -> dict:
    """One combined interface: reflected energy and the effective mass read back; one row."""
    row = interface.run_point(n1=N1, n2=N1 + float(dn), mass_ratio=float(mass_ratio))
    # the reflected energy share is a pulse integral, unlike a snapshot's peak velocity,
    # which depends on where the pulse sits between beads
    r = math.sqrt(row["E_refl_frac"]) if row["E_refl_frac"] >= 0 else math.nan
    m_eff = (1 + r) / (1 - r) if r < 1 else math.nan
    return {"dn": float(dn), "mass_ratio": float(mass_ratio), **row, "m_eff": m_eff}


def default_grid(*, quick=False) -> list[dict]:
    if quick:
        return [dict(p) for p in QUICK]
    return [{"dn": dn, "mass_ratio": r} for dn in GRID_DN for r in GRID_RATIO]


def run(grid=None, *, quick=False, executor=None, cache_dir=None, workers=None,
        scheduler=None) -> pd.DataFrame:
    """The combined-interface map: one row per (dn, mass_ratio), through a sweep."""
    points = default_grid(quick=quick) if grid is None else list(grid)
    return run_sweep("combined", run_point, points, columns=COLUMNS, executor=executor,
                     cache_dir=cache_dir, workers=workers, scheduler=scheduler)


def balance(table: pd.DataFrame, *, onset=ONSET) -> pd.DataFrame:
    """Per dn, the mass ratio where reflection sets in: the balance ``m_eff = m1``.

    Below it the right-hand side, a quasi-particle of ``m_qp`` right-hand beads, is lighter
    than a left bead and nothing comes back; above it the reflection grows. The onset is
    where ``E_refl_frac`` rises through ``onset`` (1%), linearly interpolated in
    ``log2(mass_ratio)`` between the grid points around it; its uncertainty is half that
    grid step. There the quasi-particle balances a left bead, ``m_qp m2 = m1``, so
    ``m_qp = 1 / mass_ratio``.

    Returns
    -------
    pandas.DataFrame
        ``dn, mass_ratio, log2_err, m_qp``; ``below_grid`` is True where even the lightest
        right-hand beads reflect more than ``onset`` (then ``mass_ratio`` is the grid's
        lowest, an upper bound).
    """
    rows = []
    ok = table[(table["status"] == "success") & np.isfinite(table["E_refl_frac"])]
    for dn, group in ok.groupby("dn"):
        group = group.sort_values("mass_ratio")
        x = np.log2(group["mass_ratio"].to_numpy(float))
        y = group["E_refl_frac"].to_numpy(float)
        above = np.flatnonzero(y > onset)
        if above.size == 0:
            continue
        k = int(above[0])
        if k == 0:
            rows.append({"dn": dn, "mass_ratio": 2.0 ** x[0], "log2_err": math.nan,
                         "m_qp": 2.0 ** -x[0], "below_grid": True})
            continue
        fraction = (onset - y[k - 1]) / (y[k] - y[k - 1])
        at = x[k - 1] + fraction * (x[k] - x[k - 1])
        rows.append({"dn": dn, "mass_ratio": 2.0 ** at, "log2_err": 0.5 * (x[k] - x[k - 1]),
                     "m_qp": 2.0 ** -at, "below_grid": False})
    return pd.DataFrame(rows, columns=["dn", "mass_ratio", "log2_err", "m_qp", "below_grid"])


def summarize(table: pd.DataFrame) -> str:
    lines = ["reflected energy fraction (rows dn, columns m2/m1):"]
    ok = table[table["status"] == "success"]
    if not ok.empty:
        lines.append(ok.pivot_table(index="dn", columns="mass_ratio", values="E_refl_frac")
                     .to_string(float_format=lambda x: f"{x:.3f}"))
    for r in balance(table).itertuples():
        if r.below_grid:
            lines.append(f"dn = {r.dn:+.2f}: reflects at every mass ratio of the grid "
                         f"(onset below m2/m1 = {r.mass_ratio:.3f})")
        else:
            lines.append(f"dn = {r.dn:+.2f}: reflection sets in at m2/m1 = {r.mass_ratio:.3f} "
                         f"(x2 ** +-{r.log2_err:.2f}): the right-hand quasi-particle holds "
                         f"{r.m_qp:.2f} beads")
    return "\n".join(lines)
