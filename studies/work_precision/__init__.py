"""Work-precision study: how fast each integrator reaches a given accuracy on standard scenes.

What it measures
----------------
Three scenes in the dissertation's SI convention (:data:`sim.DISSERTATION_SI`: steel beads,
the steel Hertz prefactor on every contact, a 0.11 m/s striker at bead 0):

- ``hertz``: a monodisperse Hertz chain (n = 2.5), N = 1000, watched until the pulse reaches
  bead N - 10;
- ``interface``: the exponent interface 3.0 -> 2.5 at bead 50, N = 150, until the pulse reaches
  bead 134 (the set-up of ``sim.scene("interface-down")``);
- ``disorder``: exponents ``n_i = 2.5 + 0.04 r_i`` (``r_i`` uniform in [-1, 1], seed 1) behind
  20 monodisperse beads, N = 1000, until the pulse reaches bead N - 10.

Each scene has a tight reference (DOP853 at rtol 1e-12; its own energy error is printed with
the table) and a baseline: the dissertation's own solver as it was written
(:mod:`studies.dissertation_solver`: ``scipy.integrate.ode`` with VODE at its defaults, the
Adams method without a Jacobian, rtol 1e-10, a vectorised NumPy right-hand side, the output
sampled by ``integrate(t + dt)`` at :data:`BASELINE_SAMPLES` times), run on its own, outside
the engine. VODE through the engine (BDF with a banded Jacobian, one internal step per call)
is one more method row. Every method of
:data:`sim.METHODS` runs over a range of tolerances (adaptive schemes, ``rtol``; ``atol`` is
the engine's default ``rtol / 1000`` in scaled units) or steps (fixed-step schemes,
``dt = tau / per_bead`` with ``tau = t_ref / stop_bead`` the pulse's mean transit time per
bead in the reference run, so that ``per_bead`` means the same at any N), each also with
``contact_substeps`` (:data:`REFINED_PER_BEAD`: a step in which a contact opens or closes fast
is retaken in that many sub-steps around it, :func:`sim.simulate`) and Blanes-Moan also paced
(:data:`PACED_PER_BEAD`, ``pace=True``: ``dt`` at the first collision, each medium then at its
own time scale). Each run gives one row of a tidy table (:data:`COLUMNS`):

- ``wall_time``: seconds spent in :func:`sim.simulate` (the median of ``repeats`` runs), and the
  work: accepted ``steps`` and force evaluations ``fev`` (``Run.stats.n_fev``);
- ``energy_error``: the largest relative deviation of the total energy over the run
  (``Run.energy_error_max``), the accuracy figure every run carries;
- ``arrival_error``: ``|t_a - t_a,ref| / t_a,ref``, where ``t_a`` is when the stop bead's speed
  first reaches the level ``ARRIVAL_FRACTION V`` in the run and ``t_a,ref`` when it does in the
  reference, ``V`` being the chain's peak speed at ``t_ref``, when the reference's pulse reaches
  the stop bead by the rule of :class:`sim.PulseReaches` (that bead reaches ``V / 2``). The
  level is a quarter of ``V``, not the stop rule's half, so that it is crossed on the rising
  front: a disordered chain's pulse has spread, by bead 990, into a plateau at about ``V / 2``
  (``V`` is then the struck end's rebound), which a run with a slightly weaker pulse never
  reaches at all;
- ``velocity_error``: ``max_i |v_i(t_ref) - v_ref,i| / v0`` over the leading pulse (the
  :data:`LEAD` beads behind the stop bead and every bead ahead of it), each bead's velocity
  at the reference's arrival time against the reference, in units of the striker speed
  ``v0``; ``trail_velocity_error``, the same over the beads behind them. Only the first is
  held to the baseline's: behind a disordered chain's pulse the beads form a granular gas of
  small clusters colliding, which is chaotic. Measured on the 400-bead disordered chain
  against DOP853 at rtol 1e-12, DOP853 at rtol 1e-9, 1e-10 and 1e-11 differs there by 9, 11
  and 8% of ``v0``, not converging, while over the leading pulse its error falls from 6.5e-8
  to 2.3e-9: the trail of a run is one sample of that gas, not an approximation of the
  reference's;
- ``speedup``: the baseline's wall time over this run's, both measured in the same process.

The baseline is measured the way it is used: its energy error at its samples, its end
velocities at the sample ``t_ref`` (on its grid), its arrival on the cubic Hermite interpolant
of the stop bead's sampled velocity and acceleration, against the reference's read from the
same grid the same way (:func:`sampled_crossing`), so that the interpolation between samples,
common to both, cancels. A run's speedup counts only when its energy, arrival and
leading-pulse velocity errors are each no worse than the baseline's
(:func:`best_against_baseline`); the speedup at the baseline's energy error alone is printed
beside it, labelled as such.

How errors are measured
-----------------------
Every run integrates the scene to the same fixed time, ``(1 + MARGIN) t_ref``, with a
:class:`sim.Probe` that samples the stop bead at every step end (``t_a`` is located on the
cubic Hermite interpolant of its velocity and acceleration) and keeps the whole chain at
``t_ref``, where a fixed-step scheme lands a step. A probe declares what it needs, so a
fixed-step run never leaves its compiled loop, as in any real use. One run thus gives both
errors, and each measures one thing. Comparing the final states of runs
cut by the stop rule instead would compare every run at its own arrival time: the velocity
difference would then mix the solution's error with the arrival error (a pulse a fraction
``e`` late is compared ``e t_ref`` before its reference position, which near the steep front
is a velocity error of order ``e t_ref / (pulse width in time)``, amplified with N). The margin
lets a run whose pulse is slightly late still report its arrival; a run that has not seen the
arrival by ``(1 + MARGIN) t_ref`` reports NaN. All runs, the baseline included, pay the same
margin, so speedups are unaffected. The reference has an error of its own (its energy error
is printed with each table): errors that come within about ten times that level measure the
reference as much as the run.

How to read the charts
----------------------
One PNG per scene, ``work_precision_<scene>.png``, with three log-log panels: energy error,
arrival-time error and end-velocity error (vertical) against wall time (horizontal), one
line with markers per method (solid for the adaptive schemes, dashed for the fixed-step
ones, dash-dotted with open markers for those refined at contacts), ordered by tolerance or
step. Down and to the left is better: at a given wall time the
lowest line is the most accurate method; at a given error the leftmost is the fastest. The
baseline is the black star; the dotted line is its error, so any point below the dotted line
and left of the star is both faster and more accurate than the baseline.

``--quick`` runs one to three points per method on shorter chains (N = 200, 150 and 60), to
check the whole pipeline in under a minute; its numbers are indicative only. The full study,
with N = 1000 for the Hertz and disordered chains, takes hours on a small machine, most of it
on the disordered chain, whose closing contacts make every scheme take many short steps.

Wall times vary from run to run and from machine to machine (and with other processes on
the machine): read speedups as rough ratios, ``steps`` and ``fev`` as exact work counts.
"""

