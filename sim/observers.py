"""The observer contract: what :func:`sim.simulate` feeds while it runs.

An observer is prepared once with the chain and the initial state, updated with every accepted
step (a read-only :class:`sim.dense.Step`, whose dense output it may evaluate anywhere in the
step), and concluded when the run ends (:class:`Observer`). The detectors of
:mod:`quasiparticle` are observers; so is any object with those three methods, and
:func:`as_observer` makes one of a plain function ``f(step)`` or of an object that has only
``update``.

An observer that needs only some beads at every step end and the whole chain at some times
says so with a :class:`SaveRequest` (:class:`Saving`, as :class:`sim.Probe` does). The
compiled loop of a fixed-step scheme then serves it from inside the loop, without building a
step for it: a run whose observers all ask that much never leaves the loop.
"""

from __future__ import annotations

import dataclasses
from typing import Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class Observer(Protocol):
    """Prepared with the chain and the initial state, updated with every step, concluded."""

    def prepare(self, chain, state) -> None:
        """Called once, before the first step, with the chain and the initial state."""

    def update(self, step) -> None:
        """Called after every accepted step with a read-only :class:`sim.dense.Step`."""

    def conclude(self) -> None:
        """Called once when the run ends (not after an interruption)."""


@dataclasses.dataclass(frozen=True)
class SaveRequest:
    """What a :class:`Saving` observer needs of a run.

    Attributes
    ----------
    beads : ndarray, shape (B,), int
        Beads whose velocity, acceleration and jerk are sampled at every step end.
    times : tuple of float
        Times (chain's time units) at which the whole chain's state is kept.
    """

    beads: np.ndarray
    times: tuple


@runtime_checkable
class Saving(Observer, Protocol):
    """An observer that needs only a :class:`SaveRequest`, and takes its samples."""

    @property
    def save_request(self) -> SaveRequest:
        """The beads and times wanted (read after :meth:`prepare`)."""

    def record(self, t, v, a, jerk) -> None:
        """Samples at step ends: ``t`` (K,); ``v``, ``a``, ``jerk`` (K, B), chain's units."""

    def snapshot(self, t, u, v) -> None:
        """The whole chain's displacements and velocities (N,) at a requested time."""


class _Adapted:
    """An observer of an object that has only some of the three methods (or of a function,
    which is its ``update``): the missing ones do nothing."""

    def __init__(self, obj):
        self._obj = obj
        self.update = obj.update if hasattr(obj, "update") else obj

    def prepare(self, chain, state) -> None:
        if hasattr(self._obj, "prepare"):
            self._obj.prepare(chain, state)

    def conclude(self) -> None:
        if hasattr(self._obj, "conclude"):
            self._obj.conclude()


def as_observer(obj, where="observer") -> Observer:
    """``obj`` as an :class:`Observer`: itself when it is one; else an object with ``update``
    (and perhaps ``prepare`` or ``conclude``), or a callable ``f(step)``, with the methods it
    lacks doing nothing.

    Raises
    ------
    ValueError
        If ``obj`` has no ``update`` and is not callable (``where`` names it).
    """
    if isinstance(obj, Observer):
        return obj
    if hasattr(obj, "update") or callable(obj):
        return _Adapted(obj)
    raise ValueError(f"{where} must have update(step) or be callable; got {obj!r}")
