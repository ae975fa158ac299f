"""The stability study's hard cases: the chains, their contact times and their energies."""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
from scipy.special import gamma

import sim

#: The cases, in the order they are reported.
CASES = ("hertz", "n2.05", "n1.5", "n5", "precomp", "mass1/8", "mass8", "mass1000")
DESCRIPTIONS = {
    "hertz": "Hertz chain, n = 2.5 (control)",
    "n2.05": "n = 2.05, close to a linear one-sided spring",
    "n1.5": "n = 1.5, infinite stiffness at first contact",
    "n5": "n = 5, stiff and narrow waves",
    "precomp": "n = 2.5 precompressed by F0 = 100: nearly linear sound",
    "mass1/8": "n = 2.5, beads N/2+1.. 8 times lighter",
    "mass8": "n = 2.5, beads N/2+1.. 8 times heavier",
    "mass1000": "n = 2.5, beads N/2+1.. 1000 times heavier (a wall)",
}
#: The units of the study's table: unit masses and prefactors, times in those units.
CONVENTION = "dimensionless (m = a = 1)"
#: Chain length of every case in the default map and in ``--quick`` mode.
N_BEADS = 30
QUICK_N_BEADS = 16
#: Integration time per bead: ``t_end = T_PER_BEAD * N`` (about three Hertz traversals).
T_PER_BEAD = 2.5
#: The end force of the precompressed case.
PRECOMPRESSION_FORCE = 100.0
#: Striker speed (dimensionless units).
V0 = 1.0


# --------------------------------------------------------------------------- cases
def contact_time(mu, v, n, a=1.0) -> float:
    """Duration of a two-body collision of reduced mass ``mu`` at relative speed ``v``.

    Parameters
    ----------
    mu : float
        Reduced mass ``m1 m2 / (m1 + m2)``.
    v : float
        Relative speed before the collision.
    n, a : float
        Exponent and prefactor of the contact potential ``a delta**n``.

    Returns
    -------
    float
        ``(2 delta_m / v) sqrt(pi) Gamma(1 + 1/n) / Gamma(1/2 + 1/n)`` with
        ``delta_m = (mu v**2 / (2 a))**(1/n)``.

    Examples
    --------
    >>> round(contact_time(0.5, 1.0, 2.0), 12) == round(math.pi * math.sqrt(0.5 / 2.0), 12)
    True
    """
    delta_m = (mu * v**2 / (2.0 * a)) ** (1.0 / n)
    return float(2.0 * delta_m / v * np.sqrt(np.pi) * gamma(1.0 + 1.0 / n) / gamma(0.5 + 1.0 / n))


@dataclasses.dataclass(frozen=True)
class Case:
    """One hard case: chain, initial state, integration time and contact time scale."""

    name: str
    description: str
    chain: sim.Chain
    state: sim.State
    t_end: float
    t_c: float

    @property
    def n_beads(self) -> int:
        return self.chain.n_beads


@functools.lru_cache(maxsize=64)
def build_case(name: str, n_beads: int = N_BEADS) -> Case:
    """The case ``name`` (one of :data:`CASES`) on a chain of ``n_beads`` beads.

    Parameters
    ----------
    name : str
        One of :data:`CASES`.
    n_beads : int
        Chain length (at least 4); the mass interfaces sit at bead ``n_beads // 2``.

    Returns
    -------
    Case
    """
    if name not in CASES:
        raise ValueError(f"case must be one of {CASES}; got {name!r}")
    if isinstance(n_beads, bool) or not isinstance(n_beads, int | np.integer) or n_beads < 4:
        raise ValueError(f"n_beads must be an integer >= 4; got {n_beads!r}")
    n_beads = int(n_beads)
    exponent = {"n2.05": 2.05, "n1.5": 1.5, "n5": 5.0}.get(name, 2.5)
    ratio = {"mass1/8": 1.0 / 8.0, "mass8": 8.0, "mass1000": 1000.0}.get(name)
    if ratio is not None:
        chain = sim.Chain.mass_interface(exponent, ratio, n_beads // 2, n_beads)
        light = min(1.0, ratio)
        t_c = contact_time(light / 2.0, V0, exponent)
    else:
        chain = sim.Chain.uniform(n_beads, exponent)
        t_c = contact_time(0.5, V0, exponent)
    if name == "precomp":
        chain = chain.precompressed(PRECOMPRESSION_FORCE)
        delta = float(chain.precompression[0])
        stiffness = exponent * (exponent - 1.0) * delta ** (exponent - 2.0)
        t_c = float(np.pi * np.sqrt(0.5 / stiffness))
    return Case(name, DESCRIPTIONS[name], chain, sim.striker(chain, V0), T_PER_BEAD * n_beads, t_c)


def energy(chain: sim.Chain, state: sim.State) -> float:
    """Total energy of a state: kinetic + contact potential - work of the external forces.

    Computed here, independently of the engine's own bookkeeping (chains without walls).

    Parameters
    ----------
    chain : sim.Chain
    state : sim.State

    Returns
    -------
    float
    """
    u, v = np.asarray(state.u, float), np.asarray(state.v, float)
    overlap = np.maximum(chain.precompression + u[:-1] - u[1:], 0.0)
    with np.errstate(all="ignore"):
        return float(0.5 * np.sum(chain.masses * v**2)
                     + np.sum(chain.prefactors * overlap**chain.exponents)
                     - np.sum(chain.external_force * u))
