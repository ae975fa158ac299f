"""Gap events: every zero crossing of a contact's compression, located on the dense output.

The compression ``Delta_i + u_i - u_{i+1}`` of each contact is, within a step, an exact
septic polynomial in time (:meth:`sim.Step.compression_polynomials`). Each step, one vectorised test
keeps the contacts whose compression can reach zero in the step: a polynomial lies inside
the convex hull of its Bernstein coefficients, so one whose eight coefficients share a sign
has no root. For the few contacts left the crossings are the real roots of the polynomial,
polished by Newton's method to the precision of the arithmetic. Two
crossings inside one step (the compression dips through zero and back) are therefore found,
which scipy's end-point sign test misses.

Hysteresis: a contact counts as closed above ``+eps`` and open below ``-eps``, with
``eps = tolerance * L`` (``L`` the engine's length scale, :mod:`sim.units`). A gap event is a
change between open and closed, placed at the zero crossing; touching beads at rest
(compression exactly 0) and rounding noise inside the band produce no events; the first
departure of touching beads from the band sets the state without an event, so a contact's
events alternate from then on. A crossing whose far side stays inside the band until a
later step is still placed at the crossing: each contact remembers its last zero crossing
until its state changes.
"""

from __future__ import annotations

import math

import numpy as np

from quasiparticle.detector import Detector, contact_state


class GapEvents(Detector):
    """Detect ``gap_open`` and ``gap_close`` events on every contact.

    Parameters
    ----------
    tolerance : float
        Half-width of the hysteresis band in units of the engine's length scale (the
        scene's overlap scale); default 1e-9, far above the solver's absolute tolerance.
    """

    name = "gaps"

    def __init__(self, tolerance=1e-9):
        super().__init__()
        if not tolerance > 0:
            raise ValueError(f"tolerance must be > 0; got {tolerance}")
        self.tolerance = float(tolerance)
        self.state = None

    def _prepare(self, chain, state):
        self.state = None  # set from the first step, which knows the length scale
        self.last_root = np.full(chain.n_contacts, np.nan)   # time of the last crossing
        self.last_rate = np.zeros(chain.n_contacts)          # d(compression)/dt there

    def update(self, step):
        eps = self.tolerance * step.scales.length
        if self.state is None:
            self.state = contact_state(np.zeros(self.chain.n_contacts, dtype=np.int8),
                                       step.compressions(step.t_old), eps)
        c_end = step.compressions()
        walked = np.zeros(self.chain.n_contacts, dtype=bool)
        lo, hi = step.active_contacts()
        slopes = {}
        if hi > lo:
            p = step.compression_polynomials(slice(lo, hi))
            x_end = float(step.x_of(step.t))
            b = MONOMIAL_TO_BERNSTEIN.T @ p.T            # (8, M): Bernstein coefficients
            b[0] = step.compressions(step.t_old)[lo:hi]  # the ends exactly as recorded
            b[7] = step.compressions(step.t_solver)[lo:hi]
            low, high = b.min(axis=0), b.max(axis=0)
            state = self.state[lo:hi]
            # the compression may cross zero (tracked even inside the band, for the time of
            # the crossing), or may leave the band on the side opposite to the state
            candidates = np.flatnonzero(
                ((low < 0) & (high > 0) & (state != 0))
                | ((state >= 0) & (low < -eps)) | ((state <= 0) & (high > eps)))
            if candidates.size:
                changes = np.count_nonzero(np.diff(np.sign(b[:, candidates]), axis=0), axis=0)
                for k, n_changes in zip(candidates.tolist(), changes.tolist(), strict=True):
                    self._walk(step, lo + k, p[k].tolist(), x_end, eps, n_changes)
                walked[lo + candidates] = True
            slopes = p[:, 1]
        # the others keep their sign through the step; one that leaves the band on the far
        # side of an earlier crossing changes state at that crossing
        sign = np.where(c_end > eps, 1, np.where(c_end < -eps, -1, 0)).astype(np.int8)
        update = ~walked & (sign != 0)
        for i in np.flatnonzero(update & (self.state == -sign)).tolist():
            rate = slopes[i - lo] / (step.t_solver - step.t_old) if lo <= i < hi else 0.0
            self._crossed(step, i, int(sign[i]), rate)
        self.state[update] = sign[update]

    def _walk(self, step, i, poly, x_end, eps, sign_changes):
        """Follow contact ``i`` (``poly``: a list of coefficients) through ``[0, x_end]``."""
        edges = [0.0, *polynomial_roots(poly, x_end, sign_changes), x_end]
        slope = [k * c for k, c in enumerate(poly)][1:]
        duration = step.t_solver - step.t_old
        for j in range(len(edges) - 1):
            if j > 0:  # edges[j] is a crossing
                self.last_root[i] = step.t_of(edges[j])
                self.last_rate[i] = horner(slope, edges[j]) / duration
            # a stretch between crossings has one sign; judge it by its largest magnitude
            a, b = edges[j], edges[j + 1]
            value = max((horner(poly, a + (b - a) * f) for f in _STRETCH_SAMPLES), key=abs)
            if abs(value) <= eps:
                continue
            sign = 1 if value > 0 else -1
            if self.state[i] == -sign:
                self._crossed(step, i, sign, horner(slope, 0.0) / duration)
            elif self.state[i] != sign:
                self.last_root[i] = np.nan
            self.state[i] = sign

    def _crossed(self, step, i, sign, rate_at_start):
        """Emit contact ``i`` entering state ``sign`` at its last crossing, and forget it.

        Without a recorded crossing (it fell between two steps, within rounding of the step
        end) the event is placed at the start of this step.
        """
        t, rate = self.last_root[i], self.last_rate[i]
        if np.isnan(t):
            t, rate = step.t_old, rate_at_start
        self._emit(t, "gap_close" if sign > 0 else "gap_open", contact=i, bead=i, first=i,
                   last=i + 1, velocity=rate)
        self.last_root[i] = np.nan


