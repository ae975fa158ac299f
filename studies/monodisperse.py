"""Monodisperse chains (docs/model.md §7.1): the solitary wave against the continuum theory.

Each point strikes a uniform chain of exponent ``n`` (the dissertation's SI convention:
steel beads, the steel Hertz prefactor, a 0.11 m/s striker) and, once the wave has formed,
measures on the beads ``[N/2, N - 20)``, sampled at every step end by a :class:`sim.Probe`:

- ``V_peak``: the speed of the velocity peak (a straight line through the peak arrival
  times, each refined by a parabola through the largest sample and its neighbours), m/s;
- ``v_max``: the peak bead velocity (median over the beads), and ``v_max / v0``;
- ``V_fit``, ``L_fit``: the speed and wavelength ``pi / B`` of the shape collapse
  (:func:`quasiparticle.waves.shape_collapse`), and its relative ``misfit``;
- ``L_excited``: the number of excited beads at a snapshot with the peak mid-way (overlap
  above 0.1% of the largest), the other measure of the wavelength;
- ``V_continuum``, ``L_continuum``: the continuum predictions at ``v_max`` (docs/model.md §6),
  and ``V_rel_error = V_fit / V_continuum - 1``;
- ``rebounding``: the beads of the chain's first half moving backwards at the end faster
  than ``REBOUND`` (0.1%) of the striker speed (the struck end's fragmentation; slower ones
  are the wave's wake); ``rebounding_1pc`` and ``rebounding_001pc`` the same count above 1%
  and 0.01% of it (the count is set by its threshold);
- ``rebound_rate``, ``rebound_rate_err``, ``rebound_r2``: the exponential decay of the rebound
  speeds with bead number, ``|v_i| ~ exp(-rate i)``: a line through ``ln |v_i|`` of beads
  1 .. ``REBOUND_FIT`` (those moving backwards above 1e-9 of the striker speed, the striker
  itself left out), its standard error and R².

These are the rows of ``kind`` "formed". Two more kinds of point answer the claims about
the wave's permanence and the solver's accuracy:

- ``kind="long"`` (claim C5.5): a chain of ``LONG_N_BEADS`` (2000) beads, sampled the same way
  on ``STATION_BEADS`` consecutive beads at each of the stations :func:`stations`, from bead
  100 to 60 beads before the end. Per station the peak velocity (median over its beads), the
  speed (a line through its peak times) and the shape (the mean of each bead's
  ``v(t_peak + tau T) / v_peak`` over ``|tau| <= PROFILE_SPAN`` transits ``T``). ``v_max`` and
  ``V_peak`` are the first station's; ``drift_v_max``, ``drift_speed`` and ``drift_shape``
  the largest change from the first station over the later ones (relative; the shape's as
  the largest difference of the normalised profiles); ``drift_noise`` the measurement's own
  scatter (the largest bead-to-bead relative standard error of a station's peak velocity or
  speed); ``distance`` the beads between the first and last station.
- ``kind="tolerance"`` (claim C5.6, the dissertation's Figure 4.1): the dissertation's own
  solver (:func:`studies.dissertation_solver.solve`, VODE) on a chain of
  ``TOLERANCE_BEADS`` beads at one ``(rtol, atol)``, from the strike to ``STEADY_MARGIN``
  times the moment the chain reaches its steady state (every contact open, the beads
  drifting apart: :class:`sim.SteadyState`, found by DOP853 at rtol 1e-10), sampled on
  ``TOLERANCE_SAMPLES`` evenly spaced times as the dissertation samples. ``energy_error`` is
  the dissertation's measure, ``|E_kin(end) - E_kin(0)| / E_kin(0)`` (at the steady state all
  energy is kinetic); ``steady`` whether the last sample is steady; ``n_fev`` VODE's
  right-hand side calls. ``finished`` says whether VODE reached the end; where it gave up
  (too strict a tolerance) ``solver_message`` says why and the row has no error: the point
  itself succeeded.

The continuum model holds for long waves (n near 2); the relative error grows with n.
:func:`claims` answers the dissertation's claims C5.1 to C5.6 (:mod:`studies.claims`) from
the table.
"""

from __future__ import annotations

import math
import time
import warnings

import numpy as np
import pandas as pd
import scipy.interpolate
import scipy.stats

import sim
from quasiparticle.excitation import excited_beads
from quasiparticle.theory import nesterenko_speed, nesterenko_wavelength
from quasiparticle.waves import sampled_peaks, shape_collapse
from studies import dissertation_solver
from studies.claims import claim_row, claims_frame, not_measured, successful
from studies.study import Study

#: Steps per bead transit of the sampled run.
PER_BEAD = 40
#: A bead rebounds when it moves backwards faster than this fraction of the striker speed;
#: the counts at a threshold ten times above and below it are recorded too.
REBOUND = 1e-3
#: The last bead of the rebound speeds' exponential fit, and the speed (over the striker's)
#: below which a bead's rebound is rounding.
REBOUND_FIT = 12
REBOUND_FLOOR = 1e-9
EXPONENTS = tuple(np.round(np.arange(2.1, 5.01, 0.1), 2))
QUICK_EXPONENTS = (2.5, 3.0, 4.0)
#: The kinds of point (module docstring).
KINDS = ("formed", "long", "tolerance")
#: C5.5: the long chain, the beads of each station, the first station, the shape's window
#: (transits either side of the peak) and its samples.
LONG_N_BEADS = 2000
LONG_EXPONENTS = (2.5, 3.0, 4.0)
STATION_BEADS = 10
FIRST_STATION = 100
STATION_SPACING = 500
PROFILE_SPAN = 3.0
PROFILE_SAMPLES = 121
#: C5.6: the struck chain of the tolerance scans, the run's length past its steady state, the
#: samples, and the scans: rtol with the dissertation's own tiny atol (VODE rejects atol = 0
#: while beads are at rest: their error weight, rtol times the component's size, would be
#: zero), atol with rtol = 0.
TOLERANCE_N = 2.5
TOLERANCE_BEADS = 30
STEADY_MARGIN = 1.2
TOLERANCE_SAMPLES = 61
RTOL_SCAN_ATOL = dissertation_solver.ATOL
RTOLS = tuple(10.0 ** -k for k in range(3, 16))
ATOLS = tuple(10.0 ** -k for k in range(3, 17))
QUICK_RTOLS = (1e-4, 1e-8, 1e-12, 1e-15)
QUICK_ATOLS = (1e-8, 1e-10, 1e-12, 1e-15)
COLUMNS = ("n", "n_beads", "convention", "kind", "V_peak", "V_fit", "V_continuum", "V_rel_error",
           "v_max", "v_max_over_v0", "L_fit", "L_excited", "L_continuum", "misfit", "rebounding",
           "rebounding_1pc", "rebounding_001pc", "rebound_rate", "rebound_rate_err", "rebound_r2",
           "rebound_fitted", "drift_v_max", "drift_speed", "drift_shape", "drift_noise",
           "distance", "rtol", "atol", "finished", "steady", "n_fev",
           "solver_message",
           "energy_error", "status", "wall_time")
