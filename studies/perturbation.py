"""Stability under perturbation (docs/model.md §7.5): up to which noise an interface's reflection
stands out.

Gaussian noise of standard deviation ``sigma |dn|`` is added to every exponent of the
interfaces n1 -> n1 + dn of :data:`CASES` (3.0 -> 3.5, 3.0 -> 2.5 and the dissertation's own
dn < 0 example 3.5 -> 3.0; exponents kept above 2.05), several seeds each, and the pulses
are measured as :func:`studies.interface.run_point` does. Noise alone makes waves too, so
every noisy interface has a background: the uniform chain n1 with the same absolute noise
and seeds, run once per ``(n1, |dn|)``.

Two criteria say up to which sigma an interface's phenomena survive. The noise-free
interface (sigma = 0, one seed: it is deterministic) runs beside the noisy ones as the
reference (a reference, not a noise level: the thresholds are read from the noisy sigmas).

- **The size comparison** (the dissertation's, its §6.5; :func:`size_thresholds`): the
  phenomena survive while the waves the noise makes are smaller than the effect. The effect
  is the noise-free interface's reflected pulse (its peak speed over the incoming pulse's,
  ``|v_refl / v_in|``) and the second pulse of its transmitted train (``peak_trans_2``: the
  delayed secondary pulse for dn > 0, the multipulse's second for dn < 0); the noise waves'
  size is the same quantity in the noisy uniform chain (the largest left-moving wave, and
  the second pulse behind the leading one), the mean over the seeds. The threshold lies
  where their ratio rises through 1, between the two sigmas measured around it.
- **Detectability** (a criterion of this project's): at each sigma the reflection stands out
  while the z-score of the interface's excess, ``z = (mean signal - mean background) /
  (se_signal + se_background)``, exceeds :data:`LEVEL` = 2 (the standard errors of the
  seeds' means, added: a conservative combined error, the one the figure draws). The
  threshold is where z falls through 2: an adaptive search (:mod:`studies.search`, a
  :class:`~studies.search.Crossing`) along ``log10(sigma)`` from the coarse sigmas
  :data:`SIGMAS` (0.0025 .. 0.4, sigma relative to ``|dn|``) until the crossing is bracketed
  to :data:`RESOLUTION` = 0.05 in ``log10(sigma)``, i.e. by two sigmas a factor
  ``10**0.05 = 1.12`` apart (a relative resolution: the claims are ~1% for dn > 0 and > 5%
  for dn < 0). :func:`thresholds` reads the bracket and adds a bootstrap interval over the
  seeds.

Every noisy 3.0 -> 3.5 interface (and its noise-free reference) is also watched by the gap
detector (:func:`gap_closing`): ``gap_lifetime``, ``strike_delay`` and ``reflect_delay`` say
when the gaps at the interface close after the interface contact opens (the sequence t1 .. t5
of :func:`studies.interface.gap_sequence`); :func:`gap_ratios` compares them with the
noise-free times at the dissertation's sigma / dn = 0.05 (claim C6.12: the gaps close sooner).
"""

from __future__ import annotations

import functools
import math
import warnings

import numpy as np
import pandas as pd
import scipy.stats

import sim
from studies import interface
from studies.claims import claim_row, claims_frame, not_measured, successful, unsucceeded
from studies.search import Crossing, Scan, coarse_points
from studies.study import Study

N1 = 3.0
#: The interfaces (n1, dn): 3.0 -> 3.5, 3.0 -> 2.5, and the dissertation's example 3.5 -> 3.0.
CASES = ((N1, 0.5), (N1, -0.5), (3.5, -0.5))
#: The coarse noise levels ``sigma / |dn|`` (log-spaced; the search refines between them).
SIGMAS = (0.0025, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.4)
SEEDS = (1, 2, 3, 4, 5)
#: The z-score of the excess over the background above which the phenomenon stands out.
LEVEL = 2.0
#: Resolution of the threshold search, in log10(sigma): a bracket of ratio 10**0.05 = 1.12.
RESOLUTION = 0.05
#: Significant digits of a refined sigma (stable cache keys, readable tables).
SIGMA_DIGITS = 4
#: The quick search: both signs of dn, three sigmas around the dn = +0.5 threshold (dn = -0.5
#: stands out at all three: a lower bound), three seeds (error bars), one refinement round.
QUICK_CASES = ((N1, 0.5), (N1, -0.5))
QUICK_SIGMAS = (0.0025, 0.005, 0.01)
QUICK_SEEDS = (1, 2, 3)
QUICK_ROUNDS = 1
#: Bootstrap resamples of the seeds behind the threshold interval, and its confidence.
BOOTSTRAP = 999
CONFIDENCE = 0.95
#: ``|z|`` where the combined error is zero (one seed, or the noise-free reference): the sign
#: alone counts; finite, so that the readers keep the point.
Z_CAP = 1e6
#: What the dissertation claims (C6.6): the dn > 0 threshold ~1%, the dn < 0 one beyond 5%.
CLAIMED_UP = 0.01
CLAIMED_DOWN = 0.05
COLUMNS = ("n1", "dn", "sigma", "seed", "background", "noise", "E_refl", "E_refl_frac", "E_trans_frac",
           "end_reached", "v_in", "v_refl", "peak_trans_2", "gap_lifetime", "strike_delay",
           "reflect_delay", "energy_error", "status", "wall_time")
