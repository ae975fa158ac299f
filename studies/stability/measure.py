"""The stability study's measurement: every method at every setting on every case, each
cell's outcome (ok, inaccurate, failed) and whether its run said so."""

from __future__ import annotations

import functools
import math
import time
import warnings

import numpy as np
import pandas as pd

import sim
from studies.stability.cases import CASES, N_BEADS, QUICK_N_BEADS, V0, Case, build_case, energy
from studies.sweep import map_points, subset

#: Energy error above which a finished run is "inaccurate".
ENERGY_BOUND = 1e-4
#: Accepted steps before a run stops with ``Status.MAX_STEPS`` (a failure).
MAX_STEPS = 200_000
#: The reference every cell's final velocities are compared with.
REFERENCE = {"method": "DOP853", "rtol": 1e-12}
#: Tolerances of the adaptive schemes and steps (in units of ``t_c``) of the fixed-step ones.
RTOLS = (1e-2, 1e-4, 1e-6, 1e-8, 1e-10)
DT_OVER_TC = (0.01, 0.03, 0.1, 0.3, 1.0, 3.0)
QUICK_RTOLS = (1e-2, 1e-5, 1e-7)
QUICK_DT_OVER_TC = (0.03, 0.3, 3.0)
#: The outcomes of a cell, best first, and their short forms in the printed table.
OUTCOMES = ("ok", "inaccurate", "failed")
#: ``status`` of a cell in which :func:`sim.simulate` raised.
EXCEPTION = "exception"
#: The columns of the study's table, one row per cell.
COLUMNS = ("case", "N", "method", "rtol", "dt", "dt_over_tc", "t_c", "t_end", "status", "outcome",
           "consistent", "energy_error", "velocity_error", "steps", "wall_time", "exception",
           "message")
_POINT_KEYS = {"case", "method", "rtol", "dt", "dt_over_tc", "n_beads"}


# --------------------------------------------------------------------------- one cell
def _quiet_simulate(case: Case, method, rtol, dt, energy_bound, max_steps):
    scheme = (sim.FixedStep(method, dt) if method in sim.FIXED_STEP_METHODS
              else sim.Adaptive(method, rtol))
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        # the map is of where methods fail: the warnings that foretell it are its subject
        for quiet in (sim.AccuracyWarning, sim.StepSizeWarning, sim.BudgetWarning, RuntimeWarning):
            warnings.simplefilter("ignore", quiet)
        return sim.simulate(case.chain, case.state, case.t_end, method=scheme, keep="none",
                            max_steps=max_steps, energy_tol=energy_bound,
                            raise_on_failure=False)


@functools.lru_cache(maxsize=64)
def reference(name: str, n_beads: int = N_BEADS) -> dict:
    """The tight reference run of a case (:data:`REFERENCE`), computed once per process.

    Returns
    -------
    dict
        ``v`` (final velocities, read-only), ``energy_error``, ``steps``, ``wall_time``.

    Raises
    ------
    RuntimeError
        If the reference does not succeed within the bound of the study.
    """
    case = build_case(name, n_beads)
    run = _quiet_simulate(case, REFERENCE["method"], REFERENCE["rtol"], None, ENERGY_BOUND,
                          10 * MAX_STEPS)
    if run.status is not sim.Status.SUCCESS:
        raise RuntimeError(f"the reference run of case {name!r} did not succeed: {run.message}")
    v = run.final_state.v.copy()
    v.flags.writeable = False
    return {**REFERENCE, "v": v, "energy_error": float(run.energy_error_max),
            "steps": run.stats.n_steps, "wall_time": run.stats.wall_time}


