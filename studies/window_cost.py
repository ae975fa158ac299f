"""The active window's cost per traversed bead against the chain's length, on each scene.

A pulse crossing a chain of N beads at rest costs, with the event-driven window of
:mod:`sim.window`, the same per bead it crosses however long the chain is when only the few
beads of the pulse move: the rest wait at rest. Behind a pulse that leaves beads moving, the
window keeps them, and the cost per bead grows with the trail. This benchmark measures both,
on the scenes of :mod:`studies.work_precision` (the dissertation's SI convention, a 0.11 m/s
striker): the Hertz chain, the 3.0 -> 2.5 interface at bead 50 and the disordered chain, each
with the fixed-step setting of :data:`studies.run_cost.SETTINGS`, run until the pulse reaches
bead ``N - 10`` (:func:`studies.run_cost.arrival_time`, found once by a run with a probe), for
N = 10^3, 10^4 and 10^5: whole-chain runs. The beads crossed are read from the final state
(:func:`studies.run_cost.front`). The
wall time includes everything the engine does for the run (its O(N) set-up too). The lengths
are timed in turn, round after round, and the ratio to the shortest chain is the median of
the ratios within a round. A length whose run is forecast (from the two before it) to take
longer than ``budget`` seconds is skipped, and its row says so.

Run ``qp window``, or ``qp bench --cost`` for every scene.
"""

from __future__ import annotations

import math
import statistics

import numpy as np

import sim
from studies import work_precision as wp
from studies.run_cost import SETTINGS, arrival_time, front, scene_run

#: Chain lengths timed, shortest first (the ratios are to the shortest).
LENGTHS = (1_000, 10_000, 100_000)
#: The acceptance bound of the longest chain's cost per bead over the shortest's (Hertz).
TARGET_RATIO = 1.5
#: Seconds a single run may be forecast to take before its length is skipped.
BUDGET = 600.0


def _run(scene: str, n_beads: int) -> tuple[sim.Run, int]:
    """One timed run of ``scene`` with ``n_beads`` beads, and the beads its pulse crossed."""
    t_end = arrival_time(scene, n_beads)
    run = scene_run(scene, n_beads, t_end, t_end / (n_beads - 10) / SETTINGS[scene][1])
    return run, front(run.final_state, wp.build_scene(scene, n_beads).v0)


def _forecast(done: dict, n: int) -> float:
    """Seconds a run of ``n`` beads should take, from the cost per bead of the runs ``done``
    (``{length: seconds}``), extrapolated in log-log from the last two (or linearly)."""
    lengths = sorted(done)
    if len(lengths) < 2:
        return done[lengths[-1]] * n / lengths[-1] if lengths else 0.0
    (n1, t1), (n2, t2) = [(k, done[k]) for k in lengths[-2:]]
    growth = math.log(t2 / t1) / math.log(n2 / n1)
    return t2 * (n / n2) ** growth


