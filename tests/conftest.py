"""Shared fixtures and physical oracles for the test suite."""

import numpy as np
import pytest
from scipy.special import gamma

import sim


def contact_time(m1, m2, v, n, a):
    """Analytic duration of a two-body collision, V = a delta**n (docs/model.md §5).

    tau = (2 delta_max / v) sqrt(pi) Gamma(1 + 1/n) / Gamma(1/2 + 1/n),
    delta_max = (mu v**2 / (2 a))**(1/n), mu the reduced mass (m2 = inf: a wall).
    """
    mu = m1 if np.isinf(m2) else m1 * m2 / (m1 + m2)
    delta_max = (mu * v**2 / (2 * a)) ** (1 / n)
    return 2 * delta_max / v * np.sqrt(np.pi) * gamma(1 + 1 / n) / gamma(0.5 + 1 / n)


def two_body_velocities(m1, m2, v):
    """Outgoing velocities of an elastic collision of m1 at v with m2 at rest."""
    return (m1 - m2) / (m1 + m2) * v, 2 * m1 / (m1 + m2) * v


@pytest.fixture
def hertz20():
    """A 20-bead monodisperse Hertz chain (m = a = 1) and a unit striker."""
    chain = sim.Chain.uniform(20, 2.5)
    return chain, sim.striker(chain, 1.0)


@pytest.fixture
def steel_interface():
    """A 30-bead steel chain in the dissertation's convention, interface 3.0 -> 2.5 at 10."""
    return sim.DISSERTATION_SI.scene("interface", n1=3.0, n2=2.5, at=10, n_beads=30)
