"""``method="auto"`` (:class:`sim.Auto`): the scheme and step that meet an energy tolerance.

The policy, measured by the work-precision study (:mod:`studies.work_precision`): the
compiled Blanes-Moan scheme with the active window, refined at contacts, is the fastest where
a fixed step can meet the target; its step is found by trial runs, and DOP853 runs instead
where no trial meets it (:func:`simulate_auto`).
"""

from __future__ import annotations

import dataclasses
import time
import warnings

import numpy as np

from sim.run import AccuracyWarning, BudgetWarning, Run, Status, StepSizeWarning
from sim.units import as_scales

#: ``method="auto"``: the first step tried (scaled units, where a pulse crosses a bead in a few
#: time units), the trial runs before falling back to DOP853, and that fallback's rtol.
AUTO_FIRST_DT = 0.1
AUTO_TRIALS = 4
AUTO_FALLBACK_RTOL = 1e-2
#: ``method="auto"``: sub-steps of a step in which a contact opens or closes fast. The energy
#: error of a fixed step comes from those steps (the work-precision study: at the same error,
#: refined Blanes-Moan runs take larger steps and less time on every standard scene).
AUTO_SUBSTEPS = 4


def simulate_auto(simulate, chain, state, t_end, *, observers, stop, keep, max_steps, energy_tol,
                  raise_on_failure, scales, window) -> Run:
    """``method="auto"``: the fastest scheme meeting ``energy_tol`` on this scene, run by
    ``simulate`` (:func:`sim.simulate`, which hands its auto runs here).

    The compiled Blanes-Moan scheme with the active window, refined at contacts
    (``contact_substeps = AUTO_SUBSTEPS``), is the fastest where a fixed step can meet the
    target (the work-precision study, :mod:`studies.work_precision`). Its step is found by
    trial runs without observers: start at ``AUTO_FIRST_DT`` scaled time units and, while the
    energy error exceeds the target, shrink the step by the error ratio to the power 1/2 (the
    order the energy error shows on scenes where contacts open, the lowest measured) with a
    safety factor. If no trial meets it, DOP853 at ``rtol = energy_tol *
    AUTO_FALLBACK_RTOL`` runs instead. The trials' wall time is counted in the run's.
    """
    energy_tol = 1e-6 if energy_tol is None else energy_tol
    scales = as_scales(scales, chain, state)
    common = {"stop": stop, "max_steps": max_steps, "energy_tol": energy_tol, "scales": scales}
    started = time.perf_counter()
    dt = AUTO_FIRST_DT * scales.time
    trial = None
    with warnings.catch_warnings():
        # the trials are the search for a step: their warnings are not the user's run's
        for quiet in (AccuracyWarning, StepSizeWarning, BudgetWarning):
            warnings.simplefilter("ignore", quiet)
        for trials in range(1, AUTO_TRIALS + 1):  # noqa: B007 (quoted in picked)
            trial = simulate(chain, state, t_end, method="blanes_moan", dt=dt, keep="none",
                             raise_on_failure=False, window=window,
                             contact_substeps=AUTO_SUBSTEPS, **common)
            error = abs(trial.energy_error_max)
            if trial.status is Status.SUCCESS:
                break
            factor = (energy_tol / error) ** 0.5 if np.isfinite(error) and error > 0 else 0.1
            dt *= max(min(0.8 * factor, 0.5), 0.05)
    if trial.status is Status.SUCCESS:
        method, options = "blanes_moan", {"dt": trial.dt, "window": window,
                                          "contact_substeps": AUTO_SUBSTEPS}
        picked = (f"blanes_moan, dt = {trial.dt:.3g} ({trial.dt / scales.time:.3g} scaled), "
                  f"{AUTO_SUBSTEPS} sub-steps where a contact opens or closes fast: "
                  f"energy error {abs(trial.energy_error_max):.1e} <= energy_tol "
                  f"{energy_tol:.0e} after {trials} trial run(s)")
    else:
        rtol = energy_tol * AUTO_FALLBACK_RTOL
        method, options = "DOP853", {"rtol": rtol}
        picked = (f"DOP853, rtol = {rtol:.0e}: no step of blanes_moan met energy_tol "
                  f"{energy_tol:.0e} in {AUTO_TRIALS} trial runs (last: {trial.status.value}, "
                  f"energy error {abs(trial.energy_error_max):.1e})")
    reuse = (method == "blanes_moan" and keep == "none" and not list(observers))
    run = trial if reuse else simulate(chain, state, t_end, method=method, observers=observers,
                                       keep=keep, raise_on_failure=raise_on_failure, **options,
                                       **common)
    run.stats = dataclasses.replace(run.stats, wall_time=time.perf_counter() - started,
                                    picked=picked)
    return run
