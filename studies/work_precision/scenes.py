"""The work-precision study's scenes: the Hertz traversal, the interface and the disordered
chain, in the dissertation's SI convention."""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

import sim

#: The scenes, in the order they are reported.
SCENES = ("hertz", "interface", "disorder")
#: The units of the study's table.
CONVENTION = sim.DISSERTATION_SI.name
#: Chain length of each scene in the full study and in ``--quick`` mode. The disordered chain
#: keeps closing contacts behind its pulse (every closing is a non-smooth event the adaptive
#: schemes must step through), so its cost grows about like N**1.7 (measured from N = 100 to
#: 400): at N = 200 its reference and baseline alone take 25 to 50 s on a small machine, hence
#: N = 60 in quick mode (its disordered section then spans beads 20 to 59).
N_BEADS = {"hertz": 1000, "interface": 150, "disorder": 1000}
QUICK_N_BEADS = {"hertz": 200, "interface": 150, "disorder": 60}
DESCRIPTIONS = {
    "hertz": "steel Hertz chain (n = 2.5)",
    "interface": "exponent interface 3.0 -> 2.5 at bead 50",
    "disorder": "disordered exponents 2.5 +- 0.04 (seed 1) after 20 monodisperse beads",
}


# --------------------------------------------------------------------------- scenes
@dataclasses.dataclass(frozen=True)
class Setup:
    """One scene: chain, initial state and the bead whose arrival ends the reference run."""

    name: str
    description: str
    chain: sim.Chain
    state: sim.State
    stop_bead: int

    @property
    def v0(self) -> float:
        """Striker speed, m/s."""
        return float(np.max(np.abs(self.state.v)))


@functools.lru_cache(maxsize=16)
def build_scene(name: str, n_beads: int | None = None) -> Setup:
    """The scene ``name`` (one of :data:`SCENES`) with ``n_beads`` beads (default: full size).

    Parameters
    ----------
    name : str
        "hertz", "interface" or "disorder".
    n_beads : int, optional
        Chain length; default :data:`N_BEADS`. The interface sits at bead 50, so that scene
        needs more than 60 beads.

    Returns
    -------
    Setup
    """
    if name not in SCENES:
        raise ValueError(f"scene must be one of {SCENES}; got {name!r}")
    n = N_BEADS[name] if n_beads is None else int(n_beads)
    conv = sim.DISSERTATION_SI
    if name == "hertz":
        chain, state = conv.scene("uniform", exponent=2.5, n_beads=n)
        stop_bead = n - 10
    elif name == "interface":
        if n <= 60:
            raise ValueError(f"n_beads must exceed 60 for the interface at bead 50; got {n}")
        s = sim.scene("interface-down", n_beads=n)
        chain, state, stop_bead = s.chain, s.state, s.stop.bead
    else:
        chain = conv.chain("disordered", n_mean=2.5, epsilon=0.04, seed=1, n_beads=n)
        state = conv.striker(chain)
        stop_bead = n - 10
    return Setup(name, DESCRIPTIONS[name], chain, state, stop_bead)
