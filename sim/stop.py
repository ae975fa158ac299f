"""Stop rules: when a run has seen what it needs.

A stop rule is asked once per accepted step, ``check(step)``, and answers None (go on) or the
time in ``[step.t_old, step.t]`` at which the run ends; the driver then cuts the run there on
the dense output. Any callable ``f(step) -> bool`` is also a stop rule (stop at the step end).
Every run says why it ended as a :class:`StopReason`; a rule also describes itself in words
(``description``, e.g. "pulse reached bead 12"), which becomes the run's message.
"""

from __future__ import annotations

import enum
import numbers

import numpy as np
import scipy.optimize

from sim._validate import as_float, as_index


class StopReason(enum.Enum):
    """Why a run ended (:attr:`sim.Run.stop_reason`)."""

    T_END = "t_end"                  #: it reached ``t_end``
    STEADY_STATE = "steady state"    #: :class:`SteadyState`
    PULSE_REACHED = "pulse reached"  #: :class:`PulseReaches`
    STOP_CALLABLE = "stop callable"  #: a callable ``stop(step) -> bool`` said so
    STOP_RULE = "stop rule"          #: any other :class:`StopRule`
    INTERRUPTED = "interrupted"      #: stopped from the keyboard
    FAILURE = "failure"              #: the run failed; its status says how


class StopRule:
    """Base class; ``prepare`` receives the chain before the first step.

    A subclass may set ``description``, what the run's message says when the rule ends it;
    its ``reason`` stays ``StopReason.STOP_RULE`` (a ``reason`` given as words, as rules wrote
    it before the reasons were an enum, counts as the description).
    """

    reason = StopReason.STOP_RULE

    @property
    def description(self) -> str:
        return self.reason.value

    def ending(self) -> tuple[StopReason, str]:
        """``(reason, description)`` of a run this rule ends."""
        if isinstance(self.reason, StopReason):
            return self.reason, self.description
        return StopReason.STOP_RULE, str(self.reason)

    def prepare(self, chain) -> None:
        pass

    def check(self, step):
        raise NotImplementedError


class SteadyState(StopRule):
    """All beads drift apart and no contact is closed (docs/model.md §3).

    Checked at step ends: no overlap anywhere, no wall touched, and
    ``v_{i+1} - v_i > -tolerance * max_j |v_j|`` for every contact; with a wall the end
    bead must also move away from it.

    Only a chain without external forces has such a state: a constant force keeps
    accelerating the beads and re-closes any gap later, so :meth:`prepare` rejects a chain
    with a non-zero ``external_force`` (a precompressed chain among them); stop those runs
    with ``t_end`` or another rule.
    """

    reason = StopReason.STEADY_STATE

    def __init__(self, tolerance=1e-5):
        self.tolerance = as_float("tolerance", tolerance, positive=True)

    def prepare(self, chain):
        forced = np.flatnonzero(chain.external_force)
        if forced.size:
            raise ValueError(
                f"external_force must be zero for sim.SteadyState: a steady state needs a chain "
                f"without external forces (a constant force re-closes the gaps later), but bead "
                f"{forced[0]} has external_force = {chain.external_force[forced[0]]:g}; stop the "
                f"run with t_end or another rule (e.g. sim.PulseReaches)"
            )
        self.chain = chain

    def check(self, step):
        compression = step.compressions()
        if np.any(compression > 0):
            return None
        v = step.velocities()
        slack = self.tolerance * np.max(np.abs(v))
        if np.any(np.diff(v) <= -slack):
            return None
        u_ends = step.displacements()[[0, -1]]
        left, right = self.chain.left_wall, self.chain.right_wall
        if left is not None and (left.precompression - u_ends[0] > 0 or v[0] < -slack):
            return None
        if right is not None and (right.precompression + u_ends[1] > 0 or v[-1] > slack):
            return None
        return step.t


class PulseReaches(StopRule):
    """A pulse reaches ``bead``: its speed rises to ``fraction`` of the chain's fastest.

    The rule fires on a crossing from below: ``|v_bead|`` going from below
    ``fraction * max_j |v_j|`` to at or above it within one step; the crossing time
    ``|v_bead(t)| = fraction * max_j |v_j(t)|`` is located on the dense output. A bead that is
    already at or above the threshold when the run starts (the striker itself, or any bead of
    a chain at rest, where ``0 >= fraction * 0``) does not stop the run: the rule waits until
    that bead has dropped below the threshold and then crosses it again (which may never
    happen; give ``t_end`` as well). Crossings are detected from the step ends, so a dip
    below the threshold and back within one step is not seen.

    Parameters
    ----------
    bead : int
        The bead watched; negative values count from the end (``-1`` is the last bead) and
        must lie within the chain.
    fraction : float
        Threshold as a fraction of the fastest bead's speed, ``0 < fraction < 1``.
    """

    reason = StopReason.PULSE_REACHED

    def __init__(self, bead, fraction=0.5):
        if isinstance(bead, bool) or not isinstance(bead, numbers.Integral):
            raise ValueError(f"bead must be an integer bead index; got {bead!r}")
        self.bead = int(bead)
        self.fraction = as_float("fraction", fraction, positive=True)
        if self.fraction >= 1:
            raise ValueError(f"fraction must be < 1; got {self.fraction}")

    @property
    def description(self) -> str:
        return f"pulse reached bead {self.bead}"

    def prepare(self, chain):
        n = chain.n_beads
        as_index("bead", self.bead, -n, n)

    def _excess(self, step, t):
        v = np.abs(step.velocities(t))
        return v[self.bead] - self.fraction * np.max(v)

    def check(self, step):
        # fire only on a crossing from below; step.t_old is the previous step's end, so a
        # bead at or above the threshold there has not (yet) come from below
        if self._excess(step, step.t) < 0 or self._excess(step, step.t_old) >= 0:
            return None
        return scipy.optimize.brentq(lambda t: self._excess(step, t), step.t_old, step.t,
                                     xtol=1e-15 * max(abs(step.t), 1e-300), rtol=1e-15)


class _CallableRule(StopRule):
    reason = StopReason.STOP_CALLABLE

    def __init__(self, func):
        self.func = func

    def check(self, step):
        answer = self.func(step)
        if not isinstance(answer, bool | np.bool_):
            raise TypeError(f"stop must return a bool (True: stop here); {self.func!r} returned "
                            f"{_describe(answer)}: return e.g. bool(...) of a scalar test, or "
                            f"np.any(...) of an array one")
        return step.t if answer else None


def _describe(value) -> str:
    if isinstance(value, np.ndarray):
        return f"an array of shape {value.shape}"
    return f"{value!r} ({type(value).__name__})"


def as_stop_rule(stop) -> StopRule | None:
    """Accept None, a :class:`StopRule` or a callable ``f(step) -> bool``."""
    if stop is None or isinstance(stop, StopRule):
        return stop
    if callable(stop):
        return _CallableRule(stop)
    raise ValueError(f"stop must be a sim.StopRule, a callable f(step) -> bool, or None; "
                     f"got {stop!r}")
