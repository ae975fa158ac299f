"""What the decay studies share: the leading pulse's energy along a chain, and its fit.

A run keeps the whole chain at ``SNAPSHOTS`` times (a :class:`sim.Probe`) until its pulse
reaches bead ``N - MARGIN``; at each the leading pulse is found
(:func:`quasiparticle.waves.leading_pulse_track`, run by :func:`track_leading_pulse`), and
``E(x) = E0 exp(-gamma x)`` is fitted to its energy against its position over the beads
``[START, N - MARGIN]`` up to where the trailing noise overtakes it (:func:`fit_decay`).
"""

from __future__ import annotations

import numpy as np
import scipy.stats

import sim
from quasiparticle.waves import energy_decay, leading_pulse_track, sampled_peaks

SNAPSHOTS = 400
#: Run length, given a transit time per bead, in units of that transit over the chain.
TRANSITS = 1.3
START = 30
MARGIN = 20
#: Robust standard deviations beyond which a point is left out of the decay fit, unless it
#: lies within CLIP_FLOOR of the line in log E (2%: a steady pulse's scatter is rounding).
CLIP = 3.0
CLIP_FLOOR = 0.02
#: Fewest points on each side of a split between the decaying pulse and the trail.
MIN_SEGMENT = 6
#: The trail can overtake only a pulse that has lost a real share of its energy: the fitted
#: line before a split must fall by at least this much in log E (10%). A clean decay with a
#: small gamma then never splits on the rounding-level kinks of its snapshots.
OVERTAKE_DROP = 0.1
#: A decay fit is trusted (``fit_ok``) with at least this many points over this many beads.
MIN_FIT_POINTS = 30
MIN_FIT_SPAN = 100.0
#: The radiated tail: the beads just behind the leading pulse whose energy is compared with
#: the pulse's (:func:`tail_energy`), from this many beads behind its first bead to 2 behind.
TAIL_BEADS = 20


def _scheme(rtol, dt):
    """DOP853 at ``rtol``, or with ``dt`` (s) the windowed Blanes-Moan scheme."""
    return sim.Adaptive("DOP853", rtol) if dt is None else sim.FixedStep("blanes_moan", dt)


def track_leading_pulse(chain, state, t_end, *, dt=None, rtol=1e-8, snapshots=SNAPSHOTS,
                        beads=()) -> dict:
    """Run the chain to ``t_end`` and find its leading pulse at ``snapshots`` times.

    DOP853 at ``rtol`` runs it, or with ``dt`` the windowed Blanes-Moan scheme (far faster on
    long chains). The pulse positions kept are those within ``[START, N - MARGIN]``.

    Returns
    -------
    dict
        ``t`` (s), ``x`` (beads), ``e`` (J): the kept snapshot times, the leading pulse's
        position and energy there; ``tail`` (the energy of the ``TAIL_BEADS`` beads behind the
        pulse over the pulse's, at each kept time); ``probe`` (the run's :class:`sim.Probe`,
        sampling ``beads`` at every step), ``run``.
    """
    times = np.linspace(0.0, t_end, snapshots + 1)[1:]
    probe = sim.Probe(beads=beads, times=times)
    run = sim.simulate(chain, state, t_end, method=_scheme(rtol, dt), keep="none",
                       observers=[probe], energy_tol=1e-4, raise_on_failure=False)
    snapshots = {t: probe.snapshots[t] for t in times if t in probe.snapshots}
    track = leading_pulse_track(chain, snapshots, START, chain.n_beads - MARGIN, TAIL_BEADS)
    return {**track, "probe": probe, "run": run}


def tail_energy(x, tail) -> tuple[float, float]:
    """The radiated tail a travelling pulse leaves: the median, over the snapshots whose pulse
    is in the second half of the tracked range, of the energy of the ``TAIL_BEADS`` beads just
    behind it over its own (:func:`track_leading_pulse`), and the standard error of its
    ``log10`` (from the snapshots' median absolute deviation). A pulse that radiates nothing
    leaves a tail of rounding size; the formation's transient lags far behind by then.
    """
    x, tail = np.asarray(x, dtype=float), np.asarray(tail, dtype=float)
    late = tail[(x >= 0.5 * (x.min() + x.max())) & (tail > 0)] if x.size else tail
    if late.size < 3:
        return np.nan, np.nan
    logs = np.log10(late)
    spread = 1.4826 * np.median(np.abs(logs - np.median(logs)))
    return float(np.median(late)), float(1.2533 * spread / np.sqrt(late.size))


