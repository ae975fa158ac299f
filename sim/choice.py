"""How a run is integrated, as a value: an adaptive scheme, a fixed step, or the auto policy.

:func:`sim.simulate` takes one of these as ``method`` (``method=sim.FixedStep("blanes_moan",
dt=1e-6, contact_substeps=4)``), or the shorthand of a scheme's name with keywords
(``method="blanes_moan", dt=1e-6``), which :func:`integrator_choice` turns into the same value.
Each value checks itself when made, and builds its integrator for a run's :class:`Setting` (``build``), so
the rules of one kind of integration live with it:

- :class:`Adaptive`: a scheme of :data:`sim.integrators.ADAPTIVE_METHODS` at tolerances;
- :class:`FixedStep`: a symplectic scheme of :data:`sim.symplectic.FIXED_STEP_METHODS` at a
  step, optionally refined at contacts, windowed and paced;
- :class:`Auto`: the scheme and step that meet an energy tolerance on the scene
  (:mod:`sim.auto`).
"""

from __future__ import annotations

import dataclasses
import numbers

import numpy as np

from sim import guards
from sim._validate import as_float
from sim.integrators import ADAPTIVE_METHODS
from sim.symplectic import FIXED_STEP_METHODS

#: Every scheme by name: the adaptive ones (``rtol``/``atol``) and the fixed-step ones (``dt``).
METHODS = {**ADAPTIVE_METHODS, **FIXED_STEP_METHODS}
WINDOW = ("auto", True, False)
#: Largest adaptive step (scaled time units, where a pulse crosses a bead in a few) of a run
#: that only a stop rule ends.
UNBOUNDED_MAX_STEP = 1e4


@dataclasses.dataclass(frozen=True)
class Setting:
    """What an integrator is built for: the run's chain and units, and its limits.

    Attributes
    ----------
    chain, state : sim.Chain, sim.State
        The caller's chain and initial state.
    scales : sim.Scales
        The internal units.
    system : sim.model.ChainODE
        The scaled equations of motion.
    z0 : ndarray, shape (2N+1,)
        The scaled initial state.
    t_end : float or None
        Stop time (chain's time units); None when only a stop rule ends the run.
    t_bound : float
        Stop time, scaled (inf without ``t_end``).
    keep : str
        "dense" or "none".
    max_steps : int
    memory_limit : float
        Bytes of dense output the run may hold.
    """

    chain: object
    state: object
    scales: object
    system: object
    z0: np.ndarray
    t_end: float | None
    t_bound: float
    keep: str
    max_steps: int
    memory_limit: float


@dataclasses.dataclass(frozen=True)
class Adaptive:
    """An adaptive scheme at tolerances.

    Parameters
    ----------
    method : str
        One of :data:`sim.integrators.ADAPTIVE_METHODS`: "RK45", "DOP853", "LSODA", "Radau",
        "BDF", "VODE".
    rtol : float
        Relative tolerance, at least ``sim.guards.RTOL_MIN`` (2.2e-14) and below 1.
    atol : float, optional
        Absolute tolerance in scaled units, where the striker speed and the wave's overlaps
        are of order one; > 0, default ``rtol / 1000``.
    first_step, max_step : float, optional
        Initial and largest step sizes (chain's time units).
    """

    method: str = "DOP853"
    rtol: float = 1e-9
    atol: float | None = None
    first_step: float | None = None
    max_step: float | None = None

    def __post_init__(self):
        if self.method not in ADAPTIVE_METHODS:
            raise ValueError(f"method must be one of {sorted(ADAPTIVE_METHODS)} (adaptive); got "
                             f"{self.method!r}")
        rtol = _checked_rtol(self.rtol)
        # atol > 0: beads ahead of a pulse sit at exactly zero, where a pure rtol asks the
        # impossible; rtol / 1000 keeps the energy error of a striker run within ~50 rtol
        rtol, atol = guards.check_tolerances(
            rtol, None if self.atol is None else as_float("atol", self.atol, positive=True))
        object.__setattr__(self, "rtol", rtol)
        object.__setattr__(self, "atol", atol)
        for name in ("first_step", "max_step"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, as_float(name, value, positive=True))

    @property
    def name(self) -> str:
        return self.method

    def build(self, setting: Setting):
        """The integrator of this scheme for ``setting``."""
        options = {}
        if self.first_step is not None:
            options["first_step"] = guards.scaled_time("first_step", self.first_step,
                                                       setting.scales)
        if self.max_step is not None:
            options["max_step"] = guards.scaled_time("max_step", self.max_step, setting.scales)
        elif setting.t_end is None:
            # only a stop rule ends this run: once every bead coasts, an adaptive step would
            # grow without bound and overflow; bounded, a rule that never fires ends in
            # Status.MAX_STEPS with its remedy instead of a non-finite state
            options["max_step"] = UNBOUNDED_MAX_STEP
        return ADAPTIVE_METHODS[self.method](setting.system, 0.0, setting.z0, setting.t_bound,
                                             rtol=self.rtol, atol=self.atol, **options)


