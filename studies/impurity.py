"""Impurities (PHYSICS.md §7.4): the reflection of s impurity contacts against the two-body picture.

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
  (:class:`quasiparticle.clusters.CollectiveClusters`) that holds an impurity bead.

For large negative ``dn = n_imp - n`` the impurity beads move as one body and ``v_ratio``
approaches ``two_body`` (PHYSICS.md §7.4).
"""

from __future__ import annotations

import math
import time

import numpy as np
import pandas as pd

import sim
from quasiparticle.clusters import CollectiveClusters
from quasiparticle.mass import effective_mass
from quasiparticle.waves import reflection_ratio
from studies.interface import transit
from studies.sweep import run_sweep

#: Beads before the impurity where the incoming and reflected pulses are measured.
PROBE_BACK = 10
#: The run ends when the transmitted pulse is this many beads past the impurity, or after
#: BOUND transits of the whole chain at the slower exponent's pace.
PAST = 40
BOUND = 3.0
#: Backward speed (over the striker's) above which the probe has seen a reflected pulse.
REFLECTED = 1e-3
#: The full grid: n = 4 (and 3) with dn from -1.5 to 1.5, s = 1, 2, 3.
GRID_N = (3.0, 4.0)
GRID_DN = tuple(np.round(np.arange(-1.5, 1.51, 0.25), 2))
GRID_S = (1, 2, 3)
QUICK = [{"n": 4.0, "n_imp": 2.5, "s": 1}, {"n": 4.0, "n_imp": 2.5, "s": 2},
         {"n": 4.0, "n_imp": 5.0, "s": 1}]
COLUMNS = ("n", "n_imp", "dn", "s", "at", "n_beads", "convention", "v_in", "v_out", "v_ratio",
           "two_body", "m_eff", "m_cluster", "energy_error", "status", "wall_time")
#: The unit convention of every row (PHYSICS.md §2).
CONVENTION = sim.DISSERTATION_SI.name


def run_point(*, n, n_imp, s, at=60, n_beads=None, rtol=1e-9, v0=None) -> dict:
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
        Chain length (default ``at + PAST + 20``).
    rtol : float
        DOP853 tolerance.
    v0 : float, optional
        Striker speed, m/s (default the convention's 0.11 m/s).
    """
    for name, value in (("n", n), ("n_imp", n_imp)):
        if not value > 2:
            raise ValueError(f"{name} must be > 2 (a solitary wave needs n > 2); got {value}")
    if isinstance(s, bool) or int(s) != s or s < 1:
        raise ValueError(f"s must be a positive integer number of contacts; got {s!r}")
    s = int(s)
    n_beads = at + PAST + 20 if n_beads is None else int(n_beads)
    if not PROBE_BACK < at < n_beads - PAST - s:
        raise ValueError(f"at must leave room for the probe and the transmitted pulse; got "
                         f"at={at}, n_beads={n_beads}")
    conv = sim.DISSERTATION_SI if v0 is None else sim.DISSERTATION_SI.with_striker(v0)
    chain, state = conv.scene("impurity", n=float(n), n_imp=float(n_imp), at=int(at), s=s,
                              n_beads=n_beads)
    started = time.perf_counter()
    clusters = CollectiveClusters()
    # until the transmitted pulse is PAST beads on and a reflected pulse has passed the
    # probe, or, if either never shows (PulseReaches compares with the fastest bead), a
    # bounded time
    t_bound = BOUND * max(transit(conv, n), transit(conv, n_imp)) * n_beads
    probe = at - PROBE_BACK
    stop = PulsesMeasured(at + s + PAST, probe, REFLECTED * conv.striker_velocity)
    run = sim.simulate(chain, state, t_bound, method="DOP853", rtol=rtol, observers=[clusters],
                       stop=stop, raise_on_failure=False)
    try:
        r = reflection_ratio(run, probe)
        v_in, v_out = r["v_in"], r["v_out"]
    except ValueError:   # no reflected pulse passed the probe
        v_in, v_out = float(np.max(run.step_velocities([probe])[0])), 0.0
    ratio = v_out / v_in
    found = clusters.clusters
    holding = found[(found["first"] <= at + s) & (found["last"] >= at)] if len(found) else found
    m = float(chain.masses[probe])
    return {"n": float(n), "n_imp": float(n_imp), "dn": float(n_imp) - float(n), "s": s,
            "at": int(at), "n_beads": n_beads, "convention": conv.name, "v_in": v_in,
            "v_out": v_out, "v_ratio": abs(ratio), "two_body": s / (s + 2),
            "m_eff": effective_mass(m, ratio) / m if ratio < 0 else math.nan,
            "m_cluster": float(holding["mass"].max()) / m if len(holding) else math.nan,
            "energy_error": float(abs(run.energy_error_max)), "status": run.status.value,
            "wall_time": time.perf_counter() - started}


class PulsesMeasured(sim.StopRule):
    """Fires once the transmitted pulse has reached bead ``far`` and a reflected pulse has
    passed bead ``probe``: its backward speed rose above ``floor`` (m/s) and has fallen back
    to half its largest. A slow impurity reflects late, after the transmitted pulse is gone.
    """

    reason = "transmitted and reflected pulses measured"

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


def default_grid(*, quick=False) -> list[dict]:
    """:data:`QUICK`, or every (n, dn, s) of the full grid with ``n_imp > 2``."""
    if quick:
        return [dict(p) for p in QUICK]
    return [{"n": n, "n_imp": round(n + dn, 4), "s": s} for n in GRID_N for dn in GRID_DN
            for s in GRID_S if n + dn > 2.05]


def run(grid=None, *, quick=False, executor=None, cache_dir=None, workers=None,
        scheduler=None) -> pd.DataFrame:
    """The impurity study: one row per point (:func:`run_point`), through a sweep."""
    points = default_grid(quick=quick) if grid is None else list(grid)
    return run_sweep("impurity", run_point, points, columns=COLUMNS, executor=executor,
                     cache_dir=cache_dir, workers=workers, scheduler=scheduler)


def summarize(table: pd.DataFrame) -> str:
    """|v_out / v_in| against s / (s + 2), per n and s, at the most negative dn."""
    lines = []
    ok = table[table["status"] == "success"]
    for (n, s), rows in ok.groupby(["n", "s"]):
        low = rows.loc[rows["dn"].idxmin()]
        lines.append(f"n = {n:g}, s = {s}: at dn = {low['dn']:+.2f}, |v_out/v_in| = "
                     f"{low['v_ratio']:.4f} against s/(s+2) = {low['two_body']:.4f}; "
                     f"m_eff = {low['m_eff']:.3f} m, cluster {low['m_cluster']:.3g} m, "
                     f"(s+1) = {s + 1}")
    failed = table[table["status"] != "success"]
    if not failed.empty:
        lines.append(f"{len(failed)} point(s) did not succeed")
    return "\n".join(lines)