#: The unit convention of every row (docs/model.md §2).
CONVENTION = sim.DISSERTATION_SI.name


def run_point(*, dn, sigma, seed, background=False, n1=N1) -> dict:
    """One noisy interface n1 -> n1 + dn (or its background, the noisy uniform chain n1); one
    row."""
    noise = float(sigma) * abs(float(dn))
    n2 = float(n1) if background else float(n1) + float(dn)
    # the windowed fixed step: noise makes the adaptive schemes step through many small
    # collisions, while both media share one time scale here
    row = interface.run_point(n1=float(n1), n2=n2, noise=noise, seed=int(seed),
                              method="blanes_moan")
    watched = not background and float(dn) > 0 and float(n1) == N1
    closing = gap_closing(dn=float(dn), sigma=float(sigma), seed=int(seed)) if watched \
        else dict.fromkeys(GAP_COLUMNS, math.nan)
    return {"dn": float(dn), "sigma": float(sigma), "seed": int(seed),
            "background": bool(background), **row, **closing}


#: The gap-closing times of a noisy dn > 0 interface (C6.12), and how long it is watched: this
#: many times the pulse's time over ``at`` beads of the first medium (the last gap of the
#: noise-free interface closes after about four).
GAP_COLUMNS = ("gap_lifetime", "strike_delay", "reflect_delay")
GAP_WATCH = 6.0


def gap_watch(at=50) -> float:
    """How long :func:`gap_closing` watches an interface at bead ``at``, s.

    Parameters
    ----------
    at : int
        First bead of the second medium.

    Returns
    -------
    float
        ``GAP_WATCH`` times the time the pulse takes over ``at`` beads of the first medium
        (exponent :data:`N1`, the dissertation's SI convention: :meth:`sim.Convention.transit`),
        in s.
    """
    return GAP_WATCH * sim.DISSERTATION_SI.transit(N1) * at


def gap_closing(*, dn, sigma, seed, at=50, n_beads=150) -> dict:
    """When the gaps at a noisy interface 3.0 -> 3.0 + dn close, from when the interface
    contact opens (the sequence of :func:`studies.interface.gap_sequence`, t1 .. t5).

    The interface of :func:`noisy_interface_chain`, run by DOP853 for ``GAP_WATCH * at``
    bead transits of the first medium and watched by the gap detector
    (:func:`studies.interface.watched_sequence`).

    Returns
    -------
    dict
        ``gap_lifetime`` = t3 - t1, the interface contact's gap from opening to its collision;
        ``strike_delay`` = t4 - t1, until the right bead strikes the second medium;
        ``reflect_delay`` = t5 - t1, until the left bead reaches its left neighbour (s; NaN
        where the event does not happen within the watch).
    """
    chain, state = noisy_interface_chain(dn=dn, sigma=sigma, seed=seed, at=at, n_beads=n_beads)
    sequence = interface.watched_sequence(chain, state, gap_watch(at), at)
    t1 = sequence["t_open"]
    return {"gap_lifetime": sequence["t_collide"] - t1, "strike_delay": sequence["t_strike"] - t1,
            "reflect_delay": sequence["t_reflect"] - t1}



def noisy_interface_chain(*, dn, sigma, seed, at=50, n_beads=150):
    """The chain and striker state of one noisy interface, as :func:`run_point` runs it.

    Parameters
    ----------
    dn : float
        Exponent step of the interface 3.0 -> 3.0 + dn at bead ``at``.
    sigma : float
        Noise relative to ``|dn|``: every contact exponent gets Gaussian noise of standard
        deviation ``sigma |dn|`` (:func:`studies.interface.noisy_chain`, kept above its floor).
    seed : int
        Seed of the noise.
    at, n_beads : int
        First bead of the second medium, and chain length.

    Returns
    -------
    (sim.Chain, sim.State)
        The noisy chain (SI convention) and the struck state (0.11 m/s at bead 0).
    """
    chain, state = interface.interface_scene(N1, N1 + dn, at, n_beads)
    return interface.noisy_chain(chain, sigma * abs(dn), seed), state


#: An example run lasts the time the striker's pulse takes over this many times ``at`` beads
#: of the first medium: it reaches the interface, and what the noise scatters travels on.
EXAMPLE_TRANSITS = 2.3


def noisy_interface_run(*, dn, sigma, seed, at=50, n_beads=150,
                        transits=EXAMPLE_TRANSITS) -> sim.Run:
    """One noisy interface (:func:`noisy_interface_chain`) run with its dense output kept.

    DOP853 (rtol 1e-8, at most 2 000 000 steps) for ``transits * at`` bead transits of the
    first medium (``sim.DISSERTATION_SI.transit(3.0)`` each, s).

    Parameters
    ----------
    dn, sigma, seed, at, n_beads
        The interface and its noise, as in :func:`noisy_interface_chain`.
    transits : float
        Length of the run, in units of the time the pulse takes over ``at`` beads of the first
        medium.

    Returns
    -------
    sim.Run
        The run (times in s, velocities in m/s).
    """
    chain, state = noisy_interface_chain(dn=dn, sigma=sigma, seed=seed, at=at, n_beads=n_beads)
    t_end = transits * sim.DISSERTATION_SI.transit(N1) * at
    return sim.simulate(chain, state, t_end, method="DOP853", rtol=1e-8, max_steps=2_000_000)

