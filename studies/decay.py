"""What the decay studies share: the leading pulse's energy along a chain, and its fit.

A run keeps the whole chain at ``SNAPSHOTS`` times (a :class:`sim.Probe`) until its pulse
reaches bead ``N - MARGIN``; at each the leading pulse is found
(:func:`quasiparticle.waves.leading_pulse`), and ``E(x) = E0 exp(-gamma x)`` is fitted to
its energy against its position over the beads ``[START, N - MARGIN]``
(:func:`quasiparticle.waves.energy_decay`).
"""

from __future__ import annotations

import numpy as np

import sim
from quasiparticle.waves import energy_decay, leading_pulse

SNAPSHOTS = 160
#: Run length, given a transit time per bead, in units of that transit over the chain.
TRANSITS = 1.3
START = 30
MARGIN = 20


def measure_decay(chain, state, *, rtol=1e-8, per_bead=None, transit=None) -> dict:
    """Run the chain and fit the leading pulse's energy decay.

    DOP853 at ``rtol`` runs the snapshots, or with ``per_bead`` the windowed Blanes-Moan
    scheme at that many steps per bead transit, which is far faster on long chains whose
    exponents share one time scale. The run lasts until the pulse reaches bead ``N -
    MARGIN`` (a DOP853 pilot finds when), or, given ``transit`` (s per bead, e.g. of the
    uniform chain), ``TRANSITS`` times that over the chain: a pulse that decays slows down
    and may never get there.

    Returns
    -------
    dict
        ``gamma``, ``gamma_err`` (per bead), ``E0``, ``points``, ``E_first``, ``E_last`` (J,
        the leading pulse's energy at the first and last fitted positions), ``energy_error``,
        ``status``.
    """
    n = chain.n_beads
    stop = n - MARGIN
    if transit is None:
        t_end = sim.simulate(chain, state, method="DOP853", rtol=rtol, keep="none",
                             stop=sim.PulseReaches(stop)).t_end
        transit = t_end / stop
    else:
        t_end = TRANSITS * transit * stop
    times = np.linspace(0.0, t_end, SNAPSHOTS + 1)[1:]
    probe = sim.Probe(times=times)
    options = ({"method": "DOP853", "rtol": rtol} if per_bead is None else
               {"method": "blanes_moan", "dt": transit / per_bead})
    run = sim.simulate(chain, state, t_end, keep="none", observers=[probe],
                       energy_tol=1e-4, raise_on_failure=False, **options)
    found = [leading_pulse(chain, probe.snapshots[t]) for t in times if t in probe.snapshots]
    found = [p for p in found if p is not None and START <= p["position"] <= stop]
    x = np.array([p["position"] for p in found])
    e = np.array([p["energy"] for p in found])
    fit = energy_decay(x, e) if len(found) >= 3 else {"gamma": np.nan, "gamma_err": np.nan,
                                                       "E0": np.nan, "points": len(found)}
    return {**fit, "E_first": float(e[0]) if len(e) else np.nan,
            "E_last": float(e[-1]) if len(e) else np.nan,
            "energy_error": float(abs(run.energy_error_max)), "status": run.status.value}


def local_minima(x, y, y_err, *, significance=0.0, draws=400, seed=0) -> list[dict]:
    """Local minima of ``y(x)`` on a grid: the vertex of the parabola through each minimum
    and its neighbours, with the spread of that vertex when ``y`` is redrawn within its
    errors (``draws`` normal redraws). A minimum counts only if both neighbours lie above it
    by more than ``significance`` times their combined error (so noise on a flat stretch
    makes none).

    Returns
    -------
    list of dict
        ``x_min``, ``x_err``, ``y_min``, one per interior grid minimum.
    """
    x, y, y_err = (np.asarray(a, dtype=float) for a in (x, y, y_err))
    order = np.argsort(x)
    x, y, y_err = x[order], y[order], np.nan_to_num(y_err[order])
    rng = np.random.default_rng(seed)
    out = []
    for k in range(1, len(x) - 1):
        margin = [significance * np.hypot(y_err[k], y_err[j]) for j in (k - 1, k + 1)]
        if not (y[k - 1] - y[k] > margin[0] and y[k + 1] - y[k] > margin[1]):
            continue
        xs = x[k - 1:k + 2]

        def vertex(ys, xs=xs):
            a, b, c = np.polyfit(xs, ys, 2)
            return (-b / (2 * a), c - b * b / (4 * a)) if a > 0 else (xs[1], ys[1])

        x_min, y_min = vertex(y[k - 1:k + 2])
        redrawn = [vertex(y[k - 1:k + 2] + y_err[k - 1:k + 2] * rng.standard_normal(3))[0]
                   for _ in range(draws)]
        out.append({"x_min": float(x_min), "x_err": float(np.std(redrawn)),
                    "y_min": float(y_min)})
    return out
