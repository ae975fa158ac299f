"""The work-precision study's measurement: the reference and the baseline of each scene, and
every method's run against them (its wall time and its three errors)."""

from __future__ import annotations

import dataclasses
import math
import statistics
import warnings

import numpy as np
import pandas as pd
import scipy.optimize

import sim
from studies import dissertation_solver
from studies.sweep import map_points, subset
from studies.work_precision.scenes import N_BEADS, QUICK_N_BEADS, SCENES, Setup, build_scene

#: The reference of every scene.
REFERENCE = {"method": "DOP853", "rtol": 1e-12}
#: A second reference, ten times looser: its distance from the first is the reference's own
#: resolution of each error. An error the baseline makes within :data:`RESOLVED` times that
#: floor is not resolved by the reference (a chaotic field, not an inaccurate method), and is
#: reported but not held to the baseline's.
CHECK = {"method": "DOP853", "rtol": 1e-11}
RESOLVED = 3.0
#: The baseline of the speedups: the dissertation's own solver (:mod:`studies.dissertation_solver`:
#: ``scipy.integrate.ode``, VODE-Adams at rtol 1e-10, its output sampled at
#: :data:`BASELINE_SAMPLES` times); VODE through the engine is one more method row.
BASELINE = {"method": "dissertation", "rtol": dissertation_solver.RTOL}
BASELINE_SAMPLES = 2000
#: The errors a run must hold to the baseline's, each no worse, for its speedup to count.
ERRORS = ("energy_error", "arrival_error", "velocity_error")
#: Beads behind the stop bead over which ``velocity_error`` is taken (module docstring).
LEAD = 30
#: The arrival level, as a fraction of the chain's peak speed when the reference's pulse
#: reaches the stop bead (module docstring).
ARRIVAL_FRACTION = 0.25
#: Every run integrates to ``(1 + MARGIN) t_ref``, so that a slightly late pulse still arrives.
MARGIN = 0.02
#: A run whose energy error exceeds this has status "inaccurate" (its row is kept).
ENERGY_TOL = 1e-3
#: Step budget of one run (a 1000-bead disordered chain needs over a million VODE steps).
MAX_STEPS = 10_000_000
#: Tolerances of the adaptive schemes, chosen (by measurement) to span energy errors from about
#: 1e-4 to 1e-10 where the scheme gets there at a bearable cost.
RTOLS = {
    "DOP853": (1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11),
    "RK45": (1e-5, 1e-6, 1e-7, 1e-8, 1e-9),
    "LSODA": (1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10),
    "VODE": (1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11),
    "BDF": (1e-5, 1e-6, 1e-7, 1e-8, 1e-9),
    "Radau": (1e-4, 1e-5, 1e-6),
}
#: Steps per bead transit of the fixed-step schemes (``dt = tau / per_bead``).
PER_BEAD = {
    "verlet": (10, 20, 50, 100, 200),
    "pefrl": (5, 10, 20, 50, 100, 200),
    "blanes_moan": (2, 5, 10, 14, 20, 50, 100, 200),
}
#: The smaller grid of ``--quick`` (the baseline's tolerance is always measured besides).
QUICK_RTOLS = {"DOP853": (1e-7, 1e-9, 1e-10), "RK45": (1e-6,), "LSODA": (1e-6,), "VODE": (1e-6,),
               "BDF": (1e-5,), "Radau": (1e-4,)}
QUICK_PER_BEAD = {"verlet": (20, 100), "pefrl": (10, 40), "blanes_moan": (10, 30, 60)}
#: Sub-steps of the refined fixed-step runs: a step in which a contact opens or closes faster
#: than :data:`sim.compiled.HARD_CROSSING` is retaken in that many sub-steps.
REFINED_SUBSTEPS = 4
#: Steps per bead transit of the refined runs (``contact_substeps = REFINED_SUBSTEPS``). The
#: disordered chain is where they pay: its energy error comes from the contacts that close and
#: open behind the pulse, not from the travelling pulse.
REFINED_PER_BEAD = {"verlet": (20, 50, 100), "pefrl": (10, 20, 50),
                    "blanes_moan": (10, 20, 25, 30, 40, 50)}
