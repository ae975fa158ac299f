"""Guards of a run: what :func:`sim.simulate` checks before it starts and while it steps.

A run must end, must fit in memory, and must not report a wrong answer as a success. Before
the first step the tolerances, the times in the engine's units, the step count of a fixed
step and the memory of the dense output are checked; a fixed step longer than a fraction of
the fastest contact's period is warned about, since there the energy error stays small
while the velocities are wrong (a symplectic scheme keeps a shadow energy). While stepping,
:class:`Progress` predicts from the steps so far whether ``max_steps`` or the memory limit
will be reached long before ``t_end``, warns with the predicted numbers, and ends a run
that would need many times its step budget at once instead of after minutes.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from sim.run import BudgetWarning, Status, StepSizeWarning
from sim.stop import StopReason

#: Smallest rtol: below 100 machine epsilons a relative tolerance asks for digits a double
#: does not hold (scipy raises smaller ones to this too).
RTOL_MIN = 100 * float(np.finfo(float).eps)
#: Smallest t_end, dt, first_step or max_step, in the engine's time unit T (a contact closes
#: in a few T). Below it nothing happens in a run, and some solvers never leave t = 0.
MIN_SCALED_TIME = 1e-12
#: Steps a fixed step should take in the fastest contact's period (:func:`contact_periods`),
#: by scheme. On a struck Hertz chain (n = 2.5) a period is 1.56 collision times; at 8 steps a
#: period Verlet's end velocities are 4% off and at 5 steps 11%, while PEFRL and Blanes-Moan
#: are within 0.5% down to 4.7 steps; all three blow up at 3.1. Below these counts the
#: energy error can look acceptable while the velocities are not.
STEPS_PER_PERIOD = {"verlet": 8, "pefrl": 4, "blanes_moan": 4}
#: Default limit on the dense output kept by ``keep="dense"`` (bytes; ``memory_limit``).
MEMORY_LIMIT = 2 * 1024**3
#: Steps between two predictions of :class:`Progress`, and the share of ``max_steps`` (or
#: of the memory limit) after which a run predicted to need more than ``EARLY_FACTOR`` times
#: its budget is ended.
CHECK_EVERY = 1000
EARLY_SHARE = 0.005
EARLY_FACTOR = 10.0


def check_tolerances(rtol, atol):
    """``(rtol, atol)`` of an adaptive run, or ValueError naming the one to change.

    ``atol`` None means ``rtol / 1000`` (scaled units).
    """
    if rtol < RTOL_MIN:
        raise ValueError(f"rtol = {rtol:.3g} is below what double precision resolves: use "
                         f"rtol >= {RTOL_MIN:.2g} (100 machine epsilons)")
    atol = rtol / 1000 if atol is None else atol
    if atol < np.finfo(float).tiny:
        raise ValueError(f"atol = {atol:.3g} is below the smallest normal float: use atol >= "
                         f"1e-300 (scaled units, where the striker speed is 1)")
    return rtol, atol


def check_energy_scale(scales):
    """ValueError when the scene's energy ``M V**2`` is not a normal float in the caller's
    units: the run's energies and energy errors could not be reported."""
    energy = scales.units("scaled").energy
    if not (np.isfinite(energy) and energy >= np.finfo(float).tiny):
        raise ValueError(
            f"the scene's energy M V^2 = {scales.mass:.3g} * ({scales.velocity:.3g})^2 is beyond "
            f"the float range in the caller's units (M: masses[0], V: the fastest initial "
            f"speed): give the masses and velocities in units closer to the scene")


def check_reach(t_end, scales):
    """ValueError when beads moving at the scene's speed for ``t_end`` would be displaced
    beyond the float range (their displacements could not be reported)."""
    with np.errstate(over="ignore"):
        reach = t_end * np.float64(scales.velocity)
        beyond = not np.isfinite(reach * 10)   # headroom: a light bead outruns the striker
    if beyond:
        raise ValueError(f"t_end = {t_end:.3g} at the scene's speed V = {scales.velocity:.3g} "
                         f"displaces beads by about {reach:.3g}, beyond the float range: give "
                         f"a shorter t_end, or stop the run with a stop rule")


def scaled_time(name, value, scales):
    """``value`` (caller's time units) in the engine's units, checked against
    ``MIN_SCALED_TIME``."""
    scaled = value / scales.time
    if not scaled >= MIN_SCALED_TIME:
        raise ValueError(
            f"{name} = {value:.3g} is {scaled:.3g} of the scene's time scale T = "
            f"{scales.time:.3g} (a contact closes in a few T at the striker's speed), so nothing "
            f"would happen within it: give {name} >= {MIN_SCALED_TIME * scales.time:.3g} "
            f"({MIN_SCALED_TIME:g} T), or check the units of the velocities, masses and "
            f"prefactors that set T")
    return scaled


