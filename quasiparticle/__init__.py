"""quasiparticle: analysis of granular-chain runs, event by event.

Detectors read the step stream of :func:`sim.simulate` (live, as observers) or a stored run
(offline, :func:`analyze`) and produce one timeline of events (gaps opening and closing,
beads excited and relaxing, clusters born, merging, splitting and dying), cluster lives with
their genealogy (a networkx graph), pulse tracks, and effective masses compared with the
two-body collision formula.
"""

from quasiparticle.analysis import Analysis, analyze, default_detectors
from quasiparticle.clusters import CollectiveClusters, ContactClusters
from quasiparticle.detector import EVENT_COLUMNS, EVENT_KINDS, Detector, Results
from quasiparticle.excitation import ExcitedBeads, excited_beads
from quasiparticle.gaps import GapEvents
from quasiparticle.mass import effective_mass, mass_comparison, reflection_mass, two_body
from quasiparticle.plots import plot_timeline
from quasiparticle.pulses import PulseTracker, segment_pulses
from quasiparticle.storage import StoredAnalysis, load_analysis
from quasiparticle.theory import nesterenko_speed, nesterenko_wavelength
from quasiparticle.timeline import select
from quasiparticle.waves import peak, reflection_ratio, wave_speed
from sim._version import __version__ as __version__  # the distribution's one version

__all__ = [
    "EVENT_COLUMNS", "EVENT_KINDS", "Analysis", "CollectiveClusters", "ContactClusters",
    "Detector", "ExcitedBeads", "GapEvents", "PulseTracker", "Results", "StoredAnalysis", "analyze",
    "default_detectors", "effective_mass", "excited_beads", "load_analysis", "mass_comparison",
    "nesterenko_speed", "nesterenko_wavelength", "peak", "plot_timeline", "reflection_mass",
    "reflection_ratio", "segment_pulses", "select", "two_body", "wave_speed",
]
