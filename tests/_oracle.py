"""The contact law stated once more, in plain NumPy, as the oracle the compiled kernels (the
engine's one implementation of it, :mod:`sim.compiled`) are tested against.

``F = n a overlap**(n-1)`` on every contact and wall, the overlap being the positive part of
the signed compression (docs/model.md §1); the accelerations sum the contact forces, the
walls' and the external ones over the masses; the jerk sums ``dF/dt = (n-1) F / overlap`` times
each compression's rate.
"""

import numpy as np


def contact_force(compression, n, a):
    """``n a overlap**(n-1)``, 0 for a gap; the shape of ``compression``."""
    overlap = np.maximum(compression, 0.0)
    return n * a * overlap ** (np.asarray(n, dtype=float) - 1.0)


def _motion(chain, u, v, u_last):
    """Forces on each bead and their rates of change, each (N,), from displacements ``u`` and
    velocities ``v`` (N,); a right wall reads the last bead's own coordinate ``u_last`` (the
    state's last entry, :mod:`sim.model`)."""
    compression = chain.precompression + u[:-1] - u[1:]
    force = contact_force(compression, chain.exponents, chain.prefactors)
    with np.errstate(divide="ignore", invalid="ignore"):
        rate = np.where(compression > 0, (chain.exponents - 1) * force / compression, 0.0) \
            * (v[:-1] - v[1:])
    f, df = chain.external_force.astype(float).copy(), np.zeros_like(u)
    f[:-1] -= force
    f[1:] += force
    df[:-1] -= rate
    df[1:] += rate
    # a wall pushes the end bead inwards: its overlap grows as bead 0 moves left, bead N-1 right
    for wall, end, sign, position in ((chain.left_wall, 0, 1.0, u[0]),
                                      (chain.right_wall, -1, -1.0, u_last)):
        if wall is None:
            continue
        d = wall.precompression - sign * position
        if d > 0:
            g = wall.exponent * wall.prefactor * d ** (wall.exponent - 1)
            f[end] += sign * g
            df[end] -= (wall.exponent - 1) * g / d * v[end]
    return f, df


def accelerations(system, z):
    """Accelerations of every bead, (N,), of a :class:`sim.model.ChainODE` state ``z``."""
    f, _ = _motion(system.chain, system.displacements(z), system.velocities(z), z[-1])
    return f / system.chain.masses


def jerks(system, z):
    """Time derivatives of the accelerations, (N,)."""
    _, df = _motion(system.chain, system.displacements(z), system.velocities(z), z[-1])
    return df / system.chain.masses