# ------------------------------------------------------------------------ the search
def sigma_of(x: float) -> float:
    """The noise ``sigma / |dn|`` at ``x = log10(sigma)``, to :data:`SIGMA_DIGITS` digits."""
    return float(f"{10.0 ** x:.{SIGMA_DIGITS}g}")


def sigma_points(dn: float, seeds, sigma: float, n1: float = N1) -> list[dict]:
    """The sweep points at one sigma: the interface's seeds and its background's (which
    depends on ``n1`` and ``|dn|`` only: one run serves both signs)."""
    own = {} if n1 == N1 else {"n1": float(n1)}
    return ([{"dn": dn, "sigma": sigma, "seed": seed, "background": False, **own}
             for seed in seeds]
            + [{"dn": abs(dn), "sigma": sigma, "seed": seed, "background": True, **own}
               for seed in seeds])


def _points(dn, seeds, n1, x):
    return sigma_points(dn, seeds, sigma_of(x), n1)


def n1_of(table: pd.DataFrame) -> pd.Series:
    """Each row's first exponent n1 (:data:`N1` where the table has none)."""
    return table["n1"].fillna(N1) if "n1" in table else pd.Series(N1, index=table.index)


def excess_z(signal, background):
    """The z-score of the signal's excess over the background, along the last axis.

    Parameters
    ----------
    signal, background : array_like, shape (..., k) and (..., l)
        Reflected energy fractions of the seeds (k, l >= 1; one value has no error).

    Returns
    -------
    numpy.ndarray, shape (...)
        ``(mean signal - mean background) / (se_signal + se_background)``; where that error
        is zero, ``+-Z_CAP`` by the sign of the difference (0 for none). A signal that
        reflects nothing does not stand out (z <= 0).
    """
    s, b = np.asarray(signal, float), np.asarray(background, float)
    mean = s.mean(axis=-1)
    diff = mean - b.mean(axis=-1)
    err = _standard_error(s) + _standard_error(b)
    with np.errstate(divide="ignore", invalid="ignore"):
        z = np.where(err > 0, diff / err, np.sign(diff) * Z_CAP)
    z = np.where(mean > 0, z, np.minimum(z, 0.0))
    return np.clip(z, -Z_CAP, Z_CAP)


def _standard_error(values):
    k = values.shape[-1]
    if k < 2:
        return np.zeros(values.shape[:-1])
    return values.std(axis=-1, ddof=1) / math.sqrt(k)


def _measured(table: pd.DataFrame) -> pd.DataFrame:
    """The successful rows with a finite ``E_refl_frac``, with every column of :data:`COLUMNS`
    (:func:`studies.claims.successful`)."""
    ok = successful(table, COLUMNS)
    return ok[np.isfinite(ok["E_refl_frac"].astype(float))]


def z_of(rows: pd.DataFrame) -> tuple[float, float]:
    """The searched quantity at one sigma: the z-score of the excess (NaN when the signal or
    the background has no successful seed)."""
    ok = _measured(rows)
    if ok.empty:
        return math.nan, math.nan
    background = ok["background"].astype(bool)
    signal, back = ok.loc[~background, "E_refl_frac"], ok.loc[background, "E_refl_frac"]
    if signal.empty or back.empty:
        return math.nan, math.nan
    return float(excess_z(signal.to_numpy(float), back.to_numpy(float))), 0.0


def scans(*, quick=False) -> list[Scan]:
    """One crossing search along ``log10(sigma)`` per case (quick: 3.0 -> 3.0 +- 0.5, three
    sigmas)."""
    cases, sigmas, seeds = ((QUICK_CASES, QUICK_SIGMAS, QUICK_SEEDS) if quick
                            else (CASES, SIGMAS, SEEDS))
    return [Scan(fixed={"dn": dn, **({} if n1 == N1 else {"n1": n1})}, axis="log10_sigma",
                 coarse=np.log10(sigmas), goal=Crossing(LEVEL, RESOLUTION),
                 points=functools.partial(_points, dn, seeds, n1), value=z_of)
            for n1, dn in cases]


def reference_points(*, quick=False) -> list[dict]:
    """The noise-free interfaces (sigma = 0, one seed each)."""
    return [{"dn": dn, "sigma": 0.0, "seed": 1, "background": False,
             **({} if n1 == N1 else {"n1": n1})} for n1, dn in (QUICK_CASES if quick else CASES)]


def default_grid(*, quick=False) -> list[dict]:
    """The noise-free references and the coarse points of :func:`scans` (the search adds
    its refined points to them)."""
    return reference_points(quick=quick) + coarse_points(scans(quick=quick))


