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
- ``E_trans``: the energy of the transmitted train (the pulses moving right beyond the
  interface: the leading pulse and the train behind it) at its own moment ``t_trans``, when
  the leading pulse's front is ``TRAIN_DISTANCE`` (60) beads past the interface: the train
  has split by then (a 3.0 -> 2.5 train's pulses change their energies by under 3% from
  there on) and, on the default chain, is still 40 beads from the free end; ``n_trans``
  counts the pulses carrying at least ``TRAIN_SHARE`` (1%) of ``E_in`` (a multipulse has
  several). The reflected pulse is measured at its own moment: in the SI convention the
  n = 2.5 medium is some nine times faster per bead than n = 3.0, so by ``t_refl`` a
  3.0 -> 2.5 train has run into the free end, whose beads fly off as one block;
- ``end_reached``: whether energy had reached the chain's last ``END_BEADS`` beads (their
  kinetic energy above ``END_SHARE`` of ``E_in``) by ``t_trans``; the transmitted
  quantities of such a row describe a train that was leaving the chain and are not used
  (:func:`transmitted`); a chain too short for the train's moment has ``t_trans`` NaN and
  ``end_reached`` True;
- ``E_refl_frac = E_refl / E_in``, ``E_trans_frac = E_trans / E_in``; what neither holds stays
  near the interface (trapped, or in pulses too weak to segment);
- ``peak_trans_1`` .. ``peak_trans_3``: the peak velocities of the first three transmitted
  pulses (front first) at ``t_trans`` over ``v_in``, NaN where the train has fewer; for
  dn > 0 the second is the delayed secondary pulse;
- ``refl_delay``, ``second_delay``: when the reflected pulse and the train's second pulse
  leave the interface, after the incoming pulse reached it, in bead transits of the first
  medium (:func:`departures`): prompt for dn < 0, delayed by the frozen gaps for dn > 0;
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
#: The transmitted train's moment: its leading pulse's front this many beads past the interface
#: (sampled every bead transit of the second medium, for up to ``TRAIN_SAMPLES`` transits).
TRAIN_DISTANCE = 60
TRAIN_SAMPLES = 4 * TRAIN_DISTANCE
#: The chain's last beads, and the share of ``E_in`` in their kinetic energy by ``t_trans``
#: beyond which energy has reached the free end (``end_reached``).
END_BEADS = MARGIN
END_SHARE = 1e-6
#: Perturbed exponents stay above this (a solitary wave needs n > 2).
NOISE_FLOOR = 2.05
#: The full grid: n1 and n2 from 2.2 to 4.0 in steps of 0.2 (the dissertation's range).
EXPONENTS = tuple(np.round(np.arange(2.2, 4.01, 0.2), 2))
QUICK_EXPONENTS = (2.5, 3.0, 3.5, 4.0)   # 16 points: enough for the pivot fit
#: The interfaces the dissertation describes in detail: 3.0 -> 3.5 and 3.0 -> 2.5. Their points
#: also read the gap events at the interface (``events=True``, :func:`gap_sequence`).
DESCRIBED = ((3.0, 3.5), (3.0, 2.5))
#: The columns of the gap sequence at the interface (:func:`gap_sequence`; NaN on the points
#: that do not read it).
SEQUENCE_COLUMNS = ("t_open", "t_settled", "t_collide", "t_part", "t_strike", "t_reflect",
                    "v_left_before", "v_right_before", "v_left_after", "v_right_after",
                    "exchange_error", "isolated", "striker_velocity")
COLUMNS = ("n1", "n2", "at", "n_beads", "noise", "seed", "convention", "E_in", "E_refl", "E_trans",
           "E_refl_frac", "E_trans_frac", "n_trans", "peak_trans_1", "peak_trans_2", "peak_trans_3",
           "t_in", "t_refl", "t_trans", "end_reached", "v_in", "v_refl", "refl_delay",
           "second_delay", *SEQUENCE_COLUMNS,
           "energy_error", "status", "wall_time")


