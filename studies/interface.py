"""Exponent interfaces (PHYSICS.md §7.2-7.3): the reflected energy over (n1, n2), and its collapse.

Each point strikes a chain whose contacts have exponent ``n1`` up to bead ``at`` and ``n2``
from there on (the dissertation's SI convention: steel beads, the steel Hertz prefactor on
every contact, a 0.11 m/s striker at bead 0) and measures, on the run's dense output:

- ``E_in``: the energy of the incoming pulse: the most energetic pulse moving right before
  the interface is reached, its peak within ``at / 4`` of bead ``at // 2`` (well separated
  from the struck end, whose rebounding beads are not part of it, and from the interface);
- ``E_refl``: the energy of the reflected pulse: the most energetic pulse moving left between
  the struck end and the interface (its beads at least ``MARGIN`` beads from both, its peak
  within ``at / 4`` of bead ``at // 2``) over the snapshots; 0 when none forms before
  ``t_end``;
- ``E_trans``: the energy of the transmitted pulses (moving right beyond the interface: the
  leading pulse and the train behind it) at the same time; ``n_trans`` counts those carrying
  at least ``TRAIN_SHARE`` (1%) of ``E_in`` (a multipulse has several); both NaN when nothing
  reflects;
- ``E_refl_frac = E_refl / E_in``, ``E_trans_frac = E_trans / E_in``.

A pulse is a run of beads moving the same way faster than 0.1% of the fastest bead, its
energy the kinetic energy of its beads plus the potential energy of the contacts among them
(:func:`quasiparticle.pulses.segment_pulses`).

The collapse (PHYSICS.md §7.3): the contours of ``E_refl_frac`` over the (n1, n2) plane look
like straight lines through one point (p, p), so ``E_refl_frac ~ f((n1 - p) / (n2 - p))``.
:func:`fit_pivot` finds p as the value that makes the points fall on one curve (the least
residual of one smooth curve through them against the logarithm of the collapse variable),
with a bootstrap uncertainty.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import time
import warnings

import numpy as np
import pandas as pd
import scipy.optimize

import sim
from quasiparticle.pulses import segment_pulses
from studies.sweep import run_sweep

#: Beads a measured pulse keeps from the struck end and from the interface.
MARGIN = 5
#: Run length in units of the slower medium's transit time over ``at`` beads, snapshots
#: kept, and steps per bead transit of the faster medium.
DURATION = 10.0
SNAPSHOTS = 800
PER_BEAD = 40
MAX_STEPS = 20_000_000
#: Speed (over the fastest bead's) at which the pulse counts as having reached the interface.
REACH_FRACTION = 0.2
#: Degree of the polynomial the collapsed points are fitted with (:func:`collapse_misfit`).
COLLAPSE_DEGREE = 7
#: Share of the incoming energy a transmitted pulse must carry to count in ``n_trans``.
TRAIN_SHARE = 0.01
#: Perturbed exponents stay above this (a solitary wave needs n > 2).
NOISE_FLOOR = 2.05
#: The full grid: n1 and n2 from 2.2 to 4.0 in steps of 0.2 (the dissertation's range).
EXPONENTS = tuple(np.round(np.arange(2.2, 4.01, 0.2), 2))
QUICK_EXPONENTS = (2.5, 3.0, 3.5, 4.0)   # 16 points: enough for the pivot fit
COLUMNS = ("n1", "n2", "at", "n_beads", "noise", "seed", "convention", "E_in", "E_refl", "E_trans",
           "E_refl_frac", "E_trans_frac", "n_trans", "t_in", "t_refl", "v_in", "v_refl", "energy_error",
           "status", "wall_time")


def run_point(*, n1, n2, at=50, n_beads=150, method="DOP853", v0=None, mass_ratio=1.0,
              noise=0.0, seed=0) -> dict:
    """One interface: the incoming, reflected and transmitted pulse energies; one row.

    Parameters
    ----------
    n1, n2 : float
        Exponents before and after the interface (> 2).
    at : int
        First bead of the second medium.
    n_beads : int
        Chain length; the pulse must be able to travel back to ``at // 2``.
    v0 : float, optional
        Striker speed, m/s (default the convention's 0.11 m/s).
    mass_ratio : float
        Mass of the beads after bead ``at`` over the bead mass (a combined mass and exponent
        interface, PHYSICS.md §7.6).
    noise, seed : float, int
        Gaussian noise of standard deviation ``noise`` added to every exponent (drawn from
        ``seed``; exponents kept above ``NOISE_FLOOR``), PHYSICS.md §7.5.
    method : str
        "DOP853" (rtol 1e-8) or "blanes_moan" (windowed, ``PER_BEAD`` steps per transit of
        the faster medium). In the SI convention the two media's time scales differ by up to
        three orders of magnitude (2.2 against 4.0), where the adaptive step wins by 25x;
        for close exponents the fixed step is faster. Both agree to 1e-5 in ``E_refl_frac``.

    Returns
    -------
    dict
        Keys :data:`COLUMNS` (energies in J, times in s, velocities in m/s).
    """
    for name, n in (("n1", n1), ("n2", n2)):
        if not n > 2:
            raise ValueError(f"{name} must be > 2 (a solitary wave needs n > 2); got {n}")
    if not 2 * MARGIN + 2 < at < n_beads - MARGIN:
        raise ValueError(f"at must leave room for the pulses on both sides; got at={at}, "
                         f"n_beads={n_beads}")
    conv = sim.DISSERTATION_SI if v0 is None else sim.DISSERTATION_SI.with_striker(v0)
    if not mass_ratio > 0:
        raise ValueError(f"mass_ratio must be a positive mass ratio; got {mass_ratio}")
    mass2 = None if mass_ratio == 1.0 else float(mass_ratio) * conv.mass
    chain, state = conv.scene("interface", n1=float(n1), n2=float(n2), at=int(at), mass2=mass2,
                              n_beads=int(n_beads))
    if noise:
        chain = noisy_chain(chain, noise, seed)
    started = time.perf_counter()
    # each medium's transit time per bead, struck at the same speed: the step follows the
    # faster, the run's length the slower
    transit_times = [transit(conv, n) for n in (n1, n2)]
    # the whole chain is kept at SNAPSHOTS times; an increasing exponent reflects late, when
    # the gaps at the interface close (PHYSICS.md §7.2), hence the long run
    t_end = DURATION * max(transit_times) * at
    options = ({"dt": min(transit_times) / PER_BEAD} if method == "blanes_moan"
               else {"rtol": 1e-8})
    # when the pulse reaches the interface: a fifth of the fastest speed, which a pulse
    # weakened by noise still reaches (half of it may never come; then the whole run counts
    # as before the interface)
    reach = sim.simulate(chain, state, t_end, method=method, keep="none", energy_tol=1e-4,
                         max_steps=MAX_STEPS, raise_on_failure=False,
                         stop=sim.PulseReaches(at, fraction=REACH_FRACTION), **options)
    times = np.unique(np.r_[np.linspace(0.0, reach.t_end, SNAPSHOTS // 4 + 1)[1:],
                            np.linspace(reach.t_end, t_end, SNAPSHOTS)])
    probe = sim.Probe(times=times)
    run = sim.simulate(chain, state, t_end, method=method, observers=[probe], keep="none",
                       energy_tol=1e-4, max_steps=MAX_STEPS, raise_on_failure=False, **options)
    # every snapshot is segmented once; the three pulses are picked from the same lists
    pulses = {t: snapshot_pulses(chain, probe.snapshots[t]) for t in times if t in probe.snapshots}
    (t_in, pulse_in), (t_refl, pulse_refl) = incoming_and_reflected(pulses, at, reach.t_end)
    transmitted = [] if pulse_refl is None else [
        p for p in pulses[t_refl] if p["direction"] > 0 and p["first"] >= at]
    e_in = pulse_in["energy"]
    e_refl = 0.0 if pulse_refl is None else pulse_refl["energy"]
    e_trans = math.nan if not transmitted else sum(p["energy"] for p in transmitted)
    n_trans = sum(p["energy"] >= TRAIN_SHARE * e_in for p in transmitted) if transmitted \
        else math.nan
    return {"n1": float(n1), "n2": float(n2), "at": int(at), "n_beads": int(n_beads),
            "noise": float(noise), "seed": int(seed),
            "convention": conv.name, "E_in": e_in, "E_refl": e_refl,
            "E_trans": e_trans, "E_refl_frac": e_refl / e_in, "E_trans_frac": e_trans / e_in,
            "n_trans": n_trans, "t_in": t_in, "t_refl": t_refl, "v_in": pulse_in["v_peak"],
            "v_refl": math.nan if pulse_refl is None else pulse_refl["v_peak"],
            "energy_error": float(abs(run.energy_error_max)), "status": run.status.value,
            "wall_time": time.perf_counter() - started}


def noisy_chain(chain, noise, seed):
    """``chain`` with Gaussian noise of standard deviation ``noise`` added to every contact
    exponent, drawn from ``numpy.random.default_rng(seed)`` and kept above ``NOISE_FLOOR``
    (PHYSICS.md §7.5)."""
    if not noise >= 0:
        raise ValueError(f"noise must be a standard deviation >= 0; got {noise}")
    drawn = np.random.default_rng(seed).normal(scale=noise, size=chain.n_contacts)
    return dataclasses.replace(chain, exponents=np.maximum(chain.exponents + drawn, NOISE_FLOOR))


def transit(conv, n):
    """Time per bead of the pulse in a uniform chain of exponent ``n`` (s).

    Kept per process (a short run each time, asked for several times by every point).
    """
    return _transit(conv, float(n))


@functools.lru_cache(maxsize=256)
def _transit(conv, n):
    chain, state = conv.scene("uniform", exponent=n, n_beads=40)
    reach = sim.simulate(chain, state, method="DOP853", rtol=1e-8, keep="none",
                         stop=sim.PulseReaches(30))
    return reach.t_end / 30


def snapshot_pulses(chain, state):
    """The pulses of a snapshot (:func:`quasiparticle.pulses.segment_pulses`)."""
    compressions = chain.precompression + state.u[:-1] - state.u[1:]
    return segment_pulses(state.v, compressions, chain.masses, chain.exponents, chain.prefactors)


def incoming_and_reflected(pulses, at, t_reach):
    """The incoming and the reflected pulse of an interface at bead ``at`` (module docstring).

    Parameters
    ----------
    pulses : dict
        ``{t: [pulse, ...]}`` of the snapshots (:func:`snapshot_pulses`).
    at : int
        First bead of the second medium.
    t_reach : float
        When the pulse reaches the interface: the incoming pulse is taken before, the
        reflected one after.

    Returns
    -------
    ((t_in, incoming), (t_refl, reflected))
        Each ``(nan, None)`` when no pulse qualifies.
    """
    middle = at // 2
    incoming = strongest_pulse(pulses, lambda t, p: (
        t < t_reach and p["direction"] > 0 and MARGIN <= p["first"] and p["last"] < at
        and abs(p["position"] - middle) <= at / 4))
    reflected = strongest_pulse(pulses, lambda t, p: (
        t > t_reach and p["direction"] < 0 and p["first"] >= MARGIN
        and p["last"] <= at - MARGIN and abs(p["position"] - middle) <= at / 4))
    return incoming, reflected


def strongest_pulse(pulses, accept):
    """``(t, pulse)``: the most energetic pulse ``accept(t, pulse)`` admits over the
    snapshots' pulses ``{t: [pulse, ...]}``; ``(nan, None)`` if there is none."""
    best = (math.nan, None)
    for t, found in pulses.items():
        for p in found:
            if accept(t, p) and (best[1] is None or p["energy"] > best[1]["energy"]):
                best = (t, p)
    return best


def default_grid(*, quick=False) -> list[dict]:
    """Every (n1, n2) pair of :data:`EXPONENTS` (or :data:`QUICK_EXPONENTS`)."""
    exponents = QUICK_EXPONENTS if quick else EXPONENTS
    return [{"n1": float(a), "n2": float(b)} for a in exponents for b in exponents]


def run(grid=None, *, quick=False, executor=None, cache_dir=None, workers=None,
        scheduler=None) -> pd.DataFrame:
    """The interface map: one row per (n1, n2) point (:func:`run_point`), through a sweep."""
    points = default_grid(quick=quick) if grid is None else list(grid)
    return run_sweep("interface", run_point, points, columns=COLUMNS, executor=executor,
                     cache_dir=cache_dir, workers=workers, scheduler=scheduler)


def collapse_misfit(p, n1, n2, y):
    """How far the points are from one smooth curve of ``x = log((n1 - p) / (n2 - p))``: the
    residual sum of squares of a degree-``COLLAPSE_DEGREE`` polynomial in x fitted to them
    (a smooth function of p, unlike a criterion that depends only on the points' order)."""
    x = np.log((n1 - p) / (n2 - p))
    with warnings.catch_warnings():   # bootstrap resamples repeat points: few distinct x
        warnings.simplefilter("ignore", np.exceptions.RankWarning)
        curve = np.polynomial.Polynomial.fit(x, y, COLLAPSE_DEGREE)
    return float(np.sum((y - curve(x)) ** 2))


def fit_pivot(table: pd.DataFrame, *, bootstrap=200, seed=0) -> dict:
    """The pivot p that collapses ``E_refl_frac`` onto one curve of ``(n1 - p) / (n2 - p)``.

    p must lie below every exponent of the map (so the variable is positive). At the right p
    the points trace one curve, so one smooth curve through them leaves the least residual
    (:func:`collapse_misfit`); it is minimised over p (on a grid, then refined). The
    uncertainty is the standard deviation of p over ``bootstrap`` resamplings of the points.

    Returns
    -------
    dict
        ``p``, ``p_err``, ``misfit`` (residual sum of squares at p), ``points``.
    """
    ok = table[(table["status"] == "success") & np.isfinite(table["E_refl_frac"])]
    n1, n2, y = (ok[c].to_numpy(float) for c in ("n1", "n2", "E_refl_frac"))
    least = COLLAPSE_DEGREE + 3
    if len(y) < least:
        raise ValueError(f"fit_pivot needs at least {least} successful points (a smooth curve of "
                         f"degree {COLLAPSE_DEGREE} through them); got {len(y)}")
    upper = min(n1.min(), n2.min()) - 1e-3

    def solve(a, b, c):
        # the misfit may have several local minima: a grid first, then refine
        grid = np.linspace(0.0, upper, 100)   # the misfit is smooth: refined below
        k = int(np.argmin([collapse_misfit(p, a, b, c) for p in grid]))
        lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
        res = scipy.optimize.minimize_scalar(lambda p: collapse_misfit(p, a, b, c),
                                             bounds=(lo, hi), method="bounded",
                                             options={"xatol": 1e-6})
        return float(res.x), float(res.fun)

    p, misfit = solve(n1, n2, y)
    rng = np.random.default_rng(seed)
    samples = []
    for _ in range(bootstrap):
        k = rng.integers(0, len(y), len(y))
        if len(np.unique(np.c_[n1[k], n2[k]], axis=0)) >= least:
            samples.append(solve(n1[k], n2[k], y[k])[0])
    return {"p": p, "p_err": float(np.std(samples)) if samples else math.nan,
            "misfit": misfit, "points": len(y)}


#: The unit convention of every row (PHYSICS.md §2).
CONVENTION = sim.DISSERTATION_SI.name


def summarize(table: pd.DataFrame) -> str:
    """The printed summary: the map, the largest reflections and the fitted pivot."""
    lines = []
    ok = table[table["status"] != "exception"]
    if not ok.empty:
        grid = ok.pivot_table(index="n1", columns="n2", values="E_refl_frac")
        lines.append("reflected energy fraction E_refl / E_in (rows n1, columns n2):")
        lines.append(grid.to_string(float_format=lambda x: f"{x:.4f}"))
    failed = table[table["status"] != "success"]
    if not failed.empty:
        lines.append(f"{len(failed)} point(s) did not succeed: " + ", ".join(
            f"({r.n1}, {r.n2}) {r.status}" for r in failed.itertuples()))
    try:
        fit = fit_pivot(table)
        lines.append(f"collapse E_refl ~ f((n1 - p) / (n2 - p)): p = {fit['p']:.3f} +- "
                     f"{fit['p_err']:.3f} ({fit['points']} points, bootstrap)")
    except ValueError as err:
        lines.append(f"no pivot fit: {err}")
    return "\n".join(lines)
