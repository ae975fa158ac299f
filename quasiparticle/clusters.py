"""Clusters: contact clusters and collectively moving clusters, with identities and genealogy.

In 1D a cluster is a run of consecutive beads, so each step costs one vectorised pass and a
sweep over the runs (linear time, no graph search). Identities are kept by overlap: the runs
of a step and of the one before are grouped into components of overlapping bead ranges.
In each component the heaviest old cluster continues as the heaviest new run (its identity
survives, as a tracked pulse should); the other old ones end in a ``cluster_merge`` into it
and the other new runs begin with a ``cluster_split`` from it. A new run overlapping nothing
is a ``cluster_birth``, an old cluster overlapping nothing a ``cluster_death``.

A cluster life reports the bead range it held longest (``first``, ``last``, ``mass``), its
largest mass and size, and its birth and death times. The genealogy is a
:class:`networkx.DiGraph`: one node per cluster life with those attributes, one edge per
merge (absorbed -> survivor) or split (parent -> fragment) with ``kind`` and ``t``.
"""

from __future__ import annotations

import math

import networkx as nx
import numpy as np
import pandas as pd

from quasiparticle.detector import Detector, contact_state, runs_of

CLUSTER_COLUMNS = ("cluster", "kind", "first", "last", "mass", "n_beads", "t_birth", "t_death",
                   "max_mass", "max_beads", "birth_first", "birth_last", "mean_speed")


class _Tracker:
    """Identity bookkeeping for one kind of cluster (see the module docstring)."""

    def __init__(self, detector, kind, masses, first_id):
        self.detector = detector
        self.kind = kind
        self.mass_cumsum = np.concatenate(([0.0], np.cumsum(masses)))
        self.next_id = first_id
        self.active = []          # sorted [(first, last, id)]
        self.speeds = None        # id -> current speed (collective clusters only)
        self.lives = {}
        self.edges = []
        self.t_last = 0.0

    def mass(self, first, last):
        return float(self.mass_cumsum[last + 1] - self.mass_cumsum[first])

    def _emit(self, t, kind, cid, first, last, other=None):
        self.detector._emit(t, kind, cluster=cid, other=other, bead=first, first=first,
                            last=last, mass=self.mass(first, last))

    def _born(self, t, first, last):
        cid = self.next_id
        self.next_id += 1
        self.lives[cid] = {"cluster": cid, "kind": self.kind, "t_birth": t, "t_death": math.nan,
                           "birth_first": first, "birth_last": last, "max_mass": 0.0,
                           "max_beads": 0, "durations": {}, "speed_time": 0.0}
        self._grow(cid, first, last)
        return cid

    def _grow(self, cid, first, last):
        life = self.lives[cid]
        life["max_mass"] = max(life["max_mass"], self.mass(first, last))
        life["max_beads"] = max(life["max_beads"], last - first + 1)

    def _age(self, t):
        """Credit the time since the last update to each active cluster's current range."""
        dt = t - self.t_last
        for first, last, cid in self.active:
            life = self.lives[cid]
            life["durations"][first, last] = life["durations"].get((first, last), 0.0) + dt
            if self.speeds is not None:
                life["speed_time"] += dt * self.speeds.get(cid, 0.0)
        self.t_last = t

    def update(self, t, runs, speeds=None):
        """Advance from the active clusters to ``runs`` (sorted ``(first, last)`` pairs) at t.

        ``speeds`` optionally maps each run to its mean speed, averaged over each life.
        """
        self._age(t)
        old, new = self.active, runs
        i = j = 0
        active = []
        while i < len(old) or j < len(new):
            # one component: everything overlapping the running extent
            take_old = j >= len(new) or (i < len(old) and old[i][0] <= new[j][0])
            members_old, members_new = [], []
            hi = old[i][1] if take_old else new[j][1]
            if take_old:
                members_old.append(old[i])
                i += 1
            else:
                members_new.append(new[j])
                j += 1
            while True:
                if i < len(old) and old[i][0] <= hi:
                    members_old.append(old[i])
                    hi = max(hi, old[i][1])
                    i += 1
                elif j < len(new) and new[j][0] <= hi:
                    members_new.append(new[j])
                    hi = max(hi, new[j][1])
                    j += 1
                else:
                    break
            active.extend(self._resolve(t, members_old, members_new))
        self.active = sorted(active)
        if speeds is not None:
            self.speeds = {cid: speeds[first, last] for first, last, cid in self.active}

    def _resolve(self, t, olds, news):
        if not news:
            for first, last, cid in olds:
                self._die(cid, t, first, last)
                self._emit(t, "cluster_death", cid, first, last)
            return []
        if not olds:
            out = []
            for first, last in news:
                cid = self._born(t, first, last)
                self._emit(t, "cluster_birth", cid, first, last)
                out.append((first, last, cid))
            return out
        survivor = max(olds, key=lambda o: self.mass(o[0], o[1]))
        heir = max(news, key=lambda r: self.mass(r[0], r[1]))
        cid = survivor[2]
        self._grow(cid, *heir)
        ids = {heir: cid}
        for run in news:
            if run != heir:
                ids[run] = self._born(t, *run)
        # links follow the largest actual overlap, not just membership of one component
        for first, last, other in olds:
            if other != cid:
                into = max(news, key=lambda r: _overlap((first, last), r))
                self._die(other, t, first, last)
                self.edges.append((other, ids[into], "merge", t))
                self._emit(t, "cluster_merge", ids[into], into[0], into[1], other=other)
        for run in news:
            if run != heir:
                parent = max(olds, key=lambda o: _overlap(o[:2], run))[2]
                self.edges.append((parent, ids[run], "split", t))
                self._emit(t, "cluster_split", ids[run], run[0], run[1], other=parent)
        return [(run[0], run[1], ids[run]) for run in news]

    def _die(self, cid, t, first, last):
        self.lives[cid].update(t_death=t, death_first=first, death_last=last)

    def summary(self, cid, t_end):
        """The public record of one life: the range it held longest and its averages."""
        life = self.lives[cid]
        durations = life["durations"] or {(life["birth_first"], life["birth_last"]): 0.0}
        first, last = max(durations, key=durations.get)
        end = t_end if math.isnan(life["t_death"]) else life["t_death"]
        lifetime = end - life["t_birth"]
        row = {k: v for k, v in life.items()
               if k not in ("durations", "speed_time", "death_first", "death_last")}
        speed = life["speed_time"] / lifetime if lifetime > 0 and self.speeds is not None \
            else math.nan
        row.update(first=first, last=last, mass=self.mass(first, last), n_beads=last - first + 1,
                   mean_speed=speed)
        return row

    def table(self, t_end, keep=None) -> pd.DataFrame:
        rows = [self.summary(cid, t_end) for cid in self.lives if keep is None or cid in keep]
        return pd.DataFrame(rows, columns=list(CLUSTER_COLUMNS))

    def graph(self, t_end, keep=None) -> nx.DiGraph:
        g = nx.DiGraph()
        for cid in self.lives:
            if keep is None or cid in keep:
                row = self.summary(cid, t_end)
                g.add_node(cid, **{k: v for k, v in row.items() if k != "cluster"})
        for src, dst, kind, t in self.edges:
            if src in g and dst in g:
                g.add_edge(src, dst, kind=kind, t=t)
        return g


