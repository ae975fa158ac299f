"""Dense output: one septic Hermite interpolant per step, for every scheme.

At each accepted step end the engine records the relative coordinates ``q``, the velocities
``v``, the accelerations ``a`` and their time derivative (the jerk). Between two records:

- each coordinate ``q`` is the septic (degree 7) matching its value and first three time
  derivatives at both ends, ``(q, D v, D a, D jerk)``, where ``D`` takes the differences
  that turn bead rates into rates of ``q``; error O(h^8);
- each bead's velocity is the time derivative of the septic of its displacement, built from
  ``(v, a, jerk)`` at both ends and the displacement over the step (from the ``q``); error
  O(h^7), and velocities and displacements are consistent.

Why one interpolant for all schemes instead of each solver's own: it needs only four arrays
of N numbers per step (scipy's own OdeSolution for a 1000-bead traversal takes gigabytes), it
reads the same whether a detector sees it live or from a stored run, and it returns the step
end points exactly. Its accuracy matches DOP853's long 8th-order steps; contact onset (where
the force law is not smooth) limits every scheme alike.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from sim.model import displacements_from_q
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

    __slots__ = ("_pending", "_spans", "t")

    def __init__(self, t, q, v, a, jerk):
        self.t = t
        self._spans = tuple(_span(x) for x in (q, v, a, jerk))
        self._pending = None

    @classmethod
    def from_spans(cls, t, spans) -> StepRecord:
        """A record from the ``(length, first, values)`` of q, v, a and jerk (:meth:`spans`)."""
        record = cls.__new__(cls)
        record.t, record._pending = t, None
        record._spans = tuple((int(length), int(first), _frozen(values))
                              for length, first, values in spans)
        return record

    @classmethod
    def pending(cls, t, z, system) -> StepRecord:
        """A record of state ``z`` whose accelerations and jerk are computed when first read.

        A run that keeps no dense output and has no observer needs only the state at a
        step end; this saves the force evaluation and the spans on every step.
        """
        record = cls.__new__(cls)
        record.t, record._spans, record._pending = t, None, (z, system)
        return record

    def spans(self):
        """``(length, first, values)`` of q, v, a and jerk (computing a pending record)."""
        if self._spans is None:
            z, system = self._pending
            acc, jerk, _ = system.step_end(z)
            n = system.n_beads
            self._spans = tuple(_span(x) for x in (z[0::2], z[1:2 * n:2], acc, jerk))
            self._pending = None
        return self._spans

    def motion(self, beads):
        """Velocity, acceleration and jerk of the selected beads, each shape (B,), scaled.

        A pending record evaluates only those beads' contacts.
        """
        if self._spans is None:
            z, system = self._pending
            n = system.n_beads
            return (z[1:2 * n:2][beads], *system.bead_motion(z, beads))
        return self.v[beads], self.a[beads], self.jerk[beads]

    def _read(self, k, pick):
        if self._spans is None and pick is not None:
            out = np.array(self._pending[0][pick])
            out.flags.writeable = False
            return out
        return _expand(*self.spans()[k])

    @property
    def q(self) -> np.ndarray:
        return self._read(0, slice(0, None, 2))

    @property
    def v(self) -> np.ndarray:
        return self._read(1, slice(1, -1, 2))

    @property
    def a(self) -> np.ndarray:
        return self._read(2, None)

    @property
    def jerk(self) -> np.ndarray:
        return self._read(3, None)

    @property
    def nbytes(self) -> int:
        """Bytes held by the stored spans."""
        return sum(values.nbytes for _, _, values in self.spans())


def _span(x):
    """``(length, first, values)`` with ``values = x[first:last+1]`` around the non-zeros."""
    nonzero = np.flatnonzero(x)
    if nonzero.size == 0:
        return x.shape[0], 0, np.empty(0)
    first, last = nonzero[0], nonzero[-1] + 1
    values = np.array(x[first:last])
    values.flags.writeable = False
    return x.shape[0], int(first), values


def _frozen(values):
    values = np.array(values, dtype=float)
    values.flags.writeable = False
    return values


def _expand(length, first, values):
    out = np.zeros(length)
    out[first:first + values.shape[0]] = values
    out.flags.writeable = False
    return out


def differences(x: np.ndarray) -> np.ndarray:
    """The map ``D`` from bead rates (velocities, accelerations, ...) to rates of ``q``.

    Shape (N,) -> (N+1,): ``u_0``'s rate, the differences ``x_{i-1} - x_i``, ``u_{N-1}``'s rate.
    """
    out = np.empty(x.shape[0] + 1)
    out[0] = x[0]
    out[1:-1] = x[:-1] - x[1:]
    out[-1] = x[-1]
    return out


def _hermite_monomials(order):
    """Monomial coefficients of the two-point Hermite basis matching derivatives 0..order-1.

    Row ``2 k + e`` (``e = 0`` start, ``e = 1`` end) is the polynomial weighting ``h**k`` times
    the k-th derivative at that end; computed in exact rational arithmetic.
    """
    degree = 2 * order - 1
    rows = []
    for k in range(order):
        for x0 in (0, 1):
            # conditions: d^j/dx^j p(x0) = [j == k] at its end, 0 at the other end
            rows.append((k, x0))
    system = []
    for j in range(order):
        for x0 in (0, 1):
            system.append([Fraction(0) if p < j else
                           Fraction(_falling(p, j)) * Fraction(x0) ** (p - j) for p in range(degree + 1)])
    # invert the (degree+1) x (degree+1) system exactly (Gauss-Jordan on fractions)
    n = degree + 1
    aug = [row[:] + [Fraction(int(i == r)) for i in range(n)] for r, row in enumerate(system)]
    for col in range(n):
        pivot = next(r for r in range(col, n) if aug[r][col] != 0)
        aug[col], aug[pivot] = aug[pivot], aug[col]
        inv = 1 / aug[col][col]
        aug[col] = [v * inv for v in aug[col]]
        for r in range(n):
            if r != col and aug[r][col] != 0:
                factor = aug[r][col]
                aug[r] = [a - factor * b for a, b in zip(aug[r], aug[col], strict=True)]
    inverse = [row[n:] for row in aug]
    # column c of the inverse holds the polynomial meeting condition c
    conditions = [(j, x0) for j in range(order) for x0 in (0, 1)]
    out = np.empty((n, n))
    for r, (k, x0) in enumerate(rows):
        c = conditions.index((k, x0))
        out[r] = [float(inverse[p][c]) for p in range(n)]
    return out


def _falling(p, j):
    out = 1
    for i in range(j):
        out *= p - i
    return out


#: Septic Hermite basis: row 2k weighs ``h**k y^(k)(0)``, row 2k+1 ``h**k y^(k)(1)``;
#: columns are the coefficients of ``x**0 .. x**7``.
SEPTIC = _hermite_monomials(4)
#: d/dx of each septic basis polynomial, as coefficients of ``x**0 .. x**7`` (last is 0).
SEPTIC_DERIVATIVE = np.column_stack([SEPTIC[:, 1:] * np.arange(1, 8), np.zeros(8)])


class Step:
    """One accepted step as observers and offline analyses see it.

    A read-only view of the dense output on ``[t_old, t]``, in the caller's units. Every
    method takes ``t`` as a scalar or an array of times in that interval (default: ``t``);
    a time outside it is an error, not an extrapolation.

    Attributes
    ----------
    index : int
        Step number, from 1.
    t_old, t : float
        Start and end of the step (caller's time units). ``t`` may lie before the end of the
        solver's step, ``t_solver``, when a stop rule cut the run inside it.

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
        self.t_old = old.t * scales.time
        self.t_solver = new.t * scales.time
        self.t = self.t_solver if t_end is None else float(t_end)
        self._h = new.t - old.t
        self._poly = {}
        self._end = {}

    def __repr__(self):
        return f"Step(index={self.index}, t_old={self.t_old:.6g}, t={self.t:.6g})"

    def x_of(self, t):
        """Normalised position ``x = (t - t_old) / (t_solver - t_old)`` of ``t``."""
        if self.t_solver == self.t_old:
            return np.zeros(np.shape(t))
        return (np.asarray(t, dtype=float) - self.t_old) / (self.t_solver - self.t_old)

    def t_of(self, x):
        """Inverse of :meth:`x_of`."""
        return self.t_old + np.asarray(x) * (self.t_solver - self.t_old)

    def _polynomials(self, which):
        """Monomial coefficients in ``x``, shape (M, 8), of ``q`` (M = N+1) or ``v`` (M = N)."""
        if which not in self._poly:
            h = self._h
            o, n = self.old, self.new
            if which == "q":
                data = np.stack([o.q, n.q, h * differences(o.v), h * differences(n.v),
                                 h**2 * differences(o.a), h**2 * differences(n.a),
                                 h**3 * differences(o.jerk), h**3 * differences(n.jerk)], axis=1)
                self._poly[which] = data @ SEPTIC
            else:
                moved = displacements_from_q(n.q - o.q)
                # a bead with no motion data at either end did not move: keep its zeros exact
                still = ((o.v == 0) & (n.v == 0) & (o.a == 0) & (n.a == 0) & (o.jerk == 0)
                         & (n.jerk == 0))
                moved[still] = 0.0
                zero = np.zeros_like(o.v)
                data = np.stack([zero, moved / h if h > 0 else zero, o.v, n.v, h * o.a, h * n.a,
                                 h**2 * o.jerk, h**2 * n.jerk], axis=1)
                self._poly[which] = data @ SEPTIC_DERIVATIVE
        return self._poly[which]

    def _evaluate(self, which, t, rows):
        """``q`` or ``v`` (scaled units) at ``t`` (caller's units), restricted to ``rows``."""
        t = self.t if t is None else t
        if np.ndim(t) == 0 and (t == self.t_old or t == self.t_solver):
            # a step end: the record itself (what the interpolant returns there)
            key = (which, t == self.t_old)
            if key not in self._end:
                record = self.old if t == self.t_old else self.new
                self._end[key] = record.q if which == "q" else record.v
            values = self._end[key]
            return values if rows is None else values[rows]
        t = np.asarray(t, dtype=float)
        flat = np.atleast_1d(t)
        span = self.t - self.t_old
        slack = 1e-12 * max(abs(self.t), abs(self.t_old), 1e-300) + 1e-12 * span
        if np.any(~(flat >= self.t_old - slack)) or np.any(~(flat <= self.t + slack)):
            raise ValueError(f"t must lie in this step, [{self.t_old!r}, {self.t!r}]; got "
                             f"values from {flat.min()!r} to {flat.max()!r}")
        x = self.x_of(flat)
        powers = x[None, :] ** np.arange(8)[:, None]
        poly = self._polynomials(which)
        poly = poly if rows is None else poly[rows]
        out = poly @ powers
        # the end points exactly, whatever the rounding of the basis coefficients
        for x_end, record in ((0.0, self.old), (1.0, self.new)):
            at = x == x_end
            if at.any():
                values = record.q if which == "q" else record.v
                out[..., at] = (values if rows is None else values[rows])[..., None]
        return out[..., 0] if t.ndim == 0 else out

    def _contact_rows(self, contacts):
        """Rows of ``q`` holding the selected contacts, and their precompression."""
        if contacts is None:
            return slice(1, -1), self.precompression
        index = np.arange(len(self.precompression))[contacts]
        return index + 1, self.precompression[index]

    def active_contacts(self) -> tuple[int, int]:
        """Contacts ``lo .. hi-1`` outside which the compression is constant over the step.

        Beyond the non-zero spans of both records nothing moves (beads ahead of a pulse are
        exactly at rest), so detectors can skip those contacts.
        """
        lo, hi = self.n_contacts, 0
        for record in (self.old, self.new):
            (_, fq, q), *beads = record.spans()
            if q.size:   # q[j] belongs to contact j - 1
                lo, hi = min(lo, fq - 1), max(hi, fq + q.size - 1)
            for _, first, values in beads:   # bead i touches contacts i - 1 and i
                if values.size:
                    lo, hi = min(lo, first - 1), max(hi, first + values.size)
        return max(lo, 0), min(hi, self.n_contacts)

    @property
    def n_contacts(self) -> int:
        return len(self.precompression)

    def state_vector(self, t):
        """The engine's state vector ``z`` (scaled units) at a scalar ``t`` (caller's units)."""
        q = self._evaluate("q", t, None)
        z = np.empty(2 * q.shape[0] - 1)
        z[0:-1:2], z[1:-1:2], z[-1] = q[:-1], self._evaluate("v", t, None), q[-1]
        return z

    def compression_polynomials(self, contacts=None) -> np.ndarray:
        """Monomial coefficients of each contact's compression in ``x`` (:meth:`x_of`).

        ``compression_i(t) = sum_k p[i, k] x**k`` (caller's length units), shape (M, 8) for
        the M selected contacts: the exact polynomial behind :meth:`compressions`, for
        locating its zeros as roots.
        """
        rows, delta = self._contact_rows(contacts)
        p = self._polynomials("q")[rows].copy()
        p[..., 0] += delta
        return p * self.scales.length

    def velocities(self, t=None, beads=None):
        """Velocities at ``t``: shape (N,) for a scalar ``t``, (N, len(t)) for an array.

        ``beads`` (an index, slice or index array) restricts the result to those beads.
        """
        return self._evaluate("v", t, beads) * self.scales.velocity

    def accelerations(self, t=None, beads=None):
        """Accelerations at a scalar ``t``, shape (N,) (or the ``beads`` selected).

        The time derivative of the velocity interpolant; the recorded value at a step end.
        """
        return self._velocity_derivative(t, beads, 1)

    def jerks(self, t=None, beads=None):
        """Time derivatives of the accelerations at a scalar ``t``, shaped like
        :meth:`accelerations`; the recorded value at a step end."""
        return self._velocity_derivative(t, beads, 2)

    def _velocity_derivative(self, t, beads, order):
        t = self.t if t is None else float(t)
        unit = self.scales.velocity / self.scales.time**order
        for t_end, record in ((self.t_old, self.old), (self.t_solver, self.new)):
            if t == t_end:
                values = record.a if order == 1 else record.jerk
                return (values if beads is None else values[beads]) * unit
        self._evaluate("v", t, beads)   # checks that t lies in the step
        x = float(self.x_of(t))
        poly = self._polynomials("v")
        poly = poly if beads is None else poly[beads]
        k = np.arange(order, 8)
        falling = k if order == 1 else k * (k - 1)
        slope = poly[..., order:] @ (falling * x ** (k - order))
        return slope / self._h**order * unit

    def compressions(self, t=None, contacts=None):
        """Signed compressions ``Delta_i + u_i - u_{i+1}``; shape (N-1,) or (N-1, len(t))."""
        rows, delta = self._contact_rows(contacts)
        w = self._evaluate("q", t, rows)
        delta = np.asarray(delta)
        return (w + (delta if w.ndim == delta.ndim else delta[..., None])) * self.scales.length

    def overlaps(self, t=None, contacts=None):
        """Overlaps ``max(compression, 0)``, shaped like :meth:`compressions`."""
        return np.maximum(self.compressions(t, contacts), 0.0)

    def displacements(self, t=None):
        """Absolute displacements; shape (N,) or (N, len(t))."""
        return displacements_from_q(self._evaluate("q", t, None)) * self.scales.length
