"""quasiparticle: analysis of granular-chain runs.

This release holds the wave measurements (:mod:`quasiparticle.waves`), the continuum theory
(:mod:`quasiparticle.theory`), figures (:mod:`quasiparticle.plots`) and the ``qp`` command.
"""

from quasiparticle.theory import nesterenko_speed, nesterenko_wavelength
from quasiparticle.waves import peak, wave_speed

__all__ = ["nesterenko_speed", "nesterenko_wavelength", "peak", "wave_speed"]