#: The unit convention of every row (docs/model.md §2).
CONVENTION = sim.DISSERTATION_SI.name


def default_beads(n) -> int:
    """Chain length: long waves (n near 2) need a longer run to form."""
    return 400 if n < 2.5 else 200


def _validated(n, n_beads, default=None, minimum=60, purpose="for the wave to form") -> int:
    """The chain length of exponent ``n`` (default ``default``, or :func:`default_beads`),
    checked against ``minimum``."""
    if not n > 2:
        raise ValueError(f"n must be > 2 (a solitary wave needs n > 2); got {n}")
    if n_beads is None:
        n_beads = default_beads(n) if default is None else default
    n_beads = int(n_beads)
    if n_beads < minimum:
        raise ValueError(f"n_beads must be at least {minimum} {purpose}; got {n_beads}")
    return n_beads


def _sampled_run(chain, state, *, snapshot, beads=None, raise_on_failure=True):
    """The study's sampled run of the struck chain: ``(probe, run)``.

    A DOP853 run finds when the pulse reaches bead ``N - 20``; a Blanes-Moan run with
    ``PER_BEAD`` steps per bead transit to that time samples ``beads`` (default ``[N/2,
    N - 20)``) at every step end (``probe.t``, ``probe.v``) and, with ``snapshot``, keeps the
    whole chain once the peak is mid-way (the fixed step is shortened once to land on that
    time).
    """
    n_beads = chain.n_beads
    last = n_beads - 20
    # only its time is used: its energy error (1e-6 over 2000 beads) does not matter
    arrival = sim.simulate(chain, state, method="DOP853", rtol=1e-9, keep="none",
                           stop=sim.PulseReaches(last), energy_tol=1e-4)
    first = n_beads // 2
    times = [arrival.t_end * (first + last) / 2 / last] if snapshot else []
    probe = sim.Probe(beads=np.arange(first, last) if beads is None else beads, times=times)
    run = sim.simulate(chain, state, arrival.t_end, method="blanes_moan",
                       dt=arrival.t_end / last / PER_BEAD, keep="none", observers=[probe],
                       energy_tol=1e-4, raise_on_failure=raise_on_failure)
    return probe, run