# ------------------------------------------------------------------------ the readers
def _by_sigma(signals: pd.DataFrame, backgrounds: pd.DataFrame):
    """Per sigma with a background: the sigma, the signal's and the background's seeds."""
    out = []
    for sigma, group in signals.groupby("sigma"):
        back = backgrounds.loc[backgrounds["sigma"] == sigma, "E_refl_frac"].to_numpy(float)
        if back.size:
            out.append((float(sigma), group["E_refl_frac"].to_numpy(float), back))
    return out


def _last_standing(z, level):
    """Per row of ``z`` (shape (..., K), in order of sigma): the index of the largest sigma
    that stands out, -1 where none does."""
    above = np.asarray(z) > level
    last = above.shape[-1] - 1 - np.argmax(above[..., ::-1], axis=-1)
    return np.where(above.any(axis=-1), last, -1)


def _threshold(sigmas, z, level):
    """The threshold per row of ``z``: the middle of the bracket after the last sigma that
    stands out; the largest sigma where every sigma does, 0 where none does (censored)."""
    sigmas = np.asarray(sigmas, float)
    last = _last_standing(z, level)
    upper = np.r_[sigmas[1:], sigmas[-1]]
    middle = 0.5 * (sigmas + upper)
    middle[-1] = sigmas[-1]
    return np.where(last >= 0, middle[np.maximum(last, 0)], 0.0)


def _bootstrap(measured, level, n_resamples, confidence, seed):
    """The percentile interval of the threshold when every sigma's seeds are resampled
    (:func:`scipy.stats.bootstrap`; a group of one seed stays as it is)."""
    slots, data = [], []
    for _, signal, back in measured:
        for values in (signal, back):
            if values.size >= 2:
                slots.append(len(data))
                data.append(values)
            else:
                slots.append(values)
    if not data or n_resamples <= 0:
        return math.nan, math.nan
    sigmas = [m[0] for m in measured]

    def statistic(*drawn, axis=-1):
        batch = np.shape(drawn[0])[:-1]
        groups = [drawn[slot] if isinstance(slot, int) else np.broadcast_to(slot, batch + slot.shape)
                  for slot in slots]
        z = np.stack([excess_z(groups[2 * k], groups[2 * k + 1]) for k in range(len(sigmas))],
                     axis=-1)
        return _threshold(sigmas, z, level)

    with warnings.catch_warnings():   # few seeds: many resamples repeat one threshold
        warnings.simplefilter("ignore", scipy.stats.DegenerateDataWarning)
        # random_state (not rng) is what scipy >= 1.11 accepts
        res = scipy.stats.bootstrap(data, statistic, n_resamples=n_resamples, vectorized=True,
                                    method="percentile", confidence_level=confidence,
                                    random_state=np.random.default_rng(seed))
    return float(res.confidence_interval.low), float(res.confidence_interval.high)


def thresholds(table: pd.DataFrame, *, level=LEVEL, bootstrap=BOOTSTRAP, confidence=CONFIDENCE,
               seed=0) -> pd.DataFrame:
    """Per dn: the noise ``sigma / |dn|`` up to which the reflection stands out, with intervals.

    At every noisy sigma measured (coarse or refined) the excess's z-score
    (:func:`excess_z`) is compared with ``level``; the threshold lies between the largest
    sigma that stands out and the next sigma measured. A background row serves every dn of
    its size ``|dn|``. The noise-free reference (sigma = 0) is no noise level and is left
    out: with no background and no error it always stands out, so it would put a threshold
    between 0 and the smallest sigma where the reflection stands out nowhere.

    Parameters
    ----------
    table : pandas.DataFrame
        The study's rows (a search or a plain grid); only successful ones count.
    level : float
        The z-score that counts as standing out.
    bootstrap : int
        Resamples of the seeds at each sigma (0: no bootstrap interval).
    confidence : float
        Confidence level of the bootstrap interval.
    seed : int
        Seed of the resampling.

    Returns
    -------
    pandas.DataFrame
        Per case (``n1``, ``dn``): ``sigma_max`` (the middle of the bracket), ``sigma_err`` (its half width),
        ``sigma_low``, ``sigma_high`` (the bracket), ``sigma_boot_low``, ``sigma_boot_high``
        (the percentile interval of the threshold over the resampled seeds; a resample in
        which no sigma stands out counts as 0, one in which every sigma does as the largest),
        ``survival`` ("threshold"; "everywhere": it stands out at every sigma, ``sigma_max``
        is the largest, a lower bound, ``sigma_err`` 0 and ``sigma_high`` inf; "nowhere": it
        stands out at no sigma measured, so the threshold lies below the scan: ``sigma_high``
        is the smallest sigma, an upper bound, the rest NaN), ``sigmas``
        (the noisy sigmas measured) and ``seeds`` (the fewest at any of them).
    """
    columns = ["n1", "dn", "sigma_max", "sigma_err", "sigma_low", "sigma_high", "sigma_boot_low",
               "sigma_boot_high", "survival", "sigmas", "seeds"]
    ok = _measured(table)
    if ok.empty:
        return pd.DataFrame([], columns=columns)
    ok = ok.assign(n1=n1_of(ok))
    background = ok["background"].astype(bool)
    signals, backgrounds = ok[~background & (ok["sigma"] > 0)], ok[background]
    rows = []
    for (n1, dn), group in signals.groupby(["n1", "dn"]):
        own = backgrounds[(backgrounds["n1"] == n1) & (backgrounds["dn"].abs() == abs(dn))]
        measured = _by_sigma(group, own)
        if not measured:
            continue
        sigmas = np.array([m[0] for m in measured])
        z = np.array([float(excess_z(signal, back)) for _, signal, back in measured])
        last = int(_last_standing(z, level))
        row = {"n1": float(n1), "dn": float(dn), "sigmas": len(sigmas),
               "seeds": min(min(signal.size, back.size) for _, signal, back in measured)}
        if last < 0:
            row.update(sigma_max=math.nan, sigma_err=math.nan, sigma_low=math.nan,
                       sigma_high=sigmas[0], survival="nowhere")
        elif last == len(sigmas) - 1:
            row.update(sigma_max=sigmas[last], sigma_err=0.0, sigma_low=sigmas[last],
                       sigma_high=math.inf, survival="everywhere")
        else:
            low, high = sigmas[last], sigmas[last + 1]
            row.update(sigma_max=0.5 * (low + high), sigma_err=0.5 * (high - low),
                       sigma_low=low, sigma_high=high, survival="threshold")
        row["sigma_boot_low"], row["sigma_boot_high"] = (
            _bootstrap(measured, level, bootstrap, confidence, seed) if last >= 0
            else (math.nan, math.nan))
        rows.append(row)
    return pd.DataFrame(rows, columns=columns)


