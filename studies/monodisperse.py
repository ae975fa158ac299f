"""Monodisperse chains (docs/model.md §7.1): the solitary wave against the continuum theory.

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
- ``V_continuum``, ``L_continuum``: the continuum predictions at ``v_max`` (docs/model.md §6),
  and ``V_rel_error = V_fit / V_continuum - 1``;
- ``rebounding``: the beads of the chain's first half moving backwards at the end faster
  than ``REBOUND`` (0.1%) of the striker speed (the struck end's fragmentation; slower ones
  are the wave's wake).

The continuum model holds for long waves (n near 2); the relative error grows with n.
:func:`claims` answers the dissertation's claims C5.1 to C5.4 (:mod:`studies.claims`) from
the table.
"""

from __future__ import annotations

import math
import time
import warnings

import numpy as np
import pandas as pd
import scipy.stats

import sim
from quasiparticle.excitation import excited_beads
from quasiparticle.theory import nesterenko_speed, nesterenko_wavelength
from quasiparticle.waves import sampled_peaks, shape_collapse
from studies.claims import claim_row, claims_frame, not_measured, pending, successful
from studies.study import Study

#: Steps per bead transit of the sampled run.
PER_BEAD = 40
#: A bead rebounds when it moves backwards faster than this fraction of the striker speed.
REBOUND = 1e-3
EXPONENTS = tuple(np.round(np.arange(2.1, 5.01, 0.1), 2))
QUICK_EXPONENTS = (2.5, 3.0, 4.0)
COLUMNS = ("n", "n_beads", "convention", "V_peak", "V_fit", "V_continuum", "V_rel_error",
           "v_max", "v_max_over_v0", "L_fit", "L_excited", "L_continuum", "misfit", "rebounding",
           "energy_error", "status", "wall_time")
#: The unit convention of every row (docs/model.md §2).
CONVENTION = sim.DISSERTATION_SI.name


def default_beads(n) -> int:
    """Chain length: long waves (n near 2) need a longer run to form."""
    return 400 if n < 2.5 else 200


def _validated(n, n_beads) -> int:
    """The chain length of exponent ``n`` (default :func:`default_beads`), checked."""
    if not n > 2:
        raise ValueError(f"n must be > 2 (a solitary wave needs n > 2); got {n}")
    n_beads = default_beads(n) if n_beads is None else int(n_beads)
    if n_beads < 60:
        raise ValueError(f"n_beads must be at least 60 for the wave to form; got {n_beads}")
    return n_beads


def _sampled_run(chain, state, *, snapshot, raise_on_failure=True):
    """The study's sampled run of the struck chain: ``(probe, run)``.

    A DOP853 run finds when the pulse reaches bead ``N - 20``; a Blanes-Moan run with
    ``PER_BEAD`` steps per bead transit to that time samples the beads ``[N/2, N - 20)`` at
    every step end (``probe.t``, ``probe.v``) and, with ``snapshot``, keeps the whole chain
    once the peak is mid-way (the fixed step is shortened once to land on that time).
    """
    n_beads = chain.n_beads
    last = n_beads - 20
    arrival = sim.simulate(chain, state, method="DOP853", rtol=1e-9, keep="none",
                           stop=sim.PulseReaches(last))
    first = n_beads // 2
    times = [arrival.t_end * (first + last) / 2 / last] if snapshot else []
    probe = sim.Probe(beads=np.arange(first, last), times=times)
    run = sim.simulate(chain, state, arrival.t_end, method="blanes_moan",
                       dt=arrival.t_end / last / PER_BEAD, keep="none", observers=[probe],
                       energy_tol=1e-4, raise_on_failure=raise_on_failure)
    return probe, run