def rebounding_beads(v, v0, threshold=REBOUND) -> int:
    """The beads of the chain's first half moving backwards faster than ``threshold v0``.

    Parameters
    ----------
    v : array_like, shape (N,)
        Bead velocities at the end of a run, m/s.
    v0 : float
        Striker speed, m/s.
    threshold : float
        Backward speed over ``v0`` above which a bead counts.
    """
    v = np.asarray(v, dtype=float)
    return int(np.sum(v[:v.size // 2] < -threshold * v0))


def largest_rebound(v, v0) -> float:
    """The largest backward speed among the chain's first half (the struck end's fragments;
    the wave is in the second), over ``v0``; 0 when no bead there moves backwards. ``v`` and
    ``v0`` as in :func:`rebounding_beads`."""
    v = np.asarray(v, dtype=float)
    return float(max(0.0, -v[:v.size // 2].min()) / v0)


def rebound_decay(v, v0) -> dict:
    """The exponential decay of the rebound speeds with bead number (module docstring);
    ``v`` and ``v0`` as in :func:`rebounding_beads`.

    Returns
    -------
    dict
        ``rebound_rate`` (per bead), ``rebound_rate_err``, ``rebound_r2`` (NaN with fewer
        than three beads to fit) and ``rebound_fitted``, the beads fitted.
    """
    speeds = -np.asarray(v, dtype=float)[1:REBOUND_FIT + 1] / v0
    moving = speeds > REBOUND_FLOOR
    # the contiguous run of rebounding beads from bead 1
    count = int(np.argmin(moving)) if not moving.all() else moving.size
    if count < 3:
        return {"rebound_rate": math.nan, "rebound_rate_err": math.nan, "rebound_r2": math.nan,
                "rebound_fitted": count}
    fit = scipy.stats.linregress(np.arange(1, count + 1), np.log(speeds[:count]))
    return {"rebound_rate": float(-fit.slope), "rebound_rate_err": float(fit.stderr),
            "rebound_r2": float(fit.rvalue ** 2), "rebound_fitted": count}


def run_point(*, n, n_beads=None, v0=None, kind="formed", rtol=None, atol=None) -> dict:
    """One point of ``kind`` (module docstring); one row.

    Parameters
    ----------
    n : float
        Contact exponent (> 2).
    n_beads : int, optional
        Chain length (default: :func:`default_beads`, ``LONG_N_BEADS`` or
        ``TOLERANCE_BEADS``).
    v0 : float, optional
        Striker speed, m/s (the convention's 0.11 m/s by default; "formed" points only).
    kind : {"formed", "long", "tolerance"}
    rtol, atol : float
        VODE's tolerances ("tolerance" points only; atol in the solver's O(1) units).
    """
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}; got {kind!r}")
    if kind == "long":
        return long_point(n, n_beads)
    if kind == "tolerance":
        if rtol is None or atol is None:
            raise ValueError("a tolerance point needs both rtol and atol (use 0 for none)")
        return tolerance_point(n, n_beads, rtol=rtol, atol=atol)
    return formed_point(n, n_beads, v0)


def formed_point(n, n_beads=None, v0=None) -> dict:
    """One exponent: the formed wave's speed, shape and length against the continuum; the
    row of a "formed" point (:func:`run_point`).

    The chain is the convention's uniform steel chain, sampled on the beads ``[N/2, N - 20)``
    at every step end and once, whole, with the peak mid-way (module docstring).

    Parameters
    ----------
    n : float
        Contact exponent (> 2).
    n_beads : int, optional
        Chain length N, at least 60 (default :func:`default_beads`: 400 below n = 2.5, else
        200).
    v0 : float, optional
        Striker speed, m/s (default the convention's 0.11 m/s).

    Returns
    -------
    dict
        The row, keys of :data:`COLUMNS` that a "formed" point measures (module docstring):
        ``V_peak``, ``V_fit`` and ``V_continuum`` in m/s, and ``V_rel_error``; ``v_max`` in
        m/s and ``v_max_over_v0``; ``L_fit``, ``L_continuum`` in bead diameters and
        ``L_excited`` in beads; ``misfit``; the rebound counts (beads) and the rebound fit
        (``rebound_rate`` per bead); ``energy_error``, the largest relative energy error of
        the sampled run; ``status``; ``wall_time`` in s.

    Raises
    ------
    ValueError
        For ``n <= 2`` or fewer than 60 beads.
    """
    n_beads = _validated(n, n_beads)
    conv = sim.DISSERTATION_SI if v0 is None else sim.DISSERTATION_SI.with_striker(v0)
    chain, state = conv.scene("uniform", exponent=float(n), n_beads=n_beads)
    started = time.perf_counter()
    probe, run = _sampled_run(chain, state, snapshot=True, raise_on_failure=False)
    d, m, a = float(chain.diameters[0]), float(chain.masses[0]), float(chain.prefactors[0])
    t, v = probe.t, probe.v
    peak_t, peak_v = sampled_peaks(t, v)
    x = probe.beads.astype(float)                 # positions in bead diameters
    ok = np.isfinite(peak_t)
    slope = np.polyfit(peak_t[ok], x[ok], 1)[0]   # beads per second
    v_max = float(np.median(peak_v[ok]))
    collapse = shape_collapse(t, v, x, n, slope)
    snapshot = next(iter(probe.snapshots.values()))
    overlaps = np.maximum(chain.precompression + snapshot.u[:-1] - snapshot.u[1:], 0.0)
    v_c = nesterenko_speed(n, a, m, d, v_max)
    v0 = float(np.max(state.v))
    return {"n": float(n), "n_beads": n_beads, "convention": conv.name, "kind": "formed",
            "V_peak": slope * d, "V_fit": collapse["speed"] * d, "V_continuum": v_c,
            "V_rel_error": collapse["speed"] * d / v_c - 1.0, "v_max": v_max,
            "v_max_over_v0": v_max / v0, "L_fit": collapse["wavelength"],
            "L_excited": int(excited_beads(overlaps).sum()),
            "L_continuum": float(nesterenko_wavelength(n)), "misfit": collapse["misfit"],
            "rebounding": rebounding_beads(run.final_state.v, v0),
            "rebounding_1pc": rebounding_beads(run.final_state.v, v0, 10 * REBOUND),
            "rebounding_001pc": rebounding_beads(run.final_state.v, v0, REBOUND / 10),
            **rebound_decay(run.final_state.v, v0),
            "energy_error": float(abs(run.energy_error_max)), "status": run.status.value,
            "wall_time": time.perf_counter() - started}


def stations(n_beads) -> np.ndarray:
    """The first beads of the long run's stations: every ``STATION_SPACING`` beads from
    ``FIRST_STATION`` (the wave formed), and one 60 beads before the end (its peak passes
    there, and ``PROFILE_SPAN`` transits after, before the run stops at ``N - 20``).

    Parameters
    ----------
    n_beads : int
        Length of the long chain, at least ``FIRST_STATION + 60 + STATION_BEADS`` (170) for
        two stations (:func:`long_point` checks it).

    Returns
    -------
    numpy.ndarray of int, shape (S,)
        The first bead of each station, increasing; station ``k`` is the ``STATION_BEADS``
        beads from its first on.

    Examples
    --------
    >>> stations(2000)
    array([ 100,  600, 1100, 1600, 1940])
    """
    last = n_beads - 60
    return np.unique([*range(FIRST_STATION, last, STATION_SPACING), last])


def station_measures(t, v, n_stations) -> dict:
    """The wave at each station of a sampled run (module docstring, ``kind="long"``).

    Parameters
    ----------
    t : array_like, shape (K,)
        Sample times, s.
    v : array_like, shape (K, n_stations * STATION_BEADS)
        Velocities of the stations' beads, station by station, in bead order, m/s.
    n_stations : int

    Returns
    -------
    dict
        ``v_max`` (S,) m/s, ``speed`` (S,) beads per s, ``profile`` (S, PROFILE_SAMPLES)
        (velocity over the peak velocity), ``noise`` (S,): the larger relative standard
        error of the station's peak velocity and of its speed.
    """
    t, v = np.asarray(t, dtype=float), np.asarray(v, dtype=float)
    peak_t, peak_v = sampled_peaks(t, v)
    x = np.arange(STATION_BEADS, dtype=float)
    tau = np.linspace(-PROFILE_SPAN, PROFILE_SPAN, PROFILE_SAMPLES)
    out = {"v_max": [], "speed": [], "profile": [], "noise": []}
    for k in range(n_stations):
        cols = slice(k * STATION_BEADS, (k + 1) * STATION_BEADS)
        fit = scipy.stats.linregress(peak_t[cols], x)
        per_bead = 1.0 / fit.slope
        # cubic: a straight line between samples 1/PER_BEAD transit apart errs by 1e-4
        shapes = [scipy.interpolate.make_interp_spline(t, v[:, c], k=3)(
            peak_t[c] + tau * per_bead) / peak_v[c] for c in range(cols.start, cols.stop)]
        vk = peak_v[cols]
        out["v_max"].append(float(np.median(vk)))
        out["speed"].append(float(fit.slope))
        out["profile"].append(np.mean(shapes, axis=0))
        out["noise"].append(max(float(np.std(vk, ddof=1) / math.sqrt(vk.size) / np.median(vk)),
                                float(fit.stderr / fit.slope)))
    return {key: np.asarray(value) for key, value in out.items()}


def long_point(n, n_beads=None) -> dict:
    """The wave over a long chain (C5.5): the row of a "long" point (:func:`run_point`).

    The convention's uniform steel chain, struck at 0.11 m/s and sampled on the
    ``STATION_BEADS`` beads of each station (:func:`stations`) at every step end, measured
    per station by :func:`station_measures` (module docstring, ``kind="long"``).

    Parameters
    ----------
    n : float
        Contact exponent (> 2).
    n_beads : int, optional
        Chain length, at least ``FIRST_STATION + 60 + STATION_BEADS`` (170; default
        ``LONG_N_BEADS``, 2000).

    Returns
    -------
    dict
        The row, keys of :data:`COLUMNS` that a "long" point measures: ``V_peak`` (m/s) and
        ``v_max`` (m/s), ``v_max_over_v0``, all at the first station; ``drift_v_max``,
        ``drift_speed``, ``drift_shape`` and ``drift_noise``, dimensionless (relative
        changes from the first station, and the measurement's own scatter); ``distance``,
        beads from the first station to the last; ``energy_error``, ``status``, and
        ``wall_time`` in s.

    Raises
    ------
    ValueError
        For ``n <= 2`` or a chain too short for two stations.
    """
    n_beads = _validated(n, n_beads, LONG_N_BEADS, minimum=FIRST_STATION + 60 + STATION_BEADS,
                         purpose="for a long run (two stations)")
    conv = sim.DISSERTATION_SI
    chain, state = conv.scene("uniform", exponent=float(n), n_beads=n_beads)
    started = time.perf_counter()
    firsts = stations(n_beads)
    beads = (firsts[:, None] + np.arange(STATION_BEADS)).ravel()
    probe, run = _sampled_run(chain, state, snapshot=False, beads=beads, raise_on_failure=False)
    at = station_measures(probe.t, probe.v, firsts.size)
    d = float(chain.diameters[0])
    return {"n": float(n), "n_beads": n_beads, "convention": conv.name, "kind": "long",
            "V_peak": at["speed"][0] * d, "v_max": at["v_max"][0],
            "v_max_over_v0": at["v_max"][0] / float(np.max(state.v)),
            "drift_v_max": float(np.max(np.abs(at["v_max"][1:] / at["v_max"][0] - 1))),
            "drift_speed": float(np.max(np.abs(at["speed"][1:] / at["speed"][0] - 1))),
            "drift_shape": float(np.max(np.abs(at["profile"][1:] - at["profile"][0]))),
            "drift_noise": float(np.max(at["noise"])), "distance": int(firsts[-1] - firsts[0]),
            "energy_error": float(abs(run.energy_error_max)), "status": run.status.value,
            "wall_time": time.perf_counter() - started}


def tolerance_point(n, n_beads=None, *, rtol, atol) -> dict:
    """The dissertation's energy error at one pair of VODE tolerances (C5.6): the row of a
    "tolerance" point (:func:`run_point`).

    The convention's uniform steel chain, struck at 0.11 m/s, is run by the dissertation's
    solver (:func:`studies.dissertation_solver.solve`) to ``STEADY_MARGIN`` times the moment
    the chain reaches its steady state (found by DOP853 at rtol 1e-10), sampled on
    ``TOLERANCE_SAMPLES`` evenly spaced times.

    Parameters
    ----------
    n : float
        Contact exponent (> 2).
    n_beads : int, optional
        Chain length, at least 3 (default ``TOLERANCE_BEADS``, 30).
    rtol, atol : float
        VODE's tolerances, each >= 0 and not both 0; ``atol`` in the solver's scaled units
        (striker speed, bead 0's mass and contact 0's prefactor one).

    Returns
    -------
    dict
        The row, keys of :data:`COLUMNS` that a "tolerance" point measures: ``rtol``,
        ``atol``, ``n_fev`` (VODE's right-hand side calls), ``wall_time`` in s, ``finished``
        and ``status`` ("success": VODE giving up at a tolerance is the measurement). When
        VODE finished, ``energy_error`` = ``|E_kin(end) - E_kin(0)| / E_kin(0)``
        (dimensionless) and ``steady``, whether the last sample is steady (every contact
        open, the beads drifting apart); otherwise ``solver_message``, VODE's reason.

    Raises
    ------
    ValueError
        For ``n <= 2``, fewer than 3 beads, or tolerances that are negative or both 0.
    """
    n_beads = _validated(n, n_beads, TOLERANCE_BEADS, minimum=3,
                         purpose="for a chain to strike")
    rtol, atol = float(rtol), float(atol)
    if not (rtol >= 0 and atol >= 0 and rtol + atol > 0):
        raise ValueError(f"rtol and atol must be >= 0 and not both 0; got {rtol}, {atol}")
    conv = sim.DISSERTATION_SI
    chain, state = conv.scene("uniform", exponent=float(n), n_beads=n_beads)
    started = time.perf_counter()
    steady = sim.simulate(chain, state, method="DOP853", rtol=1e-10, keep="none",
                          stop=sim.SteadyState())
    times = np.linspace(0.0, STEADY_MARGIN * steady.t_end, TOLERANCE_SAMPLES)
    run = dissertation_solver.solve(chain, state, times, rtol=rtol, atol=atol)
    row = {"n": float(n), "n_beads": n_beads, "convention": conv.name, "kind": "tolerance",
           "rtol": rtol, "atol": atol, "n_fev": run.n_fev, "wall_time": time.perf_counter() - started}
    if not run.success:
        # VODE giving up at a tolerance is the measurement, not a failed point
        return {**row, "finished": False, "solver_message": run.message, "status": "success"}
    kinetic = chain.masses @ run.v[[0, -1]].T ** 2
    v, u = run.v[-1], run.u[-1]
    is_steady = bool(np.all(chain.precompression + u[:-1] - u[1:] <= 0)
                     and np.all(np.diff(v) > -1e-5 * np.max(np.abs(v))))
    return {**row, "energy_error": float(abs(kinetic[1] - kinetic[0]) / kinetic[0]),
            "finished": True, "steady": is_steady, "status": "success"}


def formed_wave_samples(n, n_beads=None) -> dict:
    """The formed wave's velocity samples: the sampled run of :func:`run_point`.

    The same two runs (DOP853 to the pulse at bead ``N - 20``, then Blanes-Moan with
    ``PER_BEAD`` steps per bead transit sampling the beads ``[N/2, N - 20)`` at every step
    end), without the mid-way snapshot, which would shorten one step.

    Parameters
    ----------
    n : float
        Contact exponent (> 2).
    n_beads : int, optional
        Chain length (at least 60; default :func:`default_beads`).

    Returns
    -------
    dict
        ``t`` (K,): the step-end times, s; ``v`` (K, B): the sampled beads' velocities,
        m/s; ``x`` (B,): their positions, bead diameters; ``chain``: the struck
        :class:`sim.Chain` (SI convention); ``energy_error``: the sampled run's largest
        relative energy error.
    """
    n_beads = _validated(n, n_beads)
    chain, state = sim.DISSERTATION_SI.scene("uniform", exponent=float(n), n_beads=n_beads)
    probe, run = _sampled_run(chain, state, snapshot=False)
    return {"t": probe.t, "v": probe.v, "x": probe.beads.astype(float), "chain": chain,
            "energy_error": float(abs(run.energy_error_max))}


#: The formation run stops when the pulse is this many beads before the far end.
FORMATION_MARGIN = 8


def formation_run(n, n_beads) -> sim.Run:
    """The struck chain of exponent ``n`` while its solitary wave forms, with dense output.

    The uniform chain of the SI convention (steel, 0.11 m/s striker at bead 0), run by
    DOP853 (rtol 1e-9) until the pulse reaches bead ``n_beads - FORMATION_MARGIN``.

    Parameters
    ----------
    n : float
        Contact exponent (> 2).
    n_beads : int
        Chain length (more than ``FORMATION_MARGIN``).

    Returns
    -------
    sim.Run
        The run (times in s, velocities in m/s), its dense output kept.
    """
    if not n > 2:
        raise ValueError(f"n must be > 2 (a solitary wave needs n > 2); got {n}")
    if not int(n_beads) > FORMATION_MARGIN:
        raise ValueError(f"n_beads must exceed {FORMATION_MARGIN}; got {n_beads}")
    chain, state = sim.DISSERTATION_SI.scene("uniform", exponent=n, n_beads=int(n_beads))
    return sim.simulate(chain, state, method="DOP853", rtol=1e-9,
                        stop=sim.PulseReaches(int(n_beads) - FORMATION_MARGIN))


def default_grid(*, quick=False) -> list[dict]:
    """The "formed" points over :data:`EXPONENTS`, the "long" ones over
    :data:`LONG_EXPONENTS` and both tolerance scans (quick: fewer of each)."""
    formed = [{"n": float(n)} for n in (QUICK_EXPONENTS if quick else EXPONENTS)]
    long = [{"n": float(n), "kind": "long"} for n in (LONG_EXPONENTS[:1] if quick
                                                       else LONG_EXPONENTS)]
    rtols, atols = (QUICK_RTOLS, QUICK_ATOLS) if quick else (RTOLS, ATOLS)
    scans = ([{"rtol": r, "atol": RTOL_SCAN_ATOL} for r in rtols]
             + [{"rtol": 0.0, "atol": a} for a in atols])
    return formed + long + [{"n": TOLERANCE_N, "kind": "tolerance", **scan} for scan in scans]


def kind_of(table: pd.DataFrame) -> pd.Series:
    """Each row's kind (a table written before the kinds holds "formed" rows only)."""
    if "kind" not in table:
        return pd.Series("formed", index=table.index)
    kind = table["kind"].astype(object)   # all NaN in a table of "formed" rows reindexed
    return kind.where(kind.notna(), "formed")


def summarize(table: pd.DataFrame) -> str:
    cols = ["n", "V_fit", "V_continuum", "V_rel_error", "v_max_over_v0", "L_fit", "L_excited",
            "L_continuum", "rebounding", "status"]
    kind = kind_of(table)
    formed = table[kind == "formed"]
    lines = ["speed (m/s) and wavelength (beads) of the formed wave against the continuum:",
             formed[[c for c in cols if c in formed]].to_string(
                 index=False, float_format=lambda x: f"{x:.4g}")]
    long = table[kind == "long"]
    if not long.empty:
        lines += ["the wave over a long chain (largest relative change from the first station):",
                  long[["n", "n_beads", "distance", "drift_v_max", "drift_speed", "drift_shape",
                        "drift_noise", "status"]].to_string(index=False,
                                                            float_format=lambda x: f"{x:.3g}")]
    scans = table[kind == "tolerance"]
    if not scans.empty:
        lines += ["the dissertation's energy error against VODE's tolerances:",
                  scans[["rtol", "atol", "energy_error", "n_fev", "status"]].to_string(
                      index=False, float_format=lambda x: f"{x:.3g}")]
    return "\n".join(lines)


#: What the claims expect: the rebounding beads at n = 2.5 (C5.1, "~5"), and an exponential
#: decay of the rebound speeds (a line through the logarithm of the rebound speeds with R² at
#: least ``EXPONENTIAL_R2``).
REBOUND_N = 2.5
REBOUND_CLAIMED = 5
EXPONENTIAL_R2 = 0.99
#: The smallest exponents whose wavelength ratio is extrapolated to the long-wave limit n = 2
#: (a quadratic in n - 2; C5.3), and how close to 1 that limit must lie for the fitted
#: wavelength to agree with the continuum's at small n (the dissertation gives no number).
LONG_WAVE_ROWS = 6
LONG_WAVE_AGREES = 0.01
#: Bootstrap resamples and the confidence level of the claims' intervals.
BOOTSTRAP = 999
CONFIDENCE = 0.95


#: C5.5: the largest relative change of the wave over the long run that still counts as
#: keeping its shape and speed (the dissertation saw "no sign of dispersion": a change a plot
#: would show is about 1%; this asks ten times less), with twice the measurement's scatter.
DISPERSION = 1e-3
#: C5.6: a run's energy error is at machine precision when it is below the rounding of its
#: right-hand side evaluations added up (``n_fev`` times double precision's ``EPSILON``); the
#: trend is read where the tolerance, not rounding, sets the error (above ``TREND_ABOVE``
#: times that bound), and must follow the tolerance down (the Spearman correlation of their
#: logarithms at least ``FALLS``); the strictest finished tolerances whose errors make the
#: interval.
EPSILON = float(np.finfo(float).eps)
TREND_ABOVE = 10.0
FALLS = 0.9
FLOOR_POINTS = 2


def claims(table: pd.DataFrame, *, bootstrap=BOOTSTRAP, seed=0) -> pd.DataFrame:
    """The answers to claims C5.1 to C5.6 (:mod:`studies.claims`) from the study's table.

    Only rows with ``status == "success"`` count; a claim the rows cannot decide (too few
    exponents on a quick grid, failed points) is "not measured".

    Parameters
    ----------
    table : pandas.DataFrame
        The study's table (:func:`run`).
    bootstrap, seed : int
        Resamples of the misfit's rank correlation (C5.2) and their seed.

    Returns
    -------
    pandas.DataFrame
        One row per claim (two for C5.3), columns :data:`studies.claims.COLUMNS`.
    """
    # a table of failed rows lacks the measured columns: they are NaN here
    everything = successful(table, COLUMNS)
    kind = kind_of(everything)
    ok = everything[(kind == "formed") & np.isfinite(everything["n"])].sort_values("n")
    return claims_frame([*_claims_rebound(ok), _claim_shape(ok, bootstrap, seed),
                         *_claims_wavelength(ok), _claim_speed(ok),
                         *_claims_long(everything[kind == "long"]),
                         *_claims_tolerance(table)])


def _claims_rebound(ok) -> list[dict]:
    """C5.1: the rebounding beads at n = 2.5 against their threshold, and the exponential
    decay of their speeds."""
    count_q = f"rebounding beads at n = {REBOUND_N:g} (threshold 0.1% of the striker speed)"
    count_d = ("beads of the chain's first half moving backwards at the run's end faster than "
               "a threshold times the striker speed; interval: the counts at 1% and 0.01%")
    decay_q = f"decay rate of the rebound speeds with bead number at n = {REBOUND_N:g}"
    decay_d = (f"a line through ln |v_i| of beads 1 .. {REBOUND_FIT} moving backwards at the "
               "run's end (the striker left out); rate = -slope, per bead; interval: 95% t")
    rows = ok[np.isclose(ok["n"], REBOUND_N) & np.isfinite(ok["rebounding"])]
    if rows.empty:
        why = f"no successful point n = {REBOUND_N:g} in the table"
        return [not_measured("C5.1", count_q, why, definition=count_d),
                not_measured("C5.1", decay_q, why, definition=decay_d)]
    r = rows.iloc[0]
    count, loose, strict = (float(r[c]) for c in ("rebounding", "rebounding_1pc",
                                                  "rebounding_001pc"))
    answers = []
    if not (np.isfinite(loose) and np.isfinite(strict)):
        answers.append(not_measured("C5.1", count_q, "the table has the count at one threshold "
                                    "only", definition=count_d))
    else:
        held = loose <= REBOUND_CLAIMED <= strict
        answers.append(claim_row(
            "C5.1", count_q, count, loose, strict, f"~{REBOUND_CLAIMED} (read by eye)",
            "reproduced" if held else ("refuted" if strict == 0 else "differs"),
            f"{loose:g} beads above 1%, {count:g} above 0.1%, {strict:g} above 0.01% of the "
            f"striker speed: the count is its threshold's; the claim's ~{REBOUND_CLAIMED} "
            f"{'lies' if held else 'does not lie'} in that range; the wave forming within ~10 "
            "beads is not measured by the table", definition=count_d))
    rate, err, r2 = (float(r.get(c, math.nan)) for c in ("rebound_rate", "rebound_rate_err",
                                                          "rebound_r2"))
    if not np.isfinite(rate):
        answers.append(not_measured("C5.1", decay_q, "no rebound speeds fitted in the table",
                                    definition=decay_d))
    else:
        fitted = r.get("rebound_fitted", math.nan)
        fitted = int(fitted) if np.isfinite(fitted) else REBOUND_FIT
        half = scipy.stats.t.ppf((1 + CONFIDENCE) / 2, fitted - 2) * err
        exponential = r2 >= EXPONENTIAL_R2 and rate - half > 0
        answers.append(claim_row(
            "C5.1", decay_q, rate, rate - half, rate + half,
            f"> 0, exponential (R² >= {EXPONENTIAL_R2:g})",
            "reproduced" if exponential else "differs",
            f"R² = {r2:.5f} over {fitted} beads; each bead rebounds {math.exp(-rate):.3g} times "
            "as fast as the one before", definition=decay_d))
    return answers


def _claim_shape(ok, bootstrap, seed) -> dict:
    quantity = "Spearman correlation of the shape misfit with n"
    method = (f"{CONFIDENCE:.0%} percentile bootstrap over the rows (scipy.stats.bootstrap, "
              f"{bootstrap} resamples)")
    definition = ("misfit: the relative residual of the continuum's cos^(2/(n-2)) shape fitted "
                  "to the formed wave's samples on beads N/2 .. N - 20, collapsed by its speed "
                  f"(quasiparticle.waves.shape_collapse); its rank correlation with n; interval: "
                  f"{method}")
    rows = ok[np.isfinite(ok["misfit"])]
    n, misfit = rows["n"].to_numpy(float), rows["misfit"].to_numpy(float)
    if np.unique(n).size < 3:
        return not_measured("C5.2", quantity, f"{np.unique(n).size} exponent(s) with a shape fit; "
                            "a trend needs at least 3", definition=definition)

    def rho(a, b):
        # a resample of one n (or one misfit) shows no trend: 0, not NaN, which would
        # void the interval and which leans towards "no trend"
        if np.ptp(a) == 0 or np.ptp(b) == 0:
            return 0.0
        return scipy.stats.spearmanr(a, b).statistic

    value = rho(n, misfit)
    # random_state (not rng) is what scipy >= 1.11 accepts
    with warnings.catch_warnings():   # a few points give a degenerate distribution: reported
        warnings.simplefilter("ignore", scipy.stats.DegenerateDataWarning)
        res = scipy.stats.bootstrap((n, misfit), rho, paired=True, vectorized=False,
                                    n_resamples=bootstrap, method="percentile",
                                    confidence_level=CONFIDENCE,
                                    random_state=np.random.default_rng(seed))
    low, high = float(res.confidence_interval.low), float(res.confidence_interval.high)
    ends = (f"misfit {misfit[0]:.3g} at n = {n[0]:g}, {misfit[-1]:.3g} at n = {n[-1]:g} "
            f"({len(n)} rows); L_fit {rows['L_fit'].iloc[-1]:.3g} beads at n = {n[-1]:g}")
    if not (math.isfinite(low) and math.isfinite(high)):
        verdict, why = "not measured", "no interval"
    elif low > 0:
        verdict, why = "reproduced", "the misfit to the continuum shape grows with n"
    elif high < 0:
        verdict, why = "refuted", "the misfit to the continuum shape falls with n"
    else:
        verdict, why = "not measured", "the interval holds 0: these rows do not resolve the trend"
    return claim_row("C5.2", quantity, value, low, high, "> 0 (small at small n, large at large n)",
                     verdict, f"{why}; {ends}", definition=definition)


def _long_wave_limit(n, ratio):
    """The ratio extrapolated to n = 2 from the :data:`LONG_WAVE_ROWS` smallest n (a quadratic
    in n - 2) with its 95% t-interval: ``(value, low, high)``."""
    x, y = n[:LONG_WAVE_ROWS] - 2.0, ratio[:LONG_WAVE_ROWS]
    coef, cov = np.polyfit(x, y, 2, cov=True)
    half = scipy.stats.t.ppf((1 + CONFIDENCE) / 2, len(x) - 3) * math.sqrt(cov[2, 2])
    return float(coef[2]), float(coef[2] - half), float(coef[2] + half)


def _claims_wavelength(ok) -> list[dict]:
    """C5.3: each wavelength over the continuum's, judged by its trend over n.

    ``L_fit / L_n``: it tends to 1 in the long-wave limit (extrapolated to n = 2) and falls
    below 1 at large n; ``L_excited / L_n``: a count of beads, known to one bead, below 1 at
    the smallest n and above it at the largest."""
    rows = ok[np.isfinite(ok["L_fit"]) & np.isfinite(ok["L_excited"]) & (ok["L_continuum"] > 0)]
    n = rows["n"].to_numpy(float)
    fit_q, count_q = "L_fit / L_continuum at the largest n", "L_excited / L_continuum at the largest n"
    fit_d = ("lambda = pi / B of the shape fit (the middle of the wave, above half its peak) "
             "over L_n; its trend over n and its limit at n = 2 (a quadratic over the "
             f"{LONG_WAVE_ROWS} smallest n, 95% t)")
    count_d = ("beads whose overlap exceeds 0.1% of the largest, at a snapshot with the peak "
               "mid-way, over L_n; interval: the count's resolution of one bead")
    if len(n) < LONG_WAVE_ROWS + 1:
        why = (f"{len(n)} exponent(s) with both wavelengths; the trend and the long-wave limit "
               f"need {LONG_WAVE_ROWS + 1}")
        return [not_measured("C5.3", fit_q, why, definition=fit_d),
                not_measured("C5.3", count_q, why, definition=count_d)]
    continuum = rows["L_continuum"].to_numpy(float)
    fitted = rows["L_fit"].to_numpy(float) / continuum
    rho = scipy.stats.spearmanr(n, fitted).statistic
    limit, low, high = _long_wave_limit(n, fitted)
    small_ok = 1 - LONG_WAVE_AGREES <= low and high <= 1 + LONG_WAVE_AGREES and rho < 0
    large_ok = fitted[-1] < 1
    verdict = "reproduced" if small_ok and large_ok else (
        "refuted" if not large_ok and fitted[-1] > 1 else "differs")
    answers = [claim_row(
        "C5.3", f"{fit_q} (n = {n[-1]:g})", fitted[-1], math.nan, math.nan,
        f"-> 1 as n -> 2 (agrees at small n: the limit within {LONG_WAVE_AGREES:.0%}), < 1 at "
        "large n", verdict,
        f"limit at n = 2: {limit:.3f} [{low:.3f}, {high:.3f}]; {fitted[0]:.3f} at n = {n[0]:g}; "
        f"Spearman correlation with n {rho:.3f} (it falls with n); no interval at the largest n: "
        "one fit, whose own uncertainty is not recorded", definition=fit_d)]
    count = rows["L_excited"].to_numpy(float)
    ratio = count / continuum
    bounds = [((count[k] - 1) / continuum[k], (count[k] + 1) / continuum[k]) for k in (0, -1)]
    below, above = bounds[0][1] < 1, bounds[1][0] > 1
    crossing = n[np.argmax(ratio > 1)] if (ratio > 1).any() else math.nan
    verdict = "reproduced" if below and above else (
        "refuted" if bounds[0][0] > 1 and bounds[1][1] < 1 else "differs")
    answers.append(claim_row(
        "C5.3", f"{count_q} (n = {n[-1]:g})", ratio[-1], bounds[1][0], bounds[1][1],
        "< 1 at the smallest n, > 1 at the largest", verdict,
        f"{ratio[0]:.3f} [{bounds[0][0]:.3f}, {bounds[0][1]:.3f}] at n = {n[0]:g}; above 1 from "
        f"n = {crossing:g}", definition=count_d))
    return answers


def _claim_speed(ok) -> dict:
    """C5.4: the speed error against n, judged as the statement it is: the dissertation gives
    no number, so "good agreement" is read against the continuum model's own accuracy, the
    error of its wavelength at the same n."""
    quantity = "largest |V_fit / V_continuum - 1| over n"
    definition = ("V_fit from the shape collapse, V_peak from the peak's travel over the beads "
                  "N/2 .. N - 20, against the continuum speed at the measured peak velocity; "
                  "interval: the error's range over n")
    rows = ok[np.isfinite(ok["V_rel_error"]) & np.isfinite(ok["L_fit"])]
    if len(rows) < 3:
        return not_measured("C5.4", quantity, f"{len(rows)} exponent(s) with a speed fit; a "
                            "trend over n needs at least 3", definition=definition)
    error = np.abs(rows["V_rel_error"].to_numpy(float))
    n = rows["n"].to_numpy(float)
    shape = np.abs(rows["L_fit"].to_numpy(float) / rows["L_continuum"].to_numpy(float) - 1)
    peak = np.abs(rows["V_peak"] / rows["V_continuum"] - 1).to_numpy(float)
    rho = scipy.stats.spearmanr(n, error).statistic
    worst = int(np.argmax(error))
    # the speed agrees well where its error stays well below the wavelength's at every n
    better = bool(np.all(error < shape / 2))
    return claim_row(
        "C5.4", quantity, error[worst], error.min(), error.max(),
        "good agreement (no number): the speed's error well below the model's own departure in "
        "wavelength", "reproduced" if better else "differs",
        f"|error| {'grows' if rho > 0 else 'falls' if rho < 0 else 'is flat'} with n (Spearman "
        f"{rho:.3f}): {error[0]:.2g} at n = {n[0]:g}, largest {error[worst]:.3g} at n = "
        f"{n[worst]:g}; the wavelength departs by {shape[worst]:.2g} "
        f"there; from the peak's travel the largest error is {np.nanmax(peak):.3g}",
        definition=definition)


def _claims_long(rows) -> list[dict]:
    """C5.5: per long run, the largest change of the wave's peak velocity, speed and shape
    between its first and last stations, against :data:`DISPERSION`."""
    definition = (f"the wave sampled at every step on {STATION_BEADS} beads at each station "
                  f"(from bead {FIRST_STATION}, every {STATION_SPACING}, and 60 before the end of "
                  f"a {LONG_N_BEADS}-bead chain): its peak velocity (median), speed (a line through "
                  f"the peak times) and shape (v / v_peak within {PROFILE_SPAN:g} transits of the "
                  "peak); value: the largest change from the first station of the three (of the "
                  "peak velocity and speed relative, of the shape the largest difference of the "
                  "normalised profiles); interval: +- twice the stations' own scatter; kept "
                  f"shape and speed: the interval below {DISPERSION:g}, dispersed: above it")
    quantity = "largest change of the wave's peak velocity, speed or shape along the chain"
    if rows.empty:
        return [not_measured("C5.5", quantity, "no long run in the table (kind 'long')",
                             definition=definition)]
    answers = []
    for r in rows.sort_values("n").itertuples():
        drifts = {"peak velocity": r.drift_v_max, "speed": r.drift_speed, "shape": r.drift_shape}
        where = f"{quantity} (n = {r.n:g}, over {r.distance:g} beads)"
        if not all(math.isfinite(d) for d in (*drifts.values(), r.drift_noise)):
            answers.append(not_measured("C5.5", where, "a station's measure is missing (NaN)",
                                        definition=definition))
            continue
        value = max(drifts.values())
        low, high = max(value - 2 * r.drift_noise, 0.0), value + 2 * r.drift_noise
        verdict = ("reproduced" if high < DISPERSION else "refuted" if low > DISPERSION
                   else "not measured")
        why = "; the interval holds the criterion" if verdict == "not measured" else ""
        answers.append(claim_row(
            "C5.5", where, value, low, high, f"no dispersion (below {DISPERSION:g})", verdict,
            "; ".join(f"{name} {change:.2g}" for name, change in drifts.items())
            + f"; scatter {r.drift_noise:.2g}; energy error {r.energy_error:.2g}{why}",
            definition=definition))
    return answers


def tolerance_scans(table: pd.DataFrame) -> dict:
    """The two tolerance scans of the study's table (``kind="tolerance"`` rows that
    succeeded), loosest tolerance first.

    Returns
    -------
    dict
        ``{"rtol": rows, "atol": rows}``: the rtol scan (atol ``RTOL_SCAN_ATOL``) and the atol
        scan (rtol 0), each with the boolean columns ``finished`` (VODE reached the end; True
        where a table has no such column) and ``used`` (finished with the chain steady at the
        end: the runs the dissertation's kinetic-energy error applies to).
    """
    rows = table.reindex(columns=list(dict.fromkeys([*COLUMNS, *table.columns])))
    rows = rows[(kind_of(rows) == "tolerance") & (rows["status"] == "success")].copy()
    rows["finished"] = rows["finished"].astype("boolean").fillna(True).astype(bool)
    rows["used"] = rows["finished"] & rows["steady"].astype("boolean").fillna(False).astype(bool)
    return {"rtol": rows[(rows["atol"] == RTOL_SCAN_ATOL) & (rows["rtol"] > 0)]
            .sort_values("rtol", ascending=False),
            "atol": rows[rows["rtol"] == 0].sort_values("atol", ascending=False)}


def _claims_tolerance(table) -> list[dict]:
    """C5.6: per scan (rtol with a tiny atol; atol with rtol 0), whether the dissertation's
    energy error falls with the tolerance, and how low it gets."""
    definition = (f"the dissertation's own solver (VODE, Adams) on a {TOLERANCE_BEADS}-bead chain "
                  f"of n = {TOLERANCE_N:g} to {STEADY_MARGIN:g} times its steady state; error "
                  "|E_kin(end) - E_kin(0)| / E_kin(0) (its §4 measure), over the runs that "
                  "finished steady; falls: Spearman correlation of log error with log tolerance "
                  f">= {FALLS:g} where the error is above {TREND_ABOVE:g} times the run's rounding "
                  "bound; near machine precision: the smallest error below its run's rounding "
                  "bound, n_fev x 2.2e-16 (every right-hand side evaluation's rounding added up); "
                  f"value: the smallest error, interval: the errors of the {FLOOR_POINTS} strictest "
                  "runs")
    answers = []
    for name, scan in tolerance_scans(table).items():
        column = name
        fixed = f"atol = {RTOL_SCAN_ATOL:g}" if name == "rtol" else "rtol = 0"
        quantity = f"smallest energy error over the {name} scan ({fixed})"
        failed = scan[~scan["finished"]]
        done, unsteady = scan[scan["used"]], scan[scan["finished"] & ~scan["used"]]
        if len(done) < FLOOR_POINTS + 2:
            answers.append(not_measured("C5.6", quantity, f"{len(done)} finished steady run(s) "
                                        f"in the {name} scan; a trend needs {FLOOR_POINTS + 2}",
                                        definition=definition))
            continue
        tol, error = done[column].to_numpy(float), done["energy_error"].to_numpy(float)
        bound = done["n_fev"].to_numpy(float) * EPSILON
        limited = error > TREND_ABOVE * bound          # the tolerance, not rounding, sets these
        if limited.sum() < 3:
            answers.append(not_measured("C5.6", quantity, f"{int(limited.sum())} run(s) of the "
                                        f"{name} scan above the rounding floor; a trend needs 3",
                                        definition=definition))
            continue
        rho = scipy.stats.spearmanr(np.log(tol[limited]), np.log(error[limited])).statistic
        floor = error[-FLOOR_POINTS:]
        best = int(np.argmin(error))
        value = float(error[best])
        low, high = min(value, float(floor.min())), max(value, float(floor.max()))
        falls, near = rho >= FALLS, value < bound[best]
        verdict = "reproduced" if falls and near else ("differs" if falls else "refuted")
        note = (f"error {error[0]:.2g} at {name} {tol[0]:g} down to {value:.2g} at "
                f"{tol[best]:g}, its run's rounding bound {bound[best]:.2g} ({bound[best] / value:.3g} "
                f"times it); Spearman {rho:.3f} over {int(limited.sum())} of {len(done)} runs")
        if len(failed):
            note += (f"; VODE did not finish at {name} "
                     + ", ".join(f"{t:g}" for t in failed[column]))
        if len(unsteady):
            note += (f"; left out, not steady at the end (contacts still closed: the kinetic "
                     f"energy is not the whole energy) at {name} "
                     + ", ".join(f"{t:g}" for t in unsteady[column]))
        if name == "rtol":
            note += ("; the dissertation's pure rtol (atol 0) cannot be run: VODE rejects a "
                     "zero error weight for beads at rest, so its own tiny atol stands in")
        answers.append(claim_row("C5.6", quantity, value, low, high,
                                 "falls with the tolerance to near machine precision", verdict,
                                 note, definition=definition))
    return answers


#: The study's contract (:class:`studies.study.Study`).
STUDY = Study("monodisperse", run_point, COLUMNS, CONVENTION, default_grid, summarize, claims)
#: The study's table: one row per point (:meth:`studies.study.Study.run`).
run = STUDY.run