def check_step_count(t_end, dt, max_steps):
    """The steps a fixed step ``dt`` takes to ``t_end``; ValueError if above ``max_steps``."""
    steps = math.ceil(t_end / dt) if t_end / dt < 1e18 else math.inf
    if steps > max_steps:
        raise ValueError(f"t_end / dt = {t_end:.3g} / {dt:.3g} = {float(steps):.3g} steps exceeds "
                         f"max_steps = {max_steps}: take a larger dt, a shorter t_end, or raise "
                         f"max_steps")
    return steps


def dense_bytes(n_beads, steps):
    """Estimated bytes of the dense output of ``steps`` steps of a pulse crossing a chain.

    A record keeps four arrays of N numbers, each only over its non-zero span; a pulse
    crossing the chain grows that span from one bead to N, so half the full size on average.
    """
    return 0.5 * (steps + 1) * 4 * 8 * n_beads


def check_dense_memory(n_beads, steps, memory_limit):
    """ValueError when ``steps`` fixed steps of dense output would exceed ``memory_limit``."""
    need = dense_bytes(n_beads, steps)
    if need > memory_limit:
        raise ValueError(
            f"keep='dense' for {steps} steps of {n_beads} beads needs about {need / 1e9:.3g} GB, "
            f"above memory_limit = {memory_limit / 1e9:.3g} GB: pass keep='none' with "
            f"observers (sim.Probe, detectors) that keep only what they need, a larger dt or "
            f"shorter t_end, or raise memory_limit")


def contact_periods(chain, state):
    """Each contact's period of small oscillations at the scene's largest force, shape (K,).

    The largest force is that of the hardest first collision: contact ``j`` closing at the
    initial approach speed ``w_j`` of its beads (reduced mass ``mu_j``) peaks at
    ``F_j = n a d**(n-1)`` with ``d = (mu_j w_j**2 / (2 a))**(1/n)``; a precompression's static
    force counts too. Every contact (walls last, each with its end bead's mass) is then
    linearised at that force, stiffness ``(n - 1) F / d(F)``, and its period is
    ``2 pi sqrt(mu / stiffness)``. For the first collision of a striker this is 1.56 times
    the collision's duration (n = 2.5); a stiff contact inside a softer chain carries the
    chain's force, not a two-body collision's, so its period is longer than its collision
    time. ``inf`` where nothing pushes (a scene with no force).
    """
    return _periods_and_hardest(chain, state)[0]


def _periods_and_hardest(chain, state):
    """:func:`contact_periods` and the index of the hardest first collision among them."""
    masses = chain.masses
    mu = masses[:-1] * masses[1:] / (masses[:-1] + masses[1:])
    n, a, delta = chain.exponents, chain.prefactors, chain.precompression
    approach = np.maximum(state.v[:-1] - state.v[1:], 0.0)
    for wall, mass, speed in ((chain.left_wall, masses[0], -state.v[0]),
                              (chain.right_wall, masses[-1], state.v[-1])):
        if wall is not None:
            mu, n = np.append(mu, mass), np.append(n, wall.exponent)
            a, delta = np.append(a, wall.prefactor), np.append(delta, wall.precompression)
            approach = np.append(approach, max(speed, 0.0))
    overlap = np.maximum((mu * approach**2 / (2 * a)) ** (1 / n), delta)
    forces = n * a * overlap ** (n - 1)
    hardest = int(np.argmax(forces))
    force = float(forces[hardest])
    if force == 0.0:
        return np.full(n.shape, np.inf), hardest
    overlap_at = (force / (n * a)) ** (1 / (n - 1))
    stiffness = (n - 1) * force / overlap_at
    return 2 * np.pi * np.sqrt(mu / stiffness), hardest


def pace_periods(chain, state):
    """The periods a paced run steps by: :func:`contact_periods` laid out as the N - 1
    contacts, then the left and the right wall (inf where there is none), shape (N + 1,),
    and the period of the hardest first collision, where the step is ``dt``."""
    periods, hardest = _periods_and_hardest(chain, state)
    out = np.full(chain.n_beads + 1, np.inf)
    out[:chain.n_contacts] = periods[:chain.n_contacts]
    walls = iter(periods[chain.n_contacts:])
    if chain.left_wall is not None:
        out[chain.n_beads - 1] = next(walls)
    if chain.right_wall is not None:
        out[chain.n_beads] = next(walls)
    return out, float(periods[hardest])