def classify(status, energy_error, finite=True, bound=ENERGY_BOUND) -> str:
    """The outcome of a cell from the evidence: "ok", "inaccurate" or "failed".

    Parameters
    ----------
    status : sim.Status or str
        The run's status, or :data:`EXCEPTION` when :func:`sim.simulate` raised.
    energy_error : float
        Worst relative energy error of the run (NaN if unknown).
    finite : bool
        Whether the final state (displacements and velocities) is finite.
    bound : float
        The energy error above which a finished run is inaccurate.

    Returns
    -------
    str
        "failed" if the run raised, reported a failed status or ended in a non-finite state;
        else "inaccurate" if it reported ``Status.INACCURATE`` or its energy error exceeds
        ``bound`` (or is NaN or infinite: a finite state whose energy overflows); else "ok".

    Examples
    --------
    >>> classify(sim.Status.SUCCESS, 1e-6), classify("inaccurate", 1e-3)
    ('ok', 'inaccurate')
    >>> classify(sim.Status.NON_FINITE, math.nan), classify("exception", math.nan)
    ('failed', 'failed')
    """
    if status == EXCEPTION:
        return "failed"
    status = sim.Status(status)
    if status.failed or not finite:
        return "failed"
    if status is sim.Status.INACCURATE or not abs(energy_error) <= bound:
        return "inaccurate"
    return "ok"


def consistent(status, outcome, message) -> bool:
    """Whether a run's report agrees with its outcome (the study's guarantee, per cell).

    A failed cell must come from an exception with a message, or from a failed
    :class:`sim.Status` whose message contains that status's remedy; an inaccurate cell from
    ``Status.INACCURATE``; an ok cell from ``Status.SUCCESS``.

    Parameters
    ----------
    status : sim.Status or str
    outcome : str
        One of :data:`OUTCOMES`.
    message : str

    Returns
    -------
    bool
    """
    if status == EXCEPTION:
        return outcome == "failed" and bool(message)
    status = sim.Status(status)
    if outcome == "failed":
        return status.failed and bool(message) and status.remedy in message
    if outcome == "inaccurate":
        return status is sim.Status.INACCURATE and status.remedy in message
    return status is sim.Status.SUCCESS


def _check_point(point: dict) -> dict:
    """Validate one grid point; returns a copy with ``rtol``, ``dt``, ``dt_over_tc``, ``n_beads``."""
    unknown = set(point) - _POINT_KEYS
    if unknown:
        raise ValueError(f"unknown grid keys {sorted(unknown)}; a point has {sorted(_POINT_KEYS)}")
    p = {"rtol": None, "dt": None, "dt_over_tc": None, "n_beads": None, **point}
    if p.get("case") not in CASES:
        raise ValueError(f"case must be one of {CASES}; got {p.get('case')!r}")
    method = p.get("method")
    if method not in sim.METHODS:
        raise ValueError(f"method must be one of {sorted(sim.METHODS)}; got {method!r}")
    if method in sim.FIXED_STEP_METHODS:
        if p["rtol"] is not None or (p["dt"] is None) == (p["dt_over_tc"] is None):
            raise ValueError(f"the fixed-step method {method!r} takes exactly one of dt or "
                             f"dt_over_tc (the step in units of the contact time), and no rtol; "
                             f"got {point}")
    elif p["rtol"] is None or p["dt"] is not None or p["dt_over_tc"] is not None:
        raise ValueError(f"the adaptive method {method!r} takes rtol (and no dt or dt_over_tc); "
                         f"got {point}")
    return p


