"""Materials and the dissertation's SI convention (docs/model.md §2).

Hertz's law for two elastic spheres gives ``V = a delta**(5/2)`` with

    a = 2 / (5 D) * sqrt(R1 R2 / (R1 + R2)),   D = 3/4 [(1 - s1**2)/Y1 + (1 - s2**2)/Y2].

The dissertation whose set-ups the studies follow used lengths in metres and the SAME numeric
prefactor (the steel-sphere Hertz value) on every contact, whatever its exponent; that
convention is part of the physics of interfaces, so it is one object here:
:data:`DISSERTATION_SI`.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sim._validate import as_float
from sim.chain import Chain


def hertz_prefactor(radius, young, poisson, radius2=None, young2=None, poisson2=None):
    """Hertz contact prefactor ``a`` (N/m^(5/2)) of two spheres.

    Parameters
    ----------
    radius, young, poisson : float or ndarray
        Radius (m), Young's modulus (Pa) and Poisson ratio of the first sphere.
    radius2, young2, poisson2 : float or ndarray, optional
        The second sphere; each defaults to the first sphere's value.

    Returns
    -------
    float or ndarray
        ``a`` such that the contact potential is ``a * overlap**2.5``.

    Examples
    --------
    >>> round(float(hertz_prefactor(4e-3, 2.26e11, 0.3)) / 1e9, 4)
    2.9618
    """
    r1, y1, s1 = (np.asarray(x, dtype=float) for x in (radius, young, poisson))
    r2 = r1 if radius2 is None else np.asarray(radius2, dtype=float)
    y2 = y1 if young2 is None else np.asarray(young2, dtype=float)
    s2 = s1 if poisson2 is None else np.asarray(poisson2, dtype=float)
    for name, x in (("radius", r1), ("radius2", r2), ("young", y1), ("young2", y2)):
        if not np.all(np.isfinite(x)) or np.any(x <= 0):
            raise ValueError(f"{name} must be finite and > 0; got {x}")
    for name, x in (("poisson", s1), ("poisson2", s2)):
        if not np.all(np.isfinite(x)) or np.any(x <= -1) or np.any(x >= 0.5):
            raise ValueError(f"{name} must lie in (-1, 0.5); got {x}")
    d = 0.75 * ((1 - s1**2) / y1 + (1 - s2**2) / y2)
    a = 2.0 / (5.0 * d) * np.sqrt(r1 * r2 / (r1 + r2))
    return a[()] if a.ndim == 0 else a


def sphere_mass(radius, density):
    """Mass ``rho (4/3) pi R**3`` (kg) of a sphere of radius (m) and density (kg/m^3)."""
    r = np.asarray(radius, dtype=float)
    return density * (4.0 / 3.0) * np.pi * r**3


@dataclasses.dataclass(frozen=True)
class Material:
    """An elastic bead material (SI units)."""

    name: str
    young: float      #: Young's modulus, Pa
    poisson: float    #: Poisson ratio
    density: float    #: kg/m^3


#: Stainless steel of Coste, Falcon & Fauve (1997), docs/model.md §2.
STEEL = Material("stainless steel", young=2.26e11, poisson=0.3, density=7650.0)


#: The :class:`sim.Chain` builders :meth:`Convention.chain` accepts (an allow-list).
CONVENTION_BUILDERS = ("uniform", "segments", "interface", "mass_interface", "impurity",
                       "periodic", "dimer", "disordered", "container")
_NOT_BUILDERS = {
    **{name: f" ({name} derives from a built chain: convention.chain(...).{name}(...))"
       for name in ("precompressed", "with_walls", "with_heavy_bead")},
    **{name: f" (Chain.{name} takes its masses and prefactors from radii and materials)"
       for name in ("spheres", "tapered")},
}


@dataclasses.dataclass(frozen=True)
class Convention:
    """A unit convention for the studies: one bead size, one prefactor, one striker speed.

    The :class:`sim.Chain` builders listed in :data:`CONVENTION_BUILDERS`, called through
    :meth:`chain`, get this convention's mass, prefactor (on every contact, whatever its
    exponent) and bead diameter, except ``segments``, whose :class:`sim.Segment` entries carry
    their own mass and prefactor (give them ``convention.mass`` and ``convention.prefactor``).
    The sphere builders (``spheres``, ``tapered``) derive masses and prefactors from radii and
    materials instead, and the derivations (``precompressed``, ``with_walls``, ...) apply to a
    built chain, so neither is accepted.
    """

    name: str
    radius: float             #: bead radius, m
    material: Material
    striker_velocity: float   #: m/s

    @property
    def mass(self) -> float:
        """Bead mass, kg."""
        return float(sphere_mass(self.radius, self.material.density))

    @property
    def prefactor(self) -> float:
        """The numeric Hertz prefactor used on every contact."""
        m = self.material
        return float(hertz_prefactor(self.radius, m.young, m.poisson))

    def chain(self, builder: str, **params) -> Chain:
        """Build a chain with a :class:`sim.Chain` builder in this convention.

        >>> c = DISSERTATION_SI.chain("interface", n1=3.0, n2=2.5, at=50, n_beads=150)
        >>> c.units, c.n_beads, round(float(c.masses[0]) * 1e3, 3)
        ('SI (dissertation convention)', 150, 2.051)
        """
        if not isinstance(builder, str) or builder not in CONVENTION_BUILDERS:
            hint = _NOT_BUILDERS.get(builder, "") if isinstance(builder, str) else ""
            raise ValueError(
                f"builder must name a Chain builder that takes this convention's mass and "
                f"prefactor, one of {', '.join(repr(b) for b in CONVENTION_BUILDERS)}; "
                f"got {builder!r}{hint}"
            )
        make = getattr(Chain, builder)
        if builder == "periodic":
            params.setdefault("masses", (self.mass,))
        elif builder != "segments":  # segments carry their own mass and prefactor
            params.setdefault("mass", self.mass)
        if builder != "segments":
            params.setdefault("prefactor", self.prefactor)
        chain = make(**params, units=self.name)
        return dataclasses.replace(chain, diameters=np.full(chain.n_beads, 2 * self.radius))

    def striker(self, chain: Chain, bead: int = 0):
        """The convention's striker: ``bead`` moves at ``striker_velocity``, the rest at rest."""
        from sim.state import striker

        return striker(chain, self.striker_velocity, bead=bead)

    def with_striker(self, velocity) -> Convention:
        """The same convention with the striker at ``velocity`` (the chain's units).

        >>> DISSERTATION_SI.with_striker(1.0).striker_velocity
        1.0
        """
        velocity = as_float("velocity", velocity, positive=True)
        return dataclasses.replace(self, striker_velocity=velocity)

    def scene(self, builder: str, **params):
        """``(chain, striker state)`` in this convention, in one call."""
        chain = self.chain(builder, **params)
        return chain, self.striker(chain)


#: The dissertation's convention: steel beads R = 4 mm, the steel Hertz prefactor on every
#: contact, a 0.11 m/s striker, SI units.
DISSERTATION_SI = Convention(
    name="SI (dissertation convention)", radius=4e-3, material=STEEL, striker_velocity=0.11
)
