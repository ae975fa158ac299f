"""Pulses (docs/model.md §5): segmentation of a snapshot, and tracking over time.

A pulse is a maximal run of consecutive beads moving the same way with ``|v|`` above
``threshold`` times the largest ``|v|`` in the chain. In dimers and disordered chains a pulse
sheds a radiated tail that such a run would swallow, corrupting the pulse's energy, so each
run is cut at the first local minimum of ``|v|`` behind its peak (behind: on the side it moves
away from) that the tail behind it rises above by more than ``prominence`` times the peak;
the cut-off rear is segmented again. A weaker pulse running just ahead of a stronger one in
the same run is not separated (only rears are cut). Energy: kinetic energy of the pulse's
beads plus the potential energy of the contacts among them.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import scipy.optimize

from quasiparticle.detector import Detector, runs_of
from sim.kernels import contact_potential


def segment_pulses(v, compressions, masses, exponents, prefactors, threshold=1e-3,
                   bound_tails=True, prominence=0.01):
    """Split one snapshot of the chain into pulses.

    Parameters
    ----------
    v : ndarray, shape (N,)
        Bead velocities.
    compressions : ndarray, shape (N-1,)
        Signed contact compressions (same length unit as the prefactors expect).
    masses, exponents, prefactors : ndarray
        The chain's masses (N,) and contact laws (N-1,).
    threshold : float
        Fraction of ``max |v|`` above which a bead belongs to a pulse.
    bound_tails : bool
        Cut each pulse at the velocity minimum behind its peak (see the module docstring).
    prominence : float
        How far, as a fraction of the pulse's peak speed, the tail must rise above that
        minimum for a cut (rounding noise on a flat-topped pulse makes no cut).

    Returns
    -------
    list of dict
        Keys ``first``, ``last`` (beads, inclusive), ``peak`` (bead of largest ``|v|``),
        ``position`` (sub-bead peak position from a parabola through the peak and its
        neighbours), ``v_peak``, ``direction`` (+1 right, -1 left), ``energy``; ordered by
        ``first``.
    """
    v = np.asarray(v)
    speed = np.abs(v)
    top = speed.max(initial=0.0)
    if top == 0:
        return []
    potential = contact_potential(compressions, exponents, prefactors)
    kinetic = 0.5 * masses * v**2
    above = speed > threshold * top
    pulses = []
    for sign in (1, -1):
        for a, b in runs_of(above & (np.sign(v) == sign)):
            pulses.extend(_split(a, b, sign, speed, bound_tails, prominence))
    out = []
    for a, b, sign in sorted(pulses):
        peak = a + int(np.argmax(speed[a:b + 1]))
        out.append({"first": a, "last": b, "peak": peak,
                    "position": _parabola_peak(speed, peak), "v_peak": float(v[peak]),
                    "direction": sign,
                    "energy": float(kinetic[a:b + 1].sum() + potential[a:b].sum())})
    return out


def _split(a, b, sign, speed, bound_tails, prominence):
    """Cut run [a, b] at the first prominent |v| minimum behind its peak; recurse on the rear."""
    pieces = []
    while True:
        peak = a + int(np.argmax(speed[a:b + 1]))
        rise = prominence * speed[peak]
        cut = None
        if bound_tails:
            if sign > 0:   # moving right: behind is to the left of the peak
                for k in range(peak - 1, a, -1):
                    if speed[k - 1] > speed[k] and speed[a:k].max() - speed[k] > rise:
                        cut = k
                        break
            else:
                for k in range(peak + 1, b):
                    if speed[k + 1] > speed[k] and speed[k + 1:b + 1].max() - speed[k] > rise:
                        cut = k
                        break
        if cut is None:
            pieces.append((a, b, sign))
            return pieces
        if sign > 0:
            pieces.append((cut, b, sign))
            b = cut - 1
        else:
            pieces.append((a, cut, sign))
            a = cut + 1


def _parabola_peak(speed, k):
    if 0 < k < speed.shape[0] - 1:
        left, mid, right = speed[k - 1], speed[k], speed[k + 1]
        denom = left - 2 * mid + right
        if denom < 0:
            return k + 0.5 * (left - right) / denom
    return float(k)


class PulseTracker(Detector):
    """Track pulses over time: peak position, speed, extent and energy.

    At every ``every``-th step end the chain is segmented (:func:`segment_pulses`). Pulses
    holding at least ``min_energy`` of the energy put in are assigned to tracks moving the
    same way by the least total distance between each pulse's peak and the track's predicted
    peak (last position plus its speed times the time since), within ``max_jump`` beads;
    the others start tracks, and a track not matched ends.

    Parameters
    ----------
    threshold : float
        Pulse membership threshold (fraction of the largest speed).
    min_energy : float
        Smallest tracked pulse energy, as a fraction of the initial kinetic energy.
    max_jump : float
        Largest peak displacement (beads) between two samples of one track.
    every : int
        Sample every ``every``-th step.
    """

    result_names = ("events", "table")

    name = "pulses"

    def __init__(self, threshold=1e-3, min_energy=1e-3, max_jump=3.0, every=1):
        super().__init__()
        self.threshold, self.min_energy = float(threshold), float(min_energy)
        self.max_jump, self.every = float(max_jump), int(every)

    def _prepare(self, chain, state):
        # the energy put in: kinetic plus contact energy above that of the chain at rest
        compression = chain.precompression + state.u[:-1] - state.u[1:]
        stored = contact_potential(compression, chain.exponents, chain.prefactors).sum()
        rest = contact_potential(chain.precompression, chain.exponents, chain.prefactors).sum()
        self.energy_in = float(0.5 * np.sum(chain.masses * state.v**2) + stored - rest)
        self._rows = []
        self._tracks = {}      # id -> (t, position, direction, speed in beads per time)
        self._next = 0
        self._count = 0

    def update(self, step):
        self._count += 1
        if self._count % self.every:
            return
        chain = self.chain
        pulses = segment_pulses(step.velocities(), step.compressions(), chain.masses,
                                chain.exponents, chain.prefactors, self.threshold)
        pulses = [p for p in pulses if p["energy"] >= self.min_energy * self.energy_in]
        ids = list(self._tracks)
        assigned = {}
        if ids and pulses:
            cost = np.full((len(pulses), len(ids)), np.inf)
            for j, tid in enumerate(ids):
                t0, pos, direction, speed = self._tracks[tid]
                predicted = pos + speed * (step.t - t0)
                for i, p in enumerate(pulses):
                    d = abs(p["position"] - predicted)
                    if p["direction"] == direction and d <= self.max_jump:
                        cost[i, j] = d
            big = 1e6 * (self.max_jump + 1)
            rows, cols = scipy.optimize.linear_sum_assignment(np.where(np.isinf(cost), big, cost))
            assigned = {i: ids[j] for i, j in zip(rows, cols, strict=True) if cost[i, j] < np.inf}
        tracks = {}
        for i, p in enumerate(pulses):
            tid = assigned.get(i)
            speed = 0.0
            if tid is None:
                tid, self._next = self._next, self._next + 1
            else:
                t0, pos, _, _ = self._tracks[tid]
                speed = (p["position"] - pos) / (step.t - t0) if step.t > t0 else 0.0
            tracks[tid] = (step.t, p["position"], p["direction"], speed)
            self._rows.append({"t": step.t, "pulse": tid, **p})
        self._tracks = tracks

    @property
    def table(self) -> pd.DataFrame:
        """One row per tracked pulse per sample: ``t``, ``pulse`` and the segment keys."""
        self._need_concluded()
        return pd.DataFrame(self._rows, columns=["t", "pulse", "first", "last", "peak",
                                                 "position", "v_peak", "direction", "energy"])

    def speed(self, pulse, first_bead=None, last_bead=None) -> float:
        """Speed of a track's peak (beads per time unit, or length per time with diameters).

        A least-squares line through the peak position against time, over the samples whose
        peak lies between ``first_bead`` and ``last_bead``.
        """
        t = self.table
        t = t[t["pulse"] == pulse]
        if first_bead is not None:
            t = t[t["position"] >= first_bead]
        if last_bead is not None:
            t = t[t["position"] <= last_bead]
        if len(t) < 3:
            raise ValueError(f"pulse {pulse} has fewer than 3 samples in that bead range")
        x = np.interp(t["position"], np.arange(self.chain.n_beads), self.chain.positions())
        return float(np.polyfit(t["t"], x, 1)[0])
