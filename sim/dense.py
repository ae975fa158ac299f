"""Dense output: one quintic Hermite interpolant per step, for every scheme.

At each accepted step end the engine records the relative coordinates ``q``, the velocities
``v``, the accelerations ``a`` and their time derivative (the jerk). Between two records each
coordinate is the quintic matching its value and first two derivatives at both ends:
``q`` from (q, dq/dt, d2q/dt2) = (q, D v, D a) and ``v`` from (v, a, jerk), where ``D`` takes
velocity differences. Its error is O(h^6).

Why one interpolant for all schemes instead of each solver's own: it needs only four arrays
of N numbers per step (scipy's own OdeSolution for a 1000-bead traversal takes gigabytes), it
is identical whether a detector reads it live or from a stored run, and it matches the step
end points exactly.
"""

from __future__ import annotations

import numpy as np

from sim.units import Scales


class StepRecord:
    """The state at one step end, in scaled units.

    Stored compactly and losslessly: each array keeps only the span between its first and
    last non-zero entry. Beads ahead of a pulse are exactly at rest and beads coasting behind
    it feel no force, so a traversal stores a fraction of the four N-long arrays.

    Parameters
    ----------
    t : float
        Time (scaled units).
    q : ndarray, shape (N+1,)
        ``u_0``, the relative displacements ``u_{i-1} - u_i`` and ``u_{N-1}``.
    v, a, jerk : ndarray, shape (N,)
        Velocities, accelerations and their time derivative.
    """

    __slots__ = ("_spans", "t")

    def __init__(self, t, q, v, a, jerk):
        self.t = t
        self._spans = tuple(_span(x) for x in (q, v, a, jerk))

    @property
    def q(self) -> np.ndarray:
        return _expand(*self._spans[0])

    @property
    def v(self) -> np.ndarray:
        return _expand(*self._spans[1])

    @property
    def a(self) -> np.ndarray:
        return _expand(*self._spans[2])

    @property
    def jerk(self) -> np.ndarray:
        return _expand(*self._spans[3])

    @property
    def nbytes(self) -> int:
        """Bytes held by the stored spans."""
        return sum(values.nbytes for _, _, values in self._spans)


def _span(x):
    """``(length, first, values)`` with ``values = x[first:last+1]`` around the non-zeros."""
    nonzero = np.flatnonzero(x)
    if nonzero.size == 0:
        return x.shape[0], 0, np.empty(0)
    first, last = nonzero[0], nonzero[-1] + 1
    values = np.array(x[first:last])
    values.flags.writeable = False
    return x.shape[0], int(first), values


def _expand(length, first, values):
    out = np.zeros(length)
    out[first:first + values.shape[0]] = values
    out.flags.writeable = False
    return out


def differences(x: np.ndarray) -> np.ndarray:
    """The map ``D`` from bead velocities (or accelerations) to rates of ``q``, shape (N+1,)."""
    out = np.empty(x.shape[0] + 1)
    out[0] = x[0]
    out[1:-1] = x[:-1] - x[1:]
    out[-1] = x[-1]
    return out


def quintic_basis(x: np.ndarray) -> np.ndarray:
    """The six quintic Hermite basis polynomials at ``x`` in [0, 1], shape (6, len(x)).

    Rows weigh (y0, h y0', h^2 y0'', y1, h y1', h^2 y1''). They take exactly the values
    0 and 1 at the ends, so the interpolant reproduces the step end points bit for bit.
    """
    x2 = x * x
    x3 = x2 * x
    x4 = x3 * x
    x5 = x4 * x
    return np.array([
        1.0 - 10.0 * x3 + 15.0 * x4 - 6.0 * x5,
        x - 6.0 * x3 + 8.0 * x4 - 3.0 * x5,
        0.5 * (x2 - 3.0 * x3 + 3.0 * x4 - x5),
        10.0 * x3 - 15.0 * x4 + 6.0 * x5,
        -4.0 * x3 + 7.0 * x4 - 3.0 * x5,
        0.5 * (x3 - 2.0 * x4 + x5),
    ])


#: The rows of :func:`quintic_basis` as monomial coefficients (x**0 .. x**5).
QUINTIC_MONOMIALS = np.array([
    [1.0, 0.0, 0.0, -10.0, 15.0, -6.0],
    [0.0, 1.0, 0.0, -6.0, 8.0, -3.0],
    [0.0, 0.0, 0.5, -1.5, 1.5, -0.5],
    [0.0, 0.0, 0.0, 10.0, -15.0, 6.0],
    [0.0, 0.0, 0.0, -4.0, 7.0, -3.0],
    [0.0, 0.0, 0.0, 0.5, -1.0, 0.5],
])


