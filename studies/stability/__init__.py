"""Stability study: where each integrator fails, and whether it says so.

What it maps
------------
Every method of :data:`sim.METHODS` runs over a range of settings on a set of hard cases, and
each run (one *cell*) is sorted into one of three outcomes:

- ``ok``: the run finished with a relative energy error (worst over the run) within the bound
  (default :data:`ENERGY_BOUND` = 1e-4);
- ``inaccurate``: it finished, but its energy error exceeds the bound;
- ``failed``: the state became non-finite, a step failed, the step budget ran out
  (:data:`MAX_STEPS` accepted steps), or :func:`sim.simulate` raised.

The settings are the tolerance of the adaptive schemes (``rtol`` from 1e-2 to 1e-10; ``atol``
is the engine's default ``rtol / 1000`` in scaled units) and the step of the fixed-step ones,
``dt = f t_c`` with ``f`` from 0.01 to 3, where ``t_c`` is the case's contact time scale (below).

The cases are short chains in dimensionless units (``m = a = 1`` on the striker's side, bead 0
struck at unit speed, every other bead at rest and touching), integrated to
``t_end = 2.5 N`` time units (a Hertz pulse moves about 1.3 beads per unit time, so this is about
three traversals of the chain; the faster media of the precompressed chain and n = 1.5 see more):

- ``hertz``: n = 2.5, the control case;
- ``n2.05``: n close to 2, whose waves are very long (a wavelength of about 38 beads);
- ``n1.5``: n < 2, a force whose stiffness is infinite at first contact;
- ``n5``: a stiff exponent with narrow waves;
- ``precomp``: n = 2.5 precompressed by an end force ``F0 = 100`` (static overlaps of about
  11.7, so the striker launches nearly linear sound waves);
- ``mass1/8``, ``mass8``, ``mass1000``: n = 2.5 with beads ``N/2 + 1 ..`` lighter by 8,
  heavier by 8, or 1000 times heavier (a wall), :meth:`sim.Chain.mass_interface`.

The contact time scale ``t_c`` is the duration of a two-body collision at the striker speed,
``t_c = (2 delta_m / v) sqrt(pi) Gamma(1 + 1/n) / Gamma(1/2 + 1/n)`` with
``delta_m = (mu v**2 / (2 a))**(1/n)`` and ``mu`` the reduced mass of the lightest pair of
touching beads (two light beads in ``mass1/8``); for the precompressed chain it is the
half-period ``pi sqrt(mu / k)`` of two beads on the linearised contact,
``k = n (n - 1) a Delta**(n - 2)``, which there sets the step a fixed-step scheme can take.

Every cell also records ``velocity_error``, ``max_i |v_i(t_end) - v_ref,i| / v0`` against a
tight reference of the same case (DOP853, rtol 1e-12), which the outcome does not use: it tells
how wrong an ``ok`` run's final state still is, and lets a wrong answer that conserves energy
stand out. The energy error the outcome uses is the larger of the engine's figure
(``Run.energy_error_max``) and this study's own evaluation of the final state's energy.

How to read the map
-------------------
``stability_map.png`` has one row per method and setting (adaptive schemes from the loosest
``rtol`` down, then the fixed-step schemes from the finest step up) and one column per case;
green is ok, amber inaccurate, red failed. Each cell is labelled with its energy error (ok and
inaccurate) or with what failed. Reading down a column shows the setting at which a method
becomes trustworthy on that case; reading across a row shows which cases break a setting that
works on the control. The printed table is the same map in text (``ok`` / ``inacc`` / ``FAIL``).

The study's guarantee is that a run is never silently wrong: every failed cell was reported
by the run's status (a failed :class:`sim.Status`, whose message names a remedy) or by an
exception, every inaccurate one by ``Status.INACCURATE``, and only ``Status.SUCCESS`` runs are
ok. The ``consistent`` column checks that per cell, and the report lists any cell where the
status and the evidence disagree.

``--quick`` runs shorter chains (N = 16) on three settings per method, in about half a minute.
The default map (N = 30, five tolerances and six steps) takes about two minutes on a small
machine, most of it in Radau and BDF at tight tolerances. Wall times are measured per run and
vary from machine to machine; steps are exact counts.
"""

from studies.stability.cases import (
    CASES,
    CONVENTION,
    DESCRIPTIONS,
    N_BEADS,
    PRECOMPRESSION_FORCE,
    QUICK_N_BEADS,
    T_PER_BEAD,
    V0,
    Case,
    build_case,
    contact_time,
    energy,
)
from studies.stability.measure import (
    COLUMNS,
    DT_OVER_TC,
    ENERGY_BOUND,
    EXCEPTION,
    MAX_STEPS,
    OUTCOMES,
    QUICK_DT_OVER_TC,
    QUICK_RTOLS,
    REFERENCE,
    RTOLS,
    classify,
    consistent,
    default_grid,
    reference,
    run,
    run_point,
)
from studies.stability.report import (
    SHORT,
    format_cases,
    format_findings,
    format_map,
    inconsistent,
    outcome_matrix,
    setting_label,
)

__all__ = [
    "CASES",
    "COLOURS",
    "COLUMNS",
    "CONVENTION",
    "DESCRIPTIONS",
    "DT_OVER_TC",
    "ENERGY_BOUND",
    "EXCEPTION",
    "MAX_STEPS",
    "N_BEADS",
    "OUTCOMES",
    "PRECOMPRESSION_FORCE",
    "QUICK_DT_OVER_TC",
    "QUICK_N_BEADS",
    "QUICK_RTOLS",
    "REFERENCE",
    "RTOLS",
    "SHORT",
    "T_PER_BEAD",
    "V0",
    "Case",
    "build_case",
    "cell_text",
    "classify",
    "consistent",
    "contact_time",
    "default_grid",
    "energy",
    "format_cases",
    "format_findings",
    "format_map",
    "inconsistent",
    "outcome_matrix",
    "reference",
    "run",
    "run_point",
    "setting_label",
]
