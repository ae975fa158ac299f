"""Stability under perturbation (PHYSICS.md §7.5): up to which noise an interface's reflection
stands out.

Gaussian noise of standard deviation ``sigma |dn|`` is added to every exponent of the
interfaces 3.0 -> 3.0 + dn (dn = +0.5 and -0.5; exponents kept above 2.05), several seeds
each, and the reflected energy fraction is measured as :func:`studies.interface.run_point`
does. Noise alone reflects too, so every noisy interface has a background: the uniform
chain n = 3.0 with the same absolute noise and seeds, run once per ``|dn|``. :func:`thresholds`
finds, per dn, the largest ``sigma`` at which the interface's mean reflection still exceeds
the background's by more than twice their combined standard error: the survival threshold
of the phenomenon, with the grid's resolution as its uncertainty.
"""

from __future__ import annotations

import math

import pandas as pd

import sim
from studies import interface
from studies.sweep import run_sweep

N1 = 3.0
DNS = (0.5, -0.5)
SIGMAS = (0.0, 0.05, 0.1, 0.2, 0.4)
SEEDS = (1, 2, 3)
QUICK = [{"dn": dn, "sigma": 0.1, "seed": 1, "background": b} for dn in (-0.5,)
         for b in (False, True)]
COLUMNS = ("dn", "sigma", "seed", "background", "noise", "E_refl_frac", "E_trans_frac",
           "energy_error", "status", "wall_time")
#: The unit convention of every row (PHYSICS.md §2).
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


def default_grid(*, quick=False) -> list[dict]:
    if quick:
        return [dict(p) for p in QUICK]
    # the background depends on |dn| only (its noise is sigma |dn|): one run serves both signs
    signals = [{"dn": dn, "sigma": s, "seed": seed, "background": False} for dn in DNS
               for s in SIGMAS for seed in SEEDS if not (s == 0.0 and seed > 1)]
    backgrounds = [{"dn": size, "sigma": s, "seed": seed, "background": True}
                   for size in sorted({abs(dn) for dn in DNS}) for s in SIGMAS if s > 0
                   for seed in SEEDS]
    return signals + backgrounds


def run(grid=None, *, quick=False, executor=None, cache_dir=None, workers=None,
        scheduler=None) -> pd.DataFrame:
    """The perturbation study: one row per (dn, sigma, seed, background), through a sweep."""
    points = default_grid(quick=quick) if grid is None else list(grid)
    return run_sweep("perturbation", run_point, points, columns=COLUMNS, executor=executor,
                     cache_dir=cache_dir, workers=workers, scheduler=scheduler)


def thresholds(table: pd.DataFrame) -> pd.DataFrame:
    """Per dn: the largest sigma where the reflection stands out, ``sigma_max`` and its
    resolution ``sigma_err`` (half the gap to the next sigma of the grid). A background row
    serves every dn of its size ``|dn|``."""
    ok = table[table["status"] == "success"]
    signals = ok[~ok["background"].astype(bool)]
    backgrounds = ok[ok["background"].astype(bool)]
    rows = []
    for dn, group in signals.groupby("dn"):
        sigmas = sorted(group["sigma"].unique())
        own = backgrounds[backgrounds["dn"].abs() == abs(dn)]
        survived = []
        for s in sigmas:
            signal = group[group["sigma"] == s]["E_refl_frac"]
            back = own[own["sigma"] == s]["E_refl_frac"] if s > 0 else pd.Series([0.0])
            error = math.sqrt(signal.var(ddof=1) / len(signal) if len(signal) > 1 else 0.0) + \
                math.sqrt(back.var(ddof=1) / len(back) if len(back) > 1 else 0.0)
            survived.append(signal.mean() - back.mean() > 2 * error and signal.mean() > 0)
        last = max((k for k, ok_ in enumerate(survived) if ok_), default=None)
        if last is None:
            rows.append({"dn": dn, "sigma_max": math.nan, "sigma_err": math.nan})
            continue
        upper = sigmas[last + 1] if last + 1 < len(sigmas) else sigmas[last]
        rows.append({"dn": dn, "sigma_max": 0.5 * (sigmas[last] + upper),
                     "sigma_err": 0.5 * (upper - sigmas[last])})
    return pd.DataFrame(rows, columns=["dn", "sigma_max", "sigma_err"])


def summarize(table: pd.DataFrame) -> str:
    lines = ["mean reflected energy fraction (interface | noise alone), rows sigma/|dn|:"]
    ok = table[table["status"] == "success"]
    if not ok.empty:
        lines.append(ok.pivot_table(index="sigma", columns=["dn", "background"],
                                    values="E_refl_frac").to_string(
            float_format=lambda x: f"{x:.4f}"))
    for r in thresholds(table).itertuples():
        lines.append(f"dn = {r.dn:+.2f}: the reflection stands out up to sigma/|dn| = "
                     f"{r.sigma_max:.3g} +- {r.sigma_err:.2g}")
    return "\n".join(lines)