#: The effects the size comparison weighs against the noise waves (:func:`size_thresholds`):
#: name -> (the column, whether it is a transmitted quantity).
EFFECTS = {"reflected pulse": ("reflected", False), "second transmitted pulse": ("peak_trans_2", True)}


def _effect_values(rows: pd.DataFrame, column: str, transmitted: bool) -> np.ndarray:
    """``column`` of ``rows`` (``"reflected"``: ``|v_refl / v_in|``, 0 where no reflected wave
    formed), NaN where a transmitted quantity was measured after energy reached the chain's
    end."""
    if column == "reflected":
        values = (rows["v_refl"] / rows["v_in"]).abs()
        if "E_refl" in rows:   # E_refl is 0 exactly where no reflected wave formed
            values = values.where(rows["E_refl"] != 0, 0.0)
    else:
        values = rows[column].astype(float)
    if transmitted:
        values = values.where(interface.transmitted(rows))
    return values.to_numpy(float)


def size_thresholds(table: pd.DataFrame) -> pd.DataFrame:
    """Per case and effect: up to which sigma the noise waves stay smaller than the effect.

    The effect is the noise-free interface's value (sigma = 0); the noise waves' size at a
    sigma is the same quantity's mean over the background's seeds (module docstring). Their
    ratio rises with sigma; the threshold lies where it first reaches 1, between the last
    sigma below and the first at or above (``sigma_low``, ``sigma_high``), ``sigma_max`` the
    geometric middle of that bracket.

    Returns
    -------
    pandas.DataFrame
        Per (``n1``, ``dn``, ``effect``): ``size`` (the effect, over v_in), ``sigma_max``,
        ``sigma_low``, ``sigma_high``, ``survival`` ("threshold", "everywhere": smaller at
        every sigma measured, ``sigma_high`` inf; "nowhere": not even at the smallest,
        ``sigma_low`` 0), ``ratios`` (``sigma: noise / effect`` in words) and ``seeds`` (the
        fewest background seeds at any sigma).
    """
    columns = ["n1", "dn", "effect", "size", "sigma_max", "sigma_low", "sigma_high", "survival",
               "ratios", "seeds"]
    ok = _measured(table)
    if ok.empty:
        return pd.DataFrame([], columns=columns)
    ok = ok.assign(n1=n1_of(ok))
    background = ok["background"].astype(bool)
    rows = []
    for (n1, dn), reference in ok[~background & (ok["sigma"] == 0)].groupby(["n1", "dn"]):
        noise = ok[background & (ok["n1"] == n1) & (ok["dn"].abs() == abs(dn))
                   & (ok["sigma"] > 0)]
        for effect, (column, transmitted) in EFFECTS.items():
            sizes = _effect_values(reference, column, transmitted)
            sizes = sizes[np.isfinite(sizes)]
            size = float(sizes.mean()) if sizes.size else math.nan
            if not size > 0 or noise.empty:
                continue
            sigmas, ratios, seeds = [], [], []
            for sigma, group in noise.groupby("sigma"):
                values = _effect_values(group, column, transmitted)
                values = values[np.isfinite(values)]
                if values.size:
                    sigmas.append(float(sigma))
                    ratios.append(float(values.mean()) / size)
                    seeds.append(values.size)
            if not sigmas:
                continue
            sigmas, ratios = np.array(sigmas), np.array(ratios)
            above = np.flatnonzero(ratios >= 1.0)
            row = {"n1": float(n1), "dn": float(dn), "effect": effect, "size": size,
                   "seeds": min(seeds), "ratios": ", ".join(
                       f"{x:.4g}: {r:.3g}" for x, r in zip(sigmas, ratios, strict=True))}
            if not above.size:
                row.update(sigma_max=sigmas[-1], sigma_low=sigmas[-1], sigma_high=math.inf,
                           survival="everywhere")
            elif above[0] == 0:
                row.update(sigma_max=math.nan, sigma_low=0.0, sigma_high=sigmas[0],
                           survival="nowhere")
            else:
                low, high = sigmas[above[0] - 1], sigmas[above[0]]
                row.update(sigma_max=math.sqrt(low * high), sigma_low=low, sigma_high=high,
                           survival="threshold")
            rows.append(row)
    return pd.DataFrame(rows, columns=columns)


