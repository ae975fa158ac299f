"""Physics kernels derived from the contact law: stiffnesses and energies (docs/model.md §1, §3).

Plain vectorised NumPy; they work in any consistent units. The forces themselves come from
the compiled kernels (:mod:`sim.compiled`), the law's one implementation.
``compression`` is the signed quantity ``Delta_i + u_i - u_{i+1}``; the overlap is its
positive part, so a negative compression (a gap) carries no force.
"""

from __future__ import annotations

import numpy as np


def contact_stiffness(compression, force, n):
    """Contact stiffness ``dF/d(overlap) = (n-1) F / overlap``; 0 where there is no overlap.

    Taking ``force`` from the force evaluation avoids a second power. For ``n < 2`` the
    stiffness diverges as the overlap goes to 0 (docs/model.md §8); it stays finite here
    because an overlap of exactly 0 has stiffness 0.
    """
    overlap = np.maximum(compression, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        k = (np.asarray(n) - 1.0) * force / overlap
    return np.where(overlap > 0, k, 0.0)


def contact_potential(compression, n, a):
    """Contact potential energy ``a overlap**n``, shape of ``compression``."""
    return a * np.maximum(compression, 0.0) ** n


def kinetic_energy(v, m):
    """Kinetic energy ``m v**2 / 2`` of each bead, shape of ``v``."""
    return 0.5 * m * np.square(v)