QUICK_REFINED_PER_BEAD = {"verlet": (20,), "pefrl": (10,), "blanes_moan": (10, 30, 60)}
#: Steps per bead transit (of the first collision, which the step follows from there) of the
#: paced refined runs (``pace=True``, :func:`sim.simulate`).
PACED_PER_BEAD = {"blanes_moan": (20, 40, 60, 80)}
QUICK_PACED_PER_BEAD = {"blanes_moan": (30,)}
#: The columns of the study's table, one row per run.
COLUMNS = ("scene", "N", "method", "rtol", "dt", "per_bead", "contact_substeps", "pace", "status",
           "wall_time", "steps", "fev",
           "energy_error", "arrival_error", "velocity_error", "trail_velocity_error", "speedup",
           "baseline", "t_arrival",
           "repeats", "window")
_POINT_KEYS = {"scene", "method", "rtol", "dt", "per_bead", "contact_substeps", "pace",
               "n_beads"}


# --------------------------------------------------------------------------- measurement
def _simulate(setup: Setup, t_end, method, rtol, dt, observers=(), stop=None, substeps=None,
              pace=False):
    """One quiet study run (failures and inaccurate runs come back with their status)."""
    scheme = (sim.FixedStep(method, dt, contact_substeps=substeps or 1, pace=pace)
              if method in sim.FIXED_STEP_METHODS else sim.Adaptive(method, rtol))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sim.AccuracyWarning)
        return sim.simulate(setup.chain, setup.state, t_end, method=scheme, stop=stop,
                            observers=observers, keep="none", max_steps=MAX_STEPS,
                            energy_tol=ENERGY_TOL, raise_on_failure=False)


@dataclasses.dataclass(frozen=True)
class Context:
    """What every run of one scene is compared with: the reference and the baseline.

    Attributes
    ----------
    scene : str
    n_beads : int
    t_ref : float
        The reference's arrival time at ``stop_bead`` by :class:`sim.PulseReaches`, s: the end
        of the reference run and the time of ``v_ref``.
    level : float
        :data:`ARRIVAL_FRACTION` of the reference's peak speed at ``t_ref``, m/s: the arrival
        level of every run.
    t_arrival : float
        When the reference's stop bead first reaches ``level``, s.
    v_ref : ndarray, shape (n_beads,)
        The reference's velocities at ``t_ref``, m/s.
    samples : ndarray, shape (BASELINE_SAMPLES + 1,)
        The baseline's output grid, s: uniform, with ``t_ref`` on it (:func:`sample_times`).
    t_arrival_sampled : float
        When the reference's stop bead reaches ``level`` as read from ``samples`` the way the
        baseline's is (:func:`sampled_crossing`), s.
    reference : dict
        The reference run: method, rtol, wall_time, steps, fev, energy_error.
    floor : dict
        The arrival and velocity errors of :data:`CHECK` against the reference: how well the
        reference resolves each.
    baseline : dict
        The baseline's row (as :func:`run_point` returns it; speedup 1).
    """

    scene: str
    n_beads: int
    t_ref: float
    level: float
    t_arrival: float
    v_ref: np.ndarray
    samples: np.ndarray
    t_arrival_sampled: float
    reference: dict
    floor: dict
    baseline: dict

    @property
    def setup(self) -> Setup:
        return build_scene(self.scene, self.n_beads)

    @property
    def tau(self) -> float:
        """Mean transit time of the pulse per bead in the reference run, s."""
        return self.t_ref / self.setup.stop_bead

    @property
    def held(self) -> tuple:
        """The errors a run's speedup holds to the baseline's: the energy error, and each of
        the others that the baseline makes beyond :data:`RESOLVED` times the reference's floor."""
        return tuple(e for e in ERRORS if e not in self.floor
                     or self.baseline[e] > RESOLVED * self.floor[e])


_CONTEXTS: dict = {}


