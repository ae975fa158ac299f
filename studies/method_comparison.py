"""Every adaptive method on the steel Hertz chain at one tolerance: the work and the accuracy.

The chain of docs/model.md §2 (the dissertation's SI convention: steel beads, a 0.11 m/s
striker at bead 0), run by each method until the pulse reaches bead ``N - 1 - N // 4``. Each
run gives a row: status, wall time, steps (and rejected steps where the solver exposes them),
force evaluations, Jacobians, the energy error at the end and at its worst, and the arrival
time. ``qp compare`` prints the table; :mod:`studies.work_precision` is the full study of speed
against accuracy.
"""

from __future__ import annotations

import pandas as pd

import sim


def stop_bead(n_beads: int) -> int:
    """The bead whose arrival ends every run of an ``n_beads`` chain."""
    return n_beads - 1 - n_beads // 4


def compare(n_beads: int = 200, rtol: float = 1e-8, methods=tuple(sim.ADAPTIVE_METHODS)
            ) -> pd.DataFrame:
    """One run per method, as a table.

    Parameters
    ----------
    n_beads : int
        Chain length.
    rtol : float
        Relative tolerance of every method.
    methods : sequence of str
        Adaptive methods (:data:`sim.ADAPTIVE_METHODS`).

    Returns
    -------
    pandas.DataFrame
        One row per method: ``method, status, wall_time_s, steps, rejected`` ("n/a" where the
        solver does not expose it), ``force_evals, jacobians, energy_error, energy_error_max``
        and ``arrival_ms``, when the pulse first moves :func:`stop_bead` at half the chain's
        peak speed (ms).
    """
    chain, state = sim.DISSERTATION_SI.scene("uniform", n_beads=n_beads, exponent=2.5)
    stop = sim.PulseReaches(stop_bead(n_beads))
    rows = []
    for method in methods:
        run = sim.simulate(chain, state, method=method, rtol=rtol, stop=stop,
                           raise_on_failure=False)
        rejected = run.stats.n_rejected
        rows.append({"method": method, "status": run.status.value,
                     "wall_time_s": run.stats.wall_time, "steps": run.stats.n_steps,
                     "rejected": "n/a" if rejected is None else rejected,
                     "force_evals": run.stats.n_fev, "jacobians": run.stats.n_jev,
                     "energy_error": run.energy_error, "energy_error_max": run.energy_error_max,
                     "arrival_ms": run.t_end * 1e3})
    return pd.DataFrame(rows)