class Step:
    """One accepted step as observers and offline analyses see it.

    A read-only view of the dense output on ``[t_old, t]``, in the caller's units. Every
    method takes ``t`` as a scalar or an array of times in that interval (default: ``t``).

    Attributes
    ----------
    index : int
        Step number, from 1.
    t_old, t : float
        Start and end of the step (caller's time units). ``t`` may lie before the end of the
        solver's step when a stop rule cut the run inside it.

    Parameters
    ----------
    index : int
        Step number.
    old, new : StepRecord
        The records at both ends.
    scales : Scales
        Converts scaled values to the caller's units.
    precompression : ndarray, shape (N-1,)
        Scaled precompression, to turn relative displacements into compressions.
    t_end : float, optional
        Where the step ends for its user if before ``new`` (caller's units).
    """

    def __init__(self, index, old: StepRecord, new: StepRecord, scales: Scales, precompression,
                 t_end=None):
        self.index = index
        self.old, self.new = old, new
        self.scales = scales
        self.precompression = precompression
        self.t0 = old.t * scales.time
        self.t1 = new.t * scales.time
        self.t_old = self.t0
        self.t = self.t1 if t_end is None else float(t_end)
        self._h = new.t - old.t
        self._q_coef = None
        self._v_coef = None
        self._end = {}

    def __repr__(self):
        return f"Step(index={self.index}, t_old={self.t_old:.6g}, t={self.t:.6g})"

    def _basis(self, t):
        t = np.asarray(self.t if t is None else t, dtype=float)
        if self.t1 == self.t0:
            x = np.zeros(np.atleast_1d(t).shape)
        else:
            x = (np.atleast_1d(t) - self.t0) / (self.t1 - self.t0)
        return quintic_basis(x), t.ndim == 0

    def _coefficients(self, which):
        h = self._h
        if which == "q":
            if self._q_coef is None:
                self._q_coef = np.stack(
                    [c for r in (self.old, self.new)
                     for c in (r.q, h * differences(r.v), h * h * differences(r.a))], axis=1)
            return self._q_coef
        if self._v_coef is None:
            self._v_coef = np.stack(
                [c for r in (self.old, self.new) for c in (r.v, h * r.a, h * h * r.jerk)], axis=1)
        return self._v_coef

    def _evaluate(self, which, t, rows):
        if t is None and self.t == self.t1:
            # the step end: the record itself (what the interpolant returns there, exactly)
            if which not in self._end:
                self._end[which] = self.new.q if which == "q" else self.new.v
            values = self._end[which]
            return values if rows is None else values[rows]
        basis, scalar = self._basis(t)
        coef = self._coefficients(which)
        if rows is not None:
            coef = coef[rows]
        out = coef @ basis
        return out[..., 0] if scalar else out

    def state_vector(self, t):
        """The engine's state vector ``z`` at a scalar ``t`` (scaled units), shape (2N+1,)."""
        q = self._evaluate("q", t, None)
        z = np.empty(2 * q.shape[0] - 1)
        z[0:-1:2], z[1:-1:2], z[-1] = q[:-1], self._evaluate("v", t, None), q[-1]
        return z

    def x_of(self, t):
        """Normalised position ``x = (t - t_old) / (t_end_of_solver_step - t_old)`` of ``t``."""
        return 0.0 if self.t1 == self.t0 else (np.asarray(t) - self.t0) / (self.t1 - self.t0)

    def t_of(self, x):
        """Inverse of :meth:`x_of`."""
        return self.t0 + np.asarray(x) * (self.t1 - self.t0)

    def compression_polynomials(self, contacts=None) -> np.ndarray:
        """Monomial coefficients of each contact's compression in ``x`` (:meth:`x_of`).

        ``compression_i(t) = sum_k p[i, k] x**k`` (caller's length units), shape (M, 6) for
        the M selected contacts; the exact polynomial behind :meth:`compressions`, for
        locating its zeros as roots.
        """
        rows = slice(1, -1) if contacts is None else np.arange(1, len(self.precompression) + 1)[contacts]
        p = self._coefficients("q")[rows] @ QUINTIC_MONOMIALS
        p[:, 0] += self.precompression if contacts is None else self.precompression[contacts]
        return p * self.scales.length

    def velocities(self, t=None, beads=None):
        """Velocities at ``t``: shape (N,) for a scalar ``t``, (N, len(t)) for an array.

        ``beads`` (slice or index array) restricts the result to those beads.
        """
        return self._evaluate("v", t, beads) * self.scales.velocity

    def compressions(self, t=None, contacts=None):
        """Signed compressions ``Delta_i + u_i - u_{i+1}``; shape (N-1,) or (N-1, len(t))."""
        rows = slice(1, -1) if contacts is None else np.arange(1, len(self.precompression) + 1)[contacts]
        delta = self.precompression if contacts is None else self.precompression[contacts]
        w = self._evaluate("q", t, rows)
        delta = delta if w.ndim == 1 else delta[:, None]
        return (w + delta) * self.scales.length

    def overlaps(self, t=None, contacts=None):
        """Overlaps ``max(compression, 0)``, shaped like :meth:`compressions`."""
        return np.maximum(self.compressions(t, contacts), 0.0)

    def displacements(self, t=None):
        """Absolute displacements; shape (N,) or (N, len(t))."""
        q = self._evaluate("q", t, slice(0, -1))
        u = q[:1] - np.cumsum(q[1:], axis=0)
        return np.concatenate([q[:1], u], axis=0) * self.scales.length
