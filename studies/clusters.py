"""Quasi-particle statistics (docs/model.md §7.3-7.4): the sizes and lifetimes of the clusters
an exponent interface or an impurity makes.

Each point is one scene in the dissertation's SI convention (steel beads, the steel Hertz
prefactor on every contact, a 0.11 m/s striker at bead 0), watched by the collective-cluster
detector (:class:`quasiparticle.CollectiveClusters`, default settings: beads in contact moving
as one body, within 10% of their mean velocity, for at least their two-body contact time,
docs/model.md §5). A quasi-particle is such a cluster's life; contact clusters
(:class:`quasiparticle.ContactClusters`) are not counted: the solitary wave itself is one.

- ``kind="interface"``: exponent ``n_in`` (n1) up to bead ``at``, ``n_out`` (n2) from there
  on (the scenes "interface-up" and "interface-down" of :mod:`sim.scenes` for n2 = 3.5, 2.5),
  run as :func:`studies.interface.scene_run_with_events` runs them (DOP853 at
  :data:`studies.interface.SCENE_RTOL`, until the leading pulse is in the last tenth of the
  chain), bounded in time;
- ``kind="impurity"``: ``s`` contacts of exponent ``n_out`` (n_imp) from bead ``at`` in a
  chain of ``n_in`` (n), run as :func:`studies.impurity.run_point` runs it (DOP853 at 1e-9,
  until the transmitted and the reflected pulse are measured, bounded in time), so its
  heaviest life holding an impurity bead is that study's ``m_cluster``.

Only the lives the defect makes count: those born within :data:`NEAR` beads of it (the range
held at birth overlaps ``[lo - NEAR, hi + NEAR]``, where ``lo .. hi`` is the interface bead
``at`` or the impurity beads ``at .. at+s``). Per life:

- its size: the number of beads of the range it held longest (``n_beads`` of
  :data:`quasiparticle.clusters.CLUSTER_COLUMNS`, the range whose mass is the impurity study's
  ``m_cluster``); a collective cluster holds at least 2 beads by construction, so the size
  bins start at 2: ``size_2`` .. ``size_7`` count the lives of that many beads, ``size_8plus``
  those of 8 or more;
- its lifetime, from birth to death (or to the run's end for a life still alive then:
  ``n_alive`` counts those, whose lifetime is a lower bound), in bead transit times of the
  incident medium (``transit``: :meth:`sim.Convention.transit` of ``n_in``, seconds per bead).
  The bins are logarithmic, edges :data:`LIFE_EDGES` = 0.1, 0.3, 1, 3, 10, 30 transit times:
  ``life_lt_0p1`` (below 0.1), ``life_0p1_0p3`` .. ``life_10_30`` (from the lower edge, below
  the upper), ``life_ge_30``.

Each histogram's counts sum to ``n_lives``; ``median_size`` (beads), ``max_size`` (beads) and
``median_life`` (transit times) are NaN without lives. The study answers no claim of
:data:`studies.claims.CLAIMS`; its figure is ``qp_statistics``.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pandas as pd

import sim
from quasiparticle.clusters import CollectiveClusters
from sim.scenes import near_end
from studies import impurity, interface
from studies.claims import claims_frame
from studies.study import Study

KINDS = ("interface", "impurity")
#: A life counts when born within this many beads of the defect (module docstring).
NEAR = 10
#: The run ends at the scene's stop rule or after this many transits of the whole chain at
#: the slower medium's pace (a 3.0 -> 2.2 interface never meets its stop rule).
BOUND = impurity.BOUND
#: Size bins (beads held longest): one per size from 2 to 7, then 8 and more.
SIZES = tuple(range(2, 8))
SIZE_COLUMNS = (*(f"size_{k}" for k in SIZES), "size_8plus")
#: Lifetime bin edges, in bead transit times of the incident medium, and the bins' columns.
LIFE_EDGES = (0.1, 0.3, 1.0, 3.0, 10.0, 30.0)
LIFE_COLUMNS = ("life_lt_0p1", "life_0p1_0p3", "life_0p3_1", "life_1_3", "life_3_10",
                "life_10_30", "life_ge_30")
#: The incident medium of every scene (the interfaces' n1, the impurities' n).
INTERFACE_N1 = 3.0
IMPURITY_N = 4.0
#: The scenes: interfaces 3.0 -> n2, impurities n_imp with s contacts in n = 4.0.
INTERFACE_N2 = (2.2, 2.5, 3.5, 4.0)
IMPURITY_N_IMP = (2.5, 3.0, 3.5, 4.5)
IMPURITY_S = (1, 2, 3)
#: The quick grid keeps 2.2, the interface that makes the most lives (some 30, in 1.4 s).
QUICK_INTERFACE_N2 = (2.2, 2.5, 3.5)
QUICK_IMPURITY_N_IMP = (2.5, 3.5)
QUICK_IMPURITY_S = (1,)
#: Where each kind's defect sits (first bead of the second medium, first impurity bead) and
#: its chain's length by default: the scenes of :mod:`sim.scenes` and of the impurity study.
DEFAULT_AT = {"interface": 50, "impurity": 60}
COLUMNS = ("kind", "n_in", "n_out", "step", "s", "at", "n_beads", "convention", "transit",
           "duration", "n_lives", "n_alive", *SIZE_COLUMNS, *LIFE_COLUMNS, "median_size",
           "max_size", "median_life", "energy_error", "status", "wall_time")
#: The unit convention of every row (docs/model.md §2); lifetimes are in transit times.
CONVENTION = sim.DISSERTATION_SI.name


def run_point(*, kind, n_in, n_out, s=None, at=None, n_beads=None) -> dict:
    """One scene's quasi-particles: the size and lifetime histograms of the collective
    cluster lives born near its defect; one row.

    Parameters
    ----------
    kind : {"interface", "impurity"}
        The defect.
    n_in, n_out : float
        The incident medium's exponent (n1, or the impurity chain's n) and the defect's (n2,
        or n_imp); both > 2.
    s : int, optional
        Impurity contacts (>= 1; only, and required, for an impurity).
    at : int, optional
        First bead of the second medium, or first impurity bead (default
        :data:`DEFAULT_AT`).
    n_beads : int, optional
        Chain length (default 150 for an interface, ``at + 60`` for an impurity, as the
        scenes of :mod:`sim.scenes` and :func:`studies.impurity.run_point`).

    Returns
    -------
    dict
        Keys :data:`COLUMNS`: ``step = n_out - n_in`` (Δn or δn), ``s`` NaN for an interface,
        ``transit`` in s per bead, ``duration`` the run's length in transit times, the
        histograms (module docstring), ``energy_error`` the run's largest relative energy
        error, ``status`` the run's.
    """
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}; got {kind!r}")
    for name, value in (("n_in", n_in), ("n_out", n_out)):
        if not value > 2:
            raise ValueError(f"{name} must be > 2 (a solitary wave needs n > 2); got {value}")
    conv = sim.DISSERTATION_SI
    at = DEFAULT_AT[kind] if at is None else int(at)
    started = time.perf_counter()
    detector = CollectiveClusters()
    if kind == "interface":
        if s is not None:
            raise ValueError(f"s counts impurity contacts; an interface has none (got s={s!r})")
        n_beads = 150 if n_beads is None else int(n_beads)
        stop = near_end(n_beads)   # the stop rule of the scenes of sim.scenes
        if not 0 < at < stop.bead:
            raise ValueError(f"at must lie before the stop bead; got at={at}, n_beads={n_beads}")
        chain, state = conv.scene("interface", n1=float(n_in), n2=float(n_out), at=at,
                                  n_beads=n_beads)
        t_bound = BOUND * max(conv.transit(n_in), conv.transit(n_out)) * n_beads
        run = sim.simulate(chain, state, t_bound, method="DOP853", rtol=interface.SCENE_RTOL,
                           stop=stop, observers=[detector], keep="none", raise_on_failure=False)
        defect = (at, at)
    else:   # the impurity study's own run (studies.impurity.measured_run)
        run = impurity.measured_run(n=n_in, n_imp=n_out, s=s, at=at, n_beads=n_beads,
                                    observers=[detector])
        s, n_beads = int(s), run.chain.n_beads
        defect = (at, at + s)
    transit = conv.transit(n_in)
    lives = near_lives(detector.clusters, *defect)
    return {"kind": kind, "n_in": float(n_in), "n_out": float(n_out),
            "step": float(n_out) - float(n_in), "s": math.nan if s is None else s, "at": at,
            "n_beads": n_beads, "convention": conv.name, "transit": transit,
            "duration": run.t_end / transit, **statistics(lives, run.t_end, transit),
            "energy_error": float(abs(run.energy_error_max)), "status": run.status.value,
            "wall_time": time.perf_counter() - started}


def near_lives(clusters: pd.DataFrame, lo: int, hi: int) -> pd.DataFrame:
    """The cluster lives born within :data:`NEAR` beads of the defect's beads, ``lo`` to ``hi``.

    Parameters
    ----------
    clusters : pandas.DataFrame
        Cluster lives (:data:`quasiparticle.clusters.CLUSTER_COLUMNS`).
    lo, hi : int
        The defect's first and last bead.
    """
    near = (clusters["birth_first"] <= hi + NEAR) & (clusters["birth_last"] >= lo - NEAR)
    return clusters[near]


def statistics(lives: pd.DataFrame, t_end: float, transit: float) -> dict:
    """The histograms and medians of ``lives`` (module docstring).

    Parameters
    ----------
    lives : pandas.DataFrame
        Cluster lives (:data:`quasiparticle.clusters.CLUSTER_COLUMNS`, times in s).
    t_end : float
        The run's end (s): the death of a life still alive then.
    transit : float
        The lifetimes' unit (s per bead).

    Returns
    -------
    dict
        ``n_lives``, ``n_alive``, :data:`SIZE_COLUMNS`, :data:`LIFE_COLUMNS`,
        ``median_size``, ``max_size`` (beads) and ``median_life`` (transit times).
    """
    size = lives["n_beads"].to_numpy(int)
    death = lives["t_death"].to_numpy(float)
    life = (np.where(np.isnan(death), t_end, death) - lives["t_birth"].to_numpy(float)) / transit
    size_counts = np.histogram(size, bins=[*SIZES, 8, np.inf])[0]
    life_counts = np.histogram(life, bins=[0.0, *LIFE_EDGES, np.inf])[0]
    empty = not len(lives)
    return {"n_lives": len(lives), "n_alive": int(np.isnan(death).sum()),
            **dict(zip(SIZE_COLUMNS, size_counts.tolist(), strict=True)),
            **dict(zip(LIFE_COLUMNS, life_counts.tolist(), strict=True)),
            "median_size": math.nan if empty else float(np.median(size)),
            "max_size": math.nan if empty else float(size.max()),
            "median_life": math.nan if empty else float(np.median(life))}


def default_grid(*, quick=False) -> list[dict]:
    """The interfaces 3.0 -> n2 and the impurities n_imp (s contacts) in n = 4.0; quick: n2 in
    {2.2, 2.5, 3.5}, n_imp in {2.5, 3.5} with s = 1."""
    n2s, n_imps, sizes = ((QUICK_INTERFACE_N2, QUICK_IMPURITY_N_IMP, QUICK_IMPURITY_S) if quick
                          else (INTERFACE_N2, IMPURITY_N_IMP, IMPURITY_S))
    return ([{"kind": "interface", "n_in": INTERFACE_N1, "n_out": n2} for n2 in n2s]
            + [{"kind": "impurity", "n_in": IMPURITY_N, "n_out": n_imp, "s": s}
               for s in sizes for n_imp in n_imps])


def summarize(table: pd.DataFrame) -> str:
    """One line per scene: its lives near the defect, their median size and lifetime."""
    lines = []
    for r in table.itertuples():
        scene = (f"interface {r.n_in:g} -> {r.n_out:g}" if r.kind == "interface"
                 else f"impurity n = {r.n_in:g}, n_imp = {r.n_out:g}, s = {r.s:g}")
        if r.status != "success":
            lines.append(f"{scene}: {r.status}")
        elif not r.n_lives:
            lines.append(f"{scene}: no collective cluster born within {NEAR} beads")
        else:
            lines.append(f"{scene}: {r.n_lives:g} lives ({r.n_alive:g} alive at the end), median "
                         f"{r.median_size:g} beads (largest {r.max_size:g}), median lifetime "
                         f"{r.median_life:.3g} transit times")
    return "\n".join(lines)


def claims(table: pd.DataFrame) -> pd.DataFrame:
    """No claim of :data:`studies.claims.CLAIMS` rests on these statistics: an empty table."""
    return claims_frame([])


#: The study's contract (:class:`studies.study.Study`).
STUDY = Study("clusters", run_point, COLUMNS, CONVENTION, default_grid, summarize, claims)
#: The study's table: one row per point (:meth:`studies.study.Study.run`).
run = STUDY.run
