"""Compiled kernels (numba) for the fixed-step schemes: forces and whole splitting steps.

One implementation per kernel, checked against the vectorised NumPy one of
:mod:`sim.model` in the tests. Every kernel works on a window of beads ``[lo, hi)`` of the
interleaved state of :mod:`sim.model` (the whole chain is the window ``[0, N)``); the
event-driven active window of :mod:`sim.window` moves those bounds. Inside a window only the
contacts between window beads act; the two edge contacts are kept up to date by the drifts
but exert no force (the window keeps them force-free, :mod:`sim.window`).

Common exponents take exact fast paths instead of ``pow`` (``overlap**(n-1)`` for n = 2, 5/2,
3, 4, 5 by multiplications and one square root), which is where a generic power spends most
of a contact's cost. A kick, the drift after it and the forces the next kick needs run in
one pass over the beads (measured 10-15% faster per step than separate passes); the first
force evaluation of a step is a branch-free pass of its own, which the compiler vectorises.
The kernels take no part in reference counting (``_nrt=False``): with it, every call of a
small kernel cost ~40 ns of atomic operations, which dominated the steps of a small window.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from sim.model import ChainODE

#: exponent -> fast-path code (0: generic power)
FAST_EXPONENTS = {2.0: 1, 2.5: 2, 3.0: 3, 4.0: 4, 5.0: 5}


@numba.njit(cache=True, _nrt=False)
def _power(d, code, nm1):
    if code == 2:
        return d * math.sqrt(d)
    if code == 3:
        return d * d
    if code == 1:
        return d
    if code == 4:
        return d * d * d
    if code == 5:
        d2 = d * d
        return d2 * d2
    if d <= 0.0:   # an open contact: skip the generic power, the costliest call here
        return 0.0
    return math.pow(d, nm1)


@numba.njit(cache=True, _nrt=False)
def contact_forces(z, lo, hi, delta, nm1, na, code, uniform, wall, force, wall_force):
    """Forces ``n a overlap**(n-1)`` of the contacts between window beads, into ``force``.

    ``force[i]`` is the contact between beads i and i+1, written for ``lo <= i < hi - 1``;
    ``wall_force`` (2,) the left and right wall forces (0 unless the window reaches that end).
    Without branches on the overlap (a non-positive overlap is clamped to 0, whose power is 0),
    so the loops vectorise.
    """
    if uniform == 2:   # Hertz: one loop without a branch, which the compiler vectorises
        for i in range(lo, hi - 1):
            d = max(delta[i] + z[2 * i + 2], 0.0)
            force[i] = na[i] * d * math.sqrt(d)
    elif uniform >= 0:
        for i in range(lo, hi - 1):
            d = max(delta[i] + z[2 * i + 2], 0.0)
            force[i] = na[i] * _power(d, uniform, nm1[i])
    else:
        for i in range(lo, hi - 1):
            d = max(delta[i] + z[2 * i + 2], 0.0)
            force[i] = na[i] * _power(d, code[i], nm1[i])
    _wall_forces(z, lo, hi, wall, wall_force)


@numba.njit(cache=True, _nrt=False)
def _wall_forces(z, lo, hi, wall, wall_force):
    n_beads = (z.shape[0] - 1) // 2
    wall_force[0] = 0.0
    wall_force[1] = 0.0
    if wall[0] != 0.0 and lo == 0:
        d = wall[3] - z[0]
        if d > 0.0:
            wall_force[0] = wall[2] * math.pow(d, wall[1])
    if wall[4] != 0.0 and hi == n_beads:
        d = wall[7] + z[2 * n_beads]
        if d > 0.0:
            wall_force[1] = wall[6] * math.pow(d, wall[5])


@numba.njit(cache=True, _nrt=False)
def accelerations(z, lo, hi, chain, force, wall_force, out):
    """Accelerations of the window beads into ``out[lo:hi]`` from one force evaluation."""
    delta, nm1, na, code, uniform, inv_m, w_ext, wall = chain
    contact_forces(z, lo, hi, delta, nm1, na, code, uniform[0], wall, force, wall_force)
    left = 0.0
    for j in range(lo, hi - 1):
        out[j] = (w_ext[j] + left - force[j]) * inv_m[j]
        left = force[j]
    out[hi - 1] = (w_ext[hi - 1] + left) * inv_m[hi - 1]
    out[lo] += wall_force[0] * inv_m[lo]
    out[hi - 1] -= wall_force[1] * inv_m[hi - 1]


@numba.njit(cache=True, _nrt=False)
def _kick(z, lo, hi, c, inv_m, w_ext, force, wall_force):
    left = 0.0
    for j in range(lo, hi - 1):
        right = force[j]
        z[2 * j + 1] += c * (w_ext[j] + left - right) * inv_m[j]
        left = right
    j = hi - 1
    z[2 * j + 1] += c * (w_ext[j] + left) * inv_m[j]
    z[2 * lo + 1] += c * wall_force[0] * inv_m[lo]
    z[2 * j + 1] -= c * wall_force[1] * inv_m[j]


@numba.njit(cache=True, _nrt=False)
def _drift(z, lo, hi, c):
    """``q += c D v`` on the coordinates ``q_lo ... q_hi`` (the two edges included)."""
    n_beads = (z.shape[0] - 1) // 2
    if lo == 0:
        z[0] += c * z[1]
    else:
        z[2 * lo] += c * (z[2 * lo - 1] - z[2 * lo + 1])
    for i in range(lo + 1, hi):
        z[2 * i] += c * (z[2 * i - 1] - z[2 * i + 1])
    if hi == n_beads:
        z[2 * n_beads] += c * z[2 * n_beads - 1]
    else:
        z[2 * hi] += c * (z[2 * hi - 1] - z[2 * hi + 1])


@numba.njit(cache=True, _nrt=False)
def _kick_drift(z, lo, hi, c, d, delta, nm1, na, code, uniform, inv_m, w_ext, wall, force,
                wall_force, with_forces):
    """A kick ``v += c a``, the drift ``q += d D v`` after it and, ``with_forces``, the forces
    at the drifted state, in one pass over the beads (each drifted coordinate's contact force
    is written once its old value has been used by the kick)."""
    n_beads = (z.shape[0] - 1) // 2
    j = lo
    right = force[j] if j < hi - 1 else 0.0
    v = z[2 * j + 1] + c * (w_ext[j] - right + wall_force[0]) * inv_m[j]
    if j == hi - 1:
        v -= c * wall_force[1] * inv_m[j]
    z[2 * j + 1] = v
    if lo == 0:
        z[0] += d * v
    else:
        z[2 * lo] += d * (z[2 * lo - 1] - v)
    previous, left = v, right
    last = hi - 1
    for j in range(lo + 1, hi):
        right = force[j] if j < last else wall_force[1]
        v = z[2 * j + 1] + c * (w_ext[j] + left - right) * inv_m[j]
        z[2 * j + 1] = v
        q = z[2 * j] + d * (previous - v)
        z[2 * j] = q
        if with_forces:
            overlap = max(delta[j - 1] + q, 0.0)
            if uniform == 2:
                force[j - 1] = na[j - 1] * overlap * math.sqrt(overlap)
            else:
                force[j - 1] = na[j - 1] * _power(overlap, uniform if uniform >= 0
                                                  else code[j - 1], nm1[j - 1])
        previous, left = v, right
    if hi == n_beads:
        z[2 * n_beads] += d * previous
    else:
        z[2 * hi] += d * (previous - z[2 * hi + 1])
    if with_forces:
        _wall_forces(z, lo, hi, wall, wall_force)


@numba.njit(cache=True, _nrt=False)
def splitting_step(z, lo, hi, h, kinds, coefs, delta, nm1, na, code, uniform, inv_m, w_ext, wall,
                   force, wall_force, have_force):
    """One kick/drift composition of step ``h`` on the window, in place.

    ``kinds[k]`` is 0 for a kick ``v += c h a`` and 1 for a drift ``q += c h D v``;
    ``force`` holds the forces at the current ``z`` when ``have_force``. Returns
    ``(have_force, force evaluations)``.
    """
    evaluations = 0
    k = 0
    while k < kinds.shape[0]:
        c = coefs[k] * h
        if kinds[k] == 0:
            if not have_force:
                contact_forces(z, lo, hi, delta, nm1, na, code, uniform, wall, force, wall_force)
                evaluations += 1
                have_force = True
            if k + 1 < kinds.shape[0]:   # a drift follows (and a kick after it: its forces)
                have_force = k + 2 < kinds.shape[0]
                _kick_drift(z, lo, hi, c, coefs[k + 1] * h, delta, nm1, na, code, uniform,
                            inv_m, w_ext, wall, force, wall_force, have_force)
                evaluations += int(have_force)
                k += 1
            else:
                _kick(z, lo, hi, c, inv_m, w_ext, force, wall_force)
        else:
            _drift(z, lo, hi, c)
            have_force = False
        k += 1
    return have_force, evaluations


@numba.njit(cache=True, _nrt=False)
def contact_crossed(z_old, z_new, lo, hi, delta, min_change):
    """True when a window contact opened or closed, its compression changing by more than
    ``min_change`` (a zero overlap counts as open: beads that just touch close a contact)."""
    for i in range(lo, hi - 1):
        before = delta[i] + z_old[2 * i + 2]
        after = delta[i] + z_new[2 * i + 2]
        if (before > 0.0) != (after > 0.0) and abs(after - before) > min_change:
            return True
    return False


@numba.njit(cache=True, _nrt=False)
def window_energy(z, lo, hi, delta, nm1, na, code, uniform, wall, masses, exponents, force,
                  have_force, wall_force, w_ext, external):
    """Kinetic and potential energy of the window beads and their contacts.

    Reuses the forces when they are current (``a overlap**n = overlap F / n``); otherwise
    evaluates them (returned as the third value, the number of evaluations). With
    ``external`` forces (whose window is the whole chain) the potential includes their
    work, ``-sum_j F_j u_j``, with ``u_j`` rebuilt from the relative coordinates.
    """
    evaluations = 0
    if not have_force:
        contact_forces(z, lo, hi, delta, nm1, na, code, uniform, wall, force, wall_force)
        evaluations = 1
    kinetic = 0.0
    for j in range(lo, hi):
        v = z[2 * j + 1]
        kinetic += 0.5 * masses[j] * v * v
    potential = 0.0
    for i in range(lo, hi - 1):
        d = max(delta[i] + z[2 * i + 2], 0.0)
        potential += d * force[i] / exponents[i]
    n_beads = masses.shape[0]
    if wall_force[0] != 0.0:
        potential += (wall[3] - z[0]) * wall_force[0] / (wall[1] + 1.0)
    if wall_force[1] != 0.0:
        potential += (wall[7] + z[2 * n_beads]) * wall_force[1] / (wall[5] + 1.0)
    if external:
        u = z[0]
        potential -= w_ext[0] * u
        for j in range(1, n_beads):
            u -= z[2 * j]
            potential -= w_ext[j] * u
    return kinetic, potential, evaluations


class Kernel:
    """The compiled kernels' view of a :class:`sim.model.ChainODE` (arrays laid out once).

    ``chain`` is the tuple the kernels take: ``(delta, n - 1, n a, fast-path codes,
    [uniform code or -1], 1 / m, external forces, walls)`` with ``walls = [has_left,
    nL - 1, nL aL, deltaL, has_right, ...]``.
    """

    def __init__(self, system: ChainODE):
        chain = system.chain
        n = chain.exponents
        code = np.array([FAST_EXPONENTS.get(float(x), 0) for x in n], dtype=np.int64)
        uniform = int(code[0]) if np.all(code == code[0]) else -1
        wall = np.zeros(8)
        for offset, w in ((0, chain.left_wall), (4, chain.right_wall)):
            if w is not None:
                wall[offset:offset + 4] = (1.0, w.exponent - 1.0, w.exponent * w.prefactor,
                                           w.precompression)
        self.n_beads = chain.n_beads
        self.delta = np.ascontiguousarray(chain.precompression, dtype=float)
        self.masses = np.ascontiguousarray(chain.masses, dtype=float)
        self.exponents = np.ascontiguousarray(n, dtype=float)
        self.prefactors = np.ascontiguousarray(chain.prefactors, dtype=float)
        self.chain = (self.delta, np.ascontiguousarray(n - 1.0), np.ascontiguousarray(n * chain.prefactors),
                      code, np.array([uniform], dtype=np.int64), 1.0 / self.masses,
                      np.ascontiguousarray(chain.external_force, dtype=float), wall)
        self.force = np.zeros(max(len(n), 1))
        self.wall_force = np.zeros(2)

    def accelerations(self, z, out=None):
        """Accelerations of every bead, shape (N,)."""
        out = np.empty(self.n_beads) if out is None else out
        accelerations(z, 0, self.n_beads, self.chain, self.force, self.wall_force, out)
        return out

    def forces(self, z):
        """Contact forces of every contact, shape (N-1,) (a view of the kernel's buffer)."""
        delta, nm1, na, code, uniform, _, _, wall = self.chain
        contact_forces(z, 0, self.n_beads, delta, nm1, na, code, uniform[0], wall, self.force,
                       self.wall_force)
        return self.force[:self.n_beads - 1]

    def step(self, z, h, kinds, coefs, have_force, lo=0, hi=None):
        """One composition on the window ``[lo, hi)`` (default the whole chain)."""
        hi = self.n_beads if hi is None else hi
        delta, nm1, na, code, uniform, inv_m, w_ext, wall = self.chain
        return splitting_step(z, lo, hi, h, kinds, coefs, delta, nm1, na, code, uniform[0], inv_m,
                              w_ext, wall, self.force, self.wall_force, have_force)

    def crossed(self, z_old, z_new, lo=0, hi=None, min_change=0.0):
        hi = self.n_beads if hi is None else hi
        return contact_crossed(z_old, z_new, lo, hi, self.delta, min_change)
