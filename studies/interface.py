"""Exponent interfaces (docs/model.md §7.2-7.3): the reflected energy over (n1, n2), and its collapse.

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
- ``E_refl_frac = E_refl / E_in``, ``E_trans_frac = E_trans / E_in``; what neither holds stays
  near the interface (trapped, or in pulses too weak to segment);
- ``peak_trans_1`` .. ``peak_trans_3``: the peak velocities of the first three transmitted
  pulses (front first) over ``v_in``, NaN where the train has fewer;
- ``v_in``, ``v_refl``: the crest speeds of the incoming and the reflected pulse, the largest
  peak speed of each over the snapshots in which it qualifies (:func:`crest_speeds`).

A pulse is a run of beads moving the same way faster than 0.1% of the fastest bead, its
energy the kinetic energy of its beads plus the potential energy of the contacts among them
(:func:`quasiparticle.pulses.segment_pulses`).

The collapse (docs/model.md §7.3): the contours of ``E_refl_frac`` over the (n1, n2) plane look
like straight lines through one point (p, p), so ``E_refl_frac ~ f((n1 - p) / (n2 - p))``.
:func:`fit_pivot` finds p as the value that makes the points fall on one curve (the least
residual of one smooth curve through them against the logarithm of the collapse variable),
with a bootstrap interval.

:func:`claims` answers the dissertation's claims C6.1 to C6.4 (:mod:`studies.claims`) from
the table.
"""

from __future__ import annotations

import dataclasses
import math
import time
import warnings

import numpy as np
import pandas as pd
import scipy.optimize
import scipy.stats

import quasiparticle as qp
import sim
from quasiparticle.pulses import segment_pulses
from studies.claims import claim_row, claims_frame, not_measured, successful
from studies.study import Study

#: Beads a measured pulse keeps from the struck end and from the interface.
MARGIN = 5
#: Run length in units of the slower medium's transit time over ``at`` beads, snapshots
#: kept, and steps per bead transit of the struck medium (the paced fixed step).
DURATION = 10.0
SNAPSHOTS = 800
PER_BEAD = 40
MAX_STEPS = 20_000_000
#: Speed (over the fastest bead's) at which the pulse counts as having reached the interface.
REACH_FRACTION = 0.2
#: Degree of the polynomial the collapsed points are fitted with (:func:`collapse_misfit`).
COLLAPSE_DEGREE = 7
#: numpy's warning of a poorly conditioned fit (numpy.exceptions from 2.0, polyutils before)
RANK_WARNING = getattr(np.exceptions, "RankWarning", None) or np.polynomial.polyutils.RankWarning
#: Bootstrap resamples of the pivot fit (each one a full minimisation, some 40 ms on the full
#: grid) and the confidence level of its interval and of the claims' intervals.
BOOTSTRAP = 199
CONFIDENCE = 0.95
#: Share of the incoming energy a transmitted pulse must carry to count in ``n_trans``.
TRAIN_SHARE = 0.01
#: Perturbed exponents stay above this (a solitary wave needs n > 2).
NOISE_FLOOR = 2.05
#: The full grid: n1 and n2 from 2.2 to 4.0 in steps of 0.2 (the dissertation's range).
EXPONENTS = tuple(np.round(np.arange(2.2, 4.01, 0.2), 2))
QUICK_EXPONENTS = (2.5, 3.0, 3.5, 4.0)   # 16 points: enough for the pivot fit
#: The interfaces the dissertation describes in detail: 3.0 -> 3.5 and 3.0 -> 2.5.
DESCRIBED = ((3.0, 3.5), (3.0, 2.5))
COLUMNS = ("n1", "n2", "at", "n_beads", "noise", "seed", "convention", "E_in", "E_refl", "E_trans",
           "E_refl_frac", "E_trans_frac", "n_trans", "peak_trans_1", "peak_trans_2", "peak_trans_3",
           "t_in", "t_refl", "v_in", "v_refl", "energy_error", "status", "wall_time")


