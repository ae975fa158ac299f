"""Probes: observers that declare what they need, so the engine records nothing else.

A generic observer receives every step's full dense output, which costs O(N) per step. A
:class:`Probe` says up front which beads it watches and at which times it wants the whole
chain; the engine then evaluates exactly that once per step (inside the compiled loop of the
fixed-step schemes, which never leave it for a probe) and stores nothing more.
"""

from __future__ import annotations

import numbers

import numpy as np
import scipy.optimize

from sim._validate import as_float
from sim.observers import SaveRequest
from sim.state import State

#: Quintic Hermite basis on [0, 1]: rows are the weights of (f0, h f0', h^2 f0'', f1, h f1',
#: h^2 f1'') as polynomials in x, coefficients of x**0 ... x**5.
_QUINTIC = np.array([[1, 0, 0, -10, 15, -6], [0, 1, 0, -6, 8, -3], [0, 0, 0.5, -1.5, 1.5, -0.5],
                     [0, 0, 0, 10, -15, 6], [0, 0, 0, -4, 7, -3], [0, 0, 0, 0.5, -1, 0.5]])


class Probe:
    """Velocities and accelerations of some beads at every step end; snapshots at given times.

    Parameters
    ----------
    beads : sequence of int
        Beads sampled at every step end (negative values count from the end).
    times : sequence of float
        Times (chain's time units) at which the whole chain's state is kept. A fixed-step
        scheme shortens one step to land on each; an adaptive one reads its dense output.

    Attributes
    ----------
    t : ndarray, shape (K,)
        The step-end times, the start included (chain's time units).
    v, a, jerk : ndarray, shape (K, B)
        Velocity, acceleration and its time derivative of each probed bead at those times.
    snapshots : dict
        ``{time: State}`` at each requested time the run reached.

    Examples
    --------
    >>> import sim
    >>> chain = sim.Chain.uniform(30, 2.5)
    >>> probe = sim.Probe(beads=[20], times=[10.0])
    >>> run = sim.simulate(chain, sim.striker(chain, 1.0), 30.0, method="blanes_moan", dt=0.02,
    ...                    observers=[probe], keep="none")
    >>> probe.v.shape[1], 10.0 in probe.snapshots
    (1, True)
    """

    def __init__(self, beads=(), times=()):
        beads = list(np.atleast_1d(np.asarray(beads)).ravel()) if np.size(beads) else []
        for b in beads:
            if isinstance(b, (bool, np.bool_)) or not isinstance(b, (numbers.Integral, np.integer)):
                raise ValueError(f"beads must be integer bead indices; got {b!r}")
        self._requested = [int(b) for b in beads]
        times = [as_float("times", t, positive=True) for t in np.atleast_1d(times)] \
            if np.size(times) else []
        self.times = tuple(sorted(set(times)))
        self.beads = np.array(self._requested, dtype=np.int64)
        self._t, self._v, self._a, self._jerk = [], [], [], []
        self.snapshots = {}

    def prepare(self, chain, state):
        n = chain.n_beads
        for b in self._requested:
            if not -n <= b < n:
                raise ValueError(f"Probe beads must lie in [-{n}, {n}); got {b}")
        self.beads = np.array([b % n for b in self._requested], dtype=np.int64)
        self._t, self._v, self._a, self._jerk = [], [], [], []
        self.snapshots = {}

    @property
    def save_request(self) -> SaveRequest:
        """The beads sampled at every step end and the snapshot times (:mod:`sim.observers`)."""
        return SaveRequest(self.beads, self.times)

    def conclude(self):
        """Nothing to finish: the samples are complete when the run ends."""

    # ---------------------------------------------------------------- filled by the engine
    def record(self, t, v, a, jerk):
        """Append samples: ``t`` (K,), ``v``, ``a`` and ``jerk`` (K, B), chain's units."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        self._t.append(t)
        for store, values in ((self._v, v), (self._a, a), (self._jerk, jerk)):
            store.append(np.asarray(values, dtype=float).reshape(t.size, len(self.beads)))

    def snapshot(self, t, u, v):
        """Keep the whole chain's displacements and velocities at time ``t``."""
        self.snapshots[t] = State(np.array(u, dtype=float), np.array(v, dtype=float))

    def update(self, step):
        """Sample a step given by the generic driver (adaptive schemes, or stop rules).

        At a step end only the probed beads are evaluated (from the record), so a probe costs
        O(beads) per step; a step cut by a stop rule ends on its dense output.
        """
        ends = [(step.t_old, step.old)] if not self._t else []
        ends.append((step.t, step.new if step.t == step.t_solver else None))
        velocity, time = step.scales.velocity, step.scales.time
        for t, record in ends:
            if record is None:
                self.record(t, step.velocities(t, self.beads), step.accelerations(t, self.beads),
                            step.jerks(t, self.beads))
            else:
                v, a, jerk = record.motion(self.beads)
                self.record(t, v * velocity, a * velocity / time, jerk * velocity / time**2)
        for t in self.times:
            if step.t_old < t <= step.t and t not in self.snapshots:
                self.snapshot(t, step.displacements(t), step.velocities(t))

    # ---------------------------------------------------------------------- results
    @property
    def t(self) -> np.ndarray:
        return np.concatenate(self._t) if self._t else np.empty(0)

    @property
    def v(self) -> np.ndarray:
        return np.concatenate(self._v) if self._v else np.empty((0, len(self.beads)))

    @property
    def a(self) -> np.ndarray:
        return np.concatenate(self._a) if self._a else np.empty((0, len(self.beads)))

    @property
    def jerk(self) -> np.ndarray:
        return np.concatenate(self._jerk) if self._jerk else np.empty((0, len(self.beads)))

    def column(self, bead) -> int:
        """Column of ``bead`` in :attr:`v` and :attr:`a`."""
        matches = np.flatnonzero(self.beads == bead)
        if matches.size == 0:
            raise ValueError(f"bead {bead} is not probed; the probe watches {self.beads.tolist()}")
        return int(matches[0])

    def interpolate(self, bead, times):
        """Velocity and acceleration of ``bead`` at ``times`` within the sampled run.

        Read from the quintic Hermite interpolant of ``v``, ``a`` and the jerk between step
        ends (error O(h^6) in ``v``, O(h^5) in ``a``).

        Parameters
        ----------
        bead : int
            A probed bead.
        times : array_like, shape (K,)
            Times (chain's units) between the first and the last step end.

        Returns
        -------
        v, a : ndarray, shape (K,)
        """
        k = self.column(bead)
        t, v, a, jerk = self.t, self.v[:, k], self.a[:, k], self.jerk[:, k]
        times = np.atleast_1d(np.asarray(times, dtype=float))
        if t.size < 2 or np.any(times < t[0]) or np.any(times > t[-1]):
            raise ValueError(f"times must lie within the sampled run [{t[0] if t.size else 0:g}, "
                             f"{t[-1] if t.size else 0:g}]")
        j = np.clip(np.searchsorted(t, times, side="right"), 1, t.size - 1)
        h = t[j] - t[j - 1]
        x = (times - t[j - 1]) / h
        data = np.stack([v[j - 1], h * a[j - 1], h * h * jerk[j - 1], v[j], h * a[j],
                         h * h * jerk[j]], axis=1)
        powers = x[:, None] ** np.arange(6)
        slopes = np.arange(6) * np.concatenate([np.zeros((x.size, 1)), powers[:, :5]], axis=1)
        weights = data @ _QUINTIC
        return np.sum(weights * powers, axis=1), np.sum(weights * slopes, axis=1) / h

    def crossing(self, bead, level) -> float:
        """First time ``|v_bead|`` rises to ``level`` (chain's units), or NaN if it never does.

        Located on the quintic Hermite interpolant of ``v``, ``a`` and the jerk between step
        ends (error O(h^6)); the speed must cross from below between two samples.
        """
        level = as_float("level", level, positive=True)
        k = self.column(bead)
        t, v, a, jerk = self.t, self.v[:, k], self.a[:, k], self.jerk[:, k]
        sign = np.sign(v)
        above = np.flatnonzero(np.abs(v) >= level)
        above = above[above > 0]
        if above.size == 0:
            return float("nan")
        j = int(above[0])
        if abs(v[j - 1]) >= level:
            return float("nan")
        s = sign[j]
        t0, t1, h = t[j - 1], t[j], t[j] - t[j - 1]

        data = np.array([v[j - 1], h * a[j - 1], h * h * jerk[j - 1], v[j], h * a[j],
                         h * h * jerk[j]])

        def excess(x):
            return s * float(np.dot(data, _QUINTIC @ x ** np.arange(6))) - level

        x = scipy.optimize.brentq(excess, 0.0, 1.0, xtol=1e-15, rtol=1e-15)
        return float(t0 + x * (t1 - t0))