def scene_context(scene: str, n_beads: int | None = None, *, repeat: int = 1) -> Context:
    """The reference and the baseline of a scene, computed once per process and kept.

    Parameters
    ----------
    scene : str
        One of :data:`SCENES`.
    n_beads : int, optional
        Chain length (default :data:`N_BEADS`).
    repeat : int
        Runs of the baseline whose median wall time the speedups divide.

    Returns
    -------
    Context

    Raises
    ------
    RuntimeError
        If the reference run fails or never sees the pulse arrive.
    """
    setup = build_scene(scene, n_beads)
    key = (scene, setup.chain.n_beads, repeat)
    if key in _CONTEXTS:
        return _CONTEXTS[key]
    probe = sim.Probe(beads=[setup.stop_bead])
    ref = _simulate(setup, None, REFERENCE["method"], REFERENCE["rtol"], None,
                    stop=sim.PulseReaches(setup.stop_bead), observers=[probe])
    if ref.status.failed:
        raise RuntimeError(f"the reference run of scene {scene!r} failed: {ref.message}")
    v_ref = ref.final_state.v.copy()
    level = ARRIVAL_FRACTION * float(np.max(np.abs(v_ref)))
    t_arrival = probe.crossing(setup.stop_bead, level)
    if not np.isfinite(t_arrival):
        raise RuntimeError(f"the reference run of scene {scene!r} never saw bead "
                           f"{setup.stop_bead} reach {level:.3g} m/s")
    v_ref.flags.writeable = False
    samples = sample_times(ref.t_end)
    on_grid = samples[samples <= ref.t_end]
    v_grid, a_grid = probe.interpolate(setup.stop_bead, on_grid)
    t_arrival_sampled = sampled_crossing(on_grid, v_grid, a_grid, level)
    reference = {**REFERENCE, "status": ref.status.value, "wall_time": ref.stats.wall_time,
                 "steps": ref.stats.n_steps, "fev": ref.stats.n_fev,
                 "energy_error": ref.energy_error_max}
    partial = Context(scene, setup.chain.n_beads, ref.t_end, level, t_arrival, v_ref, samples,
                      t_arrival_sampled, reference, floor={}, baseline={})
    check = _measure(partial, CHECK["method"], CHECK["rtol"], None, 1)
    partial = dataclasses.replace(partial, floor={e: check[e] for e in ("arrival_error",
                                                                       "velocity_error")})
    baseline = _row(partial, BASELINE["method"], BASELINE["rtol"], None, None,
                    _measure_baseline(partial, repeat), speedup=1.0, is_baseline=True)
    ctx = dataclasses.replace(partial, baseline=baseline)
    _CONTEXTS[key] = ctx
    return ctx


def sample_times(t_ref: float) -> np.ndarray:
    """The baseline's output grid: :data:`BASELINE_SAMPLES` equal intervals to about
    ``(1 + MARGIN) t_ref``, with ``t_ref`` one of the samples, s."""
    at_ref = round(BASELINE_SAMPLES / (1 + MARGIN))
    times = t_ref * np.arange(BASELINE_SAMPLES + 1) / at_ref
    times[at_ref] = t_ref   # exactly, whatever the rounding of the product
    return times


def sampled_crossing(t, v, a, level) -> float:
    """First time ``|v|`` rises to ``level`` on the cubic Hermite interpolant of samples.

    Parameters
    ----------
    t : ndarray, shape (K,)
        Sample times.
    v, a : ndarray, shape (K,)
        Velocity and acceleration at those times.
    level : float
        A speed, > 0.

    Returns
    -------
    float
        The crossing time, or NaN if the speed never rises through ``level``.
    """
    speed = np.abs(v)
    above = np.flatnonzero(speed >= level)
    above = above[above > 0]
    if above.size == 0 or speed[above[0] - 1] >= level:
        return math.nan
    j = int(above[0])
    h, sign = t[j] - t[j - 1], np.sign(v[j])

    def excess(x):
        basis = (2 * x**3 - 3 * x**2 + 1, x**3 - 2 * x**2 + x, -2 * x**3 + 3 * x**2, x**3 - x**2)
        value = basis[0] * v[j - 1] + basis[1] * h * a[j - 1] + basis[2] * v[j] + basis[3] * h * a[j]
        return sign * value - level

    return float(t[j - 1] + h * scipy.optimize.brentq(excess, 0.0, 1.0, xtol=1e-15, rtol=1e-15))


def _measure_baseline(ctx: Context, repeat) -> dict:
    """The dissertation's solver on the scene: ``repeat`` runs on the grid ``ctx.samples``.

    Its energy error is read at its samples, its arrival by :func:`sampled_crossing` against
    the reference's read the same way (so the interpolation between samples, common to both,
    cancels), its velocities at the sample ``t_ref``.
    """
    setup = ctx.setup
    times = []
    for _ in range(repeat):
        result = dissertation_solver.solve(setup.chain, setup.state, ctx.samples)
        times.append(result.wall_time)
    b = setup.stop_bead
    t_arrival = sampled_crossing(result.t, result.v[:, b], result.a[:, b], ctx.level)
    at_ref = np.flatnonzero(result.t == ctx.t_ref)
    lead, trail = (_velocity_errors(ctx, result.v[at_ref[0]]) if at_ref.size
                   else (math.nan, math.nan))
    return {"status": "success" if result.success else "failed",
            "wall_time": statistics.median(times), "steps": math.nan, "fev": result.n_fev,
            "energy_error": result.energy_error,
            "arrival_error": abs(t_arrival - ctx.t_arrival_sampled) / ctx.t_arrival,
            "velocity_error": lead, "trail_velocity_error": trail, "t_arrival": t_arrival,
            "repeats": repeat, "window": math.nan}


