"""Stability under perturbation (docs/model.md §7.5): up to which noise an interface's reflection
stands out.

Gaussian noise of standard deviation ``sigma |dn|`` is added to every exponent of the
interfaces 3.0 -> 3.0 + dn (dn = +0.5 and -0.5; exponents kept above 2.05), several seeds
each, and the reflected energy fraction is measured as :func:`studies.interface.run_point`
does. Noise alone reflects too, so every noisy interface has a background: the uniform
chain n = 3.0 with the same absolute noise and seeds, run once per ``|dn|``. The noise-free
interface (sigma = 0, one seed: it is deterministic) runs beside them as the reference (a
reference, not a noise level: the survival threshold is read from the noisy sigmas).

At each sigma the phenomenon stands out while the z-score of the interface's excess,

    z = (mean signal - mean background) / (se_signal + se_background),

exceeds :data:`LEVEL` = 2 (the standard errors of the seeds' means, added: a conservative
combined error, the one the figure draws). The survival threshold is where z falls through
2: an adaptive search (:mod:`studies.search`, a :class:`~studies.search.Crossing`) along
``log10(sigma)`` from the coarse sigmas :data:`SIGMAS` (0.0025 .. 0.4, sigma relative to
``|dn|``) until the crossing is bracketed to :data:`RESOLUTION` = 0.05 in ``log10(sigma)``,
i.e. by two sigmas a factor ``10**0.05 = 1.12`` apart (a relative resolution: the claims
are ~1% for dn > 0 and > 5% for dn < 0). :func:`thresholds` reads the bracket and adds a
bootstrap interval over the seeds.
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
from studies.claims import claim_row, claims_frame, not_measured, pending, successful, unsucceeded
from studies.search import Crossing, Scan, coarse_points
from studies.study import Study

N1 = 3.0
DNS = (0.5, -0.5)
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
QUICK_DNS = (0.5, -0.5)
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
COLUMNS = ("dn", "sigma", "seed", "background", "noise", "E_refl_frac", "E_trans_frac",
           "end_reached", "energy_error", "status", "wall_time")
#: The unit convention of every row (docs/model.md §2).
CONVENTION = sim.DISSERTATION_SI.name


def run_point(*, dn, sigma, seed, background=False) -> dict:
    """One noisy interface (or its background, the noisy uniform chain); one row."""
    noise = float(sigma) * abs(float(dn))
    n2 = N1 if background else N1 + float(dn)
    # the windowed fixed step: noise makes the adaptive schemes step through many small
    # collisions, while both media share one time scale here
    row = interface.run_point(n1=N1, n2=n2, noise=noise, seed=int(seed), method="blanes_moan")
    return {"dn": float(dn), "sigma": float(sigma), "seed": int(seed),
            "background": bool(background), **row}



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
    chain, state = sim.DISSERTATION_SI.scene("interface", n1=N1, n2=N1 + dn, at=at,
                                             n_beads=n_beads)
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


def sigma_points(dn: float, seeds, sigma: float) -> list[dict]:
    """The sweep points at one sigma: the interface's seeds and its background's (which
    depends on ``|dn|`` only: one run serves both signs)."""
    return ([{"dn": dn, "sigma": sigma, "seed": seed, "background": False} for seed in seeds]
            + [{"dn": abs(dn), "sigma": sigma, "seed": seed, "background": True} for seed in seeds])


def _points(dn, seeds, x):
    return sigma_points(dn, seeds, sigma_of(x))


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
    """One crossing search along ``log10(sigma)`` per dn (quick: dn = +-0.5, three sigmas)."""
    dns, sigmas, seeds = (QUICK_DNS, QUICK_SIGMAS, QUICK_SEEDS) if quick else (DNS, SIGMAS, SEEDS)
    return [Scan(fixed={"dn": dn}, axis="log10_sigma", coarse=np.log10(sigmas),
                 goal=Crossing(LEVEL, RESOLUTION), points=functools.partial(_points, dn, seeds),
                 value=z_of) for dn in dns]


def reference_points(*, quick=False) -> list[dict]:
    """The noise-free interfaces (sigma = 0, one seed each)."""
    return [{"dn": dn, "sigma": 0.0, "seed": 1, "background": False}
            for dn in (QUICK_DNS if quick else DNS)]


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
        Per dn: ``sigma_max`` (the middle of the bracket), ``sigma_err`` (its half width),
        ``sigma_low``, ``sigma_high`` (the bracket), ``sigma_boot_low``, ``sigma_boot_high``
        (the percentile interval of the threshold over the resampled seeds; a resample in
        which no sigma stands out counts as 0, one in which every sigma does as the largest),
        ``survival`` ("threshold"; "everywhere": it stands out at every sigma, ``sigma_max``
        is the largest, a lower bound, ``sigma_err`` 0 and ``sigma_high`` inf; "nowhere": it
        stands out at no sigma measured, so the threshold lies below the scan: ``sigma_high``
        is the smallest sigma, an upper bound, the rest NaN), ``sigmas``
        (the noisy sigmas measured) and ``seeds`` (the fewest at any of them).
    """
    columns = ["dn", "sigma_max", "sigma_err", "sigma_low", "sigma_high", "sigma_boot_low",
               "sigma_boot_high", "survival", "sigmas", "seeds"]
    ok = _measured(table)
    if ok.empty:
        return pd.DataFrame([], columns=columns)
    background = ok["background"].astype(bool)
    signals, backgrounds = ok[~background & (ok["sigma"] > 0)], ok[background]
    rows = []
    for dn, group in signals.groupby("dn"):
        own = backgrounds[backgrounds["dn"].abs() == abs(dn)]
        measured = _by_sigma(group, own)
        if not measured:
            continue
        sigmas = np.array([m[0] for m in measured])
        z = np.array([float(excess_z(signal, back)) for _, signal, back in measured])
        last = int(_last_standing(z, level))
        row = {"dn": float(dn), "sigmas": len(sigmas),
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


def _interval(r) -> tuple[float, float]:
    """The threshold's interval: the bracket widened to the bootstrap interval."""
    return (float(np.nanmin([r.sigma_low, r.sigma_boot_low])),
            float(np.nanmax([r.sigma_high, r.sigma_boot_high])))


def claims(table: pd.DataFrame) -> pd.DataFrame:
    """C6.6 (:mod:`studies.claims`): the dn > 0 threshold ~1%, the dn < 0 one beyond 5%.

    The interval judged is the bracket of the crossing widened to the seeds' bootstrap
    interval (:func:`thresholds`). A reflection that stands out at no sigma scanned has its
    threshold below the smallest: "differs" (dn > 0) or "refuted" (dn < 0) when that lies at
    or below the claimed value, else "not measured".
    """
    found = thresholds(table)
    rows = []
    for sign, claimed in ((1, CLAIMED_UP), (-1, CLAIMED_DOWN)):
        here = found[np.sign(found["dn"]) == sign]
        label = "dn > 0" if sign > 0 else "dn < 0"
        if here.empty:
            rows.append(not_measured("C6.6", f"survival threshold sigma/|dn|, {label}",
                                     f"no {label} interface with its background measured"))
            continue
        for r in here.itertuples():
            quantity = f"survival threshold sigma/|dn|, dn = {r.dn:+.2f}"
            expected = f"~{claimed:g}" if sign > 0 else f"> {claimed:g}"
            basis = (f"z = {LEVEL:g} crossed between sigma = {r.sigma_low:.4g} and "
                     f"{r.sigma_high:.4g}; interval: that bracket widened to the {CONFIDENCE:.0%} "
                     f"bootstrap interval over {r.seeds} seeds ({r.sigma_boot_low:.4g}, "
                     f"{r.sigma_boot_high:.4g})")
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
            rows.append(claim_row("C6.6", quantity, r.sigma_max, low, high, expected, verdict, basis))
    return claims_frame(rows + pending("perturbation"))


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
        lines.append(ok.pivot_table(index="sigma", columns=["dn", "background"],
                                    values="E_refl_frac").to_string(
            float_format=lambda x: f"{x:.4f}"))
    if "stage" in table:
        lines.append(f"{int((table['stage'] == 'refined').sum())} refined points around the "
                     f"thresholds")
    found = thresholds(table)
    for r in found.itertuples():
        boot = f"; bootstrap {r.sigma_boot_low:.3g} .. {r.sigma_boot_high:.3g} ({r.seeds} seeds)"
        if r.survival == "nowhere":
            lines.append(f"dn = {r.dn:+.2f}: the reflection stands out at no sigma/|dn| measured, "
                         f"not even the smallest ({r.sigma_high:.3g}): its threshold lies below")
        elif r.survival == "everywhere":
            lines.append(f"dn = {r.dn:+.2f}: the reflection stands out at every sigma/|dn| "
                         f"measured (>= {r.sigma_max:.3g}){boot}")
        else:
            lines.append(f"dn = {r.dn:+.2f}: the reflection stands out up to sigma/|dn| = "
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
