"""Impurities (docs/model.md §7.4): the reflection of s impurity contacts against the two-body picture.

Each point strikes a chain of exponent ``n`` whose ``s`` contacts from bead ``at`` on have
exponent ``n_imp`` (the ``s + 1`` impurity beads ``at .. at+s``), in the dissertation's SI
convention, and measures:

- ``v_in``, ``v_out``: the incoming peak velocity at bead ``at - PROBE_BACK`` and the most
  negative velocity after it (the reflected pulse passing back), on the dense output;
- ``v_ratio = |v_out / v_in|`` (0 when no reflected pulse passes before the run ends);
- ``two_body = s / (s + 2)``: the two-body prediction for a bead of mass m hitting one of
  mass (s + 1) m, i.e. the impurity beads moving as one;
- ``m_eff``: the mass (in bead masses) that the two-body formula reads back from the
  measured ratio, ``(1 - r) / (1 + r)`` with ``r = v_out / v_in``;
- ``m_cluster``: the mass (in bead masses) of the largest collectively moving cluster
  (:class:`quasiparticle.clusters.CollectiveClusters`) that holds an impurity bead;
- ``asynchrony``: how far the s + 1 impurity beads are from moving as one: the largest
  spread of their velocities at a step end while they move forward (their mean above 1% of
  the fastest speed), over the largest mean (0: identical velocities).

For large negative ``dn = n_imp - n`` the impurity beads move as one body and ``v_ratio``
approaches ``two_body`` (docs/model.md §7.4). From which dn they do is found per (n, s) by an
adaptive search (:mod:`studies.search`, a :class:`~studies.search.Crossing`) along dn
(<= 0, the coarse :data:`GRID_DN`): the criterion is ``v_ratio / two_body >=``
:data:`COLLECTIVE` (0.9: the reflection within 10% of a bead hitting s + 1 beads at once),
bracketed to :data:`RESOLUTION` = 0.02 in dn. :func:`collectivity` reads the threshold.
The dn > 0 points of the grid run with the coarse scan (both signs reflect).

The dissertation's two examples (its Fig. 6.8: n = 3.0, s = 1, n_imp = 3.5 and 2.5,
:data:`DESCRIBED`) run once more with ``train=True`` on a chain with room for the transmitted
train (default ``at + s + TRAIN_DISTANCE + TRAIN_ROOM`` beads), which also measures, as the
interface study does (:mod:`studies.interface`, whose helpers it uses), on snapshots of the
whole chain every bead transit:

- ``E_in``: the incoming pulse's energy; ``E_refl_frac``: the reflected pulse's over it (the
  most energetic left-moving pulse near bead ``at // 2`` after the pulse reached the impurity);
- ``t_trans``: the train's moment, when the leading transmitted pulse's front is
  ``TRAIN_DISTANCE`` (60) beads past the impurity's last bead; ``n_trans``: the pulses moving
  right beyond the impurity then that carry at least ``TRAIN_SHARE`` (1%) of ``E_in``, and
  ``E_trans_frac`` the share of all the pulses there;
- ``end_reached``: whether the chain's last ``END_BEADS`` beads had received kinetic energy
  above ``END_SHARE`` of ``E_in`` by ``t_trans`` (True, too, when the front never got that
  far): such a row's train left the chain and is not used (:func:`train_claim`).

These columns are NaN on the other points.
"""

from __future__ import annotations

import functools
import math
import time

import numpy as np
import pandas as pd
import scipy.stats

import sim
from quasiparticle.clusters import CollectiveClusters
from quasiparticle.mass import effective_mass
from quasiparticle.waves import reflection_ratio
from studies import interface
from studies.claims import claim_row, claims_frame, not_measured, successful, unsucceeded
from studies.search import Crossing, Scan, coarse_points
from studies.study import Study

#: Beads before the impurity where the incoming and reflected pulses are measured.
PROBE_BACK = 10
#: The run ends when the transmitted pulse is this many beads past the impurity, or after
#: BOUND transits of the whole chain at the slower exponent's pace.
PAST = 40
BOUND = 3.0
#: Backward speed (over the striker's) above which the probe has seen a reflected pulse.
REFLECTED = 1e-3
#: The full grid: n = 4, 3 and 2.5 with dn from -1.5 to 1.5, s = 1, 2, 3; and for every n the
#: far impurities ``FAR_N_IMP``, as negative a dn as the exponent allows, where each series'
#: plateau is read (C6.5: the converged ratio).
GRID_N = (2.5, 3.0, 4.0)
GRID_DN = tuple(np.round(np.arange(-1.5, 1.51, 0.25), 2))
GRID_S = (1, 2, 3)
FAR_N_IMP = (2.1, 2.2)
#: Impurity exponents are kept above this (a solitary wave needs n > 2).
N_IMP_MIN = 2.05
#: A series has reached its plateau when its ratio over s/(s + 2) changes by at most this per
#: unit of dn between its two most negative dn (C6.5).
PLATEAU_SLOPE = 0.05
#: The collectivity criterion: v_ratio / two_body at or above this (:func:`collectivity`).
COLLECTIVE = 0.9
#: Resolution of the collectivity search, in dn.
RESOLUTION = 0.02
#: The quick search: n = 4 with s = 1 and 2, three dn <= 0 each, and three dn > 0 each.
QUICK_N = (4.0,)
QUICK_S = (1, 2)
QUICK_DN = (-1.5, -0.5, 0.0)
QUICK_POSITIVE = tuple({"n": 4.0, "n_imp": 4.0 + dn, "s": s} for s in QUICK_S
                       for dn in (0.5, 1.0, 1.5))
