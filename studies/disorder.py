"""Exponent disorder (PHYSICS.md §7.7): the leading pulse's decay rate and its law.

Each point strikes a chain with exponents ``n_i = n_mean + r_i eps`` (``r_i`` uniform in
[-1, 1], drawn from ``seed``) behind 20 monodisperse beads, N = 1000, in the dissertation's
SI convention, and fits the exponential decay of the leading pulse's energy along it
(:mod:`studies.decay`, on the windowed Blanes-Moan scheme): ``gamma`` per bead with its
standard error, fitted up to where the trailing noise overtakes the pulse (``x_overtake``,
PHYSICS.md §7.7). :func:`fit_law` fits ``log gamma = alpha log eps + B n_mean + C`` to the
table, with the coefficients' standard errors.
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd

import sim
from studies.decay import measure_decay
from studies.interface import transit
from studies.sweep import run_sweep

N_BEADS = 1000
#: Steps per bead transit of the windowed runs.
PER_BEAD = 20
GRID_N = (2.5, 3.0, 3.5)
GRID_EPS = (0.02, 0.04, 0.08, 0.16)
SEEDS = (1, 2, 3)
QUICK = [{"n_mean": 2.5, "eps": e, "seed": 1, "n_beads": 300} for e in (0.04, 0.16)]
COLUMNS = ("n_mean", "eps", "seed", "n_beads", "convention", "gamma", "gamma_err", "E0",
           "points", "x_overtake", "E_first", "E_last", "energy_error", "status", "wall_time")
#: The unit convention of every row (PHYSICS.md §2).
CONVENTION = sim.DISSERTATION_SI.name


def run_point(*, n_mean, eps, seed, n_beads=N_BEADS) -> dict:
    """One disordered chain: the leading pulse's energy decay rate per bead; one row."""
    if not n_mean - eps > 2:
        raise ValueError(f"n_mean - eps must be > 2 (every exponent above 2); got "
                         f"{n_mean} - {eps}")
    conv = sim.DISSERTATION_SI
    chain = conv.chain("disordered", n_mean=float(n_mean), epsilon=float(eps), seed=int(seed),
                       n_beads=int(n_beads))
    started = time.perf_counter()
    per_transit = transit(conv, n_mean)
    decay = measure_decay(chain, conv.striker(chain), dt=per_transit / PER_BEAD,
                          transit=per_transit)
    return {"n_mean": float(n_mean), "eps": float(eps), "seed": int(seed),
            "n_beads": int(n_beads), "convention": conv.name, **decay,
            "wall_time": time.perf_counter() - started}


def default_grid(*, quick=False) -> list[dict]:
    if quick:
        return [dict(p) for p in QUICK]
    return [{"n_mean": n, "eps": e, "seed": s} for n in GRID_N for e in GRID_EPS for s in SEEDS]


def run(grid=None, *, quick=False, executor=None, cache_dir=None, workers=None,
        scheduler=None) -> pd.DataFrame:
    """The disorder study: one row per (n_mean, eps, seed) (:func:`run_point`)."""
    points = default_grid(quick=quick) if grid is None else list(grid)
    return run_sweep("disorder", run_point, points, columns=COLUMNS, executor=executor,
                     cache_dir=cache_dir, workers=workers, scheduler=scheduler)


def fit_law(table: pd.DataFrame) -> dict:
    """Least squares ``log gamma = alpha log eps + B n_mean + C`` over the successful rows with
    ``gamma > 0``; the coefficients' standard errors from the residual variance.

    Returns
    -------
    dict
        ``alpha``, ``B``, ``C`` and ``alpha_err``, ``B_err``, ``C_err``, ``points``,
        ``residual`` (RMS of log gamma).
    """
    ok = table[(table["status"] == "success") & (table["gamma"] > 0)]
    if len(ok) < 4 or ok["n_mean"].nunique() < 2 or ok["eps"].nunique() < 2:
        raise ValueError(f"fit_law needs gamma > 0 at two n_mean and two eps at least (4 rows); "
                         f"got {len(ok)} rows")
    design = np.c_[np.log(ok["eps"]), ok["n_mean"], np.ones(len(ok))]
    y = np.log(ok["gamma"].to_numpy(float))
    coef, *_ = np.linalg.lstsq(design, y, rcond=None)
    residual = y - design @ coef
    dof = max(len(y) - 3, 1)
    cov = np.sum(residual**2) / dof * np.linalg.inv(design.T @ design)
    err = np.sqrt(np.diag(cov))
    return {"alpha": float(coef[0]), "B": float(coef[1]), "C": float(coef[2]),
            "alpha_err": float(err[0]), "B_err": float(err[1]), "C_err": float(err[2]),
            "points": len(y), "residual": float(np.sqrt(np.mean(residual**2)))}


def summarize(table: pd.DataFrame) -> str:
    lines = ["leading-pulse decay gamma per bead (mean over seeds):"]
    ok = table[table["status"] == "success"]
    if not ok.empty:
        lines.append(ok.pivot_table(index="n_mean", columns="eps", values="gamma").to_string(
            float_format=lambda x: f"{x:.3g}"))
    try:
        f = fit_law(table)
        lines.append(f"log gamma = alpha log eps + B n_mean + C: alpha = {f['alpha']:.3f} +- "
                     f"{f['alpha_err']:.3f}, B = {f['B']:.3f} +- {f['B_err']:.3f}, C = "
                     f"{f['C']:.3f} +- {f['C_err']:.3f} ({f['points']} points, RMS residual "
                     f"{f['residual']:.2f} in log gamma)")
    except ValueError as err:
        lines.append(f"no fit: {err}")
    return "\n".join(lines)
