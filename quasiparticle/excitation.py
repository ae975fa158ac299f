"""Excited beads (docs/model.md §5): beads pressed by a neighbour above a fraction of the wave.

A bead is excited when its overlap with at least one neighbour exceeds ``threshold`` times
the largest overlap in the chain at that moment. Evaluated at step ends: ``excite`` and
``relax`` events carry the time of the first step end at which the change is seen, so their
resolution is the step size (a moving relative threshold has no sharper crossing time).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from quasiparticle.detector import Detector


def excited_beads(overlaps, threshold=1e-3):
    """Boolean mask, shape (N,), of the beads excited by overlaps of shape (N-1,)."""
    overlaps = np.asarray(overlaps)
    reference = overlaps.max(initial=0.0)
    pressed = overlaps > threshold * reference if reference > 0 else np.zeros_like(overlaps,
                                                                                   dtype=bool)
    mask = np.zeros(overlaps.shape[0] + 1, dtype=bool)
    mask[:-1] |= pressed
    mask[1:] |= pressed
    return mask


class ExcitedBeads(Detector):
    """Excite/relax events per bead and the number of excited beads at each step end.

    Parameters
    ----------
    threshold : float
        Fraction of the largest overlap above which a contact excites its two beads.
    """

    result_names = ("events", "counts")

    name = "excitation"

    def __init__(self, threshold=1e-3):
        super().__init__()
        if not 0 < threshold < 1:
            raise ValueError(f"threshold must lie in (0, 1); got {threshold}")
        self.threshold = float(threshold)

    def _prepare(self, chain, state):
        self.excited = np.zeros(chain.n_beads, dtype=bool)
        self._times, self._counts = [], []

    def update(self, step):
        now = excited_beads(step.overlaps(), self.threshold)
        changed = np.flatnonzero(now != self.excited)
        if changed.size:
            v = step.velocities()
            for i in changed.tolist():
                self._emit(step.t, "excite" if now[i] else "relax", bead=i, first=i, last=i,
                           velocity=v[i])
        self.excited = now
        self._times.append(step.t)
        self._counts.append(int(now.sum()))

    @property
    def counts(self) -> pd.DataFrame:
        """Columns ``t`` and ``n_excited``: one row per step end."""
        self._need_concluded()
        return pd.DataFrame({"t": self._times, "n_excited": self._counts})

    def wave_width(self, t_min=None, t_max=None) -> float:
        """Median number of excited beads over step ends in ``[t_min, t_max]``.

        In a travelling solitary wave this is the wave's length in beads (docs/model.md §5).
        """
        c = self.counts
        keep = np.ones(len(c), dtype=bool)
        if t_min is not None:
            keep &= c["t"].to_numpy() >= t_min
        if t_max is not None:
            keep &= c["t"].to_numpy() <= t_max
        if not keep.any():
            raise ValueError("no step end lies in [t_min, t_max]")
        return float(np.median(c["n_excited"].to_numpy()[keep]))