def _overlap(a, b):
    """Number of beads two inclusive ranges share."""
    return min(a[1], b[1]) - max(a[0], b[0]) + 1


class _ClusterDetector(Detector):
    """Shared lifecycle of the two cluster detectors."""

    kind = "?"
    result_names = ("events", "clusters", "genealogy")
    #: cluster ids of the two kinds never collide, so one timeline can hold both
    id_offset = 0

    def __init__(self, tolerance=1e-9):
        super().__init__()
        if not tolerance > 0:
            raise ValueError(f"tolerance must be > 0; got {tolerance}")
        self.tolerance = float(tolerance)

    def _prepare(self, chain, state):
        self.tracker = _Tracker(self, self.kind, chain.masses, self.id_offset)
        self.state = None
        self.t_end = 0.0

    def _closed(self, step):
        """Closed contacts at the step end (hysteresis as in :mod:`quasiparticle.gaps`)."""
        eps = self.tolerance * step.scales.length
        if self.state is None:
            self.state = contact_state(np.zeros(self.chain.n_contacts, dtype=np.int8),
                                       step.compressions(step.t_old), eps)
        return contact_state(self.state, step.compressions(), eps) > 0

    def update(self, step):
        self.tracker.update(step.t, self._runs(step))
        self.t_end = step.t

    def _conclude(self):
        self.tracker._age(self.t_end)

    def _kept(self):
        return None

    @property
    def clusters(self) -> pd.DataFrame:
        """One row per cluster life (``t_death`` NaN: alive at the end of the run)."""
        self._need_concluded()
        return self.tracker.table(self.t_end, self._kept())

    @property
    def genealogy(self) -> nx.DiGraph:
        self._need_concluded()
        return self.tracker.graph(self.t_end, self._kept())


class ContactClusters(_ClusterDetector):
    """Contact clusters: maximal runs of beads joined by closed contacts (>= 2 beads).

    Parameters
    ----------
    tolerance : float
        Contact hysteresis band, in units of the engine's length scale.
    """

    name = "contact_clusters"
    kind = "contact"
    id_offset = 0

    def _runs(self, step):
        return [(a, b + 1) for a, b in runs_of(self._closed(step))]


