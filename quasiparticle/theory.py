"""Continuum (Nesterenko) predictions for a monodisperse chain (docs/model.md §6)."""

from __future__ import annotations

import numpy as np


def nesterenko_speed(n, prefactor, mass, diameter, v_max):
    """Solitary-wave speed ``V = (2 c^2 / n)^(1/n) v_max^((n-2)/n)``, ``c^2 = (n a / m) d^n``.

    Parameters
    ----------
    n : float
        Contact exponent (> 2 for a solitary wave).
    prefactor, mass, diameter : float
        Contact prefactor ``a``, bead mass ``m`` and diameter ``d`` (consistent units).
    v_max : float
        Peak bead velocity of the wave.

    Returns
    -------
    float
        Wave speed in length units per time unit.
    """
    c2 = n * prefactor / mass * diameter**n
    return (2.0 * c2 / n) ** (1.0 / n) * v_max ** ((n - 2.0) / n)


def nesterenko_wavelength(n, diameter=1.0):
    """Continuum wavelength ``L_n = (pi d / (n - 2)) sqrt(n (n - 1) / 6)``."""
    return np.pi * diameter / (n - 2.0) * np.sqrt(n * (n - 1.0) / 6.0)
