"""Exponent dimers (docs/model.md §7.8): the leading pulse's decay against dn, and its minima.

Each point strikes a chain whose contact exponents alternate ``n_a, n_b`` (``dn = n_b -
n_a``), in the dissertation's SI convention, and fits the exponential decay of the leading
pulse's energy along it (:mod:`studies.decay`, on the windowed Blanes-Moan scheme at
``PER_BEAD`` steps per transit of the stiffer exponent): ``gamma`` per bead with its
standard error, up to where the trail overtakes the pulse (``x_overtake``), flagged
(``fit_ok``) when the fit is cut short.

The minima of gamma(dn) — where a stable wave of periodically changing shape travels — are
narrow: gamma may fall a hundredfold within 0.05 of dn. The study therefore scans each side
of dn = 0 (the uniform chain, which does not decay) coarsely and refines around every
minimum the points show (:mod:`studies.search`) until it is bracketed to ``RESOLUTION``.
:func:`minima` reads each minimum with its interval from the refined points.

Beside the scans run the dimers the dissertation describes bead by bead (:data:`DESCRIBED`,
``profiles=True``): n_a = 2.5 with n_b = 3.0 started with either exponent (``start``: which
one contact 0 has, ``"a"`` by default), and n_b = 2.635, its first positive minimum of gamma.
Their rows add what a run of :data:`DESCRIBED_BEADS` beads sampled at every bead and step
shows (:func:`describe`; NaN on the scanned points, which the scans' readers alone use):

- ``rebound_max``: the largest backward speed of the chain's first half at the run's end,
  over the striker speed (the struck end's fragments), and ``rebound_err``, how much it
  changes at twice the steps per bead;
- ``fragment_share``: the share of the striker's energy the leading pulse does not carry at
  its first tracked position (bead 30 on), left behind in the fragmentation;
- ``peak_formed``: the formed wave's peak velocity over the striker speed (the peaks of each
  two neighbouring beads averaged, their median over the second half of the sampled beads);
- ``formed_at``: the bead from which those averaged peaks stay within ``FORMATION_BAND`` (2%)
  of ``peak_formed``; ``formed_at_low`` and ``formed_at_high`` the same within 5% and 1%;
- ``misfit_shift_even``, ``misfit_shift_odd``: how far the velocity profile of each bead of
  the formed wave (beads 40 on) is from the time-shifted profile of the reference bead of
  its parity (beads 70 and 71, the dissertation's 71 and 72), at the best shift; the largest
  over the beads, over the peak velocity (beads are counted from the struck bead, 0: the
  even ones here are the dissertation's odd ones);
- ``misfit_mirror``: the same for the two beads of each pair joined by the n_a contact, one
  profile mirrored in time about the best moment; ``misfit_partner``, the control: the median
  over those pairs of the best-shift misfit between the two beads of a pair.

:func:`claims` answers C7.5 and C7.6 from the scans, and C7.9 to C7.11 from the described
points.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pandas as pd
import scipy.optimize

import sim
from quasiparticle.waves import sampled_peaks
from studies.claims import claim_row, claims_frame, not_measured, successful
from studies.decay import MARGIN, TRANSITS, measure_decay, tracked_decay
from studies.monodisperse import largest_rebound
from studies.search import Extrema, Scan, coarse_points
from studies.study import Study

#: The scans: n_a and the range of n_b on each side of n_a. Every minimum the dissertation
#: names lies inside (n_b = 2.635 for n_a = 2.5, n_b = 5.0 for n_a = 4.0). Far from n_a the
#: two contacts' time scales part (a fixed step follows the stiffer), and a point costs up to
#: ten times more, so the ranges stop where the dimer moves in pairs.
RANGES = {2.5: ((2.05, 2.5), (2.5, 3.0)), 4.0: ((3.0, 4.0), (4.0, 5.5))}
#: Spacing of the coarse scan in dn, and the resolution every minimum is refined to.
COARSE_STEP = 0.025
RESOLUTION = 0.002
#: The scanned dimers nearest the uniform chain, in ``|dn|``: in the SI convention a contact of
#: n_a + 0.01 is already 15% stiffer or softer than one of n_a at the pulse's overlaps.
NEAR_UNIFORM = (0.001, 0.01)
#: Standard errors by which a minimum's neighbours must rise above it.
SIGNIFICANCE = 3.0
#: The quick problem: n_a = 2.5 with n_b in [2.575, 2.775], which holds the first two
#: positive minima, refined as the full scan is.
QUICK_RANGE = (2.575, 2.775)
N_BEADS = 200
#: Blanes-Moan steps per bead transit of the uniform chain of the stiffer exponent.
PER_BEAD = 40
#: A decay rate below this is "no measurable decay" (1% of the energy over 100 beads).
QUIET_GAMMA = 1e-4
#: The dimers the dissertation describes bead by bead (§7.2.1), all of n_a = 2.5, as (n_b,
#: start): n_b = 3.0 started with either exponent (its Fig. 7.7; C7.9, C7.10) and its first
#: positive minimum of gamma, n_b = 2.635 (its Fig. 7.10; C7.10, C7.11).
DESCRIBED_NA = 2.5
DESCRIBED = ((3.0, "a"), (3.0, "b"), (2.635, "a"))
#: The sampled chain of a described point: its sampled beads (0 .. N - MARGIN - 1) reach well
#: beyond the dissertation's beads 71-74, and their samples at every step of a run of
#: n_b = 3.0 stay near 120 MB.
DESCRIBED_BEADS = 120
#: The formation length: the bead from which the peak velocity, averaged over each two
#: neighbouring beads (the period-two alternation of a dimer), stays within this share of the
#: formed wave's; its interval from the looser and the tighter band.
FORMATION_BAND = 0.02
FORMATION_INTERVAL_BANDS = (0.05, 0.01)
#: The dissertation's formation lengths (C7.10), n_b -> beads (n_a = 2.5): its Fig. 7.7 and
#: Fig. 7.10, the first positive minimum of its Fig. 7.9(a).
CLAIMED_FORMATION = {3.0: 15, 2.635: 25}
#: The beads whose profiles are compared (C7.11): from PROFILE_FIRST (formed by then: beyond
#: the longest claimed formation) to the last sampled bead; the references are the
#: dissertation's beads 71 and 72 (counted from 1), here 70 and 71 (counted from the struck
#: bead, 0).
PROFILE_FIRST = 40
PROFILE_REFERENCE = 70
#: A profile is compared over this many bead transits of the wave either side of its peak
#: (the formed wave spans about five beads), its shift or mirror moment searched within one
#: transit of the peaks' own, on a grid of SEARCH_POINTS refined by a bounded scalar search.
PROFILE_WINDOW = 3.0
SEARCH_POINTS = 81
#: Profiles agree (C7.11) when they differ by less than this share of the peak velocity; the
#: comparison tells shapes apart only where the control (the two beads of a pair, shifted onto
#: each other) misfits by at least CONTROL_MIN.
PROFILE_THRESHOLD = 0.05
CONTROL_MIN = 2 * PROFILE_THRESHOLD
#: C7.9: the two starts' formed waves agree when their peak velocities differ by at most this
#: share (and their gammas by less than QUIET_GAMMA or three combined errors); a rebound is
#: larger when it exceeds the other by REBOUND_ERRORS combined numerical errors.
PEAK_AGREEMENT = 0.02
REBOUND_ERRORS = 3.0
#: Rebounds within this share of each other are alike: a difference a plot would not show.
REBOUND_ALIKE = 0.01
#: The columns only the described points fill (:func:`describe`).
DESCRIBED_COLUMNS = ("rebound_max", "rebound_err", "fragment_share", "peak_formed",
                     "formed_at", "formed_at_low", "formed_at_high", "misfit_shift_even",
                     "misfit_shift_odd", "misfit_mirror", "misfit_partner")
COLUMNS = ("n_a", "n_b", "dn", "start", "profiles", "n_beads", "convention", "gamma",
           "gamma_err", "E0", "points", "x_overtake", "fit_ok", "fit_note", "E_first", "E_last",
           *DESCRIBED_COLUMNS, "energy_error", "status", "wall_time", "stage", "round")
#: The unit convention of every row (docs/model.md §2).
CONVENTION = sim.DISSERTATION_SI.name
#: The dissertation's minima: n_a -> the n_b it names.
CLAIMED_MINIMA = {2.5: 2.635, 4.0: 5.0}
#: The decimals the dissertation states them to: a claimed 5.0 stands for 4.95 .. 5.05, so a
#: measured minimum is compared with that span, not with the point 5.000.
CLAIMED_DECIMALS = {2.5: 3, 4.0: 1}


def run_point(*, n_a, n_b, n_beads=N_BEADS, start="a", profiles=False) -> dict:
    """One dimer: the leading pulse's energy decay rate per bead; one row.

    Parameters
    ----------
    n_a, n_b : float
        The alternating contact exponents (> 2).
    n_beads : int
        Chain length of the decay fit.
    start : {"a", "b"}
        The exponent of contact 0, at the struck end (:func:`contact_exponents`).
    profiles : bool
        Also describe the dimer bead by bead (:func:`describe`: the columns
        :data:`DESCRIBED_COLUMNS`, which other points leave out).
    """
    for name, value in (("n_a", n_a), ("n_b", n_b)):
        if not value > 2:
            raise ValueError(f"{name} must be > 2 (a solitary wave needs n > 2); got {value}")
    first, second = contact_exponents(n_a, n_b, start)
    conv = sim.DISSERTATION_SI
    chain = conv.chain("dimer", n_a=first, n_b=second, n_beads=int(n_beads))
    started = time.perf_counter()
    # the step resolves the stiffer contact; the pilot run finds how long the pulse takes
    decay = measure_decay(chain, conv.striker(chain),
                          dt=min(conv.transit(n_a), conv.transit(n_b)) / PER_BEAD)
    described = describe(n_a, n_b, start=start) if profiles else {}
    return {"n_a": float(n_a), "n_b": float(n_b), "dn": float(n_b) - float(n_a),
            "start": start, "profiles": bool(profiles), "n_beads": int(n_beads),
            "convention": conv.name, **decay, **described,
            "wall_time": time.perf_counter() - started}


def contact_exponents(n_a, n_b, start="a") -> tuple[float, float]:
    """The exponents of contacts 0 and 1 of a dimer whose contact 0 has ``n_a`` (``start="a"``)
    or ``n_b`` (``"b"``); :meth:`sim.Chain.dimer` alternates them from there."""
    if start not in ("a", "b"):
        raise ValueError(f"start must be 'a' or 'b' (the exponent of contact 0); got {start!r}")
    return (float(n_a), float(n_b)) if start == "a" else (float(n_b), float(n_a))


def run_dimer(n_a, n_b, n_beads, *, start="a", reach=None, beads=(), snapshots=None,
              per_bead=PER_BEAD):
    """A struck dimer run long enough for its pulse to pass bead ``reach`` (default ``N -
    MARGIN``, as the decay studies), on windowed Blanes-Moan at ``per_bead`` steps per bead
    transit of the stiffer exponent, with the leading pulse tracked
    (:func:`studies.decay.tracked_decay`; ``snapshots`` defaults to its). Contact 0 has
    ``n_a`` or, with ``start="b"``, ``n_b``.

    The run lasts ``TRANSITS`` transits over ``reach`` beads of the slower exponent's uniform
    chain, which bounds the dimer's (between both).
    """
    conv = sim.DISSERTATION_SI
    first, second = contact_exponents(n_a, n_b, start)
    chain, state = conv.scene("dimer", n_a=first, n_b=second, n_beads=int(n_beads))
    reach = n_beads - MARGIN if reach is None else reach
    slow, fast = max(conv.transit(n_a), conv.transit(n_b)), min(conv.transit(n_a), conv.transit(n_b))
    options = {} if snapshots is None else {"snapshots": snapshots}
    res = tracked_decay(chain, state, t_end=TRANSITS * slow * reach, dt=fast / per_bead,
                        beads=beads, **options)
    return chain, res


def describe(n_a, n_b, *, start="a", n_beads=DESCRIBED_BEADS) -> dict:
    """A dimer bead by bead: the columns :data:`DESCRIBED_COLUMNS` (module docstring).

    One run of ``n_beads`` beads (:func:`run_dimer`) samples beads ``0 .. N - MARGIN - 1`` at
    every step: their peaks give the formation (:func:`formation`), their profiles the
    symmetries (:func:`profile_symmetry`), its end the rebound
    (:func:`studies.monodisperse.largest_rebound`), its tracked leading pulse the
    fragmentation. The same run at twice the steps per bead gives the rebound's numerical
    error.

    Returns
    -------
    dict
        :data:`DESCRIBED_COLUMNS`: speeds over the striker speed, energies over the
        striker's, formation lengths in beads counted from the struck bead (0); the profile
        misfits NaN on a chain too short to hold the reference beads' pairs.
    """
    reach = int(n_beads) - MARGIN
    chain, res = run_dimer(n_a, n_b, n_beads, start=start, beads=np.arange(reach))
    _, finer = run_dimer(n_a, n_b, n_beads, start=start, per_bead=2 * PER_BEAD)
    v0 = sim.DISSERTATION_SI.striker_velocity
    rebound = largest_rebound(res["run"].final_state.v, v0)
    probe = res["probe"]
    peak_times, peaks = sampled_peaks(probe.t, probe.v)
    striker_energy = 0.5 * float(chain.masses[0]) * v0 ** 2
    carried = float(res["e"][0]) / striker_energy if len(res["e"]) else math.nan
    return {"rebound_max": rebound,
            "rebound_err": abs(largest_rebound(finer["run"].final_state.v, v0) - rebound),
            "fragment_share": 1.0 - carried, **formation(peaks / v0),
            **profile_symmetry(probe.t, probe.v, peak_times, chain.exponents, n_a)}


def formation(peaks) -> dict:
    """Where the leading pulse's peak velocity settles along the chain (C7.10).

    The peaks of each two neighbouring beads ``i, i + 1`` are averaged (a dimer's peaks
    alternate from bead to bead); the formed wave's peak is their median over the second half
    of the beads, and its formation length the first bead from which every averaged peak lies
    within a band of it (:func:`formation_length`).

    Parameters
    ----------
    peaks : array_like, shape (B,)
        The peak velocity of beads ``0 .. B - 1`` (any unit; NaN where not recorded, as the
        struck bead's, which starts at its peak).

    Returns
    -------
    dict
        ``peak_formed`` (the unit of ``peaks``); ``formed_at`` within :data:`FORMATION_BAND`,
        ``formed_at_low`` and ``formed_at_high`` within the looser and the tighter band of
        :data:`FORMATION_INTERVAL_BANDS` (beads, NaN where the peak never settles so).
    """
    peaks = np.asarray(peaks, dtype=float)
    averaged = 0.5 * (peaks[:-1] + peaks[1:])
    formed = float(np.nanmedian(averaged[averaged.size // 2:]))
    loose, tight = FORMATION_INTERVAL_BANDS
    return {"peak_formed": formed,
            "formed_at": formation_length(averaged, formed, FORMATION_BAND),
            "formed_at_low": formation_length(averaged, formed, loose),
            "formed_at_high": formation_length(averaged, formed, tight)}


def formation_length(averaged, formed, band) -> float:
    """The first bead ``i`` from which every averaged peak ``i, i + 1, ...`` lies within
    ``band`` (a share) of ``formed``; NaN when the last does not (no wave settled there).

    Parameters
    ----------
    averaged : array_like, shape (B - 1,)
        The peak velocities averaged over neighbouring beads, entry ``i`` the mean of beads
        ``i`` and ``i + 1`` (as :func:`formation` averages them; any velocity unit, NaN
        where not recorded, which counts as outside the band).
    formed : float
        The formed wave's peak velocity, in the unit of ``averaged``.
    band : float
        The relative distance from ``formed`` within which a peak counts as formed (0.02 is
        2%).

    Returns
    -------
    float
        The bead index (a whole number; 0.0 when every averaged peak lies within the band),
        or NaN.
    """
    off = ~(np.abs(np.asarray(averaged, dtype=float) / formed - 1.0) <= band)   # NaN: off
    if off[-1]:
        return math.nan
    return float(np.flatnonzero(off)[-1] + 1) if off.any() else 0.0


def profile_misfit(t, v_ref, v_other, *, window, guess, width, mirror=False) -> float:
    """How far one bead's velocity profile is from another's, shifted (or mirrored) onto it.

    Over the sample times within ``window``, the largest ``|v_ref(t) - v_other(t + s)|`` —
    with ``mirror``, ``|v_ref(t) - v_other(2 c - t)|`` — over the largest ``|v_ref|`` there,
    at the best shift ``s`` (mirror moment ``c``) within ``guess +- width``: the best of a
    grid of :data:`SEARCH_POINTS`, refined by a bounded scalar search about it. ``v_other``
    is read between its samples linearly.

    Parameters
    ----------
    t : ndarray, shape (K,)
        Sample times, increasing.
    v_ref, v_other : ndarray, shape (K,)
        The two beads' velocities at ``t``.
    window : tuple of float
        The times compared, ``(start, end)``.
    guess, width : float
        Where the shift (mirror moment) is searched: ``guess - width .. guess + width``.
    mirror : bool
        Mirror ``v_other`` in time rather than shift it.

    Returns
    -------
    float
        The misfit: 0 for exact copies, 1 for profiles as different as a bead at rest.
    """
    t = np.asarray(t, dtype=float)
    inside = (t >= window[0]) & (t <= window[1])
    times, reference = t[inside], np.asarray(v_ref, dtype=float)[inside]
    peak = float(np.max(np.abs(reference)))

    def misfit(p):
        read = 2 * p - times if mirror else times + p
        return float(np.max(np.abs(reference - np.interp(read, t, v_other)))) / peak

    grid = np.linspace(guess - width, guess + width, SEARCH_POINTS)
    values = [misfit(p) for p in grid]
    k = int(np.argmin(values))
    step = grid[1] - grid[0]
    refined = scipy.optimize.minimize_scalar(misfit, bounds=(grid[k] - step, grid[k] + step),
                                             method="bounded", options={"xatol": 1e-4 * step})
    return min(float(refined.fun), values[k])


def profile_symmetry(t, v, peak_times, exponents, n_a, *, first=PROFILE_FIRST,
                     reference=PROFILE_REFERENCE) -> dict:
    """The symmetries of the beads' velocity profiles in a formed wave (C7.11).

    Each bead from ``first`` on is compared (:func:`profile_misfit`, over
    :data:`PROFILE_WINDOW` transits of the wave either side of a peak) with the reference of
    its parity (``reference`` or ``reference + 1``) shifted in time; the two beads of each pair
    joined by an ``n_a`` contact with each other mirrored in time, and, the control, shifted.
    A transit is the wave's time per bead (a line through the peak times); a bead whose
    compared times run past the samples is left out.

    Parameters
    ----------
    t : ndarray, shape (K,)
        Sample times, s.
    v : ndarray, shape (K, B)
        Velocities of beads ``0 .. B - 1``.
    peak_times : ndarray, shape (B,)
        Their peak times (:func:`quasiparticle.waves.sampled_peaks`), NaN where unrecorded.
    exponents : ndarray, shape (B + ...,)
        The chain's contact exponents (contact ``i`` joins beads ``i`` and ``i + 1``).
    n_a : float
        The exponent joining the two beads of a pair.

    Returns
    -------
    dict
        ``misfit_shift_even``, ``misfit_shift_odd`` (the largest over the beads of the even and
        the odd reference's parity), ``misfit_mirror`` (the largest over the pairs) and
        ``misfit_partner`` (the median over the pairs), over the peak velocity; NaN without
        the beads to compare.
    """
    found = dict.fromkeys(("misfit_shift_even", "misfit_shift_odd", "misfit_mirror",
                           "misfit_partner"), math.nan)
    beads = np.arange(first, v.shape[1])
    timed = beads[np.isfinite(peak_times[beads])]
    if timed.size < 2:
        return found
    transit = float(np.polyfit(timed, peak_times[timed], 1)[0])
    usable = {int(b) for b in timed if peak_times[b] + (PROFILE_WINDOW + 1) * transit <= t[-1]}
    if not {reference, reference + 1} <= usable:
        return found

    def window(bead):
        return (peak_times[bead] - PROFILE_WINDOW * transit,
                peak_times[bead] + PROFILE_WINDOW * transit)

    for ref in (reference, reference + 1):
        shifts = [profile_misfit(t, v[:, ref], v[:, j], window=window(ref), width=transit,
                                 guess=peak_times[j] - peak_times[ref])
                  for j in sorted(usable) if j % 2 == ref % 2 and j != ref]
        found["misfit_shift_even" if ref % 2 == 0 else "misfit_shift_odd"] = \
            max(shifts, default=math.nan)
    pairs = [i for i in sorted(usable) if i + 1 in usable and np.isclose(exponents[i], n_a)]
    mirrors = [profile_misfit(t, v[:, i], v[:, i + 1], window=window(i), width=transit,
                              guess=0.5 * (peak_times[i] + peak_times[i + 1]), mirror=True)
               for i in pairs]
    partners = [profile_misfit(t, v[:, i], v[:, i + 1], window=window(i), width=transit,
                               guess=peak_times[i + 1] - peak_times[i]) for i in pairs]
    if pairs:
        found["misfit_mirror"] = max(mirrors)
        found["misfit_partner"] = float(np.median(partners))
    return found


def gamma_of(rows: pd.DataFrame) -> tuple[float, float]:
    """The searched quantity at one n_b: gamma and its error, NaN for an untrusted fit."""
    row = rows.iloc[0]
    if row.get("status") != "success" or not bool(row.get("fit_ok", False)):
        return math.nan, math.nan
    return float(row["gamma"]), float(row["gamma_err"])


def scans(*, quick=False) -> list[Scan]:
    """One scan per side of dn = 0 for each n_a (quick: one short scan)."""
    if quick:
        lo, hi = QUICK_RANGE
        return [Scan(fixed={"n_a": 2.5}, axis="n_b",
                     coarse=np.round(np.arange(lo, hi + 1e-9, COARSE_STEP), 4),
                     goal=Extrema("minimum", RESOLUTION, SIGNIFICANCE), value=gamma_of)]
    out = []
    for n_a, sides in RANGES.items():
        for lo, hi in sides:
            coarse = np.round(np.arange(lo, hi + 1e-9, COARSE_STEP), 4)
            # the search refines only minima the coarse points show: a minimum narrower
            # than the step between two points of level gamma stays unseen
            # the uniform chain (n_b = n_a) is the branch's edge, not scanned; NEAR_UNIFORM
            # from it the dimer should behave as the uniform chain (C7.5)
            sign = 1.0 if math.isclose(lo, n_a) else -1.0
            near = [round(n_a + sign * d, 4) for d in NEAR_UNIFORM]
            coarse = np.r_[coarse[~np.isclose(coarse, n_a)], near]
            out.append(Scan(fixed={"n_a": n_a}, axis="n_b", coarse=coarse,
                            goal=Extrema("minimum", RESOLUTION, SIGNIFICANCE), value=gamma_of))
    return out


def described_points(*, quick=False) -> list[dict]:
    """The points of :data:`DESCRIBED`, described bead by bead (``profiles=True``), which the
    search runs beside its scans (the same in the quick study: three points)."""
    return [{"n_a": DESCRIBED_NA, "n_b": n_b, "start": start, "profiles": True}
            for n_b, start in DESCRIBED]


def default_grid(*, quick=False) -> list[dict]:
    """The coarse points of :func:`scans` (the search adds its refined points to them) and the
    described points (:func:`described_points`)."""
    return coarse_points(scans(quick=quick)) + described_points(quick=quick)


def minima(table: pd.DataFrame, *, significance=SIGNIFICANCE) -> pd.DataFrame:
    """Every local minimum of gamma(dn) the points show, per n_a, with its interval.

    Each side of dn = 0 is read apart (:func:`studies.search.local_extrema`, on the trusted
    fits): a minimum's neighbours must rise above it by ``significance`` combined standard
    errors; its bracket holds the points level with it within two errors, and one more on
    each side. Where a quadratic fits the bracket's points (five or more), the minimum is
    its vertex and ``[dn_low, dn_high]`` the vertex's 95% interval; otherwise the lowest
    point and the bracket. ``gamma_min`` is the lowest point's gamma, clipped at 0 (a decay
    rate below zero is noise about no decay), and ``gamma_upper`` that plus two errors.

    Returns
    -------
    pandas.DataFrame
        ``n_a, dn_min, dn_low, dn_high, gamma_min, gamma_err, gamma_upper, resolved`` (the
        interval's half-width within ``RESOLUTION``), one row per minimum in order of dn.
    """
    columns = ["n_a", "dn_min", "dn_low", "dn_high", "gamma_min", "gamma_err", "gamma_upper",
               "resolved"]
    ok = trusted_fits(table)
    ok = ok[ok["dn"] != 0]
    goal = Extrema("minimum", RESOLUTION, significance)
    rows = []
    for (n_a, _), group in ok.groupby(["n_a", np.sign(ok["dn"])]):
        for m in goal.answers(*(group[c].to_numpy(float) for c in ("dn", "gamma", "gamma_err"))):
            gamma = max(m["y"], 0.0)
            rows.append({"n_a": n_a, "dn_min": m["x"], "dn_low": m["low"], "dn_high": m["high"],
                         "gamma_min": gamma, "gamma_err": m["y_err"],
                         "gamma_upper": gamma + 2 * m["y_err"], "resolved": m["resolved"]})
    return pd.DataFrame(rows, columns=columns).sort_values(["n_a", "dn_min"], ignore_index=True)


def trusted_fits(table):
    """The successful scanned points with a trusted fit (a table written before the flags
    counts its fits as kept); the described points are left out, the scans' readers read the
    scans alone."""
    ok = successful(table, COLUMNS)
    ok = ok[np.isfinite(ok["gamma"].astype(float)) & ~is_described(ok)]
    return ok[ok["fit_ok"].astype(bool)]   # NaN (no flag column) counts as kept


def is_described(table) -> pd.Series:
    """Whether each row is a described point (``profiles`` True; NaN, a scanned point's or
    a table's without the column, is not)."""
    if "profiles" not in table:
        return pd.Series(False, index=table.index)
    return table["profiles"].eq(True)


def described_rows(table) -> pd.DataFrame:
    """The successful described points of ``table``."""
    ok = successful(table, COLUMNS)
    return ok[is_described(ok)]


def claims(table: pd.DataFrame) -> pd.DataFrame:
    """C7.5, C7.6 from the scans, C7.9 to C7.11 from the described points (:mod:`studies.claims`).

    C7.6 is answered by four rows: for n_a = 2.5 the first minimum at dn > 0 against
    n_b = 2.635, and whether there is one at dn < 0; for n_a = 4.0 the second minimum at
    dn > 0 against n_b = 5.0 (the dissertation's claim: the note names the minimum nearest
    5.0 and its rank too), and whether there are minima at dn < 0. A location is judged only when
    its minimum is resolved to ``RESOLUTION``. C7.9 has one row (:func:`_claim_start`), C7.10
    one per claimed length (:func:`_claim_formation`), C7.11 two (:func:`_claim_profiles`).
    """
    rows = []
    ok = trusted_fits(table)
    ok = ok[ok["dn"] != 0]
    near_definition = (f"gamma per bead of the leading pulse's energy, E0 exp(-gamma x), fitted "
                       f"on a {N_BEADS}-bead dimer (studies.decay) up to where the trail overtakes "
                       f"it, at the scanned dn nearest 0; interval: +- 2 fit standard errors; "
                       f"no measurable decay below {QUIET_GAMMA:g}")
    # C7.5: near dn = 0 the dimer behaves as the uniform chain (no measurable decay)
    if ok.empty or ok["dn"].abs().min() > max(NEAR_UNIFORM):
        rows.append(not_measured("C7.5", "gamma at the smallest |dn|", "no trusted decay fit "
                                 f"within {max(NEAR_UNIFORM):g} of the uniform chain",
                                 definition=near_definition))
    else:
        near = ok.loc[ok["dn"].abs().idxmin()]
        low, high = near["gamma"] - 2 * near["gamma_err"], near["gamma"] + 2 * near["gamma_err"]
        verdict = ("reproduced" if high < QUIET_GAMMA else "differs" if low > QUIET_GAMMA
                   else "not measured")
        rows.append(claim_row(
            "C7.5", f"gamma at the smallest |dn| scanned (n_a = {near['n_a']:g}, dn = "
            f"{near['dn']:+.3f}), per bead", near["gamma"], low, high,
            f"~0, as a uniform chain (below {QUIET_GAMMA:g})", verdict,
            "the pair motion at large |dn| is read by C7.9 to C7.11", definition=near_definition))
    found = minima(table)
    for n_a, claimed, first in ((2.5, CLAIMED_MINIMA[2.5], True), (4.0, CLAIMED_MINIMA[4.0], False)):
        rows.extend(_claim_minima(ok, found, n_a, claimed, first))
    described = described_rows(table)
    rows.append(_claim_start(described))
    rows.extend(_claim_formation(described))
    rows.extend(_claim_profiles(described))
    return claims_frame(rows)


def _claim_minima(ok, found, n_a, claimed, first) -> list[dict]:
    """The C7.6 rows of one n_a: the first minimum at dn > 0 (``first``) or the second,
    against ``claimed`` (n_b); and the minima on the negative side."""
    which = "the first minimum at dn > 0" if first else "the second minimum at dn > 0"
    where = f"{which}, n_a = {n_a:g}"
    sides = f"minima at dn < 0, n_a = {n_a:g}"
    scanned = ok[ok["n_a"] == n_a]
    if scanned.empty:
        return [not_measured("C7.6", f"n_b of {where}", f"no dimers with n_a = {n_a:g} scanned"),
                not_measured("C7.6", sides, f"no dimers with n_a = {n_a:g} scanned")]
    here = found[found["n_a"] == n_a]
    listing = ", ".join(f"{n_a + m.dn_min:.4f} [{n_a + m.dn_low:.4f}, {n_a + m.dn_high:.4f}]"
                        + ("" if m.resolved else " unresolved") for m in here.itertuples())
    note = f"{len(here)} minima at n_b = {listing or 'none'}"
    definition = (f"gamma per bead (as C7.5) along n_b, scanned every {COARSE_STEP:g} and refined "
                  f"around every minimum standing {SIGNIFICANCE:g} standard errors below its "
                  f"neighbours to {RESOLUTION:g}; interval: the vertex's 95% interval where a "
                  "quadratic fits the refined points, else the bracket")
    rows = []
    positive = here[here["dn_min"] > 0].sort_values("dn_min", ignore_index=True)
    if scanned["n_b"].max() < claimed:
        rows.append(not_measured("C7.6", f"n_b of {where}", f"n_b = {claimed} lies beyond the "
                                 f"scanned range (up to {scanned['n_b'].max():g})",
                                 definition=definition))
    elif len(positive) < (1 if first else 2):
        rows.append(claim_row("C7.6", f"n_b of {where}", math.nan, math.nan, math.nan,
                              f"{claimed}", "refuted",
                              f"{len(positive)} minima at dn > 0; " + note,
                              definition=definition))
    else:
        rank = 0 if first else 1
        nearest = int((positive["dn_min"] + n_a - claimed).abs().idxmin())
        if nearest != rank:
            note += f"; the minimum nearest {claimed} is number {nearest + 1} at dn > 0"
        m = positive.iloc[rank]
        low, high = n_a + m["dn_low"], n_a + m["dn_high"]
        half = 0.5 * 10.0 ** -CLAIMED_DECIMALS[n_a]
        if not m["resolved"]:
            verdict = "not measured"
        else:
            verdict = "reproduced" if low <= claimed + half and claimed - half <= high else "differs"
        distance = "" if verdict != "differs" else \
            f"; {abs(n_a + m['dn_min'] - claimed):.4f} from the claim"
        rows.append(claim_row("C7.6", f"n_b of {where}", n_a + m["dn_min"], low, high,
                              f"{claimed:.{CLAIMED_DECIMALS[n_a]}f} (to its stated decimals: "
                              f"{claimed - half:g} .. {claimed + half:g})", verdict,
                              f"minimum {rank + 1} of {len(positive)} at dn > 0; " + note + distance,
                              definition=definition))
    negative = here[here["dn_min"] < 0]
    if scanned["dn"].min() >= 0:
        rows.append(not_measured("C7.6", sides, "no dimers at dn < 0 scanned",
                                 definition=definition))
    else:
        rows.append(claim_row("C7.6", sides, len(negative), math.nan, math.nan, ">= 1",
                              "reproduced" if len(negative) else "refuted", note,
                              definition=definition))
    return rows


def _described(described, n_b, start):
    """The described row of ``n_a = DESCRIBED_NA``, ``n_b`` and ``start``, or None."""
    here = described[np.isclose(described["n_a"].astype(float), DESCRIBED_NA)
                     & np.isclose(described["n_b"].astype(float), n_b)
                     & (described["start"] == start)]
    return None if here.empty else here.iloc[0]


def _finite(row, columns) -> bool:
    """Whether ``row`` holds a finite number in every one of ``columns``."""
    return all(math.isfinite(float(row[c])) for c in columns)


def _claim_start(described) -> dict:
    """C7.9: the dimer of n_b = 3.0 started with n_a and with n_b.

    The largest rebound of the start with the smaller exponent over the other's, with
    ``REBOUND_ERRORS`` combined numerical errors as its interval: reproduced when it exceeds 1
    by more than them and the formed waves agree (peak velocities within ``PEAK_AGREEMENT``,
    gammas within ``QUIET_GAMMA`` or three combined standard errors); refuted when the waves
    differ or the other start rebounds faster; not measured when the runs cannot tell the two
    rebounds apart.
    """
    n_a, n_b = DESCRIBED_NA, 3.0
    quantity = (f"largest rebound speed of the struck end started with the smaller exponent "
                f"over that started with the larger (n_a = {n_a:g}, n_b = {n_b:g})")
    definition = (f"two dimers whose contact 0 has n_a or n_b; a rebound is the largest "
                  f"backward speed of the chain's first half at the end of a run of "
                  f"{DESCRIBED_BEADS} beads (the wave then past bead {DESCRIBED_BEADS - MARGIN}),"
                  f" its numerical error its change at twice the steps per bead; interval: "
                  f"+- {REBOUND_ERRORS:g} combined errors. The formed waves agree when their "
                  f"peak velocities (two neighbouring beads averaged, their median over the "
                  f"second half of beads 0-{DESCRIBED_BEADS - MARGIN - 1}) differ by at "
                  f"most {PEAK_AGREEMENT:.0%} and their gammas ({N_BEADS}-bead fits) by less "
                  f"than {QUIET_GAMMA:g} per bead or 3 combined errors; the fragments' energy: "
                  f"1 - the leading pulse's energy at its first tracked position (bead 30 on) "
                  f"over the striker's")
    runs = {start: _described(described, n_b, start) for start in ("a", "b")}
    if any(r is None for r in runs.values()):
        return not_measured("C7.9", quantity, f"needs the described points of n_b = {n_b:g} "
                            "started with n_a and with n_b", definition=definition)
    a, b = runs["a"], runs["b"]
    measured = ("rebound_max", "rebound_err", "peak_formed", "fragment_share", "gamma",
                "gamma_err")
    trusted = all(bool(r["fit_ok"]) for r in (a, b))   # NaN (no flag column) counts as kept
    if not (_finite(a, measured) and _finite(b, measured) and a["rebound_max"] > 0
            and b["rebound_max"] > 0 and trusted):
        return not_measured("C7.9", quantity, "a described point lacks its rebound, formed "
                            "wave or trusted decay fit", definition=definition)
    smaller, larger = (a, b) if n_a < n_b else (b, a)
    ratio = smaller["rebound_max"] / larger["rebound_max"]
    margin = REBOUND_ERRORS * ratio * math.hypot(smaller["rebound_err"] / smaller["rebound_max"],
                                                 larger["rebound_err"] / larger["rebound_max"])
    peak_gap = abs(a["peak_formed"] / b["peak_formed"] - 1.0)
    gamma_gap = abs(a["gamma"] - b["gamma"])
    waves_agree = (peak_gap <= PEAK_AGREEMENT and gamma_gap <= max(
        QUIET_GAMMA, 3 * math.hypot(a["gamma_err"], b["gamma_err"])))
    # two rebounds within REBOUND_ALIKE of each other are alike, whatever the runs resolve
    beyond = max(margin, REBOUND_ALIKE)
    if not waves_agree:
        verdict = "refuted"
    elif ratio - 1.0 > beyond:
        verdict = "reproduced"
    elif 1.0 - ratio > margin or abs(ratio - 1.0) <= REBOUND_ALIKE:
        verdict = "refuted"
    else:
        verdict = "not measured"
    note = (f"ratio - 1 = {ratio - 1:+.2g}: rebound {a['rebound_max']:.7f} started with n_a, "
            f"{b['rebound_max']:.7f} with n_b (of the striker speed; numerical errors "
            f"{a['rebound_err']:.1g} and {b['rebound_err']:.1g}); fragments' energy "
            f"{a['fragment_share']:.5f} and "
            f"{b['fragment_share']:.5f} of the striker's; formed peak velocity "
            f"{a['peak_formed']:.4f} and {b['peak_formed']:.4f} of the striker speed "
            f"({peak_gap:.2%} apart), gamma {a['gamma']:.2g} +- {a['gamma_err']:.1g} and "
            f"{b['gamma']:.2g} +- {b['gamma_err']:.1g} per bead"
            + ("" if waves_agree else "; the formed waves differ")
            + (f"; the two rebounds are alike (within {REBOUND_ALIKE:.0%}): no start rebounds "
               "faster" if abs(ratio - 1.0) <= REBOUND_ALIKE else ""))
    return claim_row("C7.9", quantity, ratio, ratio - margin, ratio + margin,
                     "> 1, the formed waves alike", verdict, note, definition=definition)


def _claim_formation(described) -> list[dict]:
    """C7.10: the formation length of each dimer of :data:`CLAIMED_FORMATION` (started with
    n_a) against the dissertation's, read as an upper bound ("within about"): reproduced when
    the wave has formed by the claimed bead within the looser band (the claimed length at or
    above the interval's lower end), differs when it forms beyond it."""
    loose, tight = FORMATION_INTERVAL_BANDS
    definition = (f"the peak velocity of each bead of a {DESCRIBED_BEADS}-bead run sampled at "
                  f"every step, averaged over each two neighbouring beads (the period-two "
                  f"alternation of a dimer); the formed wave's is their median over the second "
                  f"half of beads 0-{DESCRIBED_BEADS - MARGIN - 1}. The length is the first bead "
                  f"(counted from the struck bead, 0) from which every average stays within "
                  f"{FORMATION_BAND:.0%} of it; interval: the same within {loose:.0%} and "
                  f"{tight:.0%}")
    rows = []
    for n_b, claimed in CLAIMED_FORMATION.items():
        quantity = (f"formation length of the wave (n_a = {DESCRIBED_NA:g}, n_b = {n_b:g}, "
                    f"started with n_a), beads")
        row = _described(described, n_b, "a")
        if row is None:
            rows.append(not_measured("C7.10", quantity, f"needs the described point of n_b = "
                                     f"{n_b:g}", definition=definition))
            continue
        if not math.isfinite(float(row["formed_at_low"])):
            rows.append(not_measured("C7.10", quantity, f"the averaged peak velocity does not "
                                     f"settle within {loose:.0%} over the sampled beads",
                                     definition=definition))
            continue
        verdict = "reproduced" if row["formed_at_low"] <= claimed else "differs"
        note = f"the formed wave's peak velocity: {row['peak_formed']:.4f} of the striker speed"
        if n_b == CLAIMED_MINIMA[DESCRIBED_NA]:
            note += (f"; gamma there {row['gamma']:.2g} +- {row['gamma_err']:.1g} per bead. The "
                     f"claims list tied the 25 beads to n_a = 4.0; the dissertation ties them to "
                     f"its Fig. 7.10, n_a = 2.5 at the first positive minimum (n_b = 2.635), "
                     f"which is measured")
        rows.append(claim_row("C7.10", quantity, row["formed_at"], row["formed_at_low"],
                              row["formed_at_high"], f"within about {claimed}", verdict, note,
                              definition=definition))
    return rows


def _claim_profiles(described) -> list[dict]:
    """C7.11: at the first positive minimum (n_a = 2.5, n_b = 2.635) the beads of each parity
    follow one time-shifted profile, and the two beads of a pair mirror each other.

    Each row is reproduced when its misfit is below ``PROFILE_THRESHOLD`` and refuted when
    not, provided the control (the two beads of a pair shifted onto each other) misfits by at
    least ``CONTROL_MIN``; below that the comparison cannot tell shapes apart (not measured).
    """
    n_b = CLAIMED_MINIMA[DESCRIBED_NA]
    first, last = PROFILE_FIRST, DESCRIBED_BEADS - MARGIN - 1
    definition = (f"velocity profiles of beads {first}-{last} of a {DESCRIBED_BEADS}-bead run at "
                  f"n_a = {DESCRIBED_NA:g}, n_b = {n_b:g}, sampled at every step, compared over "
                  f"{PROFILE_WINDOW:g} bead transits of the wave either side of a bead's peak: "
                  f"the largest difference over the reference's peak velocity, at the best time "
                  f"shift (or mirror moment); beads counted from the struck bead (0), the "
                  f"references {PROFILE_REFERENCE} and {PROFILE_REFERENCE + 1} being the "
                  f"dissertation's 71 and 72. Control: the two beads of a pair shifted onto "
                  f"each other (median over the pairs), which must misfit by at least "
                  f"{CONTROL_MIN:g} for the threshold {PROFILE_THRESHOLD:g} to tell shapes apart")
    shifted = (f"largest misfit of a bead's profile from its parity's reference shifted in time "
               f"(n_a = {DESCRIBED_NA:g}, n_b = {n_b:g})")
    mirrored = (f"largest misfit between the two beads of a pair joined by n_a, one mirrored in "
                f"time (n_a = {DESCRIBED_NA:g}, n_b = {n_b:g})")
    row = _described(described, n_b, "a")
    measured = ("misfit_shift_even", "misfit_shift_odd", "misfit_mirror", "misfit_partner")
    if row is None or not _finite(row, measured):
        why = (f"needs the described point of n_b = {n_b:g}" if row is None else
               f"the run holds no formed beads from {first} on to compare")
        return [not_measured("C7.11", q, why, definition=definition) for q in (shifted, mirrored)]
    control = float(row["misfit_partner"])
    note = f"control {control:.3f}"
    large = _described(described, 3.0, "a")
    if large is not None and _finite(large, measured):
        note += (f"; at n_b = 3.0, where pairs move as one, the shift misfit is "
                 f"{max(large['misfit_shift_even'], large['misfit_shift_odd']):.2g}, the mirror "
                 f"{large['misfit_mirror']:.2g} and the control {large['misfit_partner']:.2g}")
    rows = []
    for quantity, value, what in (
            (shifted, max(row["misfit_shift_even"], row["misfit_shift_odd"]),
             f"even beads {row['misfit_shift_even']:.2g}, odd beads {row['misfit_shift_odd']:.2g}"),
            (mirrored, row["misfit_mirror"], "")):
        if control < CONTROL_MIN:
            verdict = "not measured"
            why = "; the pairs' beads are shifted copies of each other: shapes not told apart"
        else:
            verdict = "reproduced" if value < PROFILE_THRESHOLD else "refuted"
            why = ""
        rows.append(claim_row("C7.11", quantity, value, math.nan, math.nan,
                              f"< {PROFILE_THRESHOLD:g} of the peak velocity", verdict,
                              "; ".join(filter(None, (what, note))) + why,
                              definition=definition))
    return rows


def summarize(table: pd.DataFrame) -> str:
    lines = ["leading-pulse decay gamma per bead against dn = n_b - n_a (coarse points):"]
    coarse = table[table["stage"] == "coarse"] if "stage" in table else table
    coarse = coarse[~is_described(coarse)]
    shown = coarse[[c for c in ("n_a", "dn", "gamma", "gamma_err", "fit_ok", "status")
                    if c in coarse]]
    lines.append(shown.to_string(index=False, float_format=lambda x: f"{x:.4g}"))
    if "stage" in table:
        lines.append(f"{int((table['stage'] == 'refined').sum())} refined points around the minima")
    found = minima(table)
    if found.empty:
        lines.append("no local minimum of gamma(dn) stands out from the fits' errors")
    for r in found.itertuples():
        gamma = (f"gamma = {r.gamma_min:.3g} +- {r.gamma_err:.2g}" if r.gamma_min > 0 else
                 f"gamma consistent with 0 (< {r.gamma_upper:.2g})")
        lines.append(f"n_a = {r.n_a:g}: minimum at dn = {r.dn_min:+.4f} in [{r.dn_low:+.4f}, "
                     f"{r.dn_high:+.4f}] (n_b = {r.n_a + r.dn_min:.4f}), {gamma} per bead"
                     + ("" if r.resolved else f"; not resolved to +-{RESOLUTION:g}"))
    described = described_rows(table)
    if len(described):
        lines.append(f"described dimers (n_a = {DESCRIBED_NA:g}; speeds over the striker's, "
                     "formation in beads from the struck bead, misfits over the peak):")
    for r in described.itertuples():
        lines.append(f"  n_b = {r.n_b:g} started with n_{r.start}: largest rebound "
                     f"{r.rebound_max:.6f} (+- {r.rebound_err:.1g}), fragments' energy "
                     f"{r.fragment_share:.4f}; formed peak {r.peak_formed:.4f} from bead "
                     f"{r.formed_at:g} [{r.formed_at_low:g}, {r.formed_at_high:g}]; shift misfit "
                     f"{r.misfit_shift_even:.2g} (even) {r.misfit_shift_odd:.2g} (odd), mirror "
                     f"{r.misfit_mirror:.2g}, control {r.misfit_partner:.2g}")
    ran = table[table["status"] == "success"]
    bad = ran[~ran["fit_ok"].astype(bool)] if "fit_ok" in ran else ran.iloc[0:0]
    if len(bad):
        lines.append(f"{len(bad)} point(s) with a fit cut short, left out: "
                     + ", ".join(f"dn = {r.dn:+.3f} (n_a {r.n_a:g})" for r in bad.itertuples()))
    failed = table[table["status"] != "success"]
    if not failed.empty:
        lines.append(f"{len(failed)} point(s) did not succeed")
    return "\n".join(lines)


#: The study's contract (:class:`studies.study.Study`).
STUDY = Study("dimer", run_point, COLUMNS, CONVENTION, default_grid, summarize, claims, scans=scans,
              extra=described_points)
#: The study's table: one row per point (:meth:`studies.study.Study.run`).
run = STUDY.run
