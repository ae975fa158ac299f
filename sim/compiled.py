"""Compiled kernels (numba) for the fixed-step schemes: forces and whole splitting steps.

One implementation per kernel, checked against the vectorised NumPy one of
:mod:`sim.model` in the tests. Common exponents take exact fast paths instead of ``pow``
(``overlap**(n-1)`` for n = 2, 5/2, 3, 4, 5 by multiplications and one square root), which is
where a generic power spends most of a contact's cost.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from sim.model import ChainODE

#: exponent -> fast-path code (0: generic power)
FAST_EXPONENTS = {2.0: 1, 2.5: 2, 3.0: 3, 4.0: 4, 5.0: 5}


@numba.njit(cache=True)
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
    return d**nm1


@numba.njit(cache=True)
def accelerations(z, delta, nm1, na, code, uniform, inv_m, w_ext, wall, out, force):
    """Bead accelerations into ``out`` (N,) from the interleaved state ``z`` (2N+1,).

    ``na = n a`` per contact; ``uniform`` the fast-path code shared by every contact (-1 if
    they differ); ``wall = [has_left, nL - 1, nL aL, deltaL, has_right, ...]``; ``force``
    (N-1,) is scratch space. Two passes without branches on the overlap (a
    non-positive overlap is clamped to 0, whose power is 0), so the loops vectorise.
    """
    n_beads = out.shape[0]
    if uniform == 2:   # Hertz: one loop without a branch, which the compiler vectorises
        for i in range(n_beads - 1):
            d = max(delta[i] + z[2 * i + 2], 0.0)
            force[i] = na[i] * d * math.sqrt(d)
    elif uniform >= 0:
        for i in range(n_beads - 1):
            d = max(delta[i] + z[2 * i + 2], 0.0)
            force[i] = na[i] * _power(d, uniform, nm1[i])
    else:
        for i in range(n_beads - 1):
            d = max(delta[i] + z[2 * i + 2], 0.0)
            force[i] = na[i] * _power(d, code[i], nm1[i])
    out[0] = w_ext[0] - force[0]
    for i in range(1, n_beads - 1):
        out[i] = w_ext[i] + force[i - 1] - force[i]
    out[n_beads - 1] = w_ext[n_beads - 1] + force[n_beads - 2]
    if wall[0] != 0.0:
        d = wall[3] - z[0]
        if d > 0.0:
            out[0] += wall[2] * d ** wall[1]
    if wall[4] != 0.0:
        d = wall[7] + z[2 * n_beads]
        if d > 0.0:
            out[n_beads - 1] -= wall[6] * d ** wall[5]
    for i in range(n_beads):
        out[i] *= inv_m[i]


@numba.njit(cache=True)
def splitting_step(z, h, kinds, coefs, acc, have_acc, delta, nm1, na, code, uniform, inv_m,
                   w_ext, wall, force):
    """One kick/drift composition in place on ``z``; returns (have_acc, force evaluations).

    ``kinds[k]`` is 0 for a kick ``v += c h a`` and 1 for a drift ``q += c h D v``; ``acc``
    holds the accelerations at the current ``z`` when ``have_acc``.
    """
    n_beads = acc.shape[0]
    evaluations = 0
    for k in range(kinds.shape[0]):
        c = coefs[k] * h
        if kinds[k] == 0:
            if not have_acc:
                accelerations(z, delta, nm1, na, code, uniform, inv_m, w_ext, wall, acc, force)
                evaluations += 1
                have_acc = True
            for i in range(n_beads):
                z[2 * i + 1] += c * acc[i]
        else:
            previous = z[1]
            z[0] += c * previous
            for i in range(1, n_beads):
                v = z[2 * i + 1]
                z[2 * i] += c * (previous - v)
                previous = v
            z[2 * n_beads] += c * previous
            have_acc = False
    return have_acc, evaluations


@numba.njit(cache=True)
def contact_crossed(z_old, z_new, delta):
    """True when some contact's compression changed strict sign (a contact opened or closed)."""
    for i in range(delta.shape[0]):
        before = delta[i] + z_old[2 * i + 2]
        after = delta[i] + z_new[2 * i + 2]
        if (before > 0.0 and after < 0.0) or (before < 0.0 and after > 0.0):
            return True
    return False


class Kernel:
    """The compiled kernels' view of a :class:`sim.model.ChainODE` (arrays laid out once)."""

    def __init__(self, system: ChainODE):
        chain = system.chain
        n = chain.exponents
        self.delta = np.ascontiguousarray(chain.precompression)
        self.nm1 = np.ascontiguousarray(n - 1.0)
        self.na = np.ascontiguousarray(n * chain.prefactors)
        self.code = np.array([FAST_EXPONENTS.get(float(x), 0) for x in n], dtype=np.int64)
        self.uniform = int(self.code[0]) if np.all(self.code == self.code[0]) else -1
        self.inv_m = 1.0 / chain.masses
        self.w_ext = np.ascontiguousarray(chain.external_force, dtype=float)
        wall = np.zeros(8)
        for offset, w in ((0, chain.left_wall), (4, chain.right_wall)):
            if w is not None:
                wall[offset:offset + 4] = (1.0, w.exponent - 1.0, w.exponent * w.prefactor,
                                           w.precompression)
        self.wall = wall
        self.force = np.empty(len(n))

    def accelerations(self, z, out=None):
        out = np.empty(self.inv_m.shape[0]) if out is None else out
        accelerations(z, self.delta, self.nm1, self.na, self.code, self.uniform, self.inv_m,
                      self.w_ext, self.wall, out, self.force)
        return out

    def step(self, z, h, kinds, coefs, acc, have_acc):
        return splitting_step(z, h, kinds, coefs, acc, have_acc, self.delta, self.nm1, self.na,
                              self.code, self.uniform, self.inv_m, self.w_ext, self.wall,
                              self.force)

    def crossed(self, z_old, z_new):
        return contact_crossed(z_old, z_new, self.delta)
