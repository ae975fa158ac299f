"""Amplitude (issue: the study programme): the interface reflection and the impurity ratio
against the striker speed, over several decades.

With power laws of different exponents on one prefactor, which contact is the stiffer
depends on how far it is compressed, so the amplitude is part of the physics: a chain of
n = 3.0 then 2.5 reflects differently when struck harder. Each point runs
:func:`studies.interface.run_point` (3.0 -> 2.5) or :func:`studies.impurity.run_point`
(n = 4, n_imp = 2.5, s = 1) with the striker at ``v0``, in the dissertation's SI convention
otherwise.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

import sim
from studies import impurity, interface
from studies.sweep import run_sweep

#: Striker speeds, m/s: four decades around the dissertation's 0.11 m/s.
SPEEDS = tuple(float(v) for v in np.round(np.logspace(-3, 1, 9), 6))
QUICK_SPEEDS = (0.01, 0.11, 1.0)
KINDS = ("interface", "impurity")
COLUMNS = ("kind", "v0", "convention", "E_refl_frac", "v_ratio", "two_body", "m_eff",
           "energy_error", "status", "wall_time")
#: The unit convention of every row (PHYSICS.md §2), with the striker speed varied.
CONVENTION = sim.DISSERTATION_SI.name + ", striker speed varied"


def run_point(*, kind, v0) -> dict:
    """One kind of scene at striker speed ``v0`` (m/s); one row."""
    if kind == "interface":
        row = interface.run_point(n1=3.0, n2=2.5, v0=v0)
    elif kind == "impurity":
        row = impurity.run_point(n=4.0, n_imp=2.5, s=1, v0=v0)
    else:
        raise ValueError(f"kind must be one of {KINDS}; got {kind!r}")
    return {"kind": kind, "v0": float(v0), **row}


def default_grid(*, quick=False) -> list[dict]:
    return [{"kind": k, "v0": v} for k in KINDS for v in (QUICK_SPEEDS if quick else SPEEDS)]


def run(grid=None, *, quick=False, executor=None, cache_dir=None, workers=None,
        scheduler=None) -> pd.DataFrame:
    """The amplitude study: one row per (kind, v0), through a sweep."""
    points = default_grid(quick=quick) if grid is None else list(grid)
    return run_sweep("amplitude", run_point, points, columns=COLUMNS, executor=executor,
                     cache_dir=cache_dir, workers=workers, scheduler=scheduler)


def summarize(table: pd.DataFrame) -> str:
    lines = []
    for kind, column in (("interface", "E_refl_frac"), ("impurity", "v_ratio")):
        rows = table[table["kind"] == kind].sort_values("v0")
        if rows.empty:
            continue
        values = ", ".join(f"{r.v0:g} m/s: {getattr(r, column):.4f}" for r in rows.itertuples())
        lines.append(f"{kind} ({column}) against the striker speed: {values}")
        finite = rows[column].dropna()
        if len(finite) > 1:
            lines.append(f"  varies by {finite.max() - finite.min():.4f} over "
                         f"{rows['v0'].min():g} .. {rows['v0'].max():g} m/s")
    return "\n".join(lines)
