"""The equations of motion as a first-order system in relative coordinates.

Far behind a pulse the overlaps are tiny differences of large displacements (docs/model.md §8),
so the state holds the relative displacements ``w_i = u_i - u_{i+1}`` directly instead of
the ``u_i``. The state vector ``z`` (length ``2N + 1``) interleaves coordinates and
velocities so that the Jacobian is tridiagonal:

    z = [q_0, v_0, q_1, v_1, ..., q_{N-1}, v_{N-1}, u_{N-1}],
    q_0 = u_0,   q_i = w_{i-1} = u_{i-1} - u_i  (1 <= i < N).

The last entry integrates ``u_{N-1}`` on its own (``du_{N-1}/dt = v_{N-1}``) so that a right
wall, whose overlap needs the absolute position of the last bead, keeps the Jacobian banded.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse

from sim import kernels
from sim.chain import Chain
from sim.compiled import Kernel


def displacements_from_q(q: np.ndarray) -> np.ndarray:
    """Absolute displacements from ``q = (u_0, w_0, ..., w_{N-2}[, u_{N-1}])``, first axis N.

    ``u_i = u_0 - sum_{k<i} w_k``; works along the first axis of a 2-D array too.
    """
    n = q.shape[0] - 1
    u = np.empty((n, *q.shape[1:]))
    u[0] = q[0]
    u[1:] = q[0] - np.cumsum(q[1:n], axis=0)
    return u


class ChainODE:
    """Right-hand side, Jacobian and energies of a chain, in the units of ``chain``.

    The engine builds it from the scaled chain (:meth:`sim.units.Scales.scale_chain`).
    ``n_fev`` and ``n_jev`` count calls of :meth:`rhs` and of the Jacobians. Forces come from
    the compiled kernels (:class:`sim.compiled.Kernel`, the contact law's one implementation);
    the stiffnesses, the jerk and the energies are derived from them here.

    Parameters
    ----------
    chain : Chain
        Masses, exponents, prefactors, precompression, external forces and walls.
    """

    def __init__(self, chain: Chain):
        self.chain = chain
        self.n_beads = chain.n_beads
        self.size = 2 * self.n_beads + 1
        self.m = chain.masses
        uniform = np.all(chain.exponents == chain.exponents[0])
        # a scalar exponent lets NumPy use a faster power than an array of equal exponents
        self.n = float(chain.exponents[0]) if uniform else chain.exponents
        self.delta = chain.precompression
        self.w_ext = chain.external_force
        self.left = chain.left_wall
        self.right = chain.right_wall
        self.has_external = bool(np.any(self.w_ext != 0))
        self.kernel = Kernel(chain)
        self.n_fev = 0
        self.n_jev = 0
        self.n_fev_output = 0
        self._ab = np.zeros((3, self.size))
        # constant entries of the banded Jacobian: dq/dt rows depend on v with +-1
        self._ab[0, 1] = 1.0                   # dq_0/dt = v_0
        self._ab[0, 3:2 * self.n_beads:2] = -1.0   # dq_i/dt = v_{i-1} - v_i
        self._ab[2, 1:2 * self.n_beads - 2:2] = 1.0
        self._ab[2, 2 * self.n_beads - 1] = 1.0    # du_{N-1}/dt = v_{N-1}

    # ------------------------------------------------------------ conversions
    def pack(self, u, v) -> np.ndarray:
        """State vector ``z`` from displacements and velocities, each shape (N,)."""
        z = np.empty(self.size)
        z[0] = u[0]
        z[2:2 * self.n_beads:2] = u[:-1] - u[1:]
        z[1:2 * self.n_beads:2] = v
        z[-1] = u[-1]
        return z

    def compressions(self, z) -> np.ndarray:
        """Signed compressions ``Delta_i + u_i - u_{i+1}``, shape (N-1,) (positive: overlap)."""
        return self.delta + z[2:2 * self.n_beads:2]

    def velocities(self, z) -> np.ndarray:
        return z[1:2 * self.n_beads:2]

    def displacements(self, z) -> np.ndarray:
        """Absolute displacements, shape (N,), rebuilt from ``u_0`` and the ``w_i``."""
        return displacements_from_q(z[:2 * self.n_beads + 1:2])

    # ------------------------------------------------------------------ forces
    def _forces(self, z):
        """Compressions, contact forces and the wall forces (each 0 without a wall)."""
        self.kernel.forces(np.ascontiguousarray(z, dtype=float))
        return self._kept_forces(z)

    def _kept_forces(self, z):
        """The forces the kernel last evaluated (at ``z``), as :meth:`_forces` gives them."""
        f_left, f_right = (float(f) for f in self.kernel.wall_force)
        return (self.compressions(z), self.kernel.force[:self.n_beads - 1].copy(), f_left,
                f_right)

    def accelerations(self, z) -> np.ndarray:
        """Bead accelerations, shape (N,)."""
        return self.kernel.accelerations(np.ascontiguousarray(z, dtype=float))

    def rhs(self, t, z) -> np.ndarray:
        """``dz/dt``, shape (2N+1,)."""
        self.n_fev += 1
        out = np.empty(self.size)
        v = z[1:2 * self.n_beads:2]
        out[0] = v[0]
        out[2:2 * self.n_beads:2] = v[:-1] - v[1:]
        out[1:2 * self.n_beads:2] = self.accelerations(z)
        out[-1] = v[-1]
        return out

    def _stiffnesses(self, z, forces=None):
        compression, force, f_left, f_right = self._forces(z) if forces is None else forces
        k = kernels.contact_stiffness(compression, force, self.n)
        k_left = k_right = 0.0
        if self.left is not None:
            k_left = float(kernels.contact_stiffness(self.left.precompression - z[0], f_left,
                                                     self.left.exponent))
        if self.right is not None:
            k_right = float(kernels.contact_stiffness(self.right.precompression + z[-1],
                                                      f_right, self.right.exponent))
        return k, k_left, k_right

    def jerk(self, z, forces=None) -> np.ndarray:
        """Time derivative of the accelerations, shape (N,): ``sum_j (da_i/dq_j) dq_j/dt``.

        Feeds the septic Hermite dense output (:mod:`sim.dense`).
        """
        k, k_left, k_right = self._stiffnesses(z, forces)
        v = z[1:2 * self.n_beads:2]
        rate = k * (v[:-1] - v[1:])          # d(force_i)/dt
        jerk = np.zeros(self.n_beads)
        jerk[:-1] -= rate
        jerk[1:] += rate
        jerk[0] -= k_left * v[0]
        jerk[-1] -= k_right * v[-1]
        return jerk / self.m

    def bead_motion(self, z, beads):
        """Accelerations and jerks of the selected beads only, each shape (B,); O(B) work.

        What a probe needs at a step end, without the whole chain's forces.
        """
        return self.kernel.bead_motion(np.ascontiguousarray(z, dtype=float), beads)

    def jac_banded(self, t, z) -> np.ndarray:
        """Jacobian in LAPACK banded form, shape (3, 2N+1): ``ab[1 + i - j, j] = J[i, j]``."""
        self.n_jev += 1
        k, k_left, k_right = self._stiffnesses(z)
        ab = self._ab.copy()
        nb = self.n_beads
        # row 2i+1 (dv_i/dt): column 2i is q_i (w_{i-1} for i >= 1, u_0 for i = 0)
        ab[2, 2:2 * nb:2] = k / self.m[1:]
        ab[2, 0] = -k_left / self.m[0]
        # column 2i+2 is q_{i+1} = w_i (for i = N-1: u_{N-1}, the right wall)
        ab[0, 2:2 * nb:2] = -k / self.m[:-1]
        ab[0, 2 * nb] = -k_right / self.m[-1]
        return ab

    def jac_sparse(self, t, z):
        """The same Jacobian as a CSC sparse matrix (for Radau and BDF)."""
        ab = self.jac_banded(t, z)
        return scipy.sparse.dia_matrix((ab, [1, 0, -1]), shape=(self.size, self.size)).tocsc()

    def step_end(self, z):
        """Accelerations, jerk and total energy at a recorded state, from one force evaluation.

        Counted in ``n_fev_output``, apart from the solver's own evaluations.
        """
        self.n_fev_output += 1
        acc = self.accelerations(z)
        forces = self._kept_forces(z)
        return acc, self.jerk(z, forces), self.total_energy(z, forces)

    # --------------------------------------------------------------- energies
    def kinetic_energy(self, z) -> np.ndarray:
        """Kinetic energy of each bead, shape (N,)."""
        return kernels.kinetic_energy(self.velocities(z), self.m)

    def potential_energy(self, z, forces=None) -> np.ndarray:
        """Potential energy of each bead-bead contact, shape (N-1,).

        ``a overlap**n = overlap * F / n`` reuses the forces instead of a second power.
        """
        compression, force, _, _ = self._forces(z) if forces is None else forces
        return np.maximum(compression, 0.0) * force / self.n

    def wall_energy(self, z, forces=None) -> float:
        """Potential energy stored in the wall contacts (``overlap F / n`` each)."""
        _, _, f_left, f_right = self._forces(z) if forces is None else forces
        e = 0.0
        if self.left is not None and f_left:
            e += (self.left.precompression - z[0]) * f_left / self.left.exponent
        if self.right is not None and f_right:
            e += (self.right.precompression + z[-1]) * f_right / self.right.exponent
        return e

    def total_energy(self, z, forces=None) -> float:
        """Kinetic + contact + wall energy, minus the work of the external forces."""
        forces = self._forces(z) if forces is None else forces
        e = float(np.sum(self.kinetic_energy(z)) + np.sum(self.potential_energy(z, forces)))
        e += self.wall_energy(z, forces)
        if self.has_external:
            e -= float(np.dot(self.w_ext, self.displacements(z)))
        return e