QUICK_ROUNDS = 6
#: Below this ``|v_out/v_in|`` no reflected pulse counts as seen (the study writes 0 when none
#: passed its probe).
UNSEEN = 0.01
#: How close to s/(s + 2) the ratio must come at the most negative dn (C6.5), and by how
#: much a smaller n must fall short of a larger one's ratio to count.
TWO_BODY_TOLERANCE = 0.1
SHORTFALL = 0.01
#: The dissertation's example (C6.5): n = 4, s = 1 is asymmetric at dn = -0.25 and
#: synchronised at dn = -1.5.
CLAIMED_CASE = (4.0, 1)
CLAIMED_RANGE = (-1.5, -0.25)
#: The dissertation's examples of both signs of dn (its Fig. 6.8, C6.10), whose transmitted
#: train is measured (``train=True``), and the beads a train point's chain has beyond the
#: train's moment (the interface study's default chain has as many).
DESCRIBED = ({"n": 3.0, "n_imp": 3.5, "s": 1}, {"n": 3.0, "n_imp": 2.5, "s": 1})
TRAIN_ROOM = 40
#: The reflected energy share above which an impurity counts as reflecting (C6.10; the
#: interface study's significant reflection).
REFLECTED_SHARE = interface.SIGNIFICANT
#: The columns of the train points (NaN on the others).
TRAIN_COLUMNS = ("E_in", "E_refl_frac", "E_trans_frac", "n_trans", "t_trans", "end_reached")
COLUMNS = ("n", "n_imp", "dn", "s", "at", "n_beads", "convention", "v_in", "v_out", "v_ratio",
           "two_body", "m_eff", "m_cluster", "asynchrony", *TRAIN_COLUMNS, "energy_error",
           "status", "wall_time")
#: The unit convention of every row (docs/model.md §2).
CONVENTION = sim.DISSERTATION_SI.name


def run_point(*, n, n_imp, s, at=60, n_beads=None, rtol=1e-9, v0=None, train=False) -> dict:
    """One impurity: the reflection ratio, the two-body prediction and the masses; one row.

    Parameters
    ----------
    n, n_imp : float
        Exponents of the chain and of the impurity contacts (> 2).
    s : int
        Number of impurity contacts (>= 1).
    at : int
        First impurity bead.
    n_beads : int, optional
        Chain length (default ``at + PAST + 20``; with ``train``,
        ``at + s + TRAIN_DISTANCE + TRAIN_ROOM``).
    rtol : float
        DOP853 tolerance.
    v0 : float, optional
        Striker speed, m/s (default the convention's 0.11 m/s).
    train : bool
        Also measure the reflected energy and the transmitted train (:func:`transmitted_train`;
        module docstring); else their columns are NaN.
    """
    started = time.perf_counter()
    if train and n_beads is None:
        n_beads = at + contacts(s) + interface.TRAIN_DISTANCE + TRAIN_ROOM
    clusters = CollectiveClusters()
    run = measured_run(n=n, n_imp=n_imp, s=s, at=at, n_beads=n_beads, rtol=rtol, v0=v0,
                       observers=[clusters])
    chain, s, n_beads, probe = run.chain, int(s), run.chain.n_beads, at - PROBE_BACK
    conv = sim.DISSERTATION_SI if v0 is None else sim.DISSERTATION_SI.with_striker(v0)
    try:
        r = reflection_ratio(run, probe)
        v_in, v_out = r["v_in"], r["v_out"]
    except ValueError:   # no reflected pulse passed the probe
        v_in, v_out = float(np.max(run.step_velocities([probe])[0])), 0.0
    ratio = v_out / v_in
    found = clusters.clusters
    holding = found[(found["first"] <= at + s) & (found["last"] >= at)] if len(found) else found
    m = float(chain.masses[probe])
    measured = transmitted_train(chain, conv, n=n, at=int(at), s=s, rtol=rtol) if train else {}
    status = run.status.value
    if status == "success" and measured:
        status = measured["status"]
    return {"n": float(n), "n_imp": float(n_imp), "dn": float(n_imp) - float(n), "s": s,
            "at": int(at), "n_beads": n_beads, "convention": conv.name, "v_in": v_in,
            "v_out": v_out, "v_ratio": abs(ratio), "two_body": s / (s + 2),
            "m_eff": effective_mass(m, ratio) / m if ratio < 0 else math.nan,
            "m_cluster": float(holding["mass"].max()) / m if len(holding) else math.nan,
            "asynchrony": asynchrony(run.step_velocities(list(range(at, at + s + 1)))),
            **{column: measured.get(column, math.nan) for column in TRAIN_COLUMNS},
            "energy_error": max(float(abs(run.energy_error_max)),
                                measured.get("energy_error", 0.0)),
            "status": status, "wall_time": time.perf_counter() - started}


def asynchrony(v) -> float:
    """How far beads are from moving as one (module docstring).

    Parameters
    ----------
    v : array_like, shape (k, K)
        Velocities of the k beads at K step ends.
    """
    v = np.asarray(v, dtype=float)
    mean = v.mean(axis=0)
    moving = mean > 0.01 * np.abs(v).max(initial=0.0)
    if not moving.any():
        return math.nan
    return float(np.max(np.ptp(v[:, moving], axis=0)) / np.max(mean[moving]))


def contacts(s) -> int:
    """``s``, the number of impurity contacts, checked: a positive integer.

    Parameters
    ----------
    s : int or float
        The number of impurity contacts (an integral float such as 2.0 is taken).

    Returns
    -------
    int
        ``s`` as an int; the impurity joins ``s + 1`` beads.

    Raises
    ------
    ValueError
        For a bool, None, a non-integral number or one below 1.
    """
    if isinstance(s, bool) or s is None or int(s) != s or s < 1:
        raise ValueError(f"s must be a positive integer number of contacts; got {s!r}")
    return int(s)