def run_point(*, case, method, rtol=None, dt=None, dt_over_tc=None, n_beads=None, quick=False,
              energy_bound=ENERGY_BOUND, max_steps=MAX_STEPS, ref=None) -> dict:
    """Run one method at one setting on one case and classify it; one table row.

    Parameters
    ----------
    case : str
        One of :data:`CASES`.
    method : str
        One of :data:`sim.METHODS`.
    rtol : float, optional
        Relative tolerance (adaptive schemes; ``atol`` is the engine's default).
    dt : float, optional
        Step (fixed-step schemes, the chain's time units), or instead
    dt_over_tc : float, optional
        The step in units of the case's contact time scale: ``dt = dt_over_tc * t_c``.
    n_beads : int, optional
        Chain length; default :data:`QUICK_N_BEADS` if ``quick``, else :data:`N_BEADS`.
    quick : bool
        Take the quick mode's chain length when ``n_beads`` is not given.
    energy_bound : float
        Energy error above which a finished run is inaccurate (passed to :func:`sim.simulate`
        as ``energy_tol``).
    max_steps : int
        Step budget of the run.
    ref : dict, optional
        The case's reference (:func:`reference`, computed once per process by default).

    Returns
    -------
    dict
        One row with the keys :data:`COLUMNS`. A cell in which :func:`sim.simulate` raised has
        status :data:`EXCEPTION`, the exception's type in ``exception`` and ``"Type: text"``
        as its message; its energy and velocity errors, steps and wall time are NaN unless the
        exception carried a run (:class:`sim.SimulationError`).
    """
    p = _check_point({"case": case, "method": method, "rtol": rtol, "dt": dt,
                      "dt_over_tc": dt_over_tc, "n_beads": n_beads})
    n = p["n_beads"] if p["n_beads"] is not None else (QUICK_N_BEADS if quick else N_BEADS)
    setup = build_case(case, n)
    if p["dt_over_tc"] is not None:
        dt = float(p["dt_over_tc"]) * setup.t_c
    elif dt is not None:
        dt_over_tc = float(dt) / setup.t_c
    row = {"case": case, "N": setup.n_beads, "method": method, "rtol": rtol, "dt": dt,
           "dt_over_tc": dt_over_tc, "t_c": setup.t_c, "t_end": setup.t_end,
           "energy_error": math.nan, "velocity_error": math.nan, "steps": math.nan,
           "wall_time": math.nan, "exception": ""}
    started = time.perf_counter()
    result, status = None, None
    try:
        result = _quiet_simulate(setup, method, rtol, dt, energy_bound, max_steps)
        status, message = result.status, result.message
    except sim.SimulationError as err:
        result = err.run
        status, message = result.status, str(err) or result.message
    except Exception as err:  # any failure of one cell is a result of the study
        status, message = EXCEPTION, f"{type(err).__name__}: {err}"
        row["exception"] = type(err).__name__
        row["wall_time"] = time.perf_counter() - started
    finite = True
    if result is not None:
        try:
            final = result.final_state
        except ValueError:   # a state that overflowed is no State: the run left the finite
            final = None
        with np.errstate(all="ignore"):
            e0 = energy(setup.chain, setup.state)
            rest = sim.State(np.zeros(setup.n_beads), np.zeros(setup.n_beads))
            e_in = abs(e0 - energy(setup.chain, rest)) or 1.0
            own = math.inf if final is None else abs(energy(setup.chain, final) - e0) / e_in
        finite = final is not None and bool(np.all(np.isfinite(final.u))
                                            and np.all(np.isfinite(final.v)))
        worst = abs(float(result.energy_error_max))
        # a state so large that its energy overflows counts as an infinite energy error
        error = max(worst, own) if not (math.isnan(own) or math.isnan(worst)) else math.inf
        ref = ref if ref is not None else reference(case, setup.n_beads)
        reached = result.t_end >= setup.t_end * (1 - 1e-12) and not result.status.failed
        with np.errstate(all="ignore"):
            velocity_error = (math.inf if final is None
                              else float(np.max(np.abs(final.v - ref["v"])) / V0))
        row.update(energy_error=error, steps=result.stats.n_steps,
                   wall_time=result.stats.wall_time,
                   velocity_error=velocity_error if finite and reached else math.nan)
    outcome = classify(status, row["energy_error"], finite, energy_bound)
    row.update(status=status if status == EXCEPTION else status.value, outcome=outcome,
               consistent=consistent(status, outcome, message), message=message)
    return {k: row[k] for k in COLUMNS}