def _interval(r) -> tuple[float, float]:
    """The threshold's interval: the bracket widened to the bootstrap interval."""
    return (float(np.nanmin([r.sigma_low, r.sigma_boot_low])),
            float(np.nanmax([r.sigma_high, r.sigma_boot_high])))


def claims(table: pd.DataFrame) -> pd.DataFrame:
    """C6.6 (:mod:`studies.claims`): the dn > 0 threshold ~1%, the dn < 0 one beyond 5%.

    First the dissertation's criterion, the size comparison (:func:`size_thresholds`): one row
    per case and effect, judged by its bracket. Then the detectability rows (the z-score,
    :func:`thresholds`), whose interval is the bracket of the crossing widened to the seeds'
    bootstrap interval. A reflection that stands out at no sigma scanned has its
    threshold below the smallest: "differs" (dn > 0) or "refuted" (dn < 0) when that lies at
    or below the claimed value, else "not measured".
    """
    found = thresholds(table)
    rows = _claims_by_size(table)
    for sign, claimed in ((1, CLAIMED_UP), (-1, CLAIMED_DOWN)):
        here = found[np.sign(found["dn"]) == sign]
        label = "dn > 0" if sign > 0 else "dn < 0"
        if here.empty:
            rows.append(not_measured("C6.6", f"detectability threshold sigma/|dn|, {label}",
                                     f"no {label} interface with its background measured",
                                     definition=DETECTABILITY))
            continue
        for r in here.itertuples():
            quantity = (f"detectability threshold sigma/|dn| (z-score), {r.n1:g} -> "
                        f"{r.n1 + r.dn:g}")
            expected = f"~{claimed:g}" if sign > 0 else f"> {claimed:g}"
            basis = (f"z = {LEVEL:g} crossed between sigma = {r.sigma_low:.4g} and "
                     f"{r.sigma_high:.4g}; interval: that bracket widened to the {CONFIDENCE:.0%} "
                     f"bootstrap interval over {r.seeds} seeds ({r.sigma_boot_low:.4g}, "
                     f"{r.sigma_boot_high:.4g}); a criterion of this project's, whose threshold "
                     "moves with the number of seeds: the size comparison above is the claim's")
            if r.survival == "nowhere":
                rows.append(_below_scan(quantity, r, claimed, expected, sign))
                continue
            low, high = _interval(r)
            if r.survival == "everywhere":
                basis = (f"stands out at every sigma measured, up to {r.sigma_low:.4g}: a lower "
                         f"bound (bootstrap {r.sigma_boot_low:.4g} .. {r.sigma_boot_high:.4g})")
                high = math.inf
            if sign > 0:
                verdict = "reproduced" if low <= claimed <= high else "differs"
                if r.survival == "everywhere" and low <= claimed:
                    verdict = "not measured"   # the scan ends before the claimed threshold
            elif low > claimed:
                verdict = "reproduced"
            else:
                verdict = "refuted" if high < claimed else "not measured"
            rows.append(claim_row("C6.6", quantity, r.sigma_max, low, high, expected, verdict,
                                  basis, definition=DETECTABILITY))
    return claims_frame(rows + _claims_noise_waves(table))


#: A wave of the noisy uniform chain counts as seen above this peak speed over v_in.
SEEN = 0.01


def _claims_noise_waves(table) -> list[dict]:
    """C6.12: waves the noise makes in the uniform part (the background's largest left-moving
    wave, its peak over v_in, against sigma), and the gaps at the interface closing sooner
    (:func:`_claims_gaps_close`)."""
    quantity = "peak of the noise waves in a uniform chain (|v_refl / v_in|) at the largest sigma"
    definition = ("the largest left-moving wave between the struck end and bead at - 5 of the "
                  f"noisy uniform chain n = {N1:g}, seed mean, against sigma (Spearman's "
                  "correlation)")
    gaps = _claims_gaps_close(table)
    ok = _measured(table)
    back = (ok[ok["background"].astype(bool) & (ok["sigma"] > 0) & (n1_of(ok) == N1)]
            if not ok.empty else ok)
    if back.empty:
        return [not_measured("C6.12", quantity, "no noisy uniform chain in the table",
                             definition=definition), *gaps]
    size = back.assign(size=_effect_values(back, "reflected", False)).groupby("sigma")["size"].mean()
    size = size.dropna()
    if len(size) < 3:
        return [not_measured("C6.12", quantity, f"{len(size)} sigma(s) with the noise waves "
                             "measured; a trend needs 3", definition=definition), *gaps]
    rho = scipy.stats.spearmanr(size.index, size.to_numpy()).statistic
    seen = size.iloc[-1] > SEEN
    return [claim_row(
        "C6.12", quantity, float(size.iloc[-1]), math.nan, math.nan,
        f"> {SEEN:g} (noise waves appear), growing with sigma",
        "reproduced" if seen and rho > 0 else "refuted",
        f"{size.iloc[0]:.3g} at sigma/|dn| = {size.index[0]:g}, {size.iloc[-1]:.3g} at "
        f"{size.index[-1]:g}; Spearman correlation with sigma {rho:.3f}", definition=definition),
        *gaps]


