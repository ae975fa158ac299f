"""Unit systems: the caller's units, the engine's scaled units, the dissertation's.

The engine integrates in scaled variables of order one (docs/model.md §2), so that a tolerance
means the same thing whatever units the caller chose. With a reference mass ``M`` (bead 0),
contact (``a0``, ``n0``: contact 0) and velocity ``V`` (the largest initial speed),

    L = (V sqrt(M / a0))**(2 / n0),   T = L / V,

and a contact prefactor becomes ``a_i L**n_i / (M V**2)``, which is 1 on the reference contact.
Results are reported in the caller's units by default, and on request in the scaled units or
in the dissertation's "computer units" (time rescaled by ``beta = sqrt(M / (mu n0))``,
``mu = 1e9``; lengths unchanged).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sim import kernels
from sim.chain import Chain, Wall
from sim.state import State

#: The dissertation's time-scale constant, in its SI units.
DISSERTATION_MU = 1e9

UNIT_SYSTEMS = ("user", "scaled", "computer")


@dataclasses.dataclass(frozen=True)
class Units:
    """The size of one unit of time, length and mass of a unit system, in the caller's units."""

    name: str
    time: float
    length: float
    mass: float

    @property
    def velocity(self) -> float:
        return self.length / self.time

    @property
    def energy(self) -> float:
        return self.mass * self.velocity**2

    @property
    def force(self) -> float:
        return self.mass * self.length / self.time**2


@dataclasses.dataclass(frozen=True)
class Scales:
    """The engine's scale factors: mass ``M``, length ``L`` and time ``T`` in user units.

    Build with :meth:`for_scene` (the default of :func:`sim.simulate`) or :meth:`identity`
    (integrate in the caller's units, for comparison).
    """

    mass: float
    length: float
    time: float
    reference_exponent: float  #: n0 of contact 0, for the dissertation's computer units
    reference_mass: float      #: mass of bead 0 (user units), for the same

    @property
    def velocity(self) -> float:
        return self.length / self.time

    @classmethod
    def identity(cls, chain: Chain) -> Scales:
        return cls(1.0, 1.0, 1.0, float(chain.exponents[0]), float(chain.masses[0]))

    @classmethod
    def for_scene(cls, chain: Chain, state: State) -> Scales:
        """Scales from bead 0, contact 0 and the fastest bead of ``state``.

        Without initial velocities the speed comes from the initial energy
        (``V = sqrt(2 E / M)``); a scene with neither uses ``V = 1``.
        """
        m0, a0, n0 = chain.masses[0], chain.prefactors[0], chain.exponents[0]
        v = float(np.max(np.abs(state.v)))
        if v == 0.0:
            compression = chain.precompression + state.u[:-1] - state.u[1:]
            energy = float(np.sum(kernels.contact_potential(compression, chain.exponents,
                                                            chain.prefactors)))
            v = np.sqrt(2.0 * energy / m0) if energy > 0 else 1.0
        length = (v * np.sqrt(m0 / a0)) ** (2.0 / n0)
        return cls(float(m0), float(length), float(length / v), float(n0), float(m0))

    def units(self, name: str) -> Units:
        """The :class:`Units` named ``"user"``, ``"scaled"`` or ``"computer"``."""
        if name == "user":
            return Units("user", 1.0, 1.0, 1.0)
        if name == "scaled":
            return Units("scaled", self.time, self.length, self.mass)
        if name == "computer":
            beta = np.sqrt(self.reference_mass / (DISSERTATION_MU * self.reference_exponent))
            return Units("computer", float(beta), 1.0, 1.0)
        raise ValueError(f"units must be one of {UNIT_SYSTEMS}; got {name!r}")

    def scale_chain(self, chain: Chain) -> Chain:
        """The same chain in scaled units (masses / M, prefactors a L**n / (M V**2), ...)."""
        energy = self.mass * self.velocity**2

        def prefactor(a, n):
            return a * self.length**n / energy

        def wall(w: Wall | None):
            if w is None:
                return None
            return Wall(w.exponent, prefactor(w.prefactor, w.exponent),
                        w.precompression / self.length)

        return Chain(
            masses=chain.masses / self.mass,
            exponents=chain.exponents,
            prefactors=prefactor(chain.prefactors, chain.exponents),
            precompression=chain.precompression / self.length,
            external_force=chain.external_force * self.length / energy,
            left_wall=wall(chain.left_wall),
            right_wall=wall(chain.right_wall),
            diameters=None if chain.diameters is None else chain.diameters / self.length,
            units="scaled",
        )

    def scale_state(self, state: State) -> State:
        return State(state.u / self.length, state.v / self.velocity)