# --------------------------------------------------------------------------- the study
def default_grid(*, quick=False, cases=None, methods=None, n_beads=None) -> list[dict]:
    """The study's cells: every method at every setting on every case.

    Parameters
    ----------
    quick : bool
        The smaller grid (:data:`QUICK_RTOLS`, :data:`QUICK_DT_OVER_TC`) and chain length.
    cases, methods : sequence of str, optional
        Subsets of :data:`CASES` and :data:`sim.METHODS` (default: all).
    n_beads : int, optional
        Chain length of every case instead of :data:`N_BEADS` / :data:`QUICK_N_BEADS`.

    Returns
    -------
    list of dict
        Points for :func:`run`, case by case, methods in :data:`sim.METHODS` order.
    """
    cases, methods = subset("cases", cases, CASES), subset("methods", methods, sim.METHODS)
    rtols, steps = (QUICK_RTOLS, QUICK_DT_OVER_TC) if quick else (RTOLS, DT_OVER_TC)
    n = n_beads if n_beads is not None else (QUICK_N_BEADS if quick else N_BEADS)
    grid = []
    for c in cases:
        for m in methods:
            if m in sim.FIXED_STEP_METHODS:
                grid += [{"case": c, "n_beads": n, "method": m, "dt_over_tc": f} for f in steps]
            else:
                grid += [{"case": c, "n_beads": n, "method": m, "rtol": r} for r in rtols]
    return grid


def run(grid=None, *, quick=False, executor=None, cache_dir=None, energy_bound=ENERGY_BOUND,
        max_steps=MAX_STEPS) -> pd.DataFrame:
    """Run the study's grid and return its tidy table.

    Parameters
    ----------
    grid : sequence of dict, optional
        Points ``{"case", "method", "rtol" | "dt" | "dt_over_tc", "n_beads" (optional)}``;
        default :func:`default_grid`.
    quick : bool
        The quick grid, and the quick chain length for points without ``n_beads``.
    executor : concurrent.futures.Executor, optional
        Runs the cells with ``executor.map``. The references are computed first, here, and
        handed to the workers. Outcomes do not depend on it; wall times do (workers share
        the CPU).
    cache_dir : path, optional
        Accepted for the common study interface and ignored: this study recomputes every
        cell (each takes a fraction of a second to a few seconds).
    energy_bound : float
        Energy error above which a finished run is inaccurate.
    max_steps : int
        Step budget of every run.

    Returns
    -------
    pandas.DataFrame
        One row per grid point, columns :data:`COLUMNS`; ``table.attrs["cases"]`` maps each
        case to its description, ``N``, ``t_end``, ``t_c`` and reference (method, rtol, energy
        error, steps), and ``table.attrs["energy_bound"]``, ``["max_steps"]`` hold the limits.
    """
    del cache_dir
    points = default_grid(quick=quick) if grid is None else list(grid)
    params = []
    refs = {}
    for point in points:
        p = _check_point(point)
        if p["n_beads"] is None:
            p["n_beads"] = QUICK_N_BEADS if quick else N_BEADS
        key = (p["case"], p["n_beads"])
        if key not in refs:
            refs[key] = reference(*key)
        params.append({**p, "energy_bound": energy_bound, "max_steps": max_steps,
                       "ref": refs[key]})
    rows = map_points(run_point, params, "stability", executor)
    table = pd.DataFrame(rows, columns=list(COLUMNS))
    table.attrs["cases"] = {}
    for (name, n), ref in refs.items():
        c = build_case(name, n)
        table.attrs["cases"][name] = {
            "description": c.description, "N": c.n_beads, "t_end": c.t_end, "t_c": c.t_c,
            "reference": {k: ref[k] for k in ("method", "rtol", "energy_error", "steps")}}
    table.attrs["energy_bound"] = energy_bound
    table.attrs["max_steps"] = max_steps
    return table
