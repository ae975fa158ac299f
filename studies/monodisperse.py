"""Monodisperse chains (PHYSICS.md §7.1): the solitary wave against the continuum theory.

Each point strikes a uniform chain of exponent ``n`` (the dissertation's SI convention:
steel beads, the steel Hertz prefactor, a 0.11 m/s striker) and, once the wave has formed,
measures on the beads ``[N/2, N - 20)``, sampled at every step end by a :class:`sim.Probe`:

- ``V_peak``: the speed of the velocity peak (a straight line through the peak arrival
  times, each refined by a parabola through the largest sample and its neighbours), m/s;
- ``v_max``: the peak bead velocity (median over the beads), and ``v_max / v0``;
- ``V_fit``, ``L_fit``: the speed and wavelength ``pi / B`` of the shape collapse
  (:func:`quasiparticle.waves.shape_collapse`), and its relative ``misfit``;
- ``L_excited``: the number of excited beads at a snapshot with the peak mid-way (overlap
  above 0.1% of the largest), the other measure of the wavelength;
- ``V_continuum``, ``L_continuum``: the continuum predictions at ``v_max`` (PHYSICS.md §6),
  and ``V_rel_error = V_fit / V_continuum - 1``;
- ``rebounding``: the beads of the chain's first half moving backwards at the end faster
  than ``REBOUND`` (0.1%) of the striker speed (the struck end's fragmentation; slower ones
  are the wave's wake).

The continuum model holds for long waves (n near 2); the relative error grows with n.
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd

import sim
from quasiparticle.excitation import excited_beads
from quasiparticle.theory import nesterenko_speed, nesterenko_wavelength
from quasiparticle.waves import sampled_peaks, shape_collapse
from studies.sweep import run_sweep

#: Steps per bead transit of the sampled run.
PER_BEAD = 40
#: A bead rebounds when it moves backwards faster than this fraction of the striker speed.
REBOUND = 1e-3
EXPONENTS = tuple(np.round(np.arange(2.1, 5.01, 0.1), 2))
QUICK_EXPONENTS = (2.5, 3.0, 4.0)
COLUMNS = ("n", "n_beads", "convention", "V_peak", "V_fit", "V_continuum", "V_rel_error",
           "v_max", "v_max_over_v0", "L_fit", "L_excited", "L_continuum", "misfit", "rebounding",
           "energy_error", "status", "wall_time")
#: The unit convention of every row (PHYSICS.md §2).
CONVENTION = sim.DISSERTATION_SI.name


def default_beads(n) -> int:
    """Chain length: long waves (n near 2) need a longer run to form."""
    return 400 if n < 2.5 else 200


def run_point(*, n, n_beads=None) -> dict:
    """One exponent: the formed wave's speed, shape and length against the continuum; one row."""
    if not n > 2:
        raise ValueError(f"n must be > 2 (a solitary wave needs n > 2); got {n}")
    n_beads = default_beads(n) if n_beads is None else int(n_beads)
    if n_beads < 60:
        raise ValueError(f"n_beads must be at least 60 for the wave to form; got {n_beads}")
    conv = sim.DISSERTATION_SI
    chain, state = conv.scene("uniform", exponent=float(n), n_beads=n_beads)
    started = time.perf_counter()
    last = n_beads - 20
    arrival = sim.simulate(chain, state, method="DOP853", rtol=1e-9, keep="none",
                           stop=sim.PulseReaches(last))
    first = n_beads // 2
    beads = np.arange(first, last)
    probe = sim.Probe(beads=beads, times=[arrival.t_end * (first + last) / 2 / last])
    run = sim.simulate(chain, state, arrival.t_end, method="blanes_moan",
                       dt=arrival.t_end / last / PER_BEAD, keep="none", observers=[probe],
                       energy_tol=1e-4, raise_on_failure=False)
    d, m, a = float(chain.diameters[0]), float(chain.masses[0]), float(chain.prefactors[0])
    t, v = probe.t, probe.v
    peak_t, peak_v = sampled_peaks(t, v)
    x = beads.astype(float)                       # positions in bead diameters
    ok = np.isfinite(peak_t)
    slope = np.polyfit(peak_t[ok], x[ok], 1)[0]   # beads per second
    v_max = float(np.median(peak_v[ok]))
    collapse = shape_collapse(t, v, x, n, slope)
    snapshot = next(iter(probe.snapshots.values()))
    overlaps = np.maximum(chain.precompression + snapshot.u[:-1] - snapshot.u[1:], 0.0)
    v_c = nesterenko_speed(n, a, m, d, v_max)
    v0 = float(np.max(state.v))
    return {"n": float(n), "n_beads": n_beads, "convention": conv.name,
            "V_peak": slope * d, "V_fit": collapse["speed"] * d, "V_continuum": v_c,
            "V_rel_error": collapse["speed"] * d / v_c - 1.0, "v_max": v_max,
            "v_max_over_v0": v_max / v0, "L_fit": collapse["wavelength"],
            "L_excited": int(excited_beads(overlaps).sum()),
            "L_continuum": float(nesterenko_wavelength(n)), "misfit": collapse["misfit"],
            "rebounding": int(np.sum(run.final_state.v[:n_beads // 2] < -REBOUND * v0)),
            "energy_error": float(abs(run.energy_error_max)), "status": run.status.value,
            "wall_time": time.perf_counter() - started}


def default_grid(*, quick=False) -> list[dict]:
    return [{"n": float(n)} for n in (QUICK_EXPONENTS if quick else EXPONENTS)]


def run(grid=None, *, quick=False, executor=None, cache_dir=None, workers=None,
        scheduler=None) -> pd.DataFrame:
    """The monodisperse study: one row per exponent (:func:`run_point`), through a sweep."""
    points = default_grid(quick=quick) if grid is None else list(grid)
    return run_sweep("monodisperse", run_point, points, columns=COLUMNS, executor=executor,
                     cache_dir=cache_dir, workers=workers, scheduler=scheduler)


def summarize(table: pd.DataFrame) -> str:
    cols = ["n", "V_fit", "V_continuum", "V_rel_error", "v_max_over_v0", "L_fit", "L_excited",
            "L_continuum", "rebounding", "status"]
    ok = table[[c for c in cols if c in table]]
    return ("speed (m/s) and wavelength (beads) of the formed wave against the continuum:\n"
            + ok.to_string(index=False, float_format=lambda x: f"{x:.4g}"))