def run_point(*, n1, n2, at=50, n_beads=150, method="blanes_moan", v0=None, mass_ratio=1.0,
              noise=0.0, seed=0, events=False) -> dict:
    """One interface: the incoming, reflected and transmitted pulse energies; one row.

    Parameters
    ----------
    n1, n2 : float
        Exponents before and after the interface (> 2).
    at : int
        First bead of the second medium.
    n_beads : int
        Chain length; the pulse must be able to travel back to ``at // 2``, and the train
        :data:`TRAIN_DISTANCE` beads past ``at`` with room to spare (else ``end_reached``).
    v0 : float, optional
        Striker speed, m/s (default the convention's 0.11 m/s).
    mass_ratio : float
        Mass of the beads after bead ``at`` over the bead mass (a combined mass and exponent
        interface, docs/model.md §7.6).
    noise, seed : float, int
        Gaussian noise of standard deviation ``noise`` added to every exponent (drawn from
        ``seed``; exponents kept above ``NOISE_FLOOR``), docs/model.md §7.5.
    events : bool
        Also read the gap events at the interface (:func:`gap_sequence`, on a DOP853 run at
        rtol :data:`SCENE_RTOL` watched by :class:`quasiparticle.GapEvents` until ``t_refl``);
        else its columns are NaN.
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
    chain, state = interface_scene(n1, n2, at, n_beads, mass_ratio, conv)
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
    # the train is sampled every bead transit of the second medium (at its mass: the transit
    # time of a power-law chain scales as mass**(1/n) at a fixed striker speed)
    train_times = reach.t_end + transit_times[1] * mass_ratio ** (1 / n2) * np.arange(
        1, TRAIN_SAMPLES + 1)
    times = np.unique(np.r_[np.linspace(0.0, reach.t_end, SNAPSHOTS // 4 + 1)[1:],
                            np.linspace(reach.t_end, t_end, SNAPSHOTS),
                            train_times[train_times < t_end]])
    probe = sim.Probe(times=times)
    run = sim.simulate(chain, state, t_end, method=scheme, observers=[probe], keep="none",
                       energy_tol=1e-4, max_steps=MAX_STEPS, raise_on_failure=False)
    # every snapshot is segmented once; the pulses are picked from the same lists
    kept = [t for t in times if t in probe.snapshots]
    pulses = {t: snapshot_pulses(chain, probe.snapshots[t]) for t in kept}
    (t_in, pulse_in), (t_refl, pulse_refl) = incoming_and_reflected(pulses, at, reach.t_end)
    v_in, v_refl = crest_speeds(pulses, at, reach.t_end)
    e_in = pulse_in["energy"]
    e_refl = 0.0 if pulse_refl is None else pulse_refl["energy"]
    t_trans, train = train_moment(pulses, at, reach.t_end)
    end_reached = reached_end(chain, probe.snapshots, t_trans, e_in)
    e_trans = sum(p["energy"] for p in train) if train else math.nan
    n_trans = sum(p["energy"] >= TRAIN_SHARE * e_in for p in train) if train else math.nan
    front = sorted(train, key=lambda p: -p["first"])[:3]
    peaks = [abs(p["v_peak"]) / v_in for p in front] + [math.nan] * (3 - len(front))
    delays = departures(pulses, at, reach.t_end, e_refl, front[1]["energy"] if len(front) > 1
                        else math.nan, transit_times[0])
    sequence = dict.fromkeys(SEQUENCE_COLUMNS, math.nan)
    if events:
        sequence = watched_sequence(chain, state, t_refl if np.isfinite(t_refl) else t_end, at)
    return {"n1": float(n1), "n2": float(n2), "at": int(at), "n_beads": int(n_beads),
            "noise": float(noise), "seed": int(seed),
            "convention": conv.name, "E_in": e_in, "E_refl": e_refl,
            "E_trans": e_trans, "E_refl_frac": e_refl / e_in, "E_trans_frac": e_trans / e_in,
            "n_trans": n_trans, **{f"peak_trans_{k}": v for k, v in enumerate(peaks, 1)},
            "t_in": t_in, "t_refl": t_refl, "t_trans": t_trans,
            "end_reached": end_reached, "v_in": v_in, "v_refl": v_refl, **delays, **sequence,
            "energy_error": float(abs(run.energy_error_max)), "status": run.status.value,
            "wall_time": time.perf_counter() - started}


def reached_end(chain, snapshots, t_trans, e_in) -> bool:
    """Whether energy reached the chain's free end before the train was measured: the last
    ``END_BEADS`` beads' kinetic energy above ``END_SHARE * e_in`` in a snapshot up to
    ``t_trans`` (True, too, when there is no train moment).

    Parameters
    ----------
    chain : sim.Chain
    snapshots : dict
        ``{time: State}`` of the run (:attr:`sim.Probe.snapshots`), s.
    t_trans : float
        The train's moment (:func:`train_moment`), s; NaN for none.
    e_in : float
        The incoming pulse's energy, J.
    """
    if not np.isfinite(t_trans):
        return True
    last = slice(-END_BEADS, None)
    end_energy = [0.5 * float(np.sum(chain.masses[last] * state.v[last] ** 2))
                  for t, state in snapshots.items() if not t > t_trans]
    return bool(max(end_energy, default=0.0) > END_SHARE * e_in)


def watched_sequence(chain, state, t_end, at) -> dict:
    """The gap sequence (:func:`gap_sequence`) of ``chain`` struck as ``state``, read from a
    DOP853 run (rtol :data:`SCENE_RTOL`) to ``t_end`` watched by
    :class:`quasiparticle.GapEvents`.

    Parameters
    ----------
    chain : sim.Chain
        An interface chain in SI units (the studies' convention, :func:`interface_scene`).
    state : sim.State
        Its initial state (the striker).
    t_end : float
        How long the run is watched, s.
    at : int
        First bead of the second medium.

    Returns
    -------
    dict
        Keys :data:`SEQUENCE_COLUMNS` (times in s from the strike, velocities in m/s; NaN
        where an event does not happen before ``t_end``).

    Raises
    ------
    sim.SimulationError
        When the run fails (for instance it needs more than :data:`MAX_STEPS` steps, or its
        dense output more memory than allowed).
    """
    gaps = qp.GapEvents()
    watched = sim.simulate(chain, state, t_end, rtol=SCENE_RTOL, observers=[gaps],
                           max_steps=MAX_STEPS)
    return gap_sequence(gaps.results.events, watched.velocities, at)


def interface_scene(n1, n2, at, n_beads, mass_ratio=1.0, conv=sim.DISSERTATION_SI):
    """The chain and struck state of one interface as :func:`run_point` builds it (beads
    ``at + 1`` on of ``mass_ratio`` times the convention's mass), in ``conv``."""
    if not mass_ratio > 0:
        raise ValueError(f"mass_ratio must be a positive mass ratio; got {mass_ratio}")
    mass2 = None if mass_ratio == 1.0 else float(mass_ratio) * conv.mass
    return conv.scene("interface", n1=float(n1), n2=float(n2), at=int(at), mass2=mass2,
                      n_beads=int(n_beads))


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


def departures(pulses, at, t_reach, e_refl, e_second, transit) -> dict:
    """When the reflected pulse and the train's second pulse leave an interface at bead
    ``at``: ``refl_delay``, the first snapshot after ``t_reach`` with a left-moving pulse
    wholly ``MARGIN`` beads before the interface carrying half of ``e_refl``, and
    ``second_delay``, the first with two right-moving pulses wholly ``MARGIN`` beads past it,
    the second carrying half of ``e_second`` (its energy at ``t_trans``); each
    ``(t - t_reach) / transit`` (bead transits of the first medium), NaN where none."""
    def first(accept):
        times = [t for t in sorted(pulses) if t > t_reach and accept(pulses[t])]
        return (times[0] - t_reach) / transit if times else math.nan

    def reflected(found):
        return any(p["direction"] < 0 and MARGIN <= p["first"] and p["last"] <= at - MARGIN
                   and p["energy"] >= 0.5 * e_refl for p in found)

    def second(found):
        ahead = sorted((p for p in found if p["direction"] > 0 and p["first"] >= at + MARGIN),
                       key=lambda p: -p["first"])
        return len(ahead) >= 2 and ahead[1]["energy"] >= 0.5 * e_second

    return {"refl_delay": first(reflected) if e_refl > 0 else math.nan,
            "second_delay": first(second) if np.isfinite(e_second) else math.nan}


def train_moment(pulses, at, t_reach):
    """``(t_trans, train)``: the first snapshot after ``t_reach`` at which the leading
    transmitted pulse's front is :data:`TRAIN_DISTANCE` beads past the interface at bead
    ``at``, and the pulses moving right beyond the interface then (module docstring);
    ``(nan, [])`` when the front never gets there within the snapshots ``{t: [pulse, ...]}``."""
    for t in sorted(pulses):
        if not t > t_reach:
            continue
        train = [p for p in pulses[t] if p["direction"] > 0 and p["first"] >= at]
        if train and max(p["last"] for p in train) >= at + TRAIN_DISTANCE:
            return t, train
    return math.nan, []


def gap_sequence(timeline, velocities, at) -> dict:
    """The gap events at an interface read as the dissertation's sequence t1 .. t5 (§6.1).

    With ``c = at - 1`` the contact between the last bead of the first medium (``at - 1``,
    "left") and the first of the second (``at``, "right"):

    - ``t_open`` (t1): contact c opens as the pulse passes;
    - ``t_settled`` (t2): the last gap event of contacts ``c - 1 .. c + 1`` before
      ``t_collide``: from there the beads at the interface fly freely (frozen) until
    - ``t_collide`` (t3): contact c closes again, the left and right beads colliding, and
    - ``t_part``: it opens again, the collision over; the state is frozen again until
    - ``t_strike`` (t4): contact ``c + 1`` closes, the right bead striking the second medium
      (``striker_velocity``: its velocity then), and
    - ``t_reflect`` (t5): contact ``c - 1`` closes, the left bead reaching its left neighbour.

    ``v_left_before`` .. ``v_right_after``: the two beads' velocities at ``t_collide`` and at
    ``t_part`` (where contact c carries no force); ``exchange_error``: how far the collision
    is from the exchange of velocities of an elastic collision of equal masses,
    ``(|v_left_after - v_right_before| + |v_right_after - v_left_before|) / (|v_left_before|
    + |v_right_before|)``; ``isolated``: 1.0 when contacts ``c - 1`` and ``c + 1`` have no gap
    event between ``t_collide`` and ``t_part`` and are open then (a two-body collision), else
    0.0. Times NaN where an event does not happen (then the later ones are NaN too).

    Parameters
    ----------
    timeline : pandas.DataFrame
        Gap events (:class:`quasiparticle.GapEvents`; ``t`` in s).
    velocities : callable
        ``velocities(t) -> (N,)`` bead velocities of the run, m/s (:meth:`sim.Run.velocities`).
    at : int
        First bead of the second medium.

    Returns
    -------
    dict
        Keys :data:`SEQUENCE_COLUMNS` (times in s, velocities in m/s).
    """
    found = dict.fromkeys(SEQUENCE_COLUMNS, math.nan)
    c = at - 1
    gaps = timeline[timeline["kind"].isin(["gap_open", "gap_close"])]

    def first(contact, kind, after):
        t = gaps.loc[(gaps["contact"] == contact) & (gaps["kind"] == kind)
                     & (gaps["t"] > after), "t"]
        return float(t.min()) if len(t) else math.nan

    found["t_open"] = first(c, "gap_open", -math.inf)
    found["t_collide"] = first(c, "gap_close", found["t_open"])
    found["t_part"] = first(c, "gap_open", found["t_collide"])
    if not np.isfinite(found["t_part"]):
        return found
    near = gaps[gaps["contact"].between(c - 1, c + 1)]
    before = near.loc[(near["t"] > found["t_open"]) & (near["t"] < found["t_collide"]), "t"]
    found["t_settled"] = float(before.max()) if len(before) else found["t_open"]
    found["t_strike"] = first(c + 1, "gap_close", found["t_part"])
    found["t_reflect"] = first(c - 1, "gap_close", found["t_part"])
    v_before, v_after = velocities(found["t_collide"]), velocities(found["t_part"])
    found.update(v_left_before=float(v_before[c]), v_right_before=float(v_before[c + 1]),
                 v_left_after=float(v_after[c]), v_right_after=float(v_after[c + 1]))
    found["exchange_error"] = (
        (abs(found["v_left_after"] - found["v_right_before"])
         + abs(found["v_right_after"] - found["v_left_before"]))
        / (abs(found["v_left_before"]) + abs(found["v_right_before"])))
    during = near[(near["contact"] != c) & (near["t"] >= found["t_collide"])
                  & (near["t"] <= found["t_part"])]
    # a neighbouring contact is open then when its last event before the collision opened it
    kinds = [near.loc[(near["contact"] == k) & (near["t"] < found["t_collide"]), "kind"]
             for k in (c - 1, c + 1)]
    open_then = all(len(k) and k.iloc[-1] == "gap_open" for k in kinds)
    found["isolated"] = float(during.empty and open_then)
    if np.isfinite(found["t_strike"]):
        found["striker_velocity"] = float(velocities(found["t_strike"])[c + 1])
    return found


def default_grid(*, quick=False) -> list[dict]:
    """Every (n1, n2) pair of :data:`EXPONENTS` (or :data:`QUICK_EXPONENTS`), and the two
    interfaces the dissertation describes (:data:`DESCRIBED`, claims C6.1, C6.2 and C6.9), which
    also read their gap sequence."""
    exponents = QUICK_EXPONENTS if quick else EXPONENTS
    pairs = [(float(a), float(b)) for a in exponents for b in exponents]
    pairs += [pair for pair in DESCRIBED if pair not in pairs]
    return [{"n1": a, "n2": b, **({"events": True} if (a, b) in DESCRIBED else {})}
            for a, b in pairs]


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
#: The domains of the (n1, n2) map the pivot is fitted over (C6.3): the dissertation read it
#: from the dn < 0 contours of a plot whose domain it does not state; the first is the headline.
PIVOT_DOMAINS = {
    "dn < 0": lambda t: t["n2"] < t["n1"],
    "all rows": lambda t: np.isfinite(t["n1"]),
    "dn <= 0": lambda t: t["n2"] <= t["n1"],
    "dn < 0, n >= 2.4": lambda t: (t["n2"] < t["n1"]) & (t["n2"] >= 2.4 - 1e-9),
    "dn < 0, n >= 2.6": lambda t: (t["n2"] < t["n1"]) & (t["n2"] >= 2.6 - 1e-9),
    "dn < 0, n <= 3.6": lambda t: (t["n2"] < t["n1"]) & (t["n1"] <= 3.6 + 1e-9),
}
#: A part leaves the interface promptly (C6.8) when it is past ``MARGIN`` beads within this
#: many bead transits of the first medium after the incoming pulse reached it (a pulse
#: passing freely takes about ``MARGIN``).
PROMPT = 3 * MARGIN
#: An elastic collision of equal masses exchanges their velocities: the largest relative
#: departure from that exchange that still reads as the two-body collision of C6.9 (the dense
#: output resolves it to about 1e-9).
EXCHANGE_TOLERANCE = 1e-3


def claims(table: pd.DataFrame, *, bootstrap=BOOTSTRAP) -> pd.DataFrame:
    """The answers to claims C6.1 to C6.4, C6.8 and C6.9 (:mod:`studies.claims`) from the
    study's table.

    Only rows with ``status == "success"`` count, and transmitted quantities only from rows
    whose train was measured inside the chain (:func:`transmitted`); a claim whose points are
    missing or failed is "not measured", so a quick grid or a table of failed rows gives a
    table too.

    Parameters
    ----------
    table : pandas.DataFrame
        The study's table (:func:`run`).
    bootstrap : int
        Resamples of each pivot fit (:func:`fit_pivot`).

    Returns
    -------
    pandas.DataFrame
        One row per claim (two for C6.1: the reflected and the secondary pulse), columns
        :data:`studies.claims.COLUMNS`.
    """
    # a table of failed rows lacks the measured columns: they are NaN here
    ok = successful(table, COLUMNS)
    return claims_frame([*_claim_increasing(ok), _claim_decreasing(ok),
                         _claim_pivot(ok, bootstrap), _claim_raised(ok), _claim_no_delay(ok),
                         _claim_sequence(ok)])


def transmitted(rows: pd.DataFrame) -> pd.Series:
    """Which ``rows`` carry transmitted quantities measured inside the chain: ``end_reached``
    False (a row without the flag, from before it was recorded, is not trusted)."""
    flag = rows["end_reached"] if "end_reached" in rows else pd.Series(np.nan, index=rows.index)
    return flag.map(lambda f: not pd.isna(f) and f == 0).astype(bool)


def _inside(row) -> bool:
    """Whether one row's train was measured inside the chain (:func:`transmitted`)."""
    return bool(transmitted(row.to_frame().T).iloc[0])


def _point(ok, n1, n2):
    """The successful row at (n1, n2) with a measured incoming pulse, or None."""
    found = ok[np.isclose(ok["n1"], n1) & np.isclose(ok["n2"], n2) & np.isfinite(ok["E_in"])
               & np.isfinite(ok["E_refl_frac"])]
    return None if found.empty else found.iloc[0]


def _claim_increasing(ok) -> list[dict]:
    """C6.1: the reflected and the secondary transmitted pulse, each judged by its peak
    velocity over the incoming pulse's."""
    reflected_q = "|v_refl / v_in| at n1 = 3.0 -> n2 = 3.5 (the reflected pulse)"
    secondary_q = "peak_trans_2 = |v_2 / v_in| at n1 = 3.0 -> n2 = 3.5 (the secondary pulse)"
    reflected_d = ("largest peak speed of the most energetic left-moving pulse between the "
                   "struck end and the interface, over the incoming pulse's (beads moving "
                   "faster than 0.1% of the fastest, docs/model.md §7.2)")
    secondary_d = (f"peak speed of the second transmitted pulse from the front when the "
                   f"leading one's front is {TRAIN_DISTANCE} beads past the interface, over "
                   "the incoming pulse's peak speed; only if no energy reached the chain's end")
    row = _point(ok, 3.0, 3.5)
    if row is None:
        why = "no successful point (3.0, 3.5) in the table"
        return [not_measured("C6.1", reflected_q, why, definition=reflected_d),
                not_measured("C6.1", secondary_q, why, definition=secondary_d)]
    band = (WEAKER / WEAKER_FACTOR, WEAKER * WEAKER_FACTOR)
    expected = f"~{WEAKER:g} (an order of magnitude: {band[0]:.3g} .. {band[1]:.3g})"
    inside = _inside(row)
    share = row["E_trans_frac"] if inside else math.nan
    parts = f"E_refl_frac = {row['E_refl_frac']:.3g}, E_trans_frac = {share:.3g}"
    caveat = ("no interval: one run, whose peak velocities have no resolution estimate; "
              f"'an order of magnitude' read as {WEAKER:g} within a factor of {WEAKER_FACTOR:g}")
    # without a measured transmitted share, what the reflection leaves (energy is conserved)
    most = (share if np.isfinite(share) else 1.0 - row["E_refl_frac"]) > 0.5

    def judge(quantity, definition, ratio, name):
        if not np.isfinite(ratio) or not ratio > 0:
            return claim_row("C6.1", quantity, 0.0, math.nan, math.nan, expected, "refuted",
                             f"no {name} pulse formed; {parts}", definition=definition)
        verdict, why = (
            ("refuted", "most of the energy is not transmitted") if not most else
            ("reproduced", f"most energy transmitted, the {name} pulse ~10x weaker")
            if band[0] <= ratio <= band[1] else
            ("differs", f"most energy transmitted, but the {name} pulse is {1 / ratio:.3g}x "
                        "weaker in peak velocity, outside the band"))
        return claim_row("C6.1", quantity, ratio, math.nan, math.nan, expected, verdict,
                         f"{why}; {parts}; {caveat}", definition=definition)

    reflected = abs(row["v_refl"] / row["v_in"]) if row["E_refl"] > 0 else math.nan
    rows = [judge(reflected_q, reflected_d, reflected, "reflected")]
    if not inside:
        rows.append(not_measured("C6.1", secondary_q, "energy had reached the chain's end "
                                 "before the train's moment (end_reached)", definition=secondary_d))
    else:
        rows.append(judge(secondary_q, secondary_d, row["peak_trans_2"], "secondary"))
    return rows


def _claim_decreasing(ok) -> dict:
    quantity = "E_refl_frac at n1 = 3.0 -> n2 = 2.5, and n_trans"
    definition = (f"the reflected pulse's energy (kinetic and contact, eq. (6.1)) over the "
                  f"incoming pulse's; n_trans: transmitted pulses carrying >= {TRAIN_SHARE:.0%} "
                  f"of E_in when the leading one's front is {TRAIN_DISTANCE} beads past the "
                  "interface, only if no energy reached the chain's end by then")
    row = _point(ok, 3.0, 2.5)
    if row is None:
        return not_measured("C6.2", quantity, "no successful point (3.0, 2.5) in the table",
                            definition=definition)
    frac, n_trans = float(row["E_refl_frac"]), row["n_trans"]
    expected = f"> {SIGNIFICANT:g}, with n_trans >= 2 (a multipulse)"
    caveat = ("no interval: one run; the reflection being one solitary wave and the "
              "rectangular block are not measured by the table")
    if not frac > SIGNIFICANT:
        verdict, why = "refuted", f"no significant reflection (E_refl_frac <= {SIGNIFICANT:g})"
    elif not _inside(row) or not np.isfinite(n_trans):
        verdict, why = "not measured", ("a significant reflection, but the train was not "
                                        "measured inside the chain (end_reached)")
    elif n_trans >= 2:
        verdict, why = "reproduced", f"a significant reflection and a train of {n_trans:g} pulses"
    else:
        verdict, why = "differs", f"a significant reflection, but n_trans = {n_trans:g}"
    return claim_row("C6.2", quantity, frac, math.nan, math.nan, expected, verdict,
                     f"{why}; {caveat}", definition=definition)


def pivot_domains(table: pd.DataFrame, *, bootstrap=BOOTSTRAP) -> pd.DataFrame:
    """The pivot fitted over each domain of :data:`PIVOT_DOMAINS` (C6.3).

    Returns
    -------
    pandas.DataFrame
        One row per domain: ``domain``, ``points``, ``p``, ``p_low``, ``p_high``, ``at_edge``
        and ``error`` (why there is no fit, else "").
    """
    rows = []
    for name, rule in PIVOT_DOMAINS.items():
        part = table[rule(table)] if len(table) else table
        try:
            fit = fit_pivot(part, bootstrap=bootstrap)
        except ValueError as err:
            rows.append({"domain": name, "points": len(part), "p": math.nan, "p_low": math.nan,
                         "p_high": math.nan, "at_edge": False, "error": str(err)})
            continue
        rows.append({"domain": name, "points": fit["points"], "p": fit["p"],
                     "p_low": fit["p_low"], "p_high": fit["p_high"], "at_edge": fit["at_edge"],
                     "error": ""})
    return pd.DataFrame(rows)


def _claim_pivot(ok, bootstrap) -> dict:
    quantity = "pivot p of the collapse E_refl ~ f((n1 - p) / (n2 - p)) over the dn < 0 rows"
    definition = ("p minimising the misfit of one smooth curve through E_refl_frac against "
                  "log((n1 - p)/(n2 - p)); interval: the union of the 95% bootstrap intervals "
                  f"over the domains {', '.join(PIVOT_DOMAINS)} (the dissertation's domain is "
                  "not stated)")
    ok = ok[np.isfinite(ok["E_refl_frac"])]
    domains = pivot_domains(ok, bootstrap=bootstrap)
    fitted = domains[(domains["error"] == "") & ~domains["at_edge"].astype(bool)
                     & np.isfinite(domains["p_low"]) & np.isfinite(domains["p_high"])]
    table_note = "; ".join(
        f"{d.domain}: " + (f"p = {d.p:.3f} [{d.p_low:.3f}, {d.p_high:.3f}], {d.points} points"
                           if not d.error and not d.at_edge and np.isfinite(d.p_low) else
                           "at an end of the range searched" if d.at_edge else
                           d.error or "no interval")
        for d in domains.itertuples())
    expected = f"~{PIVOT_CLAIMED:g} (by eye, dn < 0 contours)"
    head = fitted[fitted["domain"] == next(iter(PIVOT_DOMAINS))]
    if head.empty:
        return claim_row("C6.3", quantity, math.nan, math.nan, math.nan, expected,
                         "not measured", f"no pivot fit with an interval over the dn < 0 "
                         f"rows; {table_note}", definition=definition)
    p = float(head["p"].iloc[0])
    low, high = float(fitted["p_low"].min()), float(fitted["p_high"].max())
    low, high = min(low, p), max(high, p)
    span = min(ok["n1"].min(), ok["n2"].min())
    if high - low > span / 2:
        return claim_row("C6.3", quantity, p, low, high, expected, "not measured",
                         "p is not determined by this grid (its domains' intervals span over "
                         f"half of 0 .. {span:.3g}); {table_note}", definition=definition)
    if low <= PIVOT_CLAIMED <= high:
        return claim_row("C6.3", quantity, p, low, high, expected, "reproduced",
                         f"{PIVOT_CLAIMED:g} lies within the domains' intervals; {table_note}",
                         definition=definition)
    distance = PIVOT_CLAIMED - (high if PIVOT_CLAIMED > high else low)
    return claim_row("C6.3", quantity, p, low, high, expected, "differs",
                     f"{PIVOT_CLAIMED:g} lies {abs(distance):.3g} "
                     f"{'above' if distance > 0 else 'below'} every domain's interval; "
                     f"{table_note}", definition=definition)


def _claim_no_delay(ok) -> dict:
    """C6.8: at 3.0 -> 2.5 the reflected pulse and the train's second pulse leave at once
    (against 3.0 -> 3.5, whose secondary pulses wait for the gaps to close)."""
    quantity = "the later departure of the reflected and the second transmitted pulse, 3.0 -> 2.5"
    definition = (f"refl_delay and second_delay: the first snapshot after the incoming pulse "
                  f"reached the interface with the part wholly {MARGIN} beads clear of it "
                  "(half its energy), in bead transits of n = 3.0")
    row, up = _point(ok, 3.0, 2.5), _point(ok, 3.0, 3.5)
    delays = [float(row.get(k, math.nan)) for k in ("refl_delay", "second_delay")] \
        if row is not None else [math.nan, math.nan]
    if not all(np.isfinite(delays)) or not _inside(row):
        return not_measured("C6.8", quantity, "no point (3.0, 2.5) with both departures "
                            "measured inside the chain", definition=definition)
    later = max(delays)
    contrast = ("" if up is None else f"; at 3.0 -> 3.5 they leave after "
                f"{up.get('refl_delay', math.nan):.1f} and {up.get('second_delay', math.nan):.1f}")
    return claim_row(
        "C6.8", quantity, later, math.nan, math.nan, f"<= {PROMPT} (no delay)",
        "reproduced" if later <= PROMPT else "differs",
        f"reflected after {row['refl_delay']:.1f}, second pulse after {row['second_delay']:.1f} "
        f"transits{contrast}", definition=definition)


def _claim_sequence(ok) -> dict:
    quantity = "the gap sequence t1 .. t5 at n1 = 3.0 -> n2 = 3.5, bead 50 the interface"
    definition = ("read from the gap events of contacts 48, 49, 50 (beads 48|49, 49|50, "
                  "50|51) on a DOP853 run at rtol 1e-10: t1 contact 49 opens; t2 the last "
                  "event there before t3 (frozen from t2); t3 contact 49 closes and opens "
                  "again, an isolated collision of beads 49 and 50; frozen until t4, contact 50 "
                  "closes (bead 50 the striker); t5 contact 48 closes; value: the collision's "
                  "relative departure from an exchange of velocities")
    expected = (f"the order t1 <= t2 < t3 < t4 < t5, bead 50 moving backwards before t3, an "
                f"exchange of velocities (departure < {EXCHANGE_TOLERANCE:g}), bead 50 moving "
                "right at t4")
    row = _point(ok, 3.0, 3.5)
    if row is None or not np.isfinite(row.get("t_open", math.nan)):
        return not_measured("C6.9", quantity, "no point (3.0, 3.5) with its gap sequence "
                            "(events=True) in the table", definition=definition)
    times = [row[k] for k in ("t_open", "t_settled", "t_collide", "t_part", "t_strike",
                              "t_reflect")]
    transit = sim.DISSERTATION_SI.transit(3.0)
    steps = ", ".join(f"{k} = {(t - times[0]) / transit:.1f}" for k, t in
                      zip(("t1", "t2", "t3", "t3'", "t4", "t5"), times, strict=True)
                      if np.isfinite(t))
    # t2 is t1 itself where nothing happens between them (frozen at once)
    intervals = np.diff(times)
    checks = {
        "every event happens": all(np.isfinite(times)),
        "in order": all(np.isfinite(times)) and intervals[0] >= 0 and all(intervals[1:] > 0),
        "bead 50 moves backwards and bead 49 forwards before the collision":
            row["v_right_before"] < 0 < row["v_left_before"],
        "an isolated two-body collision": row["isolated"] == 1.0,
        "the velocities exchanged": row["exchange_error"] < EXCHANGE_TOLERANCE,
        "bead 50 strikes the second medium": row["striker_velocity"] > 0,
    }
    failed = [name for name, held in checks.items() if not held]
    note = (f"times after t1 in bead transits of n = 3.0: {steps}; collision of "
            f"v49 = {row['v_left_before']:.4g}, v50 = {row['v_right_before']:.4g} m/s -> "
            f"{row['v_left_after']:.4g}, {row['v_right_after']:.4g} m/s")
    verdict = "reproduced" if not failed else "refuted"
    why = ("every step of the sequence holds" if not failed else
           "does not hold: " + ", ".join(failed))
    return claim_row("C6.9", quantity, row["exchange_error"], math.nan, math.nan, expected,
                     verdict, f"{why}; {note}", definition=definition)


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
    return claim_row("C6.4", quantity, fit.slope, low, high, "< 0", verdict, why,
                     definition=f"E_refl_frac as measured at each point (the reflected pulse at "
                                f"its own moment); {method}")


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