def rebounding_beads(v, v0) -> int:
    """The beads of the chain's first half moving backwards faster than ``REBOUND v0``.

    Parameters
    ----------
    v : array_like, shape (N,)
        Bead velocities at the end of a run, m/s.
    v0 : float
        Striker speed, m/s.
    """
    v = np.asarray(v, dtype=float)
    return int(np.sum(v[:v.size // 2] < -REBOUND * v0))


def run_point(*, n, n_beads=None, v0=None) -> dict:
    """One exponent: the formed wave's speed, shape and length against the continuum; one row.

    ``v0`` (m/s) is the striker speed, by default the convention's (0.11 m/s).
    """
    n_beads = _validated(n, n_beads)
    conv = sim.DISSERTATION_SI if v0 is None else sim.DISSERTATION_SI.with_striker(v0)
    chain, state = conv.scene("uniform", exponent=float(n), n_beads=n_beads)
    started = time.perf_counter()
    probe, run = _sampled_run(chain, state, snapshot=True, raise_on_failure=False)
    d, m, a = float(chain.diameters[0]), float(chain.masses[0]), float(chain.prefactors[0])
    t, v = probe.t, probe.v
    peak_t, peak_v = sampled_peaks(t, v)
    x = probe.beads.astype(float)                 # positions in bead diameters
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
            "rebounding": rebounding_beads(run.final_state.v, v0),
            "energy_error": float(abs(run.energy_error_max)), "status": run.status.value,
            "wall_time": time.perf_counter() - started}


def formed_wave_samples(n, n_beads=None) -> dict:
    """The formed wave's velocity samples: the sampled run of :func:`run_point`.

    The same two runs (DOP853 to the pulse at bead ``N - 20``, then Blanes-Moan with
    ``PER_BEAD`` steps per bead transit sampling the beads ``[N/2, N - 20)`` at every step
    end), without the mid-way snapshot, which would shorten one step.

    Parameters
    ----------
    n : float
        Contact exponent (> 2).
    n_beads : int, optional
        Chain length (at least 60; default :func:`default_beads`).

    Returns
    -------
    dict
        ``t`` (K,): the step-end times, s; ``v`` (K, B): the sampled beads' velocities,
        m/s; ``x`` (B,): their positions, bead diameters; ``chain``: the struck
        :class:`sim.Chain` (SI convention); ``energy_error``: the sampled run's largest
        relative energy error.
    """
    n_beads = _validated(n, n_beads)
    chain, state = sim.DISSERTATION_SI.scene("uniform", exponent=float(n), n_beads=n_beads)
    probe, run = _sampled_run(chain, state, snapshot=False)
    return {"t": probe.t, "v": probe.v, "x": probe.beads.astype(float), "chain": chain,
            "energy_error": float(abs(run.energy_error_max))}


#: The formation run stops when the pulse is this many beads before the far end.
FORMATION_MARGIN = 8


def formation_run(n, n_beads) -> sim.Run:
    """The struck chain of exponent ``n`` while its solitary wave forms, with dense output.

    The uniform chain of the SI convention (steel, 0.11 m/s striker at bead 0), run by
    DOP853 (rtol 1e-9) until the pulse reaches bead ``n_beads - FORMATION_MARGIN``.

    Parameters
    ----------
    n : float
        Contact exponent (> 2).
    n_beads : int
        Chain length (more than ``FORMATION_MARGIN``).

    Returns
    -------
    sim.Run
        The run (times in s, velocities in m/s), its dense output kept.
    """
    if not n > 2:
        raise ValueError(f"n must be > 2 (a solitary wave needs n > 2); got {n}")
    if not int(n_beads) > FORMATION_MARGIN:
        raise ValueError(f"n_beads must exceed {FORMATION_MARGIN}; got {n_beads}")
    chain, state = sim.DISSERTATION_SI.scene("uniform", exponent=n, n_beads=int(n_beads))
    return sim.simulate(chain, state, method="DOP853", rtol=1e-9,
                        stop=sim.PulseReaches(int(n_beads) - FORMATION_MARGIN))


def default_grid(*, quick=False) -> list[dict]:
    return [{"n": float(n)} for n in (QUICK_EXPONENTS if quick else EXPONENTS)]


def summarize(table: pd.DataFrame) -> str:
    cols = ["n", "V_fit", "V_continuum", "V_rel_error", "v_max_over_v0", "L_fit", "L_excited",
            "L_continuum", "rebounding", "status"]
    ok = table[[c for c in cols if c in table]]
    return ("speed (m/s) and wavelength (beads) of the formed wave against the continuum:\n"
            + ok.to_string(index=False, float_format=lambda x: f"{x:.4g}"))


#: What the claims expect: the rebounding beads at n = 2.5 (C5.1, "~5"), the largest relative
#: speed error that still "agrees well" (C5.4).
REBOUND_N = 2.5
REBOUND_RANGE = (3, 8)
SPEED_AGREES = 0.05
#: Rows at each end of n whose spread gives the wavelength ratios' intervals there (C5.3).
END = 3
#: Bootstrap resamples and the confidence level of the claims' intervals.
BOOTSTRAP = 999
CONFIDENCE = 0.95


def claims(table: pd.DataFrame, *, bootstrap=BOOTSTRAP, seed=0) -> pd.DataFrame:
    """The answers to claims C5.1 to C5.4 (:mod:`studies.claims`) from the study's table.

    Only rows with ``status == "success"`` count; a claim the rows cannot decide (too few
    exponents on a quick grid, failed points) is "not measured".

    Parameters
    ----------
    table : pandas.DataFrame
        The study's table (:func:`run`).
    bootstrap, seed : int
        Resamples of the misfit's rank correlation (C5.2) and their seed.

    Returns
    -------
    pandas.DataFrame
        One row per claim (two for C5.3), columns :data:`studies.claims.COLUMNS`.
    """
    # a table of failed rows lacks the measured columns: they are NaN here
    ok = successful(table, COLUMNS)
    ok = ok[np.isfinite(ok["n"])].sort_values("n")
    return claims_frame([_claim_rebound(ok), _claim_shape(ok, bootstrap, seed),
                         *_claims_wavelength(ok), _claim_speed(ok), *pending("monodisperse")])


def _claim_rebound(ok) -> dict:
    quantity = f"rebounding beads at n = {REBOUND_N:g}"
    rows = ok[np.isclose(ok["n"], REBOUND_N) & np.isfinite(ok["rebounding"])]
    if rows.empty:
        return not_measured("C5.1", quantity, f"no successful point n = {REBOUND_N:g} in the table")
    count = int(rows["rebounding"].iloc[0])
    lo, hi = REBOUND_RANGE
    if lo <= count <= hi:
        verdict = "reproduced"
    else:
        verdict = "refuted" if count == 0 else "differs"
    return claim_row("C5.1", quantity, count, math.nan, math.nan, f"~5 ({lo} .. {hi})", verdict,
                     f"criterion: {lo} to {hi} beads; no interval: a count from one run, set by "
                     f"the threshold REBOUND = {REBOUND:g} of the striker speed; the wave forming "
                     "within ~10 beads and the rebound speeds' exponential decay are not measured "
                     "by the table")


def _claim_shape(ok, bootstrap, seed) -> dict:
    quantity = "Spearman correlation of the shape misfit with n"
    rows = ok[np.isfinite(ok["misfit"])]
    n, misfit = rows["n"].to_numpy(float), rows["misfit"].to_numpy(float)
    if np.unique(n).size < 3:
        return not_measured("C5.2", quantity, f"{np.unique(n).size} exponent(s) with a shape fit; "
                            "a trend needs at least 3")

    def rho(a, b):
        # a resample of one n (or one misfit) shows no trend: 0, not NaN, which would
        # void the interval and which leans towards "no trend"
        if np.ptp(a) == 0 or np.ptp(b) == 0:
            return 0.0
        return scipy.stats.spearmanr(a, b).statistic

    value = rho(n, misfit)
    # random_state (not rng) is what scipy >= 1.11 accepts
    with warnings.catch_warnings():   # a few points give a degenerate distribution: reported
        warnings.simplefilter("ignore", scipy.stats.DegenerateDataWarning)
        res = scipy.stats.bootstrap((n, misfit), rho, paired=True, vectorized=False,
                                    n_resamples=bootstrap, method="percentile",
                                    confidence_level=CONFIDENCE,
                                    random_state=np.random.default_rng(seed))
    low, high = float(res.confidence_interval.low), float(res.confidence_interval.high)
    ends = (f"misfit {misfit[0]:.3g} at n = {n[0]:g}, {misfit[-1]:.3g} at n = {n[-1]:g}; L_fit "
            f"{rows['L_fit'].iloc[-1]:.3g} beads at n = {n[-1]:g}")
    method = (f"{CONFIDENCE:.0%} percentile bootstrap over the {len(n)} rows "
              f"(scipy.stats.bootstrap, {bootstrap} resamples)")
    if not (math.isfinite(low) and math.isfinite(high)):
        verdict, why = "not measured", "no interval"
    elif low > 0:
        verdict, why = "reproduced", "the misfit to the continuum shape grows with n"
    elif high < 0:
        verdict, why = "refuted", "the misfit to the continuum shape falls with n"
    else:
        verdict, why = "not measured", "the interval holds 0: these rows do not resolve the trend"
    return claim_row("C5.2", quantity, value, low, high, "> 0 (small at small n, large at large n)",
                     verdict, f"{why}; {ends}; {method}")


def _end_intervals(n, ratio):
    """Mean and t-interval of ``ratio`` over the ``END`` rows at each end of ``n``."""
    t = scipy.stats.t.ppf((1 + CONFIDENCE) / 2, END - 1)
    out = []
    for part in (slice(None, END), slice(-END, None)):
        r = ratio[part]
        half = t * np.std(r, ddof=1) / math.sqrt(END)
        out.append((float(np.mean(r)), float(np.mean(r) - half), float(np.mean(r) + half),
                    f"{n[part][0]:g} .. {n[part][-1]:g}"))
    return out


def _claims_wavelength(ok) -> list[dict]:
    rows = ok[np.isfinite(ok["L_fit"]) & np.isfinite(ok["L_excited"]) & (ok["L_continuum"] > 0)]
    n = rows["n"].to_numpy(float)
    measures = (("L_fit", "~1 at the smallest n, < 1 at the largest"),
                ("L_excited", "< 1 at the smallest n, > 1 at the largest"))
    if len(n) < 2 * END:
        return [not_measured("C5.3", f"{name} / L_continuum at the largest n",
                             f"{len(n)} exponent(s) with both wavelengths; each end of n needs "
                             f"{END} of its own for an interval") for name, _ in measures]
    method = (f"{CONFIDENCE:.0%} t-interval from the spread over the {END} rows at each end of n")
    answers = []
    for name, expected in measures:
        ratio = rows[name].to_numpy(float) / rows["L_continuum"].to_numpy(float)
        (s_mean, s_low, s_high, s_span), (mean, low, high, span) = _end_intervals(n, ratio)
        small = f"at n = {s_span}: {s_mean:.3g} [{s_low:.3g}, {s_high:.3g}]"
        if name == "L_fit":
            small_ok, large_ok, opposite = s_low <= 1 <= s_high, high < 1, low > 1
            parts = ("agrees with L_n at small n" if small_ok else "not L_n at small n",
                     "shorter at large n" if large_ok else "not shorter at large n")
        else:
            small_ok, large_ok, opposite = s_high < 1, low > 1, s_low > 1 and high < 1
            parts = ("below L_n at small n" if small_ok else "not below L_n at small n",
                     "above at large n" if large_ok else "not above at large n")
        if small_ok and large_ok:
            verdict = "reproduced"
        else:
            verdict = "refuted" if opposite else "differs"
        answers.append(claim_row("C5.3", f"{name} / L_continuum at the largest n (n = {span})",
                                 mean, low, high, expected, verdict,
                                 f"{', '.join(parts)}; {small}; {method}"))
    return answers


def _claim_speed(ok) -> dict:
    quantity = "V_fit / V_continuum - 1 of the largest size over n"
    rows = ok[np.isfinite(ok["V_rel_error"])]
    if len(rows) < 2:
        return not_measured("C5.4", quantity, f"{len(rows)} exponent(s) with a speed fit; a range "
                            "over n needs at least 2")
    error = rows["V_rel_error"].to_numpy(float)
    n = rows["n"].to_numpy(float)
    worst = int(np.argmax(np.abs(error)))
    peak = rows["V_peak"] / rows["V_continuum"] - 1
    over = n[np.abs(error) >= SPEED_AGREES]
    verdict = "reproduced" if abs(error[worst]) < SPEED_AGREES else "differs"
    note = (f"criterion: |V_fit / V_continuum - 1| < {SPEED_AGREES:.0%} over n = {n[0]:g} .. "
            f"{n[-1]:g}; the interval is its range over the rows; largest at n = {n[worst]:g}"
            + (f", at least {SPEED_AGREES:.0%} from n = {over.min():g}" if over.size else "")
            + f"; from the peak's travel: largest |V_peak / V_continuum - 1| = "
            f"{np.nanmax(np.abs(peak)):.3g}")
    return claim_row("C5.4", quantity, error[worst], error.min(), error.max(),
                     f"|.| < {SPEED_AGREES:g}", verdict, note)


#: The study's contract (:class:`studies.study.Study`).
STUDY = Study("monodisperse", run_point, COLUMNS, CONVENTION, default_grid, summarize, claims)
#: The study's table: one row per point (:meth:`studies.study.Study.run`).
run = STUDY.run
