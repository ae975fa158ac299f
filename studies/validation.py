"""Validation of the engine: the energy drift of every integrator over a run, the observed
convergence orders of the fixed-step schemes, and the seed-to-seed spread of the disordered
chains' decay rate.

The energy (docs/model.md §3) is conserved exactly, so how far a run's energy wanders from
its initial value measures the integrator. Each point runs one scheme of :data:`sim.METHODS`
on a steel Hertz chain (n = 2.5) struck at bead 0, in the dissertation's SI convention
(:data:`sim.DISSERTATION_SI`), N = :data:`N_BEADS` (:data:`QUICK_N_BEADS` in quick mode),
until the pulse nears bead N - 10 (``t_end = (N - 10) tau``, ``tau`` the pulse's time per
bead, :meth:`sim.Convention.transit`), before it reaches the free far end. The settings are
the studies' usual ones: the adaptive schemes at ``rtol`` :data:`RTOL` (``atol`` the engine's
default ``rtol / 1000`` in scaled units), the fixed-step ones at ``dt = tau /``
:data:`PER_BEAD` (20 steps per bead transit, the step of :mod:`studies.disorder` and
:mod:`studies.dimer`), with the engine's defaults otherwise (the active window, no
refinement at contacts). A :class:`sim.Probe` keeps the whole chain at the fractions
:data:`FRACTIONS` of the run (a fixed-step scheme lands a step on each; an adaptive one reads
its dense output there), and the relative energy drift ``|E(t) - E(0)| / E(0)`` is taken
there from the chain's energy (:func:`chain_energy`); ``E(0)`` is the striker's kinetic
energy, the energy in motion by which the engine measures ``energy_error`` too. One row per
scheme (:data:`COLUMNS`):

- ``method``, ``kind`` ("adaptive" or "fixed-step"), ``setting`` (in words), ``rtol`` or
  ``per_bead`` and ``dt`` (s) (NaN where they do not apply), ``n_beads``, ``transit`` (s per
  bead) and ``t_end`` (s);
- ``drift_05`` ... ``drift_100`` (:data:`DRIFT_COLUMNS`): the drift at ``t = f t_end`` for
  ``f`` = 0.05, 0.10, ..., 1.00 (the column's number is ``100 f``), NaN where the run did not
  get there;
- ``energy_error``: the largest relative energy error over all step ends
  (``|Run.energy_error_max|``); ``steps``, ``wall_time`` (s in :func:`sim.simulate`) and
  ``status`` (a run whose energy error exceeds :data:`ENERGY_TOL` is "inaccurate").

The convergence orders are :mod:`studies.convergence`'s, whose rows are per scheme and case
and whose errors are lists (three steps each): :func:`convergence_orders` makes them a tidy
table of its own, one row per scheme, case and step, rather than mixing two kinds of rows in
one table. :func:`seed_spread` reads the disorder study's table (:mod:`studies.disorder`):
each seed's decay rate against its point's mean over the seeds. The study answers no claim of
:data:`studies.claims.CLAIMS`.
"""

from __future__ import annotations

import warnings

import numpy as np
import pandas as pd

import sim
from sim.model import ChainODE
from studies import convergence
from studies.claims import claims_frame, successful
from studies.study import Study

#: The contact exponent of the struck chain (Hertz) and its length, full and quick.
EXPONENT = 2.5
N_BEADS = 1000
QUICK_N_BEADS = 200
#: The run ends when the pulse nears this many beads before the far end.
END_MARGIN = 10
#: The settings: the adaptive schemes' relative tolerance, the fixed-step ones' steps per
#: bead transit.
RTOL = 1e-8
PER_BEAD = 20
#: A run whose largest energy error exceeds this has status "inaccurate" (its row is kept).
ENERGY_TOL = 1e-3
#: Step budget of one run.
MAX_STEPS = 10_000_000
#: The fractions of the run at which the drift is sampled, and their columns.
FRACTIONS = tuple(k / 20 for k in range(1, 21))
DRIFT_COLUMNS = tuple(f"drift_{round(100 * f):02d}" for f in FRACTIONS)
#: The schemes, slowest first (so that a pool finishes them soonest).
METHODS = ("Radau", "BDF", "VODE", "LSODA", "RK45", "DOP853", "verlet", "pefrl", "blanes_moan")
KINDS = ("adaptive", "fixed-step")
COLUMNS = ("method", "kind", "setting", "rtol", "per_bead", "dt", "n_beads", "transit", "t_end",
           *DRIFT_COLUMNS, "energy_error", "steps", "wall_time", "status")