def measured_run(*, n, n_imp, s, at=60, n_beads=None, rtol=1e-9, v0=None, observers=()):
    """The run :func:`run_point` measures, watched by ``observers``: its parameters checked,
    the scene built, run by DOP853 until the transmitted pulse is :data:`PAST` beads on and a
    reflected pulse has passed the probe bead ``at - PROBE_BACK``, or, if either never shows
    (``PulseReaches`` compares with the fastest bead), for a bounded time. The parameters are
    :func:`run_point`'s; returns the run (``keep`` the default: dense output kept)."""
    for name, value in (("n", n), ("n_imp", n_imp)):
        if not value > 2:
            raise ValueError(f"{name} must be > 2 (a solitary wave needs n > 2); got {value}")
    s = contacts(s)
    n_beads = at + PAST + 20 if n_beads is None else int(n_beads)
    if not PROBE_BACK < at < n_beads - PAST - s:
        raise ValueError(f"at must leave room for the probe and the transmitted pulse; got "
                         f"at={at}, n_beads={n_beads}")
    conv = sim.DISSERTATION_SI if v0 is None else sim.DISSERTATION_SI.with_striker(v0)
    chain, state = conv.scene("impurity", n=float(n), n_imp=float(n_imp), at=int(at), s=s,
                              n_beads=n_beads)
    t_bound = BOUND * max(conv.transit(n), conv.transit(n_imp)) * n_beads
    stop = PulsesMeasured(at + s + PAST, at - PROBE_BACK, REFLECTED * conv.striker_velocity)
    return sim.simulate(chain, state, t_bound, method="DOP853", rtol=rtol, observers=observers,
                        stop=stop, raise_on_failure=False)


#: The passage run stops when the pulse is this many beads before the far end.
PASSAGE_MARGIN = 8


def passage_run(*, n, n_imp, s, at=60, n_beads=120) -> sim.Run:
    """The struck chain with ``s`` impurity contacts while its pulse passes them, dense output.

    The chain of exponent ``n`` whose contacts ``at .. at+s-1`` have exponent ``n_imp`` (the
    scene of :func:`run_point`, SI convention, 0.11 m/s striker), run by DOP853 (rtol 1e-9)
    until the transmitted pulse reaches bead ``n_beads - PASSAGE_MARGIN``: the incoming pulse
    at the probe bead ``at - PROBE_BACK``, the impurity beads' motion and, where the
    impurity reflects early enough, the reflected pulse are all on its dense output. The
    parameters are those of :func:`run_point` (``n_beads`` the chain's length); returns the
    run (times in s, velocities in m/s), its dense output kept.
    """
    for name, value in (("n", n), ("n_imp", n_imp)):
        if not value > 2:
            raise ValueError(f"{name} must be > 2 (a solitary wave needs n > 2); got {value}")
    if not PROBE_BACK < at < n_beads - PASSAGE_MARGIN - s:
        raise ValueError(f"at must leave room for the probe and the transmitted pulse; got "
                         f"at={at}, n_beads={n_beads}")
    chain, state = sim.DISSERTATION_SI.scene("impurity", n=n, n_imp=n_imp, at=at, s=s,
                                             n_beads=n_beads)
    return sim.simulate(chain, state, method="DOP853", rtol=1e-9,
                        stop=sim.PulseReaches(n_beads - PASSAGE_MARGIN))

class PulsesMeasured(sim.StopRule):
    """Fires once the transmitted pulse has reached bead ``far`` and a reflected pulse has
    passed bead ``probe``: its backward speed rose above ``floor`` (m/s) and has fallen back
    to half its largest. A slow impurity reflects late, after the transmitted pulse is gone.
    """

    description = "transmitted and reflected pulses measured"

    def __init__(self, far, probe, floor):
        self.reaches = sim.PulseReaches(far)
        self.probe, self.floor = int(probe), float(floor)

    def prepare(self, chain):
        self.reaches.prepare(chain)
        self.reached, self.lowest = False, 0.0

    def check(self, step):
        self.reached = self.reached or self.reaches.check(step) is not None
        v = float(step.velocities(step.t, beads=[self.probe])[0])
        self.lowest = min(self.lowest, v)
        passed = self.lowest < -self.floor and v > 0.5 * self.lowest
        return step.t if self.reached and passed else None