def _velocity_errors(ctx: Context, v) -> tuple[float, float]:
    """``(velocity_error, trail_velocity_error)`` of the velocities ``v`` at ``t_ref``."""
    error = np.abs(v - ctx.v_ref) / ctx.setup.v0
    first = max(ctx.setup.stop_bead - LEAD, 0)
    return float(np.max(error[first:])), float(np.max(error[:first])) if first else 0.0


def _measure(ctx: Context, method, rtol, dt, repeat, substeps=None, pace=False):
    """Run ``repeat`` times to ``(1 + MARGIN) t_ref``; the errors and the median wall time."""
    setup = ctx.setup
    if method in sim.FIXED_STEP_METHODS:
        # load the compiled kernels first (tens of ms the first time in a process), so a
        # millisecond run is not timed with them
        _simulate(setup, 10 * dt, method, rtol, dt, substeps=substeps, pace=pace)
    times = []
    for _ in range(repeat):
        probe = sim.Probe(beads=[setup.stop_bead], times=[ctx.t_ref])
        result = _simulate(setup, (1 + MARGIN) * ctx.t_ref, method, rtol, dt, observers=[probe],
                           substeps=substeps, pace=pace)
        times.append(result.stats.wall_time)
    snapshot = probe.snapshots.get(ctx.t_ref)
    lead, trail = ((math.nan, math.nan) if snapshot is None
                   else _velocity_errors(ctx, snapshot.v))
    t_arrival = probe.crossing(setup.stop_bead, ctx.level)
    return {"status": result.status.value, "wall_time": statistics.median(times),
            "steps": result.stats.n_steps, "fev": result.stats.n_fev,
            "energy_error": float(abs(result.energy_error_max)),
            "arrival_error": abs(t_arrival - ctx.t_arrival) / ctx.t_arrival,
            "velocity_error": lead, "trail_velocity_error": trail, "t_arrival": t_arrival,
            "repeats": repeat, "window": result.stats.window_mean}


def _row(ctx: Context, method, rtol, dt, per_bead, measured, *, speedup, is_baseline=False,
         substeps=None, pace=False):
    return {"scene": ctx.scene, "N": ctx.n_beads, "method": method, "rtol": rtol, "dt": dt,
            "per_bead": per_bead, "contact_substeps": substeps, "pace": pace,
            **{k: measured[k] for k in ("status", "wall_time", "steps", "fev", "energy_error",
                                        "arrival_error", "velocity_error",
                                        "trail_velocity_error")},
            "speedup": speedup, "baseline": is_baseline, "t_arrival": measured["t_arrival"],
            "repeats": measured["repeats"], "window": measured["window"]}


def _check_point(point: dict) -> dict:
    """Validate one grid point; returns a copy with every key of a point present
    (``contact_substeps`` 1 for a fixed-step method without it, None for an adaptive one)."""
    unknown = set(point) - _POINT_KEYS
    if unknown:
        raise ValueError(f"unknown grid keys {sorted(unknown)}; a point has {sorted(_POINT_KEYS)}")
    p = {"rtol": None, "dt": None, "per_bead": None, "contact_substeps": None, "pace": False,
         "n_beads": None, **point}
    if not isinstance(p["pace"], bool) or (p["pace"] and p.get("method") not in
                                            sim.FIXED_STEP_METHODS):
        raise ValueError(f"pace must be True or False, and True only for a fixed-step method; "
                         f"got {point}")
    if p.get("scene") not in SCENES:
        raise ValueError(f"scene must be one of {SCENES}; got {p.get('scene')!r}")
    method = p.get("method")
    if method == BASELINE["method"]:
        if p["rtol"] != BASELINE["rtol"] or any(p[k] is not None for k in
                                                 ("dt", "per_bead", "contact_substeps")):
            raise ValueError(f"the baseline point is {BASELINE} and nothing else; got {point}")
        return p
    if method not in sim.METHODS:
        raise ValueError(f"method must be one of {sorted(sim.METHODS)}; got {method!r}")
    if method in sim.FIXED_STEP_METHODS:
        if p["rtol"] is not None or (p["dt"] is None) == (p["per_bead"] is None):
            raise ValueError(f"the fixed-step method {method!r} takes exactly one of dt (s) or "
                             f"per_bead (steps per bead transit), and no rtol; got {point}")
        substeps = 1 if p["contact_substeps"] is None else p["contact_substeps"]
        if isinstance(substeps, bool) or not isinstance(substeps, int) or substeps < 1:
            raise ValueError(f"contact_substeps must be a positive integer (1: no refinement); "
                             f"got {substeps!r}")
        p["contact_substeps"] = substeps
    elif (p["rtol"] is None or p["dt"] is not None or p["per_bead"] is not None
          or p["contact_substeps"] is not None):
        raise ValueError(f"the adaptive method {method!r} takes rtol (and no dt, per_bead or "
                         f"contact_substeps); "
                         f"got {point}")
    return p


