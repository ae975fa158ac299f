"""Wave measurements on a run's dense output: velocity peaks and wave speed (PHYSICS.md §5)."""

from __future__ import annotations

import numpy as np
import scipy.optimize

from sim import Run


def peak(run: Run, bead: int, sign: int = 1, after: float = 0.0) -> tuple[float, float]:
    """Time and value of the largest (``sign=-1``: most negative) velocity of ``bead``.

    Only times from ``after`` on are searched. The largest step-end value picks the candidate
    steps; the extremum is then refined on the dense output of the two steps around it, so
    the time is not tied to the step grid.

    Returns
    -------
    (t_peak, v_peak) : tuple of float
        In the run's (caller's) units; ``v_peak`` keeps its sign.
    """
    if sign not in (1, -1):
        raise ValueError(f"sign must be 1 or -1; got {sign}")
    times = run.step_times
    v = sign * run.step_velocities([bead])[0]
    v[times < after] = -np.inf
    j = int(np.argmax(v))
    best_t, best_v = float(times[j]), float(v[j])
    for k in (j, j + 1):  # step k spans [times[k-1], times[k]]
        if not 1 <= k <= run.n_stored_steps:
            continue
        step = run.step(k)
        lo = max(step.t_old, after)
        if lo >= step.t:
            continue
        res = scipy.optimize.minimize_scalar(
            lambda t, step=step: -sign * step.velocities(t, beads=[bead])[0], bounds=(lo, step.t),
            method="bounded", options={"xatol": 1e-12 * max(step.t, 1e-300)})
        if -res.fun > best_v:
            best_t, best_v = float(res.x), float(-res.fun)
    return best_t, sign * best_v


def reflection_ratio(run: Run, bead: int) -> dict:
    """Incoming and reflected peak velocities at ``bead`` and their ratio ``v_out / v_in``.

    ``v_in`` is the largest positive velocity of the bead, ``v_out`` its most negative one
    after that (the reflected pulse passing back). Both in the run's units.
    """
    t_in, v_in = peak(run, bead)
    t_out, v_out = peak(run, bead, sign=-1, after=t_in)
    if v_out >= 0:
        raise ValueError(f"bead {bead} never moves backwards after the incoming peak: no "
                         f"reflected pulse passed it before t_end")
    return {"t_in": t_in, "v_in": v_in, "t_out": t_out, "v_out": v_out, "ratio": v_out / v_in}


def wave_speed(run: Run, first: int, last: int) -> dict:
    """Speed of the velocity peak between beads ``first`` and ``last``.

    Distances come from the chain's bead diameters (``Chain.positions``), so the speed is in
    length units per time unit, or in beads per time unit for a chain without diameters.

    Returns
    -------
    dict
        ``speed``, ``t_first``, ``t_last``, ``distance``, ``v_first``, ``v_last``.
    """
    if not 0 <= first < last < run.chain.n_beads:
        raise ValueError(f"need 0 <= first < last < {run.chain.n_beads}; got first={first}, "
                         f"last={last}")
    t1, v1 = peak(run, first)
    t2, v2 = peak(run, last)
    x = run.chain.positions()
    distance = float(x[last] - x[first])
    if t2 <= t1:
        raise ValueError(f"the peak at bead {last} (t={t2:.6g}) does not follow the one at bead "
                         f"{first} (t={t1:.6g}): run long enough for the pulse to pass both")
    return {"speed": distance / (t2 - t1), "t_first": t1, "t_last": t2, "distance": distance,
            "v_first": v1, "v_last": v2}