def measure(lengths=LENGTHS, repeat=5, scene="hertz", budget=BUDGET) -> list[dict]:
    """Cost per traversed bead for each chain length.

    Parameters
    ----------
    lengths : sequence of int
        Chain lengths (each > 60, for the interface at bead 50), shortest first.
    repeat : int
        Rounds; every length is run once per round.
    scene : str
        One of :data:`studies.work_precision.SCENES`.
    budget : float
        Seconds a single run may be forecast to take; longer lengths are skipped.

    Returns
    -------
    list of dict
        Per length: ``n_beads``, ``crossed`` (beads), ``us_per_bead`` (median wall time over
        ``crossed``, µs), ``ratio`` (the median within-round ratio to the first length),
        ``window_mean`` (beads), ``steps``, ``energy_error`` (worst relative) and ``status``
        (the run's, or "skipped: ..." with the forecast).
    """
    lengths = [int(n) for n in lengths]
    if not lengths or min(lengths) <= 60:
        raise ValueError(f"lengths must be chain lengths above 60 beads; got {lengths}")
    if isinstance(repeat, bool) or not isinstance(repeat, int) or repeat < 1:
        raise ValueError(f"repeat must be a positive integer; got {repeat!r}")
    if scene not in wp.SCENES:
        raise ValueError(f"scene must be one of {wp.SCENES}; got {scene!r}")
    _run(scene, 80)   # load the compiled kernels
    skipped, rounds, runs = {}, [], {}
    for k in range(repeat):
        per_bead = {}
        for n in lengths:
            if n in skipped:
                continue
            # the first round decides which lengths fit the budget
            forecast = _forecast({m: runs[m][0].stats.wall_time for m in per_bead}, n)
            if k == 0 and forecast > budget:
                skipped[n] = forecast
                continue
            runs[n] = _run(scene, n)
            per_bead[n] = runs[n][0].stats.wall_time / max(runs[n][1], 1)
        rounds.append(per_bead)
    timed = [n for n in lengths if n not in skipped]
    first = timed[0]
    rows = []
    for n in lengths:
        if n in skipped:
            rows.append({"n_beads": n, "crossed": math.nan, "us_per_bead": math.nan,
                         "ratio": math.nan, "window_mean": math.nan, "steps": math.nan,
                         "energy_error": math.nan,
                         "status": f"skipped: forecast {skipped[n]:.0f} s > {budget:.0f} s"})
            continue
        run, crossed = runs[n]
        rows.append({"n_beads": n, "crossed": crossed,
                     "us_per_bead": 1e6 * statistics.median(r[n] for r in rounds),
                     "ratio": statistics.median(r[n] / r[first] for r in rounds),
                     "window_mean": run.stats.window_mean, "steps": run.stats.n_steps,
                     "energy_error": run.energy_error_max, "status": run.status.value})
    return rows


def format_rows(scene: str, rows: list[dict], repeat: int) -> str:
    """The printed table of :func:`measure`, with the verdict of the Hertz chain's target."""
    method, per_bead, substeps = SETTINGS[scene]
    lines = [f"{scene}: {method} dt = tau/{per_bead}, x{substeps} at contacts, windowed, until "
             f"the pulse reaches bead N - 10 (medians of {repeat} rounds)",
             f"  {'N':>8} {'crossed':>8} {'us/bead':>9} {'ratio':>6} {'window':>8} {'steps':>9} "
             f"{'energy err':>10}  status"]
    for r in rows:
        if math.isnan(r["us_per_bead"]):
            lines.append(f"  {r['n_beads']:>8} {'-':>8} {'-':>9} {'-':>6} {'-':>8} {'-':>9} "
                         f"{'-':>10}  {r['status']}")
            continue
        lines.append(f"  {r['n_beads']:>8} {r['crossed']:>8} {r['us_per_bead']:>9.2f} "
                     f"{r['ratio']:>6.2f} {r['window_mean']:>8.1f} {r['steps']:>9} "
                     f"{r['energy_error']:>10.1e}  {r['status']}")
    measured = [r for r in rows if not math.isnan(r["ratio"])]
    last = measured[-1]
    line = (f"cost per traversed bead, N = {last['n_beads']} over N = {measured[0]['n_beads']}: "
            f"{last['ratio']:.2f}x")
    if scene == "hertz":
        line += f" (target <= {TARGET_RATIO}x: {'met' if last['ratio'] <= TARGET_RATIO else 'NOT met'})"
    elif len(measured) > 1 and last["window_mean"] > 2 * measured[0]["window_mean"]:
        growth = np.log(last["window_mean"] / measured[0]["window_mean"]) / np.log(
            last["n_beads"] / measured[0]["n_beads"])
        line += (f"; the window grows as N^{growth:.2f} ({measured[0]['window_mean']:.0f} -> "
                 f"{last['window_mean']:.0f} beads): the beads left moving behind the pulse stay "
                 f"in it")
    lines.append(line)
    return "\n".join(lines)