def run_point(*, scene, method, rtol=None, dt=None, per_bead=None, contact_substeps=None,
              pace=False, n_beads=None, quick=False, repeat=1, context=None) -> dict:
    """Run one method on one scene and measure it against the reference; one table row.

    Parameters
    ----------
    scene : str
        One of :data:`SCENES`.
    method, rtol : str, float
        The integrator (:data:`sim.METHODS`) and an adaptive one's relative tolerance (its
        ``atol`` the engine's default).
    dt : float, optional
        Step in seconds (fixed-step schemes), or instead
    per_bead : float, optional
        Steps per bead transit: ``dt = tau / per_bead``, ``tau = t_ref / stop_bead``.
    contact_substeps : int, optional
        Fixed-step schemes: sub-steps of a step in which a contact opens or closes fast
        (default 1, no refinement).
    pace : bool
        Fixed-step schemes: paced steps (``sim.simulate(pace=True)``; ``dt`` is then the
        first collision's step).
    n_beads : int, optional
        Chain length; default :data:`QUICK_N_BEADS` if ``quick``, else :data:`N_BEADS`.
    quick : bool
        Take the quick mode's chain length when ``n_beads`` is not given.
    repeat : int
        Runs whose median wall time is reported (errors and counts are deterministic).
    context : Context, optional
        The scene's reference and baseline; by default :func:`scene_context` (computed once per
        process).

    Returns
    -------
    dict
        One row with the keys :data:`COLUMNS`: errors are NaN where the run failed before
        ``t_ref`` or never saw the arrival; the baseline's own point returns the row measured
        with the context (speedup exactly 1).
    """
    p = _check_point({"scene": scene, "method": method, "rtol": rtol, "dt": dt,
                      "per_bead": per_bead, "contact_substeps": contact_substeps,
                      "pace": pace, "n_beads": n_beads})
    if n_beads is None:
        n_beads = (QUICK_N_BEADS if quick else N_BEADS)[scene]
    ctx = context if context is not None else scene_context(scene, n_beads, repeat=repeat)
    if (ctx.scene, ctx.n_beads) != (scene, n_beads):
        raise ValueError(f"context is for {ctx.scene!r} with {ctx.n_beads} beads, not {scene!r} "
                         f"with {n_beads}")
    if method == BASELINE["method"] and rtol == BASELINE["rtol"]:
        return dict(ctx.baseline)
    if p["per_bead"] is not None:
        dt = ctx.tau / float(p["per_bead"])
    elif dt is not None:
        per_bead = ctx.tau / float(dt)
    substeps = p["contact_substeps"]
    measured = _measure(ctx, method, rtol, dt, repeat, substeps, pace)
    speedup = ctx.baseline["wall_time"] / measured["wall_time"]
    return _row(ctx, method, rtol, dt, per_bead, measured, speedup=speedup, substeps=substeps,
                pace=pace)