#: The columns of :func:`convergence_orders`, one row per scheme, case and step.
CONVERGENCE_COLUMNS = ("case", "method", "nominal", "observed", "low", "high", "within", "k",
                       "dt", "error", "fitted")
#: The unit convention of every row (docs/model.md §2).
CONVENTION = sim.DISSERTATION_SI.name


def chain_energy(chain: sim.Chain, state: sim.State) -> float:
    """The total energy of ``chain`` in ``state`` (docs/model.md §3), in the chain's units:
    kinetic plus contact energy (plus walls, minus the work of external forces)."""
    system = ChainODE(chain)
    return system.total_energy(system.pack(state.u, state.v))


def run_point(*, method, n_beads, rtol=None, per_bead=None) -> dict:
    """One scheme on the struck Hertz chain: its energy drift over the run; one row.

    Parameters
    ----------
    method : str
        One of :data:`sim.METHODS`.
    n_beads : int
        Chain length.
    rtol : float, optional
        An adaptive scheme's relative tolerance (default :data:`RTOL`).
    per_bead : float, optional
        A fixed-step scheme's steps per bead transit, ``dt = tau / per_bead`` (default
        :data:`PER_BEAD`).
    """
    if method not in sim.METHODS:
        raise ValueError(f"method must be one of {sorted(sim.METHODS)}; got {method!r}")
    fixed = method in sim.FIXED_STEP_METHODS
    if (rtol if fixed else per_bead) is not None:
        raise ValueError(f"{method} takes {'per_bead' if fixed else 'rtol'}, not "
                         f"{'rtol' if fixed else 'per_bead'}")
    conv = sim.DISSERTATION_SI
    n_beads = int(n_beads)
    if n_beads <= END_MARGIN + 10:
        raise ValueError(f"n_beads must exceed {END_MARGIN + 10}; got {n_beads}")
    chain, state = conv.scene("uniform", exponent=EXPONENT, n_beads=n_beads)
    transit = conv.transit(EXPONENT)
    t_end = (n_beads - END_MARGIN) * transit
    if fixed:
        per_bead = float(PER_BEAD if per_bead is None else per_bead)
        scheme = sim.FixedStep(method, transit / per_bead)
        setting = f"dt = transit / {per_bead:g}"
    else:
        scheme = sim.Adaptive(method, RTOL if rtol is None else float(rtol))
        setting = f"rtol = {scheme.rtol:g}"
    times = tuple(f * t_end for f in FRACTIONS[:-1])
    probe = sim.Probe(times=times)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sim.AccuracyWarning)
        run = sim.simulate(chain, state, t_end, method=scheme, observers=[probe], keep="none",
                           max_steps=MAX_STEPS, energy_tol=ENERGY_TOL, raise_on_failure=False)
    e0 = chain_energy(chain, state)
    states = [probe.snapshots.get(t) for t in times]
    states.append(None if run.status.failed else run.final_state)
    drifts = [np.nan if s is None else abs(chain_energy(chain, s) - e0) / e0 for s in states]
    return {"method": method, "kind": KINDS[fixed], "setting": setting,
            "rtol": np.nan if fixed else scheme.rtol, "per_bead": per_bead if fixed else np.nan,
            "dt": scheme.dt if fixed else np.nan, "n_beads": n_beads, "transit": transit,
            "t_end": t_end, **dict(zip(DRIFT_COLUMNS, drifts, strict=True)),
            "energy_error": abs(float(run.energy_error_max)), "steps": run.stats.n_steps,
            "wall_time": run.stats.wall_time, "status": run.status.value}


def default_grid(*, quick=False) -> list[dict]:
    """Every scheme of :data:`METHODS` at its setting, on the chain of its mode."""
    n_beads = QUICK_N_BEADS if quick else N_BEADS
    return [{"method": m, "n_beads": n_beads,
             **({"per_bead": PER_BEAD} if m in sim.FIXED_STEP_METHODS else {"rtol": RTOL})}
            for m in METHODS]


def worst_final_drift(table: pd.DataFrame) -> dict:
    """The largest final drift (``drift_100``) of each kind of scheme over the successful rows:
    ``{kind: (method, drift)}``, for the kinds that have one."""
    ok = successful(table, COLUMNS).dropna(subset=[DRIFT_COLUMNS[-1]])
    worst = {}
    for kind in KINDS:
        rows = ok[ok["kind"] == kind]
        if len(rows):
            row = rows.loc[rows[DRIFT_COLUMNS[-1]].idxmax()]
            worst[kind] = (row["method"], float(row[DRIFT_COLUMNS[-1]]))
    return worst