#: C6.12's noise level: the dissertation's Fig. 6.11 shows sigma / dn = 0.05 at dn = +0.5.
FIGURE_SIGMA = 0.05


def gap_ratios(table: pd.DataFrame, sigma=FIGURE_SIGMA) -> dict:
    """The gap-closing times of the noisy 3.0 -> 3.5 interface at ``sigma`` over the
    noise-free one's, per column of :data:`GAP_COLUMNS` (C6.12).

    A gap not closed within the watch (:func:`gap_watch`) counts as closing at its end, a
    bound that favours no claim of sooner.

    Parameters
    ----------
    table : pandas.DataFrame
        The study's table (rows of :func:`run_point`); only its successful rows of the
        3.0 -> 3.5 interface (not background) are read.
    sigma : float
        The noise level compared, relative to ``|dn|`` (default :data:`FIGURE_SIGMA`, the
        dissertation's 0.05).

    Returns
    -------
    dict
        ``{column: (mean, low, high, seeds, censored)}`` for each column of
        :data:`GAP_COLUMNS` with a noise-free time and at least two noisy seeds: the seed
        mean of the noisy time over the noise-free one (dimensionless; below 1 the gap closes
        sooner), its 95% t-interval, the number of seeds and how many of them had not closed
        the gap within the watch. ``{}`` when the table has no gap times.
    """
    ok = _measured(table)
    if ok.empty or "gap_lifetime" not in ok:
        return {}
    here = ok[~ok["background"].astype(bool) & (ok["dn"] > 0) & (n1_of(ok) == N1)]
    free = here[here["sigma"] == 0]
    noisy = here[np.isclose(here["sigma"], sigma)]
    watch = gap_watch()
    out = {}
    for column in GAP_COLUMNS:
        reference = free[column].dropna()
        if reference.empty or len(noisy) < 2:
            continue
        times = noisy[column].to_numpy(float)
        censored = int(np.isnan(times).sum())
        times = np.where(np.isnan(times), watch, times) / float(reference.iloc[0])
        half = scipy.stats.t.ppf(0.975, len(times) - 1) * np.std(times, ddof=1) / math.sqrt(
            len(times))
        mean = float(np.mean(times))
        out[column] = (mean, mean - half, mean + half, len(times), censored)
    return out


#: The gaps of C6.12, each judged in its row: column -> (its interval of the sequence, in words).
GAPS = {"gap_lifetime": ("t3 - t1", "the interface contact's gap, until the two-body collision"),
        "strike_delay": ("t4 - t1", "until the right bead strikes the second medium"),
        "reflect_delay": ("t5 - t1", "until the left bead reaches its left neighbour")}


def _claims_gaps_close(table) -> list[dict]:
    """C6.12's second half, one row per gap of :data:`GAPS`: its closing time at Fig. 6.11's
    noise over the noise-free one; below 1 (its interval) the gap closes sooner."""
    definition = ("t1: the contact between beads at - 1 and at opens, t3: it closes again (the "
                  "two-body collision), t4: the right bead strikes the second medium, t5: the "
                  "left bead reaches its left neighbour, from the gap detector's timeline of a "
                  f"DOP853 run watched for {GAP_WATCH:g} x 50 transits; the seed mean over the "
                  "noise-free time, 95% t-interval over the seeds")
    ratios = gap_ratios(table)
    rows = []
    for column, (interval, words) in GAPS.items():
        quantity = (f"{interval} ({words}) at sigma/dn = {FIGURE_SIGMA:g} over the noise-free "
                    "time (3.0 -> 3.5)")
        if column not in ratios:
            rows.append(not_measured("C6.12", quantity, "no closing times at sigma/dn = "
                                     f"{FIGURE_SIGMA:g} and at 0 in the table",
                                     definition=definition))
            continue
        mean, low, high, seeds, censored = ratios[column]
        verdict = "reproduced" if high < 1 else ("refuted" if low > 1 else "not measured")
        note = f"{seeds} seeds" + (f"; {censored} not closed within the watch" if censored else "")
        if verdict == "not measured":
            note = "the seeds do not resolve it (the interval holds 1); " + note
        rows.append(claim_row("C6.12", quantity, mean, low, high, "< 1 (the gap closes sooner)",
                              verdict, note, definition=definition))
    return rows


#: The definitions of the two criteria's rows (C6.6).
SIZE_DEFINITION = ("the effect (the noise-free interface's reflected pulse |v_refl/v_in|, or "
                   "its train's second pulse peak_trans_2) against the same quantity of the "
                   "noise waves in the noisy uniform chain n1, mean over the seeds; threshold: "
                   "where their ratio reaches 1, between the two sigmas measured around it")