# --------------------------------------------------------------------------- the study
def default_grid(*, quick=False, scenes=None, methods=None, n_beads=None) -> list[dict]:
    """The study's grid points: every method at its tolerances or steps, on every scene.

    Parameters
    ----------
    quick : bool
        The smaller grid and chain lengths of quick mode.
    scenes, methods : sequence of str, optional
        Subsets of :data:`SCENES` and :data:`sim.METHODS` (default: all).
    n_beads : int, optional
        One chain length for every scene instead of :data:`N_BEADS` / :data:`QUICK_N_BEADS`.

    Returns
    -------
    list of dict
        Points for :func:`run`; the baseline's point comes first in each scene.
    """
    scenes, methods = subset("scenes", scenes, SCENES), subset("methods", methods, sim.METHODS)
    rtols, per_beads, refined, paced = (
        (QUICK_RTOLS, QUICK_PER_BEAD, QUICK_REFINED_PER_BEAD, QUICK_PACED_PER_BEAD) if quick
        else (RTOLS, PER_BEAD, REFINED_PER_BEAD, PACED_PER_BEAD))
    grid = []
    for s in scenes:
        n = n_beads if n_beads is not None else (QUICK_N_BEADS if quick else N_BEADS)[s]
        grid.append({"scene": s, "n_beads": n, **BASELINE})
        for m in methods:
            if m in sim.FIXED_STEP_METHODS:
                grid += [{"scene": s, "n_beads": n, "method": m, "per_bead": k}
                         for k in per_beads.get(m, ())]
                grid += [{"scene": s, "n_beads": n, "method": m, "per_bead": k,
                          "contact_substeps": REFINED_SUBSTEPS} for k in refined.get(m, ())]
                grid += [{"scene": s, "n_beads": n, "method": m, "per_bead": k,
                          "contact_substeps": REFINED_SUBSTEPS, "pace": True}
                         for k in paced.get(m, ())]
            else:
                grid += [{"scene": s, "n_beads": n, "method": m, "rtol": r}
                         for r in rtols.get(m, ())]
    return grid


def run(grid=None, *, quick=False, executor=None, cache_dir=None, repeat=1) -> pd.DataFrame:
    """Run the study's grid and return its tidy table.

    Parameters
    ----------
    grid : sequence of dict, optional
        Points ``{"scene", "method", "rtol" | "dt" | "per_bead", "contact_substeps" and
        "n_beads" (optional)}``;
        default :func:`default_grid`.
    quick : bool
        The quick grid, and the quick chain lengths for points without ``n_beads``.
    executor : concurrent.futures.Executor, optional
        Runs the points with ``executor.map``. Every scene's reference and baseline are computed
        first, here, so speedups divide the baseline's wall time measured in this process by
        each point's; concurrent workers share the CPU and slow each other, so keep timings
        serial (the default) when the speedups matter.
    cache_dir : path, optional
        Accepted for the common study interface and ignored: this study recomputes every run
        (caching arrives with the study programme).
    repeat : int
        Runs per point whose median wall time is reported.

    Returns
    -------
    pandas.DataFrame
        One row per grid point, columns :data:`COLUMNS`; ``table.attrs["references"]`` maps each
        scene to its reference run (method, rtol, wall time, steps, energy error, ``t_ref``,
        ``t_arrival`` and ``level``,
        ``tau``, ``stop_bead``, ``n_beads``) and ``table.attrs["baselines"]`` to its baseline row.
    """
    del cache_dir
    if isinstance(repeat, bool) or not isinstance(repeat, int) or repeat < 1:
        raise ValueError(f"repeat must be a positive integer; got {repeat!r}")
    points = default_grid(quick=quick) if grid is None else list(grid)
    params = []
    for point in points:
        p = _check_point(point)
        if p["n_beads"] is None:
            p["n_beads"] = (QUICK_N_BEADS if quick else N_BEADS)[p["scene"]]
        params.append({**p, "repeat": repeat})
    contexts = {}
    for p in params:
        key = (p["scene"], p["n_beads"])
        if key not in contexts:
            contexts[key] = scene_context(*key, repeat=repeat)
        p["context"] = contexts[key]
    rows = map_points(run_point, params, "work-precision", executor)
    table = pd.DataFrame(rows, columns=list(COLUMNS))
    table.attrs["references"] = {
        ctx.scene: {**ctx.reference, "t_ref": ctx.t_ref, "t_arrival": ctx.t_arrival,
                    "level": ctx.level, "tau": ctx.tau,
                    "stop_bead": ctx.setup.stop_bead, "n_beads": ctx.n_beads,
                    "description": ctx.setup.description,
                    "floor": dict(ctx.floor), "held": list(ctx.held)}
        for ctx in contexts.values()}
    table.attrs["baselines"] = {ctx.scene: dict(ctx.baseline) for ctx in contexts.values()}
    return table