class CollectiveClusters(_ClusterDetector):
    """Collectively moving clusters: consecutive beads in contact moving as one body.

    At each step end, beads in contact whose velocities agree within ``velocity_tolerance``
    of their mean (and move faster than ``floor`` times the fastest bead) form a coherent
    group. A group's life counts as a collective cluster when it lasts at least ``window``
    times its own time scale: the two-body contact time (docs/model.md §5) of two of its beads, with
    its mean internal contact law, at its mean speed. That is the time a pulse needs to pass
    through those beads, so the two beads sharing the peak of a passing solitary wave are not
    mistaken for a quasi-particle, in any medium or unit system. Shorter lives, and their
    events and genealogy edges, are dropped at the end.

    Parameters
    ----------
    velocity_tolerance : float
        Largest ``(max v - min v) / |mean v|`` within a group.
    window : float
        Minimum lifetime in units of the group's contact time.
    floor : float
        Beads slower than ``floor * max |v|`` count as at rest.
    tolerance : float
        Contact hysteresis band, in units of the engine's length scale.
    """

    name = "collective_clusters"
    kind = "collective"
    id_offset = 1_000_000

    def __init__(self, velocity_tolerance=0.1, window=1.0, floor=1e-2, tolerance=1e-9):
        super().__init__(tolerance)
        if not velocity_tolerance > 0:
            raise ValueError(f"velocity_tolerance must be > 0; got {velocity_tolerance}")
        if not window > 0:
            raise ValueError(f"window must be > 0 (in contact times); got {window}")
        self.velocity_tolerance = float(velocity_tolerance)
        self.window = float(window)
        self.floor = float(floor)

    def update(self, step):
        groups, speeds = self._groups(step)
        self.tracker.update(step.t, groups, speeds)
        self.t_end = step.t

    def _groups(self, step):
        closed = self._closed(step)
        v = step.velocities()
        moving = np.abs(v) > self.floor * np.abs(v).max(initial=0.0)
        link = closed & moving[:-1] & moving[1:] & (np.sign(v[:-1]) == np.sign(v[1:]))
        groups, speeds = [], {}
        tol = self.velocity_tolerance

        def close(first, last, total):
            if last > first:
                groups.append((first, last))
                speeds[first, last] = abs(total) / (last - first + 1)

        for a, b in runs_of(link):
            start, lo, hi, total = a, v[a], v[a], v[a]
            for bead in range(a + 1, b + 2):
                lo2, hi2, total2 = min(lo, v[bead]), max(hi, v[bead]), total + v[bead]
                if hi2 - lo2 <= tol * abs(total2) / (bead - start + 1):
                    lo, hi, total = lo2, hi2, total2
                    continue
                close(start, bead - 1, total)
                start, lo, hi, total = bead, v[bead], v[bead], v[bead]
            close(start, b + 1, total)
        return groups, speeds

    def time_scale(self, first, last, speed):
        """Two-body contact time of the beads ``first..last`` at ``speed`` (time units)."""
        from scipy.special import gamma

        chain = self.chain
        n = float(np.mean(chain.exponents[first:last]))
        a = float(np.mean(chain.prefactors[first:last]))
        mu = 0.5 * float(np.mean(chain.masses[first:last + 1]))
        delta_max = (mu * speed**2 / (2 * a)) ** (1 / n)
        return 2 * delta_max / speed * np.sqrt(np.pi) * gamma(1 + 1 / n) / gamma(0.5 + 1 / n)

    def _kept(self):
        keep = set()
        for cid in self.tracker.lives:
            row = self.tracker.summary(cid, self.t_end)
            end = self.t_end if math.isnan(row["t_death"]) else row["t_death"]
            speed = row["mean_speed"]
            if speed > 0 and end - row["t_birth"] >= self.window * self.time_scale(
                    row["first"], row["last"], speed):
                keep.add(cid)
        return keep

    def _conclude(self):
        super()._conclude()
        keep = self._kept()
        self._events = [e for e in self._events
                        if e["cluster"] in keep and (e.get("other") is None or e["other"] in keep)]
        # a kept life born from, or ended into, a dropped one still needs its birth and death
        born = {e["cluster"] for e in self._events if e["kind"] in ("cluster_birth", "cluster_split")}
        ended = {e["cluster"] for e in self._events if e["kind"] == "cluster_death"}
        ended |= {e["other"] for e in self._events if e["kind"] == "cluster_merge"}
        tracker = self.tracker
        for cid in sorted(keep):
            life = tracker.lives[cid]
            if cid not in born:
                tracker._emit(life["t_birth"], "cluster_birth", cid, life["birth_first"],
                              life["birth_last"])
            if cid not in ended and not math.isnan(life["t_death"]):
                tracker._emit(life["t_death"], "cluster_death", cid, life["death_first"],
                              life["death_last"])