def run_point(*, n1, n2, at=50, n_beads=150, method="blanes_moan", v0=None, mass_ratio=1.0,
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
        interface, docs/model.md §7.6).
    noise, seed : float, int
        Gaussian noise of standard deviation ``noise`` added to every exponent (drawn from
        ``seed``; exponents kept above ``NOISE_FLOOR``), docs/model.md §7.5.
    method : str
        "blanes_moan" (default: windowed and paced, ``sim.simulate(pace=True)``: ``PER_BEAD``
        steps per transit of the struck medium, each medium then stepped at its own time
        scale, which in the SI convention differ by up to three orders of magnitude, 2.2
        against 4.0) or "DOP853" (rtol 1e-8). On the quick grid (16 points) the paced scheme
        takes 19 s against DOP853's 39 s, and the two agree to 6e-8 in ``E_refl_frac``, 2e-5
        in ``E_trans_frac`` and 2e-4 (relative) in ``v_refl``, with the same ``n_trans``
        everywhere.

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
    transit_times = [conv.transit(n) for n in (n1, n2)]
    # the whole chain is kept at SNAPSHOTS times; an increasing exponent reflects late, when
    # the gaps at the interface close (docs/model.md §7.2), hence the long run
    t_end = DURATION * max(transit_times) * at
    # the fixed step is paced: PER_BEAD steps per transit in the struck medium, and each
    # medium at its own time scale from there (sim.simulate's pace)
    scheme = (sim.FixedStep("blanes_moan", transit_times[0] / PER_BEAD, pace=True)
              if method == "blanes_moan" else sim.Adaptive(method, rtol=1e-8))
    # when the pulse reaches the interface: a fifth of the fastest speed, which a pulse
    # weakened by noise still reaches (half of it may never come; then the whole run counts
    # as before the interface)
    reach = sim.simulate(chain, state, t_end, method=scheme, keep="none", energy_tol=1e-4,
                         max_steps=MAX_STEPS, raise_on_failure=False,
                         stop=sim.PulseReaches(at, fraction=REACH_FRACTION))
    times = np.unique(np.r_[np.linspace(0.0, reach.t_end, SNAPSHOTS // 4 + 1)[1:],
                            np.linspace(reach.t_end, t_end, SNAPSHOTS)])
    probe = sim.Probe(times=times)
    run = sim.simulate(chain, state, t_end, method=scheme, observers=[probe], keep="none",
                       energy_tol=1e-4, max_steps=MAX_STEPS, raise_on_failure=False)
    # every snapshot is segmented once; the three pulses are picked from the same lists
    pulses = {t: snapshot_pulses(chain, probe.snapshots[t]) for t in times if t in probe.snapshots}
    (t_in, pulse_in), (t_refl, pulse_refl) = incoming_and_reflected(pulses, at, reach.t_end)
    v_in, v_refl = crest_speeds(pulses, at, reach.t_end)
    transmitted = [] if pulse_refl is None else [
        p for p in pulses[t_refl] if p["direction"] > 0 and p["first"] >= at]
    e_in = pulse_in["energy"]
    e_refl = 0.0 if pulse_refl is None else pulse_refl["energy"]
    e_trans = math.nan if not transmitted else sum(p["energy"] for p in transmitted)
    n_trans = sum(p["energy"] >= TRAIN_SHARE * e_in for p in transmitted) if transmitted \
        else math.nan
    train = sorted(transmitted, key=lambda p: -p["first"])[:3]
    peaks = [abs(p["v_peak"]) / v_in for p in train] + [math.nan] * (3 - len(train))
    return {"n1": float(n1), "n2": float(n2), "at": int(at), "n_beads": int(n_beads),
            "noise": float(noise), "seed": int(seed),
            "convention": conv.name, "E_in": e_in, "E_refl": e_refl,
            "E_trans": e_trans, "E_refl_frac": e_refl / e_in, "E_trans_frac": e_trans / e_in,
            "n_trans": n_trans, **{f"peak_trans_{k}": v for k, v in enumerate(peaks, 1)},
            "t_in": t_in, "t_refl": t_refl, "v_in": v_in, "v_refl": v_refl,
            "energy_error": float(abs(run.energy_error_max)), "status": run.status.value,
            "wall_time": time.perf_counter() - started}


def noisy_chain(chain, noise, seed):
    """``chain`` with Gaussian noise of standard deviation ``noise`` added to every contact
    exponent, drawn from ``numpy.random.default_rng(seed)`` and kept above ``NOISE_FLOOR``
    (docs/model.md §7.5)."""
    if not noise >= 0:
        raise ValueError(f"noise must be a standard deviation >= 0; got {noise}")
    drawn = np.random.default_rng(seed).normal(scale=noise, size=chain.n_contacts)
    return dataclasses.replace(chain, exponents=np.maximum(chain.exponents + drawn, NOISE_FLOOR))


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
    incoming, reflected = _accepts(at, t_reach)
    return strongest_pulse(pulses, incoming), strongest_pulse(pulses, reflected)


def crest_speeds(pulses, at, t_reach):
    """``(v_in, v_refl)``: the largest peak speed, signed, of the incoming and the reflected
    pulse over the snapshots in which each qualifies (:func:`incoming_and_reflected`); NaN
    where none does. A discrete pulse's peak speed swings by some 5% as it moves from bead to
    bead, so the peak speed of one snapshot (the most energetic, chosen by differences of its
    energy at the level of rounding) is not a property of the pulse; its largest is, the crest
    on a bead."""
    speeds = []
    for accept in _accepts(at, t_reach):
        found = [p["v_peak"] for t, ps in pulses.items() for p in ps if accept(t, p)]
        speeds.append(max(found, key=abs) if found else math.nan)
    return tuple(speeds)


def _accepts(at, t_reach):
    """The rules that admit a snapshot's pulse as the incoming and as the reflected one."""
    middle = at // 2

    def incoming(t, p):
        return (t < t_reach and p["direction"] > 0 and MARGIN <= p["first"] and p["last"] < at
                and abs(p["position"] - middle) <= at / 4)

    def reflected(t, p):
        return (t > t_reach and p["direction"] < 0 and p["first"] >= MARGIN
                and p["last"] <= at - MARGIN and abs(p["position"] - middle) <= at / 4)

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
    """Every (n1, n2) pair of :data:`EXPONENTS` (or :data:`QUICK_EXPONENTS`), and the two
    interfaces the dissertation describes (:data:`DESCRIBED`, claims C6.1 and C6.2)."""
    exponents = QUICK_EXPONENTS if quick else EXPONENTS
    pairs = [(float(a), float(b)) for a in exponents for b in exponents]
    pairs += [pair for pair in DESCRIBED if pair not in pairs]
    return [{"n1": a, "n2": b} for a, b in pairs]


def collapse_misfit(p, n1, n2, y):
    """How far the points are from one smooth curve of ``x = log((n1 - p) / (n2 - p))``: the
    residual sum of squares of a degree-``COLLAPSE_DEGREE`` polynomial in x fitted to them
    (a smooth function of p, unlike a criterion that depends only on the points' order)."""
    x = np.log((n1 - p) / (n2 - p))
    with warnings.catch_warnings():   # bootstrap resamples repeat points: few distinct x
        warnings.simplefilter("ignore", RANK_WARNING)
        curve = np.polynomial.Polynomial.fit(x, y, COLLAPSE_DEGREE)
    return float(np.sum((y - curve(x)) ** 2))


def fit_pivot(table: pd.DataFrame, *, bootstrap=BOOTSTRAP, seed=0, confidence=CONFIDENCE) -> dict:
    """The pivot p that collapses ``E_refl_frac`` onto one curve of ``(n1 - p) / (n2 - p)``.

    p must lie below every exponent of the map (so the variable is positive). At the right p
    the points trace one curve, so one smooth curve through them leaves the least residual
    (:func:`collapse_misfit`); it is minimised over p (on a grid, then refined).

    The uncertainty comes from ``bootstrap`` resamplings of the points
    (:func:`scipy.stats.bootstrap`, percentile method): ``p_low``, ``p_high`` is the central
    ``confidence`` interval of the resampled p, ``p_err`` their standard deviation. A resample
    with fewer than ``COLLAPSE_DEGREE + 3`` distinct points has no fit and is left out (on
    the 16-point quick grid about half are).

    Parameters
    ----------
    table : pandas.DataFrame
        The study's table; only rows with ``status == "success"`` and a finite
        ``E_refl_frac`` count.
    bootstrap : int
        Resamples (0: no interval).
    seed : int
        Seed of the resampling.
    confidence : float
        Confidence level of ``p_low``, ``p_high``.

    Returns
    -------
    dict
        ``p``, ``p_err``, ``p_low``, ``p_high``, ``confidence``, ``resamples`` (those with a
        fit), ``p_max`` (the largest p searched), ``misfit`` (residual sum of squares at p),
        ``at_edge`` (True where the misfit is least at an end of the range searched, 0 or
        ``p_max``, with nothing lower inside: p is then a bound of the search, not a
        minimum) and ``points``.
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
        misfits = [collapse_misfit(p, a, b, c) for p in grid]
        k = int(np.argmin(misfits))
        lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
        res = scipy.optimize.minimize_scalar(lambda p: collapse_misfit(p, a, b, c),
                                             bounds=(lo, hi), method="bounded",
                                             options={"xatol": 1e-6})
        # least at an end of the grid and nothing lower next to it: the misfit falls towards
        # (or beyond) the range's end, so p is no minimum
        at_edge = bool(k in (0, len(grid) - 1) and misfits[k] <= res.fun)
        return float(res.x), float(res.fun), at_edge

    def resampled(k):
        k = k.astype(int)
        if len(np.unique(np.c_[n1[k], n2[k]], axis=0)) < least:
            return math.nan
        return solve(n1[k], n2[k], y[k])[0]

    p, misfit, at_edge = solve(n1, n2, y)
    low = high = err = math.nan
    samples = np.array([])
    if bootstrap > 0:
        # the rows' indices are resampled, so one statistic sees (n1, n2, y) together;
        # random_state (not rng) is what scipy >= 1.11 accepts
        with warnings.catch_warnings():   # NaN resamples make scipy's interval NaN: below
            warnings.simplefilter("ignore", scipy.stats.DegenerateDataWarning)
            res = scipy.stats.bootstrap((np.arange(len(y)),), resampled, n_resamples=bootstrap,
                                        vectorized=False, method="percentile",
                                        confidence_level=confidence,
                                        random_state=np.random.default_rng(seed))
        drawn = np.asarray(res.bootstrap_distribution, float)
        samples = drawn[np.isfinite(drawn)]
        low, high = (float(b) for b in (res.confidence_interval.low, res.confidence_interval.high))
        if not (math.isfinite(low) and math.isfinite(high)) and samples.size >= 2:
            # scipy's quantiles carry the NaN of the resamples without a fit: the same
            # percentile interval over those with one
            low, high = (float(b) for b in np.quantile(samples, [(1 - confidence) / 2,
                                                                 (1 + confidence) / 2]))
        err = float(np.std(samples)) if samples.size else math.nan
    return {"p": p, "p_err": err, "p_low": low, "p_high": high, "confidence": confidence,
            "resamples": int(samples.size), "p_max": upper, "misfit": misfit, "at_edge": at_edge,
            "points": len(y)}


#: The unit convention of every row (docs/model.md §2).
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
        lines.append(f"collapse E_refl ~ f((n1 - p) / (n2 - p)): p = {fit['p']:.3f}, "
                     f"{fit['confidence']:.0%} interval [{fit['p_low']:.3f}, {fit['p_high']:.3f}], "
                     f"+- {fit['p_err']:.3f} ({fit['points']} points; bootstrap, "
                     f"{fit['resamples']} resamples with a fit)"
                     + ("; at an end of the range searched: no minimum" if fit["at_edge"] else ""))
    except ValueError as err:
        lines.append(f"no pivot fit: {err}")
    return "\n".join(lines)


#: What the claims expect: the pivot (C6.3), the peak-velocity ratio "an order of magnitude
#: weaker" read as 0.1 within a factor of 3 (C6.1), and a "significant" reflection (C6.2).
PIVOT_CLAIMED = 1.65
WEAKER = 0.1
WEAKER_FACTOR = 3.0
SIGNIFICANT = 0.01


def claims(table: pd.DataFrame, *, bootstrap=BOOTSTRAP) -> pd.DataFrame:
    """The answers to claims C6.1 to C6.4 (:mod:`studies.claims`) from the study's table.

    Only rows with ``status == "success"`` count; a claim whose points are missing or failed
    is "not measured", so a quick grid or a table of failed rows gives a table too.

    Parameters
    ----------
    table : pandas.DataFrame
        The study's table (:func:`run`).
    bootstrap : int
        Resamples of the pivot fit (:func:`fit_pivot`).

    Returns
    -------
    pandas.DataFrame
        One row per claim, columns :data:`studies.claims.COLUMNS`.
    """
    # a table of failed rows lacks the measured columns: they are NaN here
    ok = successful(table, COLUMNS)
    return claims_frame([_claim_increasing(ok), _claim_decreasing(ok),
                         _claim_pivot(ok, bootstrap), _claim_raised(ok)])


def _point(ok, n1, n2):
    """The successful row at (n1, n2) with a measured incoming pulse, or None."""
    found = ok[np.isclose(ok["n1"], n1) & np.isclose(ok["n2"], n2) & np.isfinite(ok["E_in"])
               & np.isfinite(ok["E_refl_frac"])]
    return None if found.empty else found.iloc[0]


def _claim_increasing(ok) -> dict:
    quantity = "|v_refl / v_in| at n1 = 3.0 -> n2 = 3.5"
    row = _point(ok, 3.0, 3.5)
    if row is None:
        return not_measured("C6.1", quantity, "no successful point (3.0, 3.5) in the table")
    band = (WEAKER / WEAKER_FACTOR, WEAKER * WEAKER_FACTOR)
    expected = f"~{WEAKER:g} (an order of magnitude: {band[0]:.3g} .. {band[1]:.3g})"
    parts = (f"E_refl_frac = {row['E_refl_frac']:.3g}, E_trans_frac = {row['E_trans_frac']:.3g}, "
             f"n_trans = {row['n_trans']:g}")
    caveat = ("no interval: one run, whose peak velocities have no resolution estimate; "
              f"'an order of magnitude' read as {WEAKER:g} within a factor of {WEAKER_FACTOR:g}; "
              "the delayed secondary pulse is not separated by the table")
    if not row["E_refl"] > 0 or not np.isfinite(row["v_refl"]):
        return claim_row("C6.1", quantity, 0.0, math.nan, math.nan, expected, "refuted",
                         f"no reflected pulse formed before the run's end; {parts}")
    ratio = abs(row["v_refl"] / row["v_in"])
    # without a measured transmitted share, what the reflection leaves (energy is conserved)
    transmitted = (row["E_trans_frac"] if np.isfinite(row["E_trans_frac"])
                   else 1.0 - row["E_refl_frac"])
    verdict, why = (
        ("refuted", "most of the energy is not transmitted") if not transmitted > 0.5 else
        ("reproduced", "most energy transmitted, the reflection ~10x weaker")
        if band[0] <= ratio <= band[1] else
        ("differs", f"most energy transmitted, but the reflection is {1 / ratio:.3g}x weaker in "
                    f"peak velocity, outside the band"))
    return claim_row("C6.1", quantity, ratio, math.nan, math.nan, expected, verdict,
                     f"{why}; {parts}; {caveat}")


def _claim_decreasing(ok) -> dict:
    quantity = "E_refl_frac at n1 = 3.0 -> n2 = 2.5"
    row = _point(ok, 3.0, 2.5)
    if row is None:
        return not_measured("C6.2", quantity, "no successful point (3.0, 2.5) in the table")
    frac, n_trans = float(row["E_refl_frac"]), row["n_trans"]
    expected = f"> {SIGNIFICANT:g}, with n_trans >= 2 (a multipulse)"
    caveat = ("no interval: one run; criterion: E_refl_frac > 1% and at least two transmitted "
              "pulses carrying 1% of E_in each when the reflection is measured; the reflection "
              "being one solitary wave and the rectangular pulse are not measured by the table")
    if not frac > SIGNIFICANT:
        verdict, why = "refuted", f"no significant reflection (E_refl_frac <= {SIGNIFICANT:g})"
    elif n_trans >= 2:
        verdict, why = "reproduced", f"a significant reflection and a train of {n_trans:g} pulses"
    else:
        verdict = "differs"
        why = (f"a significant reflection, but n_trans = {n_trans:g}: no multipulse by the time "
               "the reflected pulse is measured (the train may split later)")
    return claim_row("C6.2", quantity, frac, math.nan, math.nan, expected, verdict,
                     f"{why}; {caveat}")


def _claim_pivot(ok, bootstrap) -> dict:
    quantity = "pivot p of the collapse E_refl ~ f((n1 - p) / (n2 - p))"
    try:
        fit = fit_pivot(ok, bootstrap=bootstrap)
    except ValueError as err:
        return not_measured("C6.3", quantity, f"no pivot fit: {err}")
    p, low, high = fit["p"], fit["p_low"], fit["p_high"]
    method = (f"{fit['confidence']:.0%} percentile bootstrap over the rows "
              f"(scipy.stats.bootstrap, {fit['resamples']} of {bootstrap} resamples with a fit; "
              f"{fit['points']} points)")
    expected = f"~{PIVOT_CLAIMED:g}"
    if fit["at_edge"]:
        return claim_row("C6.3", quantity, p, math.nan, math.nan, expected, "not measured",
                         f"the misfit is least at an end of the range searched (p = {p:.3g} of "
                         f"0 .. {fit['p_max']:.3g}): no minimum inside it; {method}")
    if not (math.isfinite(low) and math.isfinite(high)):
        return claim_row("C6.3", quantity, p, low, high, expected, "not measured",
                         f"too few resamples with a fit for an interval; {method}")
    if high - low > fit["p_max"] / 2:
        # an interval over half the searched range says the grid does not determine p
        return claim_row("C6.3", quantity, p, low, high, expected, "not measured",
                         f"p is not determined by this grid (the interval spans over half of "
                         f"0 .. {fit['p_max']:.3g}, the range searched); {method}")
    if low <= PIVOT_CLAIMED <= high:
        return claim_row("C6.3", quantity, p, low, high, expected, "reproduced", method)
    distance = PIVOT_CLAIMED - (high if PIVOT_CLAIMED > high else low)
    return claim_row("C6.3", quantity, p, low, high, expected, "differs",
                     f"{PIVOT_CLAIMED:g} lies {abs(distance):.3g} {'above' if distance > 0 else 'below'} "
                     f"the interval (p - {PIVOT_CLAIMED:g} = {p - PIVOT_CLAIMED:+.3g}); {method}")


def _claim_raised(ok) -> dict:
    quantity = "slope of E_refl_frac against n1 at fixed n2 - n1 < 0"
    rows = ok[np.isfinite(ok["E_refl_frac"]) & np.isfinite(ok["n1"]) & np.isfinite(ok["n2"])]
    step = (rows["n2"] - rows["n1"]).round(6)
    rows, step = rows[step < 0], step[step < 0]
    # lines of fixed step with at least two points; each line keeps its own level (its
    # mean is taken out), so the slope is the one common to the lines
    sizes = step.map(step.value_counts())
    rows, step = rows[sizes >= 2], step[sizes >= 2]
    lines = step.nunique()
    dof = len(rows) - lines - 1
    x = rows["n1"] - rows.groupby(step)["n1"].transform("mean")
    y = rows["E_refl_frac"] - rows.groupby(step)["E_refl_frac"].transform("mean")
    if lines == 0 or dof < 1 or not np.ptp(x.to_numpy(float)) > 0:
        return not_measured("C6.4", quantity, f"too few points on lines of fixed n2 - n1 < 0 "
                            f"({len(rows)} points on {lines} lines; a slope with an interval "
                            "needs one more point than lines and slope)")
    fit = scipy.stats.linregress(x.to_numpy(float), y.to_numpy(float))
    # linregress counts n - 2 degrees of freedom; the lines' means take lines - 1 more
    half = (scipy.stats.t.ppf((1 + CONFIDENCE) / 2, dof) * fit.stderr
            * math.sqrt((len(rows) - 2) / dof))
    low, high = fit.slope - half, fit.slope + half
    method = (f"a common slope over {lines} lines of fixed n2 - n1 < 0 ({len(rows)} points, one "
              f"level per line), {CONFIDENCE:.0%} t-interval on {dof} degrees of freedom "
              "(scipy.stats.linregress on the points less their line's means)")
    if high < 0:
        verdict, why = "reproduced", "the reflection falls as n rises on both sides"
    elif low > 0:
        verdict, why = "refuted", "the reflection rises as n rises on both sides"
    else:
        verdict, why = "not measured", "the interval holds 0: this grid does not resolve the sign"
    return claim_row("C6.4", quantity, fit.slope, low, high, "< 0", verdict, f"{why}; {method}")


# ------------------------------------------------------------ the described interfaces in detail
#: The named scenes of the two interfaces the dissertation describes (:func:`sim.scene`):
#: 3.0 -> 3.5 and 3.0 -> 2.5 at bead 50 of 150.
SCENES = ("interface-up", "interface-down")
#: Relative tolerance (DOP853) of their runs: at 1e-9 the contact clusters of interface-up
#: fragment differently (24 lives, not 13).
SCENE_RTOL = 1e-10


def scene_run_with_events(name, *, rtol=SCENE_RTOL) -> dict:
    """A named interface scene run to its stop rule, with the events its detectors found.

    The scene (SI convention: steel beads, a 0.11 m/s striker at bead 0) is run by DOP853
    until its leading pulse reaches the last tenth of the chain (the scene's stop rule),
    watched by the gap detector and both cluster detectors (:class:`quasiparticle.GapEvents`,
    :class:`quasiparticle.ContactClusters`, :class:`quasiparticle.CollectiveClusters`, with
    their default settings). The detectors only watch: the run is the one without them.

    Parameters
    ----------
    name : str
        One of :data:`SCENES`.
    rtol : float
        Relative tolerance of the run.

    Returns
    -------
    dict
        ``scene`` : sim.Scene
            The chain, the initial state, the stop rule and ``interface`` (its first bead of
            the second medium).
        ``run`` : sim.Run
            The run, its dense output kept (times in s, displacements in m, velocities in m/s).
        ``timeline`` : pandas.DataFrame
            Every event of the three detectors, time-ordered (``t`` in s; schema of
            :mod:`quasiparticle.detector`), the gap detector's first; ``source`` names the
            detector ("gaps", "contact_clusters", "collective_clusters").
        ``clusters`` : pandas.DataFrame
            One row per cluster life, the contact clusters' then the collective ones'
            (``kind``: "contact" or "collective"; :data:`quasiparticle.clusters.CLUSTER_COLUMNS`:
            times in s, masses in kg, ``mean_speed`` in m/s), and ``contact_time``: the
            two-body contact time (s) of the life's beads at its mean speed, the time scale
            a collective cluster's life is measured in
            (:meth:`quasiparticle.CollectiveClusters.time_scale`; NaN at no speed).
        ``genealogy`` : networkx.DiGraph
            The cluster lives of both kinds (nodes, with the columns of ``clusters``) and
            their ``merge`` and ``split`` edges (``kind``, ``t`` in s).
    """
    if name not in SCENES:
        raise ValueError(f"name must be one of {SCENES}; got {name!r}")
    scene = sim.scene(name)
    collective = qp.CollectiveClusters()
    analysis = qp.Analysis([qp.GapEvents(), qp.ContactClusters(), collective])
    run = sim.simulate(scene.chain, scene.state, rtol=rtol, stop=scene.stop, observers=[analysis])
    clusters = analysis.clusters
    clusters["contact_time"] = [
        collective.time_scale(int(c.first), int(c.last), float(c.mean_speed))
        if c.mean_speed > 0 else math.nan for c in clusters.itertuples()]
    return {"scene": scene, "run": run, "timeline": analysis.timeline, "clusters": clusters,
            "genealogy": analysis.genealogy}


#: The study's contract (:class:`studies.study.Study`).
STUDY = Study("interface", run_point, COLUMNS, CONVENTION, default_grid, summarize, claims)
#: The study's table: one row per point (:meth:`studies.study.Study.run`).
run = STUDY.run