#: Where a stretch between two crossings is sampled for its largest magnitude.
_STRETCH_SAMPLES = (0.5, 0.125, 0.25, 0.375, 0.625, 0.75, 0.875)

#: ``b = p @ MONOMIAL_TO_BERNSTEIN``: Bernstein coefficients on [0, 1] of a degree-7
#: polynomial ``sum_k p_k x**k``, ``b_j = sum_{k<=j} C(j, k) / C(7, k) p_k``.
MONOMIAL_TO_BERNSTEIN = np.array([[math.comb(j, k) / math.comb(7, k) if k <= j else 0.0
                                   for j in range(8)] for k in range(8)])


def horner(coef, x):
    """``sum_k coef[k] x**k`` for a list of coefficients and a float (plain Python: fast)."""
    out = 0.0
    for c in reversed(coef):
        out = out * x + c
    return out


def polynomial_roots(poly, x_end, sign_changes):
    """Real roots of ``sum_k poly[k] x**k`` in ``(0, x_end]``, sorted, to rounding precision.

    With ``sign_changes == 1`` (one sign change of the Bernstein coefficients on [0, 1]) the
    polynomial has exactly one root in [0, 1], found by safeguarded Newton iteration;
    otherwise all roots come from the companion matrix and are polished by Newton's method.
    """
    coef = list(poly)
    while coef and coef[-1] == 0.0:
        coef.pop()
    if len(coef) < 2:
        return []
    slope = [k * c for k, c in enumerate(coef)][1:]
    if sign_changes == 1:
        lo, hi = 0.0, 1.0
        f_lo = horner(coef, lo)
        x = 0.5
        for _ in range(100):
            f = horner(coef, x)
            if f == 0.0:
                break
            if (f < 0) == (f_lo < 0):
                lo, f_lo = x, f
            else:
                hi = x
            df = horner(slope, x)
            step_x = x - f / df if df != 0.0 else None
            x_new = step_x if step_x is not None and lo < step_x < hi else 0.5 * (lo + hi)
            if abs(x_new - x) <= 4e-16 * max(abs(x), 1e-300) or hi - lo <= 4e-16:
                x = x_new
                break
            x = x_new
        return [x] if 0.0 < x <= x_end else []
    roots = np.roots(coef[::-1])
    scale = max(1.0, float(np.abs(roots).max())) if roots.size else 1.0
    real = roots[np.abs(roots.imag) <= 1e-7 * scale].real
    real = [float(r) for r in real if -1e-9 < r < x_end * (1 + 1e-9) + 1e-12]
    polished = []
    for r in real:
        for _ in range(3):
            df = horner(slope, r)
            if df == 0.0:
                break
            r -= horner(coef, r) / df
        if 0.0 < r <= x_end:
            polished.append(r)
    polished.sort()
    # a crossing changes sign: this drops tangential touches (double roots) and the real
    # parts of near-real complex pairs
    out = []
    for r in polished:
        d = 1e-9 * max(1.0, abs(r))
        if horner(coef, r - d) * horner(coef, r + d) < 0 and (not out or r - out[-1] > 2 * d):
            out.append(r)
    return out