def transmitted_train(chain, conv, *, n, at, s, rtol=1e-9) -> dict:
    """The reflected energy and the transmitted train of an impurity (module docstring).

    The struck ``chain`` (exponent ``n``, impurity beads ``at .. at + s``, struck in ``conv``)
    is run by DOP853 at ``rtol`` and kept whole every bead transit of ``n`` until the train's
    front is ``TRAIN_DISTANCE`` beads past bead ``at + s`` and a reflected pulse has passed
    bead ``at // 4`` (:class:`PulsesMeasured`), or for :data:`BOUND` transits of the chain at
    the slower exponent's pace. The pulses are those of the
    interface study (:func:`studies.interface.snapshot_pulses`), read by its helpers: the
    incoming and reflected pulses with the impurity's first bead as the interface
    (:func:`~studies.interface.incoming_and_reflected`), the train with its last bead as the
    interface (:func:`~studies.interface.train_moment`).

    Returns
    -------
    dict
        :data:`TRAIN_COLUMNS` (``E_in`` in J, ``t_trans`` in s), ``energy_error`` and
        ``status`` of the run.
    """
    transit = conv.transit(n)
    state = conv.striker(chain)
    reach = sim.simulate(chain, state, method="DOP853", rtol=rtol, keep="none",
                         stop=sim.PulseReaches(at, fraction=interface.REACH_FRACTION),
                         raise_on_failure=False)
    slowest = max(conv.transit(exponent) for exponent in np.unique(chain.exponents))
    t_bound = BOUND * slowest * chain.n_beads
    times = transit * np.arange(1, int(t_bound / transit) + 1)
    probe = sim.Probe(times=times)
    beyond = at + s
    far = min(beyond + interface.TRAIN_DISTANCE, chain.n_beads - 1)
    stop = PulsesMeasured(far, at // 4, REFLECTED * conv.striker_velocity)
    run = sim.simulate(chain, state, t_bound, method="DOP853", rtol=rtol, keep="none",
                       observers=[probe], stop=stop, raise_on_failure=False)
    kept = [t for t in times if t in probe.snapshots]
    pulses = {t: interface.snapshot_pulses(chain, probe.snapshots[t]) for t in kept}
    (_, incoming), (_, reflected) = interface.incoming_and_reflected(pulses, at, reach.t_end)
    e_in = incoming["energy"] if incoming is not None else math.nan
    e_refl = reflected["energy"] if reflected is not None else 0.0
    t_trans, train = interface.train_moment(pulses, beyond, reach.t_end)
    end_reached = interface.reached_end(chain, probe.snapshots, t_trans, e_in)
    shares = [p["energy"] / e_in for p in train]
    status = reach.status.value if reach.status.value != "success" else run.status.value
    return {"E_in": e_in, "E_refl_frac": e_refl / e_in,
            "E_trans_frac": sum(shares) if train else math.nan,
            "n_trans": sum(share >= interface.TRAIN_SHARE for share in shares) if train
            else math.nan,
            "t_trans": float(t_trans), "end_reached": end_reached,
            "energy_error": max(float(abs(reach.energy_error_max)),
                                float(abs(run.energy_error_max))),
            "status": status}


# ------------------------------------------------------------------------ the search
def n_imp_of(n: float, dn: float) -> float:
    """The impurity exponent at ``dn`` (rounded: stable cache keys)."""
    return round(float(n) + float(dn), 6)


def _points(n, s, dn):
    return [{"n": n, "n_imp": n_imp_of(n, dn), "s": s}]


def is_train(table: pd.DataFrame) -> pd.Series:
    """Whether each row is a train point (``train=True``: its ``E_refl_frac`` measured; NaN,
    or no such column, on the others). They repeat two points of the grid on a longer chain,
    so the grid's readers leave them out."""
    if "E_refl_frac" not in table:
        return pd.Series(False, index=table.index)
    return pd.Series(np.isfinite(table["E_refl_frac"].astype(float)), index=table.index)


def _measured(table: pd.DataFrame) -> pd.DataFrame:
    """The successful rows of the grid (not the train points, :func:`is_train`) with a finite
    ``v_ratio``, with every column of :data:`COLUMNS` (:func:`studies.claims.successful`)."""
    ok = successful(table, COLUMNS)
    return ok[np.isfinite(ok["v_ratio"].astype(float)) & ~is_train(ok)]


def collective_of(rows: pd.DataFrame) -> tuple[float, float]:
    """The searched quantity at one dn: ``v_ratio / two_body`` (NaN for a failed point)."""
    ok = _measured(rows)
    if len(ok) != 1:
        return math.nan, math.nan
    return float(ok["v_ratio"].iloc[0] / ok["two_body"].iloc[0]), 0.0


def scans(*, quick=False) -> list[Scan]:
    """One collectivity search along dn <= 0 per (n, s) (quick: n = 4, s = 1 and 2), its coarse
    points reaching the far impurities :data:`FAR_N_IMP`."""
    exponents, sizes, dns = (QUICK_N, QUICK_S, QUICK_DN) if quick else (GRID_N, GRID_S, GRID_DN)
    out = []
    for n in exponents:
        far = [round(n_imp - n, 6) for n_imp in FAR_N_IMP]
        coarse = sorted({dn for dn in (*dns, *far) if dn <= 0 and n + dn > N_IMP_MIN})
        for s in sizes:
            out.append(Scan(fixed={"n": n, "s": s}, axis="dn", coarse=coarse,
                            goal=Crossing(COLLECTIVE, RESOLUTION),
                            points=functools.partial(_points, n, s), value=collective_of))
    return out


def positive_points(*, quick=False) -> list[dict]:
    """The grid's dn > 0 points, which run with the coarse scan."""
    if quick:
        return [dict(p) for p in QUICK_POSITIVE]
    return [{"n": n, "n_imp": n_imp_of(n, dn), "s": s} for n in GRID_N for dn in GRID_DN
            for s in GRID_S if dn > 0]


def train_points() -> list[dict]:
    """The dissertation's examples of both signs (:data:`DESCRIBED`), their transmitted train
    measured (``train=True``; they repeat two points of the grid on a longer chain)."""
    return [{**p, "train": True} for p in DESCRIBED]


def extra_points(*, quick=False) -> list[dict]:
    """The points the search runs beside its scans: the dn > 0 points and, on the full
    grid, the train points."""
    return positive_points(quick=quick) + ([] if quick else train_points())


def default_grid(*, quick=False) -> list[dict]:
    """The coarse points of :func:`scans` and the extra points (:func:`extra_points`): every
    (n, dn, s) of the grid with ``n_imp > 2.05`` (the search adds its refined points to
    them) and, on the full grid, the train points."""
    return coarse_points(scans(quick=quick)) + extra_points(quick=quick)


# ------------------------------------------------------------------------ the readers
def collectivity(table: pd.DataFrame, *, level=COLLECTIVE) -> pd.DataFrame:
    """Per (n, s): from which dn (< 0) the s + 1 impurity beads move as one.

    The criterion is ``v_ratio / two_body >= level`` (the reflection within 1 - level of a
    bead hitting s + 1 beads at once). From the most negative dn measured upwards, the
    collective stretch ends at the first dn where the ratio falls below ``level``: the
    threshold ``dn_c`` lies between that point and the one before (the bracket), linearly
    interpolated between them.

    Returns
    -------
    pandas.DataFrame
        Per (n, s): ``dn_c``, ``dn_low``, ``dn_high`` (the bracket), ``dn_err`` (half of it),
        ``n_imp_c``; ``state`` ("threshold"; "everywhere": collective at every dn <= 0
        measured, ``dn_low`` the largest of them and ``dn_c``, ``dn_high`` NaN; "not
        reached": not collective at the most negative dn, ``dn_high`` that dn and the rest
        NaN); ``dn_most_negative``, ``ratio_most_negative`` (``v_ratio / two_body`` there),
        ``m_cluster_most_negative`` (the detected cluster's mass there, in bead masses) and
        ``two_body``.
    """
    columns = ["n", "s", "dn_c", "dn_low", "dn_high", "dn_err", "n_imp_c", "state",
               "dn_most_negative", "ratio_most_negative", "m_cluster_most_negative", "two_body"]
    rows = []
    ok = _measured(table)
    ok = ok[ok["dn"] <= 0] if not ok.empty else ok
    for (n, s), group in ok.groupby(["n", "s"]):
        group = group.sort_values("dn").drop_duplicates("dn")
        dn = group["dn"].to_numpy(float)
        q = (group["v_ratio"] / group["two_body"]).to_numpy(float)
        first = group.iloc[0]
        row = {"n": float(n), "s": int(s), "dn_most_negative": dn[0], "ratio_most_negative": q[0],
               "m_cluster_most_negative": float(first.get("m_cluster", math.nan)),
               "two_body": float(first["two_body"]), "dn_c": math.nan, "dn_low": math.nan,
               "dn_high": math.nan, "dn_err": math.nan}
        below = np.flatnonzero(q < level)
        if below.size and below[0] == 0:
            row.update(state="not reached", dn_high=dn[0])
        elif not below.size:
            row.update(state="everywhere", dn_low=dn[-1])
        else:
            k = int(below[0])
            at = dn[k - 1] + (q[k - 1] - level) / (q[k - 1] - q[k]) * (dn[k] - dn[k - 1])
            row.update(state="threshold", dn_c=at, dn_low=dn[k - 1], dn_high=dn[k],
                       dn_err=0.5 * (dn[k] - dn[k - 1]))
        row["n_imp_c"] = row["n"] + row["dn_c"]
        rows.append(row)
    return pd.DataFrame(rows, columns=columns)


def plateaus(table: pd.DataFrame) -> pd.DataFrame:
    """Per (n, s): where the ratio over s/(s + 2) stops changing as dn falls (C6.5).

    Returns
    -------
    pandas.DataFrame
        Per (n, s): ``dn_far`` and ``dn_next``, the two most negative dn measured; ``q_far``
        and ``q_next``, ``v_ratio / two_body`` there; ``slope``, the change per unit of dn
        between them (positive while the ratio still rises as dn falls); ``converged``,
        ``|slope| <=`` :data:`PLATEAU_SLOPE`; ``two_body``.
    """
    columns = ["n", "s", "dn_far", "dn_next", "q_far", "q_next", "slope", "converged",
               "two_body"]
    ok = _measured(table)
    rows = []
    for (n, s), group in (ok[ok["dn"] < 0].groupby(["n", "s"]) if not ok.empty else ()):
        q = _ratios(ok, n, s)
        if len(q) < 2:
            continue
        slope = float((q.iloc[0] - q.iloc[1]) / (q.index[1] - q.index[0]))
        rows.append({"n": float(n), "s": int(s), "dn_far": float(q.index[0]),
                     "dn_next": float(q.index[1]), "q_far": float(q.iloc[0]),
                     "q_next": float(q.iloc[1]), "slope": slope,
                     "converged": abs(slope) <= PLATEAU_SLOPE,
                     "two_body": float(group["two_body"].iloc[0])})
    return pd.DataFrame(rows, columns=columns)


def claims(table: pd.DataFrame) -> pd.DataFrame:
    """C6.5, C6.10 and C6.11 (:mod:`studies.claims`). C6.5: both signs of dn reflect; for
    large negative dn the s + 1 impurity beads move as one and ``|v_out/v_in|`` approaches
    s/(s + 2), falling short of it for small n. C6.10: :func:`train_claim`. C6.11:
    the impurity beads synchronise as dn falls.

    Rows: both signs reflect (the weaker sign's largest ratio above :data:`UNSEEN`); per s,
    the largest n's plateau over s/(s + 2) (:func:`plateaus`; within
    :data:`TWO_BODY_TOLERANCE` of 1); per s, the smallest n whose series has converged
    against the largest n's plateau (short by more than :data:`SHORTFALL`: plateaus are
    compared, never a plateau with a curve still rising); per (n, s), the collectivity
    threshold (:func:`collectivity`). An (n, s) without the successful points a row needs
    makes that row "not measured".
    """
    ok = _measured(table)
    trains = successful(table, COLUMNS)
    if ok.empty:
        why = "no successful impurity point in the table"
        return claims_frame([*(not_measured("C6.5", q, why) for q in (
            "largest |v_out/v_in| of the weaker sign of dn", "|v_out/v_in| / (s/(s+2)) at the "
            "most negative dn", "collectivity threshold dn")), *_synchrony_claims(ok),
            train_claim(trains)])
    rows = [_both_signs(ok)]
    found = collectivity(table)
    flat = plateaus(table)
    largest = max(found["n"], default=math.nan)
    for s in sorted(found["s"].unique()):
        here = flat[flat["s"] == s].set_index("n")
        rows.append(_two_body_claim(here, largest, s))
        rows.append(_shortfall_claim(here, largest, s))
    for r in found.itertuples():
        rows.append(_collectivity_claim(r, largest))
    rows.extend(_synchrony_claims(ok))
    rows.append(train_claim(trains))
    return claims_frame(rows)


#: How C6.10 is measured.
TRAIN_DEFINITION = (
    "per sign of dn, the dissertation's example (n = 3.0, s = 1, n_imp = 3.5 and 2.5, its "
    "Fig. 6.8): E_refl_frac, the reflected pulse's energy (kinetic and contact) over the "
    "incoming pulse's, each the most energetic pulse near bead at // 2 at its own moment; "
    f"n_trans, the right-moving pulses beyond the impurity carrying >= "
    f"{interface.TRAIN_SHARE:.0%} of E_in when the leading one's front is "
    f"{interface.TRAIN_DISTANCE} beads past the impurity, used only if the chain's last "
    f"{interface.END_BEADS} beads had received no energy by then; both signs must have "
    f"E_refl_frac > {REFLECTED_SHARE:g} and n_trans >= 2")


def _described(ok: pd.DataFrame, case: dict) -> pd.DataFrame:
    """The successful train rows of one of :data:`DESCRIBED`."""
    return ok[np.isclose(ok["n"].astype(float), case["n"])
              & np.isclose(ok["n_imp"].astype(float), case["n_imp"]) & (ok["s"] == case["s"])
              & np.isfinite(ok["E_refl_frac"].astype(float))]


def train_claim(ok: pd.DataFrame) -> dict:
    """C6.10: both of the dissertation's examples (:data:`DESCRIBED`, one per sign of dn)
    reflect (``E_refl_frac >`` :data:`REFLECTED_SHARE`) and transmit a multipulse train
    (``n_trans >= 2``), measured inside the chain (``end_reached`` False).

    Parameters
    ----------
    ok : pandas.DataFrame
        The successful rows of the study's table (:func:`studies.claims.successful`); the
        train points (``train=True``: finite ``E_refl_frac``) of n = 3, s = 1 at n_imp = 3.5
        and 2.5 are read.

    Returns
    -------
    dict
        One claims row (:func:`studies.claims.claim_row`, the keys of
        :data:`studies.claims.COLUMNS`): ``value`` the fewer transmitted pulses of the two
        examples (a count; no interval, one run per sign), ``verdict`` "reproduced" when both
        reflect and transmit a train, "refuted" when one does not, and "not measured" when an
        example is missing or its train reached the chain's end.
    """
    quantity = "fewest transmitted pulses (n_trans) of the two signs of dn"
    found, missing = {}, []
    for case in DESCRIBED:
        label = f"n_imp = {case['n_imp']:g} (dn = {case['n_imp'] - case['n']:+g})"
        rows = _described(ok, case)
        if rows.empty:
            missing.append(label)
        else:
            found[label] = rows.iloc[0]
    if missing:
        return not_measured("C6.10", quantity, f"no train point (train=True) at n = 3, s = 1, "
                            f"{' and '.join(missing)}", definition=TRAIN_DEFINITION)
    inside = interface.transmitted(pd.DataFrame(list(found.values()), index=list(found)))
    if not inside.all():
        return not_measured("C6.10", quantity, "energy had reached the chain's end before the "
                            f"train's moment (end_reached) at {', '.join(inside.index[~inside])}",
                            definition=TRAIN_DEFINITION)
    parts = "; ".join(f"{label}: E_refl_frac {r['E_refl_frac']:.3g}, {r['n_trans']:g} pulses "
                      f"carrying {r['E_trans_frac']:.3g} of E_in" for label, r in found.items())
    failing = [label for label, r in found.items()
               if not (r["E_refl_frac"] > REFLECTED_SHARE and r["n_trans"] >= 2)]
    fewest = min(float(r["n_trans"]) for r in found.values())
    why = (f"no reflection or no multipulse train at {', '.join(failing)}" if failing
           else "both signs reflect and transmit a multipulse train")
    return claim_row("C6.10", quantity, fewest, math.nan, math.nan,
                     f">= 2 for each sign, each with E_refl_frac > {REFLECTED_SHARE:g}",
                     "refuted" if failing else "reproduced",
                     f"{why}; {parts}; no interval: one run per sign", definition=TRAIN_DEFINITION)


#: How the synchrony is read (C6.11).
SYNCHRONY_DEFINITION = ("asynchrony: the largest spread of the s + 1 impurity beads' velocities "
                        "at a step end while they move forward, over their largest mean speed; "
                        "its trend along dn < 0: Kendall's rank correlation with dn (an exact "
                        "test for few points)")
#: Velocities within this share of each other are indistinguishable on a plot (C6.11's
#: "synchronised"), and beyond this share plainly asymmetric.
SYNCHRONISED, ASYMMETRIC = 0.01, 0.1


def _synchrony_claims(ok) -> list[dict]:
    """C6.11: per (n, s), the impurity beads' asynchrony falls as dn falls; for the
    dissertation's example (n = 4, s = 1) asymmetric at dn = -0.25, synchronised at -1.5."""
    rows = []
    measured = ok[(ok["dn"] < 0) & np.isfinite(ok["asynchrony"].astype(float))] \
        if "asynchrony" in ok else ok.iloc[:0]
    for (n, s), group in measured.groupby(["n", "s"]):
        group = group.sort_values("dn").drop_duplicates("dn")
        quantity = f"rank correlation of the asynchrony with dn < 0 (n = {n:g}, s = {s})"
        if len(group) < 3:
            rows.append(not_measured("C6.11", quantity, f"{len(group)} dn < 0 measured; a trend "
                                     "needs 3", definition=SYNCHRONY_DEFINITION))
            continue
        test = scipy.stats.kendalltau(group["dn"], group["asynchrony"])
        ends = (f"{group['asynchrony'].iloc[0]:.3g} at dn = {group['dn'].iloc[0]:+.2f}, "
                f"{group['asynchrony'].iloc[-1]:.3g} at {group['dn'].iloc[-1]:+.2f}")
        verdict = ("reproduced" if test.statistic > 0 and test.pvalue < 0.05 else
                   "refuted" if test.statistic < 0 and test.pvalue < 0.05 else "not measured")
        rows.append(claim_row("C6.11", quantity, float(test.statistic), math.nan, math.nan,
                              "> 0 (more synchronous as dn falls)", verdict,
                              f"{ends}; p = {test.pvalue:.2g} over {len(group)} dn",
                              definition=SYNCHRONY_DEFINITION))
        if (n, s) == CLAIMED_CASE:
            rows.append(_example_synchrony(group))
    if not rows:
        rows.append(not_measured("C6.11", "asynchrony of the impurity beads against dn",
                                 "no dn < 0 point with its asynchrony in the table",
                                 definition=SYNCHRONY_DEFINITION))
    return rows


def _example_synchrony(group) -> dict:
    """The dissertation's example (its Fig. 6.9): n = 4, s = 1 at dn = -0.25 and -1.5."""
    quantity = "asynchrony at dn = -1.5 and -0.25 (n = 4, s = 1)"
    at = {dn: group.loc[np.isclose(group["dn"], dn), "asynchrony"] for dn in CLAIMED_RANGE}
    if any(v.empty for v in at.values()):
        return not_measured("C6.11", quantity, "dn = -1.5 or -0.25 not measured",
                            definition=SYNCHRONY_DEFINITION)
    tight, loose = float(at[CLAIMED_RANGE[0]].iloc[0]), float(at[CLAIMED_RANGE[1]].iloc[0])
    held = tight < SYNCHRONISED and loose > ASYMMETRIC
    return claim_row("C6.11", quantity, tight, math.nan, math.nan,
                     f"< {SYNCHRONISED:g} at -1.5 (indistinguishable), > {ASYMMETRIC:g} at -0.25",
                     "reproduced" if held else "differs",
                     f"{tight:.3g} at dn = -1.5, {loose:.3g} at dn = -0.25",
                     definition=SYNCHRONY_DEFINITION)


#: How a plateau is read (the definition of the rows that compare them, C6.5).
PLATEAU_DEFINITION = (f"|v_out/v_in| over s/(s + 2) at the most negative dn measured (the "
                      f"stiffest impurity, n_imp down to {min(FAR_N_IMP):g}), a plateau when it "
                      f"changes by at most {PLATEAU_SLOPE:g} per unit dn from the next dn")


def _plateau_text(top) -> str:
    return (f"{top['q_far']:.4f} at dn = {top['dn_far']:+.2f}, {top['q_next']:.4f} at "
            f"{top['dn_next']:+.2f} ({'converged' if top['converged'] else 'still changing'}, "
            f"{top['slope']:.3g} per unit dn)")


def _two_body_claim(here: pd.DataFrame, n: float, s: int) -> dict:
    """The plateau of exponent ``n`` over s/(s + 2) (``here``: the :func:`plateaus` rows of
    ``s``, indexed by n)."""
    quantity = f"plateau of |v_out/v_in| / (s/(s+2)) (n = {n:g}, s = {s})"
    if n not in here.index:
        return not_measured("C6.5", quantity, f"fewer than two dn < 0 points of n = {n:g}, s = {s}",
                            definition=PLATEAU_DEFINITION)
    top = here.loc[n]
    if not top["converged"]:
        return not_measured("C6.5", quantity, "no plateau: " + _plateau_text(top),
                            definition=PLATEAU_DEFINITION)
    q = top["q_far"]
    return claim_row(
        "C6.5", quantity, q, math.nan, math.nan, f"1 within {TWO_BODY_TOLERANCE:.0%}",
        "reproduced" if abs(q - 1) <= TWO_BODY_TOLERANCE else "differs",
        f"{_plateau_text(top)}; s/(s+2) = {top['two_body']:.4f}", definition=PLATEAU_DEFINITION)


def _shortfall_claim(here: pd.DataFrame, large: float, s: int) -> dict:
    """The smallest converged n's plateau against the largest n's (``here``: the
    :func:`plateaus` rows of ``s``, indexed by n): a plateau against a curve still rising
    would compare unlike things, so both must have converged."""
    smaller = sorted(n for n in here.index if n < large)
    if large not in here.index or not smaller:
        return not_measured("C6.5", f"plateau of the smallest n against n = {large:g} (s = {s})",
                            "fewer than two exponents with two dn < 0 points",
                            definition=PLATEAU_DEFINITION)
    listing = "; ".join(f"n = {n:g}: {_plateau_text(here.loc[n])}" for n in (*smaller, large))
    converged = [n for n in smaller if here.loc[n, "converged"]]
    b = here.loc[large]
    if not converged or not b["converged"]:
        return not_measured("C6.5", f"plateau of the smallest n against n = {large:g} (s = {s})",
                            f"no smaller n and n = {large:g} both converged: {listing}",
                            definition=PLATEAU_DEFINITION)
    small = converged[0]
    a = here.loc[small]
    left_out = [n for n in smaller if n not in converged]
    note = listing + (f"; n = {', '.join(f'{n:g}' for n in left_out)} still changing at the "
                      "cap, not compared" if left_out else "")
    return claim_row(
        "C6.5", f"plateau of n = {small:g} against n = {large:g} (s = {s})", a["q_far"], math.nan,
        math.nan, f"below n = {large:g}'s {b['q_far']:.3f}",
        "reproduced" if a["q_far"] < b["q_far"] - SHORTFALL else "refuted", note,
        definition=PLATEAU_DEFINITION)


def _ratios(ok: pd.DataFrame, n: float, s: int) -> pd.Series:
    """``v_ratio / two_body`` of exponent ``n`` with ``s`` contacts per dn < 0 (dn rounded to
    6 decimals, so that two exponents' equal dn match), in order of dn."""
    rows = ok[(ok["n"] == n) & (ok["s"] == s) & (ok["dn"] < 0)]
    q = pd.Series((rows["v_ratio"] / rows["two_body"]).to_numpy(float),
                  index=rows["dn"].astype(float).round(6).to_numpy())
    return q[~q.index.duplicated()].sort_index()


def _both_signs(ok: pd.DataFrame) -> dict:
    quantity = "largest |v_out/v_in| of the weaker sign of dn"
    best = {sign: ok.loc[np.sign(ok["dn"]) == sign, "v_ratio"].max() for sign in (1, -1)}
    missing = [label for sign, label in ((1, "dn > 0"), (-1, "dn < 0")) if not np.isfinite(best[sign])]
    if missing:
        return not_measured("C6.5", quantity, f"no {' or '.join(missing)} point in the table",
                            definition=BOTH_SIGNS_DEFINITION)
    weaker = min(best.values())
    return claim_row("C6.5", quantity, weaker, math.nan, math.nan, f"> {UNSEEN:g} (a reflected pulse)",
                     "reproduced" if weaker > UNSEEN else "refuted",
                     f"largest |v_out/v_in|: {best[1]:.4f} at dn > 0, {best[-1]:.4f} at dn < 0",
                     definition=BOTH_SIGNS_DEFINITION)


#: How the collectivity threshold and the reflection of both signs are measured (C6.5).
COLLECTIVITY_DEFINITION = (
    f"v_ratio = |v_out/v_in|: the incoming peak velocity at bead at - {PROBE_BACK} and the "
    f"most negative velocity there after it (the reflected pulse passing back), over s/(s + 2), the "
    f"reflection of a bead of mass m off one of (s + 1) m at rest; collective from where it "
    f"reaches {COLLECTIVE:g}, the threshold refined by the search to {RESOLUTION:g} in dn")
BOTH_SIGNS_DEFINITION = (
    f"|v_out/v_in| as for the collectivity threshold; the largest over every point of each sign "
    f"of dn; a reflected pulse is seen above {UNSEEN:g}")


def _collectivity_claim(r, largest: float) -> dict:
    """The collectivity threshold of one (n, s) (a :func:`collectivity` row); ``largest`` is
    the largest n of the table."""
    quantity = (f"dn from which v_ratio / (s/(s+2)) >= {COLLECTIVE:g}: the s + 1 beads move as one "
                f"(n = {r.n:g}, s = {r.s})")
    example = (r.n, r.s) == CLAIMED_CASE
    expected = (f"between {CLAIMED_RANGE[0]:g} and {CLAIMED_RANGE[1]:g}" if example
                else "collective for large negative dn")
    cluster = (f"; the detected cluster at dn = {r.dn_most_negative:+.2f}: "
               f"{r.m_cluster_most_negative:.3g} bead masses (s + 1 = {r.s + 1})")
    if r.state == "not reached":
        note = (f"not collective even at dn = {r.dn_most_negative:+.2f} (ratio "
                f"{r.ratio_most_negative:.3f})" + cluster)
        if r.n < largest:
            # a smaller n's scan stops early, and the claim itself has small n fall short
            return claim_row("C6.5", quantity, math.nan, math.nan, r.dn_high, expected,
                             "not measured", f"the range is capped at n_imp > {N_IMP_MIN:g}: {note}",
                             definition=COLLECTIVITY_DEFINITION)
        return claim_row("C6.5", quantity, math.nan, math.nan, r.dn_high, expected, "refuted", note,
                         definition=COLLECTIVITY_DEFINITION)
    if r.state == "everywhere":
        return claim_row("C6.5", quantity, math.nan, r.dn_low, math.nan, expected, "not measured",
                         f"collective at every dn <= 0 measured, up to {r.dn_low:+.3f}: no dn "
                         f"short of it scanned" + cluster, definition=COLLECTIVITY_DEFINITION)
    inside = CLAIMED_RANGE[0] <= r.dn_low and r.dn_high <= CLAIMED_RANGE[1]
    return claim_row("C6.5", quantity, r.dn_c, r.dn_low, r.dn_high, expected,
                     "reproduced" if inside or not example else "differs",
                     f"collective for dn <= {r.dn_low:+.3f}, not at {r.dn_high:+.3f} (n_imp = "
                     f"{r.n_imp_c:.3f}); ratio {r.ratio_most_negative:.3f} at the most negative dn"
                     + cluster, definition=COLLECTIVITY_DEFINITION)


def summarize(table: pd.DataFrame) -> str:
    """``|v_out / v_in|`` against s / (s + 2), per n and s, at the most negative dn, and the
    collectivity thresholds."""
    lines = []
    ok = _measured(table)
    for (n, s), rows in ok.groupby(["n", "s"]):
        low = rows.loc[rows["dn"].idxmin()]
        lines.append(f"n = {n:g}, s = {s}: at dn = {low['dn']:+.2f}, |v_out/v_in| = "
                     f"{low['v_ratio']:.4f} against s/(s+2) = {low['two_body']:.4f}; "
                     f"m_eff = {low['m_eff']:.3f} m, cluster {low['m_cluster']:.3g} m, "
                     f"(s+1) = {s + 1}")
    for case in DESCRIBED:
        rows = _described(ok, case)
        for r, inside in zip(rows.itertuples(), interface.transmitted(rows), strict=True):
            lines.append(f"n = {r.n:g}, n_imp = {r.n_imp:g}, s = {r.s} (train): reflected "
                         f"{r.E_refl_frac:.3g} of E_in; {r.n_trans:g} transmitted pulses above "
                         f"{interface.TRAIN_SHARE:.0%} of it, all together {r.E_trans_frac:.3g}"
                         + ("" if inside else " (energy reached the chain's end: not used)"))
    if "stage" in table:
        lines.append(f"{int((table['stage'] == 'refined').sum())} refined points around the "
                     f"collectivity thresholds")
    for r in collectivity(table).itertuples():
        head = f"n = {r.n:g}, s = {r.s}: v_ratio/(s/(s+2)) >= {COLLECTIVE:g}"
        if r.state == "threshold":
            lines.append(f"{head} for dn <= {r.dn_c:+.3f} (between {r.dn_low:+.3f} and "
                         f"{r.dn_high:+.3f})")
        elif r.state == "everywhere":
            lines.append(f"{head} at every dn <= 0 measured (up to {r.dn_low:+.3f})")
        else:
            lines.append(f"{head} nowhere: {r.ratio_most_negative:.3f} at dn = "
                         f"{r.dn_most_negative:+.2f}")
    return "\n".join(lines + unsucceeded(table, ok))


#: The study's contract (:class:`studies.study.Study`).
STUDY = Study("impurity", run_point, COLUMNS, CONVENTION, default_grid, summarize, claims,
              scans=scans, extra=extra_points, quick_rounds=QUICK_ROUNDS)
#: The study's table: one row per point (:meth:`studies.study.Study.run`).
run = STUDY.run