@dataclasses.dataclass(frozen=True)
class FixedStep:
    """A fixed-step symplectic scheme.

    Parameters
    ----------
    scheme : str
        One of :data:`sim.symplectic.FIXED_STEP_METHODS`: "verlet", "pefrl", "blanes_moan".
    dt : float
        The step (chain's time units). A ``dt`` longer than
        ``1 / sim.guards.STEPS_PER_PERIOD[scheme]`` of the fastest contact's period
        (:func:`sim.guards.contact_periods`) issues a :class:`sim.run.StepSizeWarning`.
    contact_substeps : int
        Where a contact opens or closes in a step at more than ``sim.compiled.HARD_CROSSING``
        of the striker's speed, retake the step in this many sub-steps (1: never), over the
        beads between the nearest force-free beads on either side
        (:func:`sim.compiled.crossing_segments`): the force law is not smooth there, and the
        rest of the chain is not touched by it. On a steel Hertz chain of 200 beads
        (Blanes-Moan, 20 steps per bead transit) 4 sub-steps cut the worst energy error from
        3.7e-6 to 1.1e-7 for 3.5% more force evaluations. In the 1000-bead disordered chain
        of the work-precision study, whose trail opens and closes contacts on 42% of the
        steps, 4 sub-steps at 20 steps per bead transit cost 0.77 s against the plain
        scheme's 0.62 s (1.35 s when the whole window was retaken), for an energy error of
        about 1e-6 against 5e-6.
    window : "auto", True or False
        The event-driven active window (:mod:`sim.window`): integrate only the beads where
        something happens, let the others coast exactly. "auto" (default) uses it wherever it
        applies: a chain without external forces (under which no bead coasts).
    pace : bool
        Let the step follow the stiffest contact being integrated, so that a medium of another
        time scale (the far side of an interface, a softer or stiffer section) is stepped at
        its own pace. ``dt`` is then the step of the scene's first collision, and each step is
        ``dt`` times the shortest period, over the first collision's, among the contacts that
        carry force or are about to (each contact's period at the scene's largest force,
        :func:`sim.guards.contact_periods`), rounded down to a power of 2**(1/4)
        (:func:`sim.window._pace`). The step shrinks at once and grows only once the stiffer
        contact has been gone for ``sim.window.PACE_BLOCK`` steps. Needs exponents of at
        least 2 (below, a contact's stiffness diverges at touch).
    """

    scheme: str
    dt: float
    contact_substeps: int = 1
    window: object = "auto"
    pace: bool = False

    def __post_init__(self):
        if self.scheme not in FIXED_STEP_METHODS:
            raise ValueError(f"scheme must be one of {sorted(FIXED_STEP_METHODS)} (fixed step); "
                             f"got {self.scheme!r}")
        if self.dt is None:
            raise ValueError(f"method {self.scheme!r} has a fixed step: give dt (chain's time "
                             f"units)")
        object.__setattr__(self, "dt", as_float("dt", self.dt, positive=True))
        substeps = self.contact_substeps
        if isinstance(substeps, bool) or not isinstance(substeps, numbers.Integral) \
                or substeps < 1:
            raise ValueError(f"contact_substeps must be an integer >= 1; got {substeps!r}")
        if self.window not in WINDOW:
            raise ValueError(f"window must be 'auto', True or False; got {self.window!r}")
        if self.pace is not True and self.pace is not False:
            raise ValueError(f"pace must be True or False; got {self.pace!r}")

    @property
    def name(self) -> str:
        return self.scheme

    def build(self, setting: Setting):
        """The integrator of this scheme for ``setting``: the step checked against the run's
        budgets and the scene's fastest contact, the window and the pace set."""
        system, scales = setting.system, setting.scales
        if self.window is True and system.has_external:
            raise ValueError("window=True needs a chain without external forces (no bead "
                             "coasts under them); pass window=False or 'auto'")
        window = self.window is True or (self.window == "auto" and not system.has_external)
        guards.scaled_time("dt", self.dt, scales)
        if setting.t_end is not None:
            steps = guards.check_step_count(setting.t_end, self.dt, setting.max_steps)
            if setting.keep == "dense":
                guards.check_dense_memory(setting.chain.n_beads, steps, setting.memory_limit)
        guards.warn_step_size(self.scheme, self.dt, setting.chain, setting.state)
        return FIXED_STEP_METHODS[self.scheme](
            system, 0.0, setting.z0, setting.t_bound, dt=self.dt / scales.time,
            contact_substeps=int(self.contact_substeps), window=window,
            pace=_pace_periods(self.pace, setting.chain, setting.state))


