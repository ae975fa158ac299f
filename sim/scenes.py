"""Named scenes: a chain, an initial state and a stop rule, in the dissertation's convention.

>>> s = scene("impurity")
>>> s.chain.exponents[49:52], s.interface
(array([4. , 2.5, 4. ]), 50)
"""

from __future__ import annotations

import dataclasses

from sim.chain import Chain
from sim.materials import DISSERTATION_SI
from sim.state import State
from sim.stop import PulseReaches, StopRule


@dataclasses.dataclass(frozen=True)
class Scene:
    """Everything needed to run one set-up of docs/model.md §7."""

    name: str
    description: str
    chain: Chain
    state: State
    stop: StopRule
    interface: int | None = None   #: first bead of the second medium or of the impurity


def _interface(n2, n_beads=150, at=50):
    chain, state = DISSERTATION_SI.scene("interface", n1=3.0, n2=n2, at=at, n_beads=n_beads)
    return chain, state, at


def near_end(n_beads: int) -> PulseReaches:
    """The scenes' stop rule: the leading pulse well inside the last tenth of ``n_beads``."""
    return PulseReaches(n_beads - 1 - n_beads // 10)


def scene(name: str, n_beads: int | None = None) -> Scene:
    """The scene called ``name`` (see :data:`SCENES`), optionally with another length."""
    if name not in SCENES:
        raise ValueError(f"name must be one of {sorted(SCENES)}; got {name!r}")
    description, build = SCENES[name]
    chain, state, at = build() if n_beads is None else build(n_beads=n_beads)
    return Scene(name, description, chain, state, near_end(chain.n_beads), interface=at)


#: The named scenes: ``name -> (description, builder)``; :func:`scene` builds one.
SCENES = {
    "hertz": ("steel Hertz chain (n = 2.5), 100 beads",
              lambda n_beads=100: (*DISSERTATION_SI.scene("uniform", exponent=2.5,
                                                          n_beads=n_beads), None)),
    "interface-up": ("exponent interface 3.0 -> 3.5 at bead 50, 150 beads",
                     lambda n_beads=150: _interface(3.5, n_beads)),
    "interface-down": ("exponent interface 3.0 -> 2.5 at bead 50, 150 beads",
                       lambda n_beads=150: _interface(2.5, n_beads)),
    "impurity": ("impurity n_imp = 2.5 (s = 1) at bead 50 in n = 4.0, 120 beads",
                 lambda n_beads=120: (*DISSERTATION_SI.scene("impurity", n=4.0, n_imp=2.5, at=50,
                                                             s=1, n_beads=n_beads), 50)),
}