def convergence_orders(quick=False, executor=None) -> pd.DataFrame:
    """The observed orders of :mod:`studies.convergence`, as a tidy table.

    Returns
    -------
    pandas.DataFrame
        One row per scheme, case and step (:data:`CONVERGENCE_COLUMNS`): the case's row of
        :func:`studies.convergence.run` (``nominal``, ``observed`` order and its ``EXPECTED``
        band ``low``, ``high``, ``within``) with ``k`` the steps per run, ``dt = T / k`` the
        step (the case's units, masses and prefactors 1), ``error`` the final velocity error
        (units of the fastest initial speed) and ``fitted`` the power law of the observed
        order at that step (the least-squares line of ``log error`` against ``log k``).
    """
    table = convergence.run(quick=quick, executor=executor)
    rows = []
    for r in table.to_dict("records"):
        steps, errors = np.asarray(r["steps"], float), np.asarray(r["errors"], float)
        slope, intercept = np.polyfit(np.log(steps), np.log(errors), 1)
        t_end = convergence.build_case(r["case"]).t_end
        for k, error in zip(steps, errors, strict=True):
            rows.append({**{c: r[c] for c in CONVERGENCE_COLUMNS[:6]}, "within": bool(r["within"]),
                         "k": int(k), "dt": t_end / k, "error": float(error),
                         "fitted": float(np.exp(intercept + slope * np.log(k)))})
    return pd.DataFrame(rows, columns=list(CONVERGENCE_COLUMNS))


#: The columns of :func:`seed_spread`, one row per seed.
SPREAD_COLUMNS = ("n_mean", "eps", "seed", "gamma", "seeds", "gamma_mean", "ratio", "cv")


def seed_spread(disorder: pd.DataFrame) -> pd.DataFrame:
    """Each seed's decay rate against the mean over the seeds of its (ε, n̄) point.

    Parameters
    ----------
    disorder : pandas.DataFrame
        The disorder study's table (:mod:`studies.disorder`): its successful decay rows with
        a trusted fit (``fit_ok``) and a positive ``gamma`` count.

    Returns
    -------
    pandas.DataFrame
        One row per seed of the points with at least two seeds (:data:`SPREAD_COLUMNS`):
        ``gamma`` (per bead), ``seeds`` the point's count, ``gamma_mean`` their mean,
        ``ratio = gamma / gamma_mean`` and ``cv`` the point's coefficient of variation
        (sample standard deviation over the mean).
    """
    rows = disorder[(disorder["status"] == "success") & (disorder["fit_ok"] == True)  # noqa: E712
                    & (disorder["gamma"] > 0)]
    if "measure" in rows:
        rows = rows[rows["measure"] == "decay"]
    rows = rows[["n_mean", "eps", "seed", "gamma"]].astype({"gamma": float}).copy()
    groups = rows.groupby(["n_mean", "eps"])["gamma"]
    rows["seeds"] = groups.transform("size")
    rows["gamma_mean"] = groups.transform("mean")
    rows["ratio"] = rows["gamma"] / rows["gamma_mean"]
    rows["cv"] = groups.transform("std") / rows["gamma_mean"]
    rows = rows[rows["seeds"] >= 2].sort_values(["eps", "n_mean", "seed"])
    return rows.reset_index(drop=True)[list(SPREAD_COLUMNS)]


def summarize(table: pd.DataFrame) -> str:
    lines = ["relative energy drift |E(t) - E(0)| / E(0), struck Hertz chain:"]
    for r in table.to_dict("records"):
        drifts = [r.get(c, np.nan) for c in DRIFT_COLUMNS]
        lines.append(f"  {r['method']:<12} {r.get('setting', '')!s:<22} N = {r['n_beads']}: "
                     f"at t_end/4 {drifts[4]:.1e}, at t_end {drifts[-1]:.1e}, "
                     f"largest {r.get('energy_error', np.nan):.1e} ({r['status']})")
    for kind, (method, drift) in worst_final_drift(table).items():
        lines.append(f"worst final drift of the {kind} schemes: {drift:.1e} ({method})")
    return "\n".join(lines)


def claims(table: pd.DataFrame) -> pd.DataFrame:
    """The study answers no claim of :data:`studies.claims.CLAIMS`: an empty claims table."""
    del table
    return claims_frame([])


#: The study's contract (:class:`studies.study.Study`).
STUDY = Study("validation", run_point, COLUMNS, CONVENTION, default_grid, summarize, claims)
#: The study's table: one row per scheme (:meth:`studies.study.Study.run`).
run = STUDY.run