def warn_step_size(method, dt, chain, state):
    """Warn (:class:`sim.run.StepSizeWarning`) when ``dt`` under-resolves the fastest contact."""
    periods = contact_periods(chain, state)
    k = int(np.argmin(periods))
    fastest = float(periods[k])
    steps = STEPS_PER_PERIOD[method]
    if dt > fastest / steps:
        which = f"contact {k}" if k < chain.n_contacts else "a wall contact"
        warnings.warn(
            f"dt = {dt:.3g} resolves the fastest contact ({which}, period {fastest:.3g} at the "
            f"scene's largest force) with {fastest / dt:.2g} steps, fewer than {steps}: "
            f"{method}'s velocities can be far off while its energy error looks small; take "
            f"dt <= {fastest / steps:.3g}", StepSizeWarning,
            stacklevel=4)   # the caller of sim.simulate (through FixedStep.build)


def dense_forecast(n_steps, t, t_bound, nbytes, last_bytes, n_beads):
    """Bytes of dense output a run will hold at ``t_bound``, from what it holds at ``t``.

    The traversal model: steps keep coming at the rate so far (``n_steps / t``), and the kept
    span of a record grows at the rate so far (``last_bytes / t``) until it covers the chain
    (``32 N`` bytes), as a pulse's does. Spans do not shrink: the beads behind a pulse keep
    moving.
    """
    rate, full, growth = n_steps / t, 32.0 * n_beads, last_bytes / t
    if growth == 0.0:
        return nbytes + rate * last_bytes * (t_bound - t)
    t_full = min(t_bound, max(t, full / growth))   # when the span covers the chain
    return nbytes + rate * (0.5 * growth * (t_full**2 - t**2) + full * (t_bound - t_full))


class Progress:
    """Predicts, every ``CHECK_EVERY`` steps, the steps and memory a run needs to ``t_end``.

    A run predicted to need more than ``max_steps`` or ``memory_limit`` is warned about
    (:class:`sim.run.BudgetWarning`) once; one predicted to need more than ``EARLY_FACTOR``
    times either ends at once, once it has taken ``EARLY_SHARE`` of ``max_steps`` (steps) or
    ``CHECK_EVERY`` steps (memory, forecast by :func:`dense_forecast`).

    Parameters
    ----------
    t_bound : float
        ``t_end`` in the engine's time units (``inf`` when only a stop rule ends the run).
    max_steps : int
    memory_limit : float
        Bytes of dense output allowed (``inf`` when nothing is kept).
    time_unit : float
        The engine's time unit in the caller's units (for the messages).
    n_beads : int
    """

    def __init__(self, t_bound, max_steps, memory_limit, time_unit, n_beads):
        self.t_bound, self.max_steps, self.memory_limit = t_bound, max_steps, memory_limit
        self.time_unit, self.n_beads = time_unit, n_beads
        self.warned = False

    def check(self, n_steps, t, nbytes, last_bytes):
        """``None`` (go on) or the ``(status, message, reason)`` that ends the run now.

        ``nbytes`` is the dense output kept so far, ``last_bytes`` its newest record.
        """
        if nbytes > self.memory_limit:
            return (Status.MAX_MEMORY,
                    f"the dense output reached {nbytes / 1e9:.3g} GB after {n_steps} steps at "
                    f"t = {t * self.time_unit:.6g}, above memory_limit = "
                    f"{self.memory_limit / 1e9:.3g} GB: {Status.MAX_MEMORY.remedy}", StopReason.FAILURE)
        if n_steps % CHECK_EVERY or not np.isfinite(self.t_bound) or t <= 0:
            return None
        share = t / self.t_bound
        steps = n_steps / share
        memory = (dense_forecast(n_steps, t, self.t_bound, nbytes, last_bytes, self.n_beads)
                  if np.isfinite(self.memory_limit) else 0.0)
        over_steps, over_memory = steps > self.max_steps, memory > self.memory_limit
        if not (over_steps or over_memory):
            return None
        what = (f"about {steps:.3g} steps (max_steps = {self.max_steps})" if over_steps else
                f"about {memory / 1e9:.3g} GB of dense output (memory_limit = "
                f"{self.memory_limit / 1e9:.3g} GB)")
        forecast = (f"after {n_steps} steps the run has covered {100 * share:.3g}% of t_end: at "
                    f"this rate it needs {what}")
        if (over_steps and n_steps >= EARLY_SHARE * self.max_steps
                and steps > EARLY_FACTOR * self.max_steps):
            return (Status.MAX_STEPS, f"stopped early: {forecast}, more than {EARLY_FACTOR:g} "
                                      f"times the budget: {Status.MAX_STEPS.remedy}", StopReason.FAILURE)
        if not over_steps and memory > EARLY_FACTOR * self.memory_limit:
            return (Status.MAX_MEMORY, f"stopped early: {forecast}, more than "
                                       f"{EARLY_FACTOR:g} times the limit: "
                                       f"{Status.MAX_MEMORY.remedy}", StopReason.FAILURE)
        if not self.warned:
            self.warned = True
            # the caller of sim.simulate (through _integrate and the driver's loop)
            warnings.warn(f"{forecast}; it will likely stop before t_end", BudgetWarning,
                          stacklevel=5)
        return None
