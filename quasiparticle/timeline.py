"""The timeline: all detectors' events in one tidy, time-ordered table, and views of it.

The schema is documented in :mod:`quasiparticle.detector`.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from quasiparticle.detector import EVENT_KINDS, event_frame


def merge_events(detectors) -> pd.DataFrame:
    """Concatenate the events of concluded detectors into one timeline."""
    rows = [row for d in detectors for row in d._events_for_timeline()]
    return event_frame(rows, sources=[d.name for d in detectors])


def select(timeline, kind=None, beads=None, window=None) -> pd.DataFrame:
    """Rows of ``timeline`` of the given kinds, touching a bead range, inside a time window.

    Parameters
    ----------
    kind : str or sequence of str, optional
        Event kinds to keep (see :data:`quasiparticle.detector.EVENT_KINDS`).
    beads : (int, int), optional
        Inclusive bead range; an event is kept when its ``first..last`` range meets it.
    window : (float, float), optional
        Inclusive time window.
    """
    keep = np.ones(len(timeline), dtype=bool)
    if kind is not None:
        kinds = [kind] if isinstance(kind, str) else list(kind)
        unknown = set(kinds) - set(EVENT_KINDS)
        if unknown:
            raise ValueError(f"kind must be among {EVENT_KINDS}; got {sorted(unknown)}")
        keep &= timeline["kind"].isin(kinds).to_numpy()
    if beads is not None:
        lo, hi = beads
        first = timeline["first"].fillna(timeline["bead"]).to_numpy(dtype=float, na_value=np.nan)
        last = timeline["last"].fillna(timeline["bead"]).to_numpy(dtype=float, na_value=np.nan)
        keep &= (last >= lo) & (first <= hi)
    if window is not None:
        t0, t1 = window
        keep &= ((timeline["t"] >= t0) & (timeline["t"] <= t1)).to_numpy()
    return timeline[keep].reset_index(drop=True)