@dataclasses.dataclass(frozen=True)
class Auto:
    """The fastest scheme meeting ``energy_tol`` on the scene, found by trial runs
    (:mod:`sim.auto`); the choice is reported in ``run.stats.picked``.

    Parameters
    ----------
    energy_tol : float, optional
        The largest relative energy error accepted (default 1e-6).
    window : "auto", True or False
        The active window of the trial and final fixed-step runs (:class:`FixedStep`).
    """

    energy_tol: float | None = None
    window: object = "auto"

    def __post_init__(self):
        if self.energy_tol is not None:
            object.__setattr__(self, "energy_tol",
                               as_float("energy_tol", self.energy_tol, positive=True))
        if self.window not in WINDOW:
            raise ValueError(f"window must be 'auto', True or False; got {self.window!r}")


def integrator_choice(method, *, rtol=1e-9, atol=None, first_step=None, max_step=None, dt=None,
                      contact_substeps=1, window="auto", pace=False, energy_tol=None):
    """The value (:class:`Adaptive`, :class:`FixedStep` or :class:`Auto`) of the shorthand
    ``method=NAME`` with :func:`sim.simulate`'s keywords, refusing keywords of another kind of
    integration with a message that says which to give."""
    if method == "auto":
        if dt is not None or contact_substeps != 1 or pace is not False:
            raise ValueError("method='auto' picks the scheme and its step: give energy_tol "
                             "(the accuracy target), not dt, contact_substeps or pace")
        return Auto(energy_tol, window)
    if not isinstance(method, str) or method not in METHODS:
        raise ValueError(f"method must be one of {sorted(METHODS)} or 'auto', or a sim.Adaptive, "
                         f"sim.FixedStep or sim.Auto; got {method!r}")
    _checked_rtol(rtol)
    if window not in WINDOW:
        raise ValueError(f"window must be 'auto', True or False; got {window!r}")
    if method in FIXED_STEP_METHODS:
        if dt is None:
            raise ValueError(f"method {method!r} has a fixed step: give dt (chain's time units)")
        if first_step is not None or max_step is not None:
            raise ValueError(f"first_step and max_step are for adaptive schemes; {method!r} "
                             f"takes dt")
        return FixedStep(method, dt, contact_substeps, window, pace)
    if window is True:
        raise ValueError(f"the active window is for the fixed-step schemes "
                         f"{sorted(FIXED_STEP_METHODS)}; {method!r} integrates the whole "
                         f"chain (pass window='auto' or False)")
    if dt is not None or contact_substeps != 1 or pace is not False:
        raise ValueError(f"dt, contact_substeps and pace are for the fixed-step schemes "
                         f"{sorted(FIXED_STEP_METHODS)}; {method!r} adapts its step to "
                         f"rtol and atol")
    return Adaptive(method, rtol, atol, first_step, max_step)


def _checked_rtol(rtol) -> float:
    rtol = as_float("rtol", rtol, positive=True)
    if rtol >= 1:
        raise ValueError(f"rtol must be < 1; got {rtol}")
    return rtol


def _pace_periods(pace, chain, state):
    """``(periods, reference)`` of :func:`sim.guards.pace_periods` for a paced run; None
    unpaced."""
    if pace is False:
        return None
    exponents = [chain.exponents] + [np.array([w.exponent]) for w in (chain.left_wall,
                                                                        chain.right_wall) if w]
    if np.min(np.concatenate(exponents)) < 2.0:
        raise ValueError("pace needs every exponent >= 2: below, a contact's stiffness diverges "
                         "as it touches and no step follows it; use a constant dt (pace=False)")
    periods, reference = guards.pace_periods(chain, state)
    if not np.isfinite(reference):
        raise ValueError("pace needs a scene with a force (a moving bead or a precompression) "
                         "to set the step's scale; use a constant dt (pace=False)")
    return periods, reference
