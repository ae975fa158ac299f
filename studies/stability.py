"""Stability study: where each integrator fails, and whether it says so.

What it maps
------------
Every method of :data:`sim.METHODS` runs over a range of settings on a set of hard cases, and
each run (one *cell*) is sorted into one of three outcomes:

- ``ok``: the run finished with a relative energy error (worst over the run) within the bound
  (default :data:`ENERGY_BOUND` = 1e-4);
- ``inaccurate``: it finished, but its energy error exceeds the bound;
- ``failed``: the state became non-finite, a step failed, the step budget ran out
  (:data:`MAX_STEPS` accepted steps), or :func:`sim.simulate` raised.

The settings are the tolerance of the adaptive schemes (``rtol`` from 1e-2 to 1e-10; ``atol``
is the engine's default ``rtol / 1000`` in scaled units) and the step of the fixed-step ones,
``dt = f t_c`` with ``f`` from 0.01 to 3, where ``t_c`` is the case's contact time scale (below).

The cases are short chains in dimensionless units (``m = a = 1`` on the striker's side, bead 0
struck at unit speed, every other bead at rest and touching), integrated to
``t_end = 2.5 N`` time units (a Hertz pulse moves about 1.3 beads per unit time, so this is about
three traversals of the chain; the faster media of the precompressed chain and n = 1.5 see more):

- ``hertz``: n = 2.5, the control case;
- ``n2.05``: n close to 2, whose waves are very long (a wavelength of about 38 beads);
- ``n1.5``: n < 2, a force whose stiffness is infinite at first contact;
- ``n5``: a stiff exponent with narrow waves;
- ``precomp``: n = 2.5 precompressed by an end force ``F0 = 100`` (static overlaps of about
  11.7, so the striker launches nearly linear sound waves);
- ``mass1/8``, ``mass8``, ``mass1000``: n = 2.5 with beads ``N/2 + 1 ..`` lighter by 8,
  heavier by 8, or 1000 times heavier (a wall), :meth:`sim.Chain.mass_interface`.

The contact time scale ``t_c`` is the duration of a two-body collision at the striker speed,
``t_c = (2 delta_m / v) sqrt(pi) Gamma(1 + 1/n) / Gamma(1/2 + 1/n)`` with
``delta_m = (mu v**2 / (2 a))**(1/n)`` and ``mu`` the reduced mass of the lightest pair of
touching beads (two light beads in ``mass1/8``); for the precompressed chain it is the
half-period ``pi sqrt(mu / k)`` of two beads on the linearised contact,
``k = n (n - 1) a Delta**(n - 2)``, which there sets the step a fixed-step scheme can take.

Every cell also records ``velocity_error``, ``max_i |v_i(t_end) - v_ref,i| / v0`` against a
tight reference of the same case (DOP853, rtol 1e-12), which the outcome does not use: it tells
how wrong an ``ok`` run's final state still is, and lets a wrong answer that conserves energy
stand out. The energy error the outcome uses is the larger of the engine's figure
(``Run.energy_error_max``) and this study's own evaluation of the final state's energy.

How to read the map
-------------------
``stability_map.png`` has one row per method and setting (adaptive schemes from the loosest
``rtol`` down, then the fixed-step schemes from the finest step up) and one column per case;
green is ok, amber inaccurate, red failed. Each cell is labelled with its energy error (ok and
inaccurate) or with what failed. Reading down a column shows the setting at which a method
becomes trustworthy on that case; reading across a row shows which cases break a setting that
works on the control. The printed table is the same map in text (``ok`` / ``inacc`` / ``FAIL``).

The study's guarantee is that a run is never silently wrong: every failed cell was reported
by the run's status (a failed :class:`sim.Status`, whose message names a remedy) or by an
exception, every inaccurate one by ``Status.INACCURATE``, and only ``Status.SUCCESS`` runs are
ok. The ``consistent`` column checks that per cell, and the report lists any cell where the
status and the evidence disagree.

``--quick`` runs shorter chains (N = 16) on three settings per method, in about half a minute.
The default map (N = 30, five tolerances and six steps) takes about two minutes on a small
machine, most of it in Radau and BDF at tight tolerances. Wall times are measured per run and
vary from machine to machine; steps are exact counts.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import time
import warnings

import numpy as np
import pandas as pd
from scipy.special import gamma

import sim
from studies.sweep import progress

#: The cases, in the order they are reported.
CASES = ("hertz", "n2.05", "n1.5", "n5", "precomp", "mass1/8", "mass8", "mass1000")
DESCRIPTIONS = {
    "hertz": "Hertz chain, n = 2.5 (control)",
    "n2.05": "n = 2.05, close to a linear one-sided spring",
    "n1.5": "n = 1.5, infinite stiffness at first contact",
    "n5": "n = 5, stiff and narrow waves",
    "precomp": "n = 2.5 precompressed by F0 = 100: nearly linear sound",
    "mass1/8": "n = 2.5, beads N/2+1.. 8 times lighter",
    "mass8": "n = 2.5, beads N/2+1.. 8 times heavier",
    "mass1000": "n = 2.5, beads N/2+1.. 1000 times heavier (a wall)",
}
#: Chain length of every case in the default map and in ``--quick`` mode.
N_BEADS = 30
QUICK_N_BEADS = 16
#: Integration time per bead: ``t_end = T_PER_BEAD * N`` (about three Hertz traversals).
T_PER_BEAD = 2.5
#: The end force of the precompressed case.
PRECOMPRESSION_FORCE = 100.0
#: Striker speed (dimensionless units).
V0 = 1.0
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
SHORT = {"ok": "ok", "inaccurate": "inacc", "failed": "FAIL"}
#: ``status`` of a cell in which :func:`sim.simulate` raised.
EXCEPTION = "exception"

#: The columns of the study's table, one row per cell.
COLUMNS = ("case", "N", "method", "rtol", "dt", "dt_over_tc", "t_c", "t_end", "status", "outcome",
           "consistent", "energy_error", "velocity_error", "steps", "wall_time", "exception",
           "message")

_POINT_KEYS = {"case", "method", "rtol", "dt", "dt_over_tc", "n_beads"}


# --------------------------------------------------------------------------- cases
def contact_time(mu, v, n, a=1.0) -> float:
    """Duration of a two-body collision of reduced mass ``mu`` at relative speed ``v``.

    Parameters
    ----------
    mu : float
        Reduced mass ``m1 m2 / (m1 + m2)``.
    v : float
        Relative speed before the collision.
    n, a : float
        Exponent and prefactor of the contact potential ``a delta**n``.

    Returns
    -------
    float
        ``(2 delta_m / v) sqrt(pi) Gamma(1 + 1/n) / Gamma(1/2 + 1/n)`` with
        ``delta_m = (mu v**2 / (2 a))**(1/n)``.

    Examples
    --------
    >>> round(contact_time(0.5, 1.0, 2.0), 12) == round(math.pi * math.sqrt(0.5 / 2.0), 12)
    True
    """
    delta_m = (mu * v**2 / (2.0 * a)) ** (1.0 / n)
    return float(2.0 * delta_m / v * np.sqrt(np.pi) * gamma(1.0 + 1.0 / n) / gamma(0.5 + 1.0 / n))


@dataclasses.dataclass(frozen=True)
class Case:
    """One hard case: chain, initial state, integration time and contact time scale."""

    name: str
    description: str
    chain: sim.Chain
    state: sim.State
    t_end: float
    t_c: float

    @property
    def n_beads(self) -> int:
        return self.chain.n_beads


@functools.lru_cache(maxsize=64)
def build_case(name: str, n_beads: int = N_BEADS) -> Case:
    """The case ``name`` (one of :data:`CASES`) on a chain of ``n_beads`` beads.

    Parameters
    ----------
    name : str
        One of :data:`CASES`.
    n_beads : int
        Chain length (at least 4); the mass interfaces sit at bead ``n_beads // 2``.

    Returns
    -------
    Case
    """
    if name not in CASES:
        raise ValueError(f"case must be one of {CASES}; got {name!r}")
    if isinstance(n_beads, bool) or not isinstance(n_beads, int | np.integer) or n_beads < 4:
        raise ValueError(f"n_beads must be an integer >= 4; got {n_beads!r}")
    n_beads = int(n_beads)
    exponent = {"n2.05": 2.05, "n1.5": 1.5, "n5": 5.0}.get(name, 2.5)
    ratio = {"mass1/8": 1.0 / 8.0, "mass8": 8.0, "mass1000": 1000.0}.get(name)
    if ratio is not None:
        chain = sim.Chain.mass_interface(exponent, ratio, n_beads // 2, n_beads)
        light = min(1.0, ratio)
        t_c = contact_time(light / 2.0, V0, exponent)
    else:
        chain = sim.Chain.uniform(n_beads, exponent)
        t_c = contact_time(0.5, V0, exponent)
    if name == "precomp":
        chain = chain.precompressed(PRECOMPRESSION_FORCE)
        delta = float(chain.precompression[0])
        stiffness = exponent * (exponent - 1.0) * delta ** (exponent - 2.0)
        t_c = float(np.pi * np.sqrt(0.5 / stiffness))
    return Case(name, DESCRIPTIONS[name], chain, sim.striker(chain, V0), T_PER_BEAD * n_beads, t_c)


def energy(chain: sim.Chain, state: sim.State) -> float:
    """Total energy of a state: kinetic + contact potential - work of the external forces.

    Computed here, independently of the engine's own bookkeeping (chains without walls).

    Parameters
    ----------
    chain : sim.Chain
    state : sim.State

    Returns
    -------
    float
    """
    u, v = np.asarray(state.u, float), np.asarray(state.v, float)
    overlap = np.maximum(chain.precompression + u[:-1] - u[1:], 0.0)
    with np.errstate(all="ignore"):
        return float(0.5 * np.sum(chain.masses * v**2)
                     + np.sum(chain.prefactors * overlap**chain.exponents)
                     - np.sum(chain.external_force * u))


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


def _run_params(params: dict) -> dict:
    """``run_point(**params)``, a module-level function for process pools."""
    return run_point(**params)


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
    cases = CASES if cases is None else tuple(cases)
    methods = tuple(sim.METHODS) if methods is None else tuple(methods)
    for c in cases:
        if c not in CASES:
            raise ValueError(f"cases must be among {CASES}; got {c!r}")
    for m in methods:
        if m not in sim.METHODS:
            raise ValueError(f"methods must be among {sorted(sim.METHODS)}; got {m!r}")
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
    if executor is not None:
        rows = list(progress(executor.map(_run_params, params), len(params), "stability"))
    else:
        rows = [_run_params(p) for p in progress(params, len(params), "stability")]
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


# --------------------------------------------------------------------------- reporting
def setting_label(row) -> str:
    """``rtol 1e-06`` or ``dt 0.3 t_c`` (or ``dt 0.05`` for a step given in time units)."""
    rtol = row["rtol"]
    if rtol is not None and not (isinstance(rtol, float) and math.isnan(rtol)):
        return f"rtol {float(rtol):.0e}"
    f = row["dt_over_tc"]
    if f is not None and not (isinstance(f, float) and math.isnan(f)):
        return f"dt {float(f):g} t_c"
    return f"dt {float(row['dt']):.3g}"


def _rows_and_cases(table: pd.DataFrame):
    """Row keys ``(method, setting label)`` in reading order, and the cases present."""
    order = {m: k for k, m in enumerate(sim.METHODS)}
    keyed = table.assign(
        _m=table["method"].map(order),
        # loosest tolerance first; finest step first
        _s=np.where(table["rtol"].notna(), -np.log10(table["rtol"].astype(float).fillna(1.0)),
                    table["dt_over_tc"].astype(float).fillna(table["dt"].astype(float))),
        _label=[setting_label(r) for _, r in table.iterrows()])
    keyed = keyed.sort_values(["_m", "_s"], kind="stable")
    rows = list(dict.fromkeys(zip(keyed["method"], keyed["_label"], strict=True)))
    cases = [c for c in CASES if c in set(table["case"])]
    return keyed, rows, cases


def outcome_matrix(table: pd.DataFrame):
    """The map as a matrix: outcome of every (method, setting) row and case column.

    Parameters
    ----------
    table : pandas.DataFrame
        The study's table (from :func:`run`).

    Returns
    -------
    rows : list of (str, str)
        ``(method, setting label)`` per row, adaptive schemes loosest first, fixed-step
        schemes finest step first.
    cases : list of str
        The cases, in :data:`CASES` order.
    cells : list of list of pandas.Series or None
        The table row of each cell (None where the grid has no such cell).
    """
    keyed, rows, cases = _rows_and_cases(table)
    index = {(r["method"], r["_label"], r["case"]): r for _, r in keyed.iterrows()}
    cells = [[index.get((m, s, c)) for c in cases] for m, s in rows]
    return rows, cases, cells


def format_map(table: pd.DataFrame) -> str:
    """The printed map: one line per method and setting, one column per case."""
    rows, cases, cells = outcome_matrix(table)
    bound = table.attrs.get("energy_bound", ENERGY_BOUND)
    width = max(7, *(len(c) for c in cases))
    mwidth = max(len(m) for m, _ in rows) if rows else 6
    swidth = max(len(s) for _, s in rows) if rows else 7
    lines = [f"{'method':<{mwidth}}  {'setting':<{swidth}}  "
             + " ".join(f"{c:>{width}}" for c in cases)]
    previous = None
    for (method, setting), line in zip(rows, cells, strict=True):
        name = method if method != previous else ""
        previous = method
        lines.append(f"{name:<{mwidth}}  {setting:<{swidth}}  " + " ".join(
            f"{(SHORT[cell['outcome']] if cell is not None else '-'):>{width}}" for cell in line))
    counts = table["outcome"].value_counts()
    lines.append(f"ok: energy error <= {bound:.0e}; inacc: finished, energy error above it; FAIL: "
                 f"blow-up, non-finite state, step failure, step budget or exception.  "
                 + ", ".join(f"{SHORT[o]} {int(counts.get(o, 0))}" for o in OUTCOMES))
    return "\n".join(lines)


def format_cases(table: pd.DataFrame) -> str:
    """One line per case: description, chain length, t_end, t_c and its reference."""
    lines = []
    for name, info in table.attrs.get("cases", {}).items():
        ref = info["reference"]
        lines.append(f"  {name:<9} {info['description']}; N = {info['N']}, t_end = "
                     f"{info['t_end']:g}, t_c = {info['t_c']:.3g}; reference {ref['method']} rtol "
                     f"{ref['rtol']:.0e}: energy error {ref['energy_error']:.1e}")
    return "\n".join(lines)


def inconsistent(table: pd.DataFrame) -> pd.DataFrame:
    """The cells whose status disagrees with their outcome; empty when the guarantee holds.

    Such a cell is a run that was silently wrong (status "success" with an out-of-bound or
    non-finite result), or a failure reported without a remedy.

    Parameters
    ----------
    table : pandas.DataFrame
        The study's table (from :func:`run`).

    Returns
    -------
    pandas.DataFrame
    """
    return table[~table["consistent"].astype(bool)]


def format_findings(table: pd.DataFrame) -> str:
    """The guarantee check and the worst final-state error of an ok run."""
    lines = []
    bad = inconsistent(table)
    if bad.empty:
        lines.append("every failed cell was reported by a failed status with a remedy or by an "
                     "exception, every inaccurate one by status 'inaccurate': no silent wrong "
                     "answers")
    else:
        lines.append(f"{len(bad)} cell(s) where the status disagrees with the evidence:")
        for _, r in bad.iterrows():
            lines.append(f"  {r['case']} {r['method']} {setting_label(r)}: status {r['status']}, "
                         f"outcome {r['outcome']}, energy error {r['energy_error']:.2e}, "
                         f"message {r['message']!r}")
    ok = table[table["outcome"] == "ok"]
    if not ok.empty and ok["velocity_error"].notna().any():
        worst = ok.loc[ok["velocity_error"].idxmax()]
        lines.append(f"largest final-velocity error of an ok cell, max|v - v_ref| / v0 = "
                     f"{worst['velocity_error']:.1e} ({worst['case']}, {worst['method']} "
                     f"{setting_label(worst)}, energy error {worst['energy_error']:.1e})")
    blown = table[table["status"] == sim.Status.UNSTABLE.value]
    if not blown.empty:
        lines.append(f"{len(blown)} cell(s) blew up (energy error above 1, i.e. more than the "
                     f"energy put in; the run stopped there with status 'unstable'): "
                     + ", ".join(f"{r['case']} {r['method']} {setting_label(r)}"
                                 for _, r in blown.iterrows()))
    exceptions = table[table["status"] == EXCEPTION]
    for _, r in exceptions.iterrows():
        lines.append(f"exception: {r['case']} {r['method']} {setting_label(r)}: {r['message']}")
    return "\n".join(lines)


COLOURS = {"ok": "#2e9e44", "inaccurate": "#f0a30a", "failed": "#d62728"}
_FAILURE_LABELS = {"step_failed": "step failed", "non_finite": "non-finite",
                   "max_steps": "max steps", "interrupted": "interrupted",
                   "unstable": "blew up", EXCEPTION: "exception"}


def cell_text(cell) -> str:
    if cell["outcome"] == "failed":
        return _FAILURE_LABELS.get(cell["status"], cell["status"]).replace("_", " ")
    e = cell["energy_error"]
    if not math.isfinite(e):
        return "inf"
    return f"{e:.0e}" if e >= 1e-99 else "0"


