"""One place for the results of a set of detectors, live or offline.

>>> import sim, quasiparticle
>>> chain = sim.Chain.uniform(30, 2.5)
>>> run = sim.simulate(chain, sim.striker(chain, 1.0), stop=sim.PulseReaches(25))
>>> result = quasiparticle.analyze(run)
>>> sorted(set(result.timeline["kind"].astype(str)))
['cluster_birth', 'excite', 'gap_open', 'relax']
"""

from __future__ import annotations

import networkx as nx
import pandas as pd

from quasiparticle.clusters import CLUSTER_COLUMNS, CollectiveClusters, ContactClusters
from quasiparticle.detector import Detector, Observer, Results
from quasiparticle.excitation import ExcitedBeads
from quasiparticle.gaps import GapEvents
from quasiparticle.pulses import PulseTracker
from quasiparticle.storage import save_analysis
from quasiparticle.timeline import merge_events


def default_detectors() -> list[Detector]:
    """Gap events, excited beads, contact and collective clusters, pulse tracking."""
    return [GapEvents(), ExcitedBeads(), ContactClusters(), CollectiveClusters(), PulseTracker()]


class Analysis(Observer):
    """A bundle of detectors that is itself an observer, and the place of their results.

    Pass it to ``sim.simulate(..., observers=[analysis])`` to detect live, or call
    :meth:`run` on a stored run (what :func:`analyze` does); the tables are the same.

    Parameters
    ----------
    detectors : sequence of Detector, optional
        Default :func:`default_detectors`. Names must be distinct.
    """

    def __init__(self, detectors=None):
        self.detectors = list(default_detectors() if detectors is None else detectors)
        names = [d.name for d in self.detectors]
        if len(set(names)) != len(names):
            raise ValueError(f"detectors must have distinct names; got {names}")
        for d in self.detectors:
            if not isinstance(d, Detector):
                raise ValueError(f"detectors must be quasiparticle Detectors; got {d!r}")

    def prepare(self, chain, state):
        for d in self.detectors:
            d.prepare(chain, state)

    def update(self, step):
        for d in self.detectors:
            d.update(step)

    def conclude(self):
        for d in self.detectors:
            d.conclude()

    def __getitem__(self, name) -> Detector:
        for d in self.detectors:
            if d.name == name:
                return d
        raise KeyError(f"no detector named {name!r}; have {[d.name for d in self.detectors]}")

    @property
    def results(self) -> Results:
        """The bundle's tables (``timeline``, ``clusters``, ``genealogy``, ``pulses``) and each
        detector's own results under its name."""
        own = {d.name: d.results for d in self.detectors}   # each detector's tables, once
        lives = [own[d.name] for d in self._cluster_detectors()]
        tracker = next((own[d.name] for d in self.detectors if isinstance(d, PulseTracker)), None)
        return Results({"timeline": self.timeline,
                        "clusters": self._clusters([r.clusters for r in lives]),
                        "genealogy": self._genealogy([r.genealogy for r in lives]),
                        "pulses": pd.DataFrame() if tracker is None else tracker.table, **own})

    @property
    def timeline(self) -> pd.DataFrame:
        """All events, time-ordered (schema: :mod:`quasiparticle.detector`)."""
        return merge_events(self.detectors)

    def _cluster_detectors(self):
        return [d for d in self.detectors if isinstance(d, ContactClusters | CollectiveClusters)]

    @property
    def clusters(self) -> pd.DataFrame:
        """One row per cluster life of every cluster detector."""
        return self._clusters([d.clusters for d in self._cluster_detectors()])

    @staticmethod
    def _clusters(tables):
        if not tables:
            return pd.DataFrame(columns=list(CLUSTER_COLUMNS))
        return pd.concat(tables, ignore_index=True)

    @property
    def genealogy(self) -> nx.DiGraph:
        """The cluster lives of every cluster detector and their merge/split edges."""
        return self._genealogy([d.genealogy for d in self._cluster_detectors()])

    @staticmethod
    def _genealogy(graphs):
        return nx.compose_all(graphs or [nx.DiGraph()])

    def save(self, folder):
        """Keep the timeline, clusters, pulses and genealogy in ``folder``
        (:func:`quasiparticle.storage.save_analysis`; read back with
        :func:`quasiparticle.load_analysis`)."""
        return save_analysis(self, folder)

    @property
    def pulses(self) -> pd.DataFrame:
        """The pulse tracker's table (empty without a :class:`PulseTracker`)."""
        for d in self.detectors:
            if isinstance(d, PulseTracker):
                return d.table
        return pd.DataFrame()


def analyze(run, detectors=None) -> Analysis:
    """Run ``detectors`` (default :func:`default_detectors`) offline over a stored run."""
    return Analysis(detectors).run(run)