DETECTABILITY = ("the z-score of the interface's reflected energy share over the noisy "
                 f"uniform chain's, against {LEVEL:g}")


def _claims_by_size(table) -> list[dict]:
    """The size comparison's rows of C6.6: per case and effect, its threshold against the
    claimed ~1% (dn > 0) or beyond 5% (dn < 0)."""
    found = size_thresholds(table)
    if found.empty:
        return [not_measured("C6.6", "noise waves against the effect: threshold sigma/|dn|",
                             "no noise-free interface with a noisy background measured",
                             definition=SIZE_DEFINITION)]
    rows = []
    for r in found.itertuples():
        quantity = (f"noise waves against the {r.effect}: threshold sigma/|dn|, {r.n1:g} -> "
                    f"{r.n1 + r.dn:g}")
        up = r.dn > 0
        claimed = CLAIMED_UP if up else CLAIMED_DOWN
        expected = f"~{claimed:g}" if up else f"> {claimed:g}"
        note = (f"the effect {r.size:.3g} of v_in; noise waves over it at sigma/|dn| = "
                f"{r.ratios} ({r.seeds} seeds at least)")
        if r.survival == "nowhere":
            verdict = ("not measured" if r.sigma_high > claimed else
                       "differs" if up else "refuted")
        elif r.survival == "everywhere":
            # above the claim at every sigma measured: beyond ~1% for dn > 0, as claimed for dn < 0
            verdict = ("reproduced" if not up else "differs") if r.sigma_low > claimed else \
                "not measured"
        elif up:
            verdict = "reproduced" if r.sigma_low <= claimed <= r.sigma_high else "differs"
        else:
            verdict = ("reproduced" if r.sigma_low > claimed else
                       "refuted" if r.sigma_high <= claimed else "not measured")
        rows.append(claim_row("C6.6", quantity, r.sigma_max, r.sigma_low, r.sigma_high,
                              expected, verdict, note, definition=SIZE_DEFINITION))
    return rows


def _below_scan(quantity, r, claimed, expected, sign) -> dict:
    """The claim row of a dn whose reflection stands out at no sigma scanned: its threshold
    lies below the smallest, ``r.sigma_high``."""
    note = (f"stands out at no sigma scanned, not even the smallest ({r.sigma_high:.4g}): the "
            f"threshold lies below the scan")
    if r.sigma_high > claimed:
        return claim_row("C6.6", quantity, math.nan, 0.0, r.sigma_high, expected, "not measured",
                         f"{note}, which starts above the claimed {claimed:g}")
    # below the claimed value: a dn > 0 threshold off the claimed ~1%, a dn < 0 one short of 5%
    return claim_row("C6.6", quantity, math.nan, 0.0, r.sigma_high, expected,
                     "differs" if sign > 0 else "refuted", note)


def summarize(table: pd.DataFrame) -> str:
    lines = ["mean reflected energy fraction (interface | noise alone), rows sigma/|dn|:"]
    ok = _measured(table)
    if not ok.empty:
        lines.append(ok.assign(n1=n1_of(ok)).pivot_table(
            index="sigma", columns=["n1", "dn", "background"], values="E_refl_frac").to_string(
            float_format=lambda x: f"{x:.4f}"))
    if "stage" in table:
        lines.append(f"{int((table['stage'] == 'refined').sum())} refined points around the "
                     f"thresholds")
    for r in size_thresholds(table).itertuples():
        where = (f"between {r.sigma_low:.3g} and {r.sigma_high:.3g}" if r.survival == "threshold"
                 else "beyond the scan" if r.survival == "everywhere" else "below the scan")
        lines.append(f"{r.n1:g} -> {r.n1 + r.dn:g}: the noise waves reach the {r.effect} "
                     f"({r.size:.3g} of v_in) {where}")
    found = thresholds(table)
    for r in found.itertuples():
        boot = f"; bootstrap {r.sigma_boot_low:.3g} .. {r.sigma_boot_high:.3g} ({r.seeds} seeds)"
        case = f"{r.n1:g} -> {r.n1 + r.dn:g}"
        if r.survival == "nowhere":
            lines.append(f"{case}: the reflection stands out at no sigma/|dn| measured, "
                         f"not even the smallest ({r.sigma_high:.3g}): its threshold lies below")
        elif r.survival == "everywhere":
            lines.append(f"{case}: the reflection stands out at every sigma/|dn| "
                         f"measured (>= {r.sigma_max:.3g}){boot}")
        else:
            lines.append(f"{case}: the reflection stands out up to sigma/|dn| = "
                         f"{r.sigma_max:.3g} +- {r.sigma_err:.2g} (between {r.sigma_low:.3g} and "
                         f"{r.sigma_high:.3g}){boot}")
    if found.empty:
        lines.append("no threshold: no interface with its background measured")
    return "\n".join(lines + unsucceeded(table, ok))


#: The study's contract (:class:`studies.study.Study`).
STUDY = Study("perturbation", run_point, COLUMNS, CONVENTION, default_grid, summarize, claims,
              scans=scans, extra=reference_points, quick_rounds=QUICK_ROUNDS)
#: The study's table: one row per point (:meth:`studies.study.Study.run`).
run = STUDY.run
