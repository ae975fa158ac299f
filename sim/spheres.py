"""Elastic spheres: Hertz's contact prefactor and the mass of a sphere (docs/model.md §2).

Hertz's law for two elastic spheres gives ``V = a delta**(5/2)`` with

    a = 2 / (5 D) * sqrt(R1 R2 / (R1 + R2)),   D = 3/4 [(1 - s1**2)/Y1 + (1 - s2**2)/Y2].
"""

from __future__ import annotations

import numpy as np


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