def fit_decay(x, e) -> dict:
    """Fit ``E(x) = E0 exp(-gamma x)`` to the leading pulse, up to where the trail overtakes it.

    A decaying leading pulse sinks, at some position, into the noise it leaves behind
    (docs/model.md §7.7): beyond it the "leading pulse" is trailing noise whose energy no longer
    falls. Two straight lines in ``log E``, split at each candidate position, are compared
    with one line by the Bayesian information criterion; when the split wins and the second
    line falls slower than the first, and the pulse has lost at least ``OVERTAKE_DROP`` in
    log E before it (a trail cannot overtake a pulse that has barely decayed), only the points
    before it are fitted and the split is reported as ``x_overtake``. Points more than
    ``CLIP`` robust standard deviations off the line (a snapshot whose pulse was cut in two),
    and more than 2% in energy, are left out, twice.

    Returns
    -------
    dict
        ``gamma``, ``gamma_err`` (per bead), ``E0``, ``points`` (fitted), ``x_overtake``
        (beads; NaN when the pulse stays ahead of the trail) and ``gamma_late``, the decay
        per bead of what is tracked beyond it (trailing noise in a disordered chain; in a mass
        dimer, the steady wave left once a transient has been shed).
    """
    x, e = np.asarray(x, dtype=float), np.asarray(e, dtype=float)
    if x.ndim != 1 or x.shape != e.shape or x.size < 3:
        raise ValueError(f"x and e must be matching 1-D arrays of at least 3 points; got shapes "
                         f"{x.shape} and {e.shape}")
    if not (np.all(np.isfinite(x)) and np.all(e > 0) and np.all(np.isfinite(e))):
        raise ValueError("x must be finite and e finite and > 0 (energies, fitted in log E)")
    order = np.argsort(x)
    x, y = x[order], np.log(e[order])
    keep = np.ones(x.size, dtype=bool)
    # the first line is Theil-Sen's (robust to a fifth of drop-outs, which would tilt a least
    # squares line until the good points fell outside the clip), the second least squares
    slope, intercept, *_ = scipy.stats.theilslopes(y, x)
    coef = np.array([slope, intercept])
    for _ in range(2):
        r = y - np.polyval(coef, x)
        spread = 1.4826 * np.median(np.abs(r[keep] - np.median(r[keep])))
        clipped = np.abs(r) <= max(CLIP * spread, CLIP_FLOOR)
        if clipped.sum() < max(3, x.size // 2):   # not outliers: the data are not one line
            break
        keep = clipped
        coef = np.polyfit(x[keep], y[keep], 1)
    x, y = x[keep], y[keep]
    x_overtake, gamma_late = np.nan, np.nan
    n = x.size
    if n >= 2 * MIN_SEGMENT:
        def sse(a, b):
            coef = np.polyfit(a, b, 1)
            return float(np.sum((b - np.polyval(coef, a)) ** 2)), coef[0]

        single, _ = sse(x, y)
        best = (np.inf, None, 0.0, 0.0)
        for k in range(MIN_SEGMENT, n - MIN_SEGMENT + 1):
            (s1, slope1), (s2, slope2) = sse(x[:k], y[:k]), sse(x[k:], y[k:])
            if s1 + s2 < best[0]:
                best = (s1 + s2, k, slope1, slope2)
        total, k, slope1, slope2 = best
        tiny = 1e-300
        bic_single = n * np.log(max(single, tiny) / n) + 2 * np.log(n)
        bic_split = n * np.log(max(total, tiny) / n) + 5 * np.log(n)
        dropped = -slope1 * (x[k - 1] - x[0])
        if bic_split < bic_single and slope2 > slope1 and dropped >= OVERTAKE_DROP:
            x_overtake = float(0.5 * (x[k - 1] + x[k]))
            gamma_late = float(-slope2)
            x, y = x[:k], y[:k]
    fit = energy_decay(x, np.exp(y))
    return {**fit, "x_overtake": x_overtake, "gamma_late": gamma_late}


def _fit_if_enough(x, e) -> dict:
    """:func:`fit_decay` of the tracked positions, or NaNs (and the count) below three."""
    if x.size >= 3:
        return fit_decay(x, e)
    return {"gamma": np.nan, "gamma_err": np.nan, "E0": np.nan, "points": int(x.size),
            "x_overtake": np.nan, "gamma_late": np.nan}


def measure_decay(chain, state, *, rtol=1e-8, dt=None, transit=None, peaks_at=()) -> dict:
    """Run the chain and fit the leading pulse's energy decay (:func:`fit_decay`).

    DOP853 at ``rtol`` runs the snapshots, or with ``dt`` (s) the windowed Blanes-Moan
    scheme, which is far faster on long chains (the step must resolve the stiffest contact).
    The run lasts until the pulse reaches bead ``N - MARGIN`` (a pilot run with the same
    scheme finds when), or, given ``transit`` (s per bead, e.g. of the uniform chain),
    ``TRANSITS`` times that over the chain: a pulse that decays slows down and may never get
    there. The beads ``peaks_at`` are sampled at every step of the same run.

    Returns
    -------
    dict
        ``gamma``, ``gamma_err`` (per bead), ``E0``, ``points``, ``x_overtake`` (beads),
        ``gamma_late``, ``fit_ok`` and ``fit_note`` (:func:`fit_quality`), ``tail`` and
        ``tail_log_err`` (:func:`tail_energy`), ``E_first``,
        ``E_last`` (J, the leading pulse's energy at the first and last tracked positions),
        ``energy_error``, ``status``; with ``peaks_at``, ``peaks``: the peak velocity of each
        of those beads (m/s, read off a parabola through the step-end samples).
    """
    stop = chain.n_beads - MARGIN
    if transit is None:
        t_end = sim.simulate(chain, state, method=_scheme(rtol, dt), keep="none",
                             stop=sim.PulseReaches(stop)).t_end
    else:
        t_end = TRANSITS * transit * stop
    found = track_leading_pulse(chain, state, t_end, dt=dt, rtol=rtol, beads=peaks_at)
    x, e, run = found["x"], found["e"], found["run"]
    fit = _fit_if_enough(x, e)
    fitted = x[x < fit["x_overtake"]] if np.isfinite(fit["x_overtake"]) else x
    ok, note = fit_quality(fit["points"], float(np.ptp(fitted)) if fitted.size else 0.0,
                           fit["x_overtake"])
    tail, tail_err = tail_energy(x, found["tail"])
    out = {**fit, "fit_ok": ok, "fit_note": note, "tail": tail, "tail_log_err": tail_err,
           "E_first": float(e[0]) if len(e) else np.nan,
           "E_last": float(e[-1]) if len(e) else np.nan,
           "energy_error": float(abs(run.energy_error_max)), "status": run.status.value}
    if len(peaks_at):
        probe = found["probe"]
        out["peaks"] = [float(v) for v in sampled_peaks(probe.t, probe.v)[1]]
    return out


def tracked_decay(chain, state, *, t_end, dt, snapshots=SNAPSHOTS, beads=()):
    """The study's measurement (:func:`track_leading_pulse` and :func:`fit_decay`) on windowed
    Blanes-Moan at step ``dt`` to ``t_end``, with the snapshots' velocities kept for drawing.

    Returns
    -------
    dict
        ``run``, ``probe``, ``times`` (K,), ``v`` (K, N) velocities of the snapshots, the
        leading pulse kept in ``[START, N - MARGIN]``: ``t``, ``x`` (beads), ``e`` (J), and
        ``fit`` (with ``x_overtake``, where the trail overtakes the pulse).
    """
    res = track_leading_pulse(chain, state, t_end, dt=dt, snapshots=snapshots, beads=beads)
    run, probe = res["run"], res["probe"]
    if run.status.failed:
        raise RuntimeError(f"run failed ({run.status.value}): {run.status.remedy}")
    times = np.array(sorted(probe.snapshots))
    fit = _fit_if_enough(res["x"], res["e"])
    return {**res, "times": times, "v": np.array([probe.snapshots[t].v for t in times]),
            "fit": fit}


def fit_scatter(res) -> float:
    """RMS of ``log E`` about the exponential fit of :func:`tracked_decay` over the
    fitted range (before the trail overtakes the pulse; 0: exact)."""
    fit = res["fit"]
    fitted = ~(res["x"] > fit["x_overtake"])
    x, e = res["x"][fitted], res["e"][fitted]
    return float(np.sqrt(np.mean((np.log(e / fit["E0"]) + fit["gamma"] * x) ** 2)))


def fit_quality(points, span, x_overtake) -> tuple[bool, str]:
    """Whether a decay fit can be trusted, and why not: ``(fit_ok, reason)``.

    A fit cut short — fewer than ``MIN_FIT_POINTS`` points, or spanning fewer than
    ``MIN_FIT_SPAN`` beads (a trail that overtook the pulse early) — measures the pulse's
    formation rather than its decay along the chain.
    """
    where = f" (the trail overtakes at bead {x_overtake:.0f})" if np.isfinite(x_overtake) else ""
    if points < MIN_FIT_POINTS:
        return False, f"only {points} positions fitted (fewer than {MIN_FIT_POINTS}){where}"
    if span < MIN_FIT_SPAN:
        return False, f"the fit spans only {span:.0f} beads (less than {MIN_FIT_SPAN:.0f}){where}"
    return True, ""