from studies.work_precision.measure import (
    ARRIVAL_FRACTION,
    BASELINE,
    BASELINE_SAMPLES,
    CHECK,
    COLUMNS,
    ENERGY_TOL,
    ERRORS,
    LEAD,
    MARGIN,
    MAX_STEPS,
    PACED_PER_BEAD,
    PER_BEAD,
    QUICK_PACED_PER_BEAD,
    QUICK_PER_BEAD,
    QUICK_REFINED_PER_BEAD,
    QUICK_RTOLS,
    REFERENCE,
    REFINED_PER_BEAD,
    REFINED_SUBSTEPS,
    RESOLVED,
    RTOLS,
    Context,
    default_grid,
    run,
    run_point,
    sample_times,
    sampled_crossing,
    scene_context,
)
from studies.work_precision.report import (
    BASELINE_LABEL,
    TARGET_SPEEDUP,
    best_against_baseline,
    format_scene,
    ordered_rows,
    series,
    setting,
)
from studies.work_precision.scenes import (
    CONVENTION,
    DESCRIPTIONS,
    N_BEADS,
    QUICK_N_BEADS,
    SCENES,
    Setup,
    build_scene,
)

__all__ = [
    "ARRIVAL_FRACTION",
    "BASELINE",
    "BASELINE_LABEL",
    "BASELINE_SAMPLES",
    "CHECK",
    "COLUMNS",
    "CONVENTION",
    "DESCRIPTIONS",
    "ENERGY_TOL",
    "ERRORS",
    "LEAD",
    "MARGIN",
    "MAX_STEPS",
    "N_BEADS",
    "PACED_PER_BEAD",
    "PER_BEAD",
    "QUICK_N_BEADS",
    "QUICK_PACED_PER_BEAD",
    "QUICK_PER_BEAD",
    "QUICK_REFINED_PER_BEAD",
    "QUICK_RTOLS",
    "REFERENCE",
    "REFINED_PER_BEAD",
    "REFINED_SUBSTEPS",
    "RESOLVED",
    "RTOLS",
    "SCENES",
    "TARGET_SPEEDUP",
    "Context",
    "Setup",
    "best_against_baseline",
    "build_scene",
    "default_grid",
    "format_scene",
    "ordered_rows",
    "run",
    "run_point",
    "sample_times",
    "sampled_crossing",
    "scene_context",
    "series",
    "setting",
]
