"""Exponent dimers (docs/model.md §7.8): the leading pulse's decay against dn, and its minima.

Each point strikes a chain whose contact exponents alternate ``n_a, n_b`` (``dn = n_b -
n_a``), in the dissertation's SI convention, and fits the exponential decay of the leading
pulse's energy along it (:mod:`studies.decay`, on the windowed Blanes-Moan scheme at
``PER_BEAD`` steps per transit of the stiffer exponent): ``gamma`` per bead with its
standard error, up to where the trail overtakes the pulse (``x_overtake``), flagged
(``fit_ok``) when the fit is cut short.

The minima of gamma(dn) — where a stable wave of periodically changing shape travels — are
narrow: gamma may fall a hundredfold within 0.05 of dn. The study therefore scans each side
of dn = 0 (the uniform chain, which does not decay) coarsely and refines around every
minimum the points show (:mod:`studies.search`) until it is bracketed to ``RESOLUTION``.
:func:`minima` reads each minimum with its interval from the refined points.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pandas as pd

import sim
from studies.claims import claim_row, claims_frame, not_measured, pending, successful
from studies.decay import MARGIN, TRANSITS, measure_decay, tracked_decay
from studies.search import Extrema, Scan, coarse_points
from studies.study import Study

#: The scans: n_a and the range of n_b on each side of n_a. Every minimum the dissertation
#: names lies inside (n_b = 2.635 for n_a = 2.5, n_b = 5.0 for n_a = 4.0). Far from n_a the
#: two contacts' time scales part (a fixed step follows the stiffer), and a point costs up to
#: ten times more, so the ranges stop where the dimer moves in pairs.
RANGES = {2.5: ((2.05, 2.5), (2.5, 3.0)), 4.0: ((3.0, 4.0), (4.0, 5.5))}
#: Spacing of the coarse scan in dn, and the resolution every minimum is refined to.
COARSE_STEP = 0.025
RESOLUTION = 0.002
#: The scanned dimers nearest the uniform chain, in ``|dn|``: in the SI convention a contact of
#: n_a + 0.01 is already 15% stiffer or softer than one of n_a at the pulse's overlaps.
NEAR_UNIFORM = (0.001, 0.01)
#: Standard errors by which a minimum's neighbours must rise above it.
SIGNIFICANCE = 3.0
#: The quick problem: n_a = 2.5 with n_b in [2.575, 2.775], which holds the first two
#: positive minima, refined as the full scan is.
QUICK_RANGE = (2.575, 2.775)
N_BEADS = 200
#: Blanes-Moan steps per bead transit of the uniform chain of the stiffer exponent.
PER_BEAD = 40
#: A decay rate below this is "no measurable decay" (1% of the energy over 100 beads).
QUIET_GAMMA = 1e-4
COLUMNS = ("n_a", "n_b", "dn", "n_beads", "convention", "gamma", "gamma_err", "E0", "points",
           "x_overtake", "fit_ok", "fit_note", "E_first", "E_last", "energy_error", "status",
           "wall_time", "stage", "round")
#: The unit convention of every row (docs/model.md §2).
CONVENTION = sim.DISSERTATION_SI.name
#: The dissertation's minima: n_a -> the n_b it names.
CLAIMED_MINIMA = {2.5: 2.635, 4.0: 5.0}
#: The decimals the dissertation states them to: a claimed 5.0 stands for 4.95 .. 5.05, so a
#: measured minimum is compared with that span, not with the point 5.000.
CLAIMED_DECIMALS = {2.5: 3, 4.0: 1}


def run_point(*, n_a, n_b, n_beads=N_BEADS) -> dict:
    """One dimer: the leading pulse's energy decay rate per bead; one row."""
    for name, value in (("n_a", n_a), ("n_b", n_b)):
        if not value > 2:
            raise ValueError(f"{name} must be > 2 (a solitary wave needs n > 2); got {value}")
    conv = sim.DISSERTATION_SI
    chain = conv.chain("dimer", n_a=float(n_a), n_b=float(n_b), n_beads=int(n_beads))
    started = time.perf_counter()
    # the step resolves the stiffer contact; the pilot run finds how long the pulse takes
    decay = measure_decay(chain, conv.striker(chain),
                          dt=min(conv.transit(n_a), conv.transit(n_b)) / PER_BEAD)
    return {"n_a": float(n_a), "n_b": float(n_b), "dn": float(n_b) - float(n_a),
            "n_beads": int(n_beads), "convention": conv.name, **decay,
            "wall_time": time.perf_counter() - started}


def run_dimer(n_a, n_b, n_beads, *, reach=None, beads=(), snapshots=None, per_bead=PER_BEAD):
    """A struck dimer run long enough for its pulse to pass bead ``reach`` (default ``N -
    MARGIN``, as the decay studies), on windowed Blanes-Moan at ``per_bead`` steps per bead
    transit of the stiffer exponent, with the leading pulse tracked
    (:func:`studies.decay.tracked_decay`; ``snapshots`` defaults to its).

    The run lasts ``TRANSITS`` transits over ``reach`` beads of the slower exponent's uniform
    chain, which bounds the dimer's (between both).
    """
    conv = sim.DISSERTATION_SI
    chain, state = conv.scene("dimer", n_a=float(n_a), n_b=float(n_b), n_beads=int(n_beads))
    reach = n_beads - MARGIN if reach is None else reach
    slow, fast = max(conv.transit(n_a), conv.transit(n_b)), min(conv.transit(n_a), conv.transit(n_b))
    options = {} if snapshots is None else {"snapshots": snapshots}
    res = tracked_decay(chain, state, t_end=TRANSITS * slow * reach, dt=fast / per_bead,
                        beads=beads, **options)
    return chain, res


def gamma_of(rows: pd.DataFrame) -> tuple[float, float]:
    """The searched quantity at one n_b: gamma and its error, NaN for an untrusted fit."""
    row = rows.iloc[0]
    if row.get("status") != "success" or not bool(row.get("fit_ok", False)):
        return math.nan, math.nan
    return float(row["gamma"]), float(row["gamma_err"])


def scans(*, quick=False) -> list[Scan]:
    """One scan per side of dn = 0 for each n_a (quick: one short scan)."""
    if quick:
        lo, hi = QUICK_RANGE
        return [Scan(fixed={"n_a": 2.5}, axis="n_b",
                     coarse=np.round(np.arange(lo, hi + 1e-9, COARSE_STEP), 4),
                     goal=Extrema("minimum", RESOLUTION, SIGNIFICANCE), value=gamma_of)]
    out = []
    for n_a, sides in RANGES.items():
        for lo, hi in sides:
            coarse = np.round(np.arange(lo, hi + 1e-9, COARSE_STEP), 4)
            # the search refines only minima the coarse points show: a minimum narrower
            # than the step between two points of level gamma stays unseen
            # the uniform chain (n_b = n_a) is the branch's edge, not scanned; NEAR_UNIFORM
            # from it the dimer should behave as the uniform chain (C7.5)
            sign = 1.0 if math.isclose(lo, n_a) else -1.0
            near = [round(n_a + sign * d, 4) for d in NEAR_UNIFORM]
            coarse = np.r_[coarse[~np.isclose(coarse, n_a)], near]
            out.append(Scan(fixed={"n_a": n_a}, axis="n_b", coarse=coarse,
                            goal=Extrema("minimum", RESOLUTION, SIGNIFICANCE), value=gamma_of))
    return out


def default_grid(*, quick=False) -> list[dict]:
    """The coarse points of :func:`scans` (the search adds its refined points to them)."""
    return coarse_points(scans(quick=quick))


def minima(table: pd.DataFrame, *, significance=SIGNIFICANCE) -> pd.DataFrame:
    """Every local minimum of gamma(dn) the points show, per n_a, with its interval.

    Each side of dn = 0 is read apart (:func:`studies.search.local_extrema`, on the trusted
    fits): a minimum's neighbours must rise above it by ``significance`` combined standard
    errors; its bracket holds the points level with it within two errors, and one more on
    each side. Where a quadratic fits the bracket's points (five or more), the minimum is
    its vertex and ``[dn_low, dn_high]`` the vertex's 95% interval; otherwise the lowest
    point and the bracket. ``gamma_min`` is the lowest point's gamma, clipped at 0 (a decay
    rate below zero is noise about no decay), and ``gamma_upper`` that plus two errors.

    Returns
    -------
    pandas.DataFrame
        ``n_a, dn_min, dn_low, dn_high, gamma_min, gamma_err, gamma_upper, resolved`` (the
        interval's half-width within ``RESOLUTION``), one row per minimum in order of dn.
    """
    columns = ["n_a", "dn_min", "dn_low", "dn_high", "gamma_min", "gamma_err", "gamma_upper",
               "resolved"]
    ok = trusted_fits(table)
    ok = ok[ok["dn"] != 0]
    goal = Extrema("minimum", RESOLUTION, significance)
    rows = []
    for (n_a, _), group in ok.groupby(["n_a", np.sign(ok["dn"])]):
        for m in goal.answers(*(group[c].to_numpy(float) for c in ("dn", "gamma", "gamma_err"))):
            gamma = max(m["y"], 0.0)
            rows.append({"n_a": n_a, "dn_min": m["x"], "dn_low": m["low"], "dn_high": m["high"],
                         "gamma_min": gamma, "gamma_err": m["y_err"],
                         "gamma_upper": gamma + 2 * m["y_err"], "resolved": m["resolved"]})
    return pd.DataFrame(rows, columns=columns).sort_values(["n_a", "dn_min"], ignore_index=True)


def trusted_fits(table):
    """The successful points with a trusted fit (a table written before the flags counts its
    fits as kept)."""
    ok = successful(table, COLUMNS)
    ok = ok[np.isfinite(ok["gamma"].astype(float))]
    return ok[ok["fit_ok"].astype(bool)]   # NaN (no flag column) counts as kept


def claims(table: pd.DataFrame) -> pd.DataFrame:
    """C7.5 and C7.6 (:mod:`studies.claims`).

    C7.6 is answered by four rows: for n_a = 2.5 the first minimum at dn > 0 against
    n_b = 2.635, and whether there is one at dn < 0; for n_a = 4.0 the second minimum at
    dn > 0 against n_b = 5.0 (the dissertation's claim: the note names the minimum nearest
    5.0 and its rank too), and whether there are minima at dn < 0. A location is judged only when
    its minimum is resolved to ``RESOLUTION``.
    """
    rows = []
    ok = trusted_fits(table)
    ok = ok[ok["dn"] != 0]
    # C7.5: near dn = 0 the dimer behaves as the uniform chain (no measurable decay)
    if ok.empty or ok["dn"].abs().min() > max(NEAR_UNIFORM):
        rows.append(not_measured("C7.5", "gamma at the smallest |dn|", "no trusted decay fit "
                                 f"within {max(NEAR_UNIFORM):g} of the uniform chain"))
    else:
        near = ok.loc[ok["dn"].abs().idxmin()]
        low, high = near["gamma"] - 2 * near["gamma_err"], near["gamma"] + 2 * near["gamma_err"]
        verdict = ("reproduced" if high < QUIET_GAMMA else "differs" if low > QUIET_GAMMA
                   else "not measured")
        rows.append(claim_row(
            "C7.5", f"gamma at the smallest |dn| scanned (n_a = {near['n_a']:g}, dn = "
            f"{near['dn']:+.3f}), per bead", near["gamma"], low, high,
            f"~0, as a uniform chain (below {QUIET_GAMMA:g})", verdict,
            "interval: +- 2 fit standard errors; the pair motion at large |dn| is not measured "
            "by this table"))
    found = minima(table)
    for n_a, claimed, first in ((2.5, CLAIMED_MINIMA[2.5], True), (4.0, CLAIMED_MINIMA[4.0], False)):
        rows.extend(_claim_minima(ok, found, n_a, claimed, first))
    return claims_frame(rows + pending("dimer"))


def _claim_minima(ok, found, n_a, claimed, first) -> list[dict]:
    """The C7.6 rows of one n_a: the first minimum at dn > 0 (``first``) or the second,
    against ``claimed`` (n_b); and the minima on the negative side."""
    which = "the first minimum at dn > 0" if first else "the second minimum at dn > 0"
    where = f"{which}, n_a = {n_a:g}"
    sides = f"minima at dn < 0, n_a = {n_a:g}"
    scanned = ok[ok["n_a"] == n_a]
    if scanned.empty:
        return [not_measured("C7.6", f"n_b of {where}", f"no dimers with n_a = {n_a:g} scanned"),
                not_measured("C7.6", sides, f"no dimers with n_a = {n_a:g} scanned")]
    here = found[found["n_a"] == n_a]
    listing = ", ".join(f"{n_a + m.dn_min:.4f} [{n_a + m.dn_low:.4f}, {n_a + m.dn_high:.4f}]"
                        + ("" if m.resolved else " unresolved") for m in here.itertuples())
    note = (f"{len(here)} minima at n_b = {listing or 'none'}; interval: the vertex's 95% "
            f"interval where a quadratic fits the refined points, else the bracket")
    rows = []
    positive = here[here["dn_min"] > 0].sort_values("dn_min", ignore_index=True)
    if scanned["n_b"].max() < claimed:
        rows.append(not_measured("C7.6", f"n_b of {where}", f"n_b = {claimed} lies beyond the "
                                 f"scanned range (up to {scanned['n_b'].max():g})"))
    elif len(positive) < (1 if first else 2):
        rows.append(claim_row("C7.6", f"n_b of {where}", math.nan, math.nan, math.nan,
                              f"{claimed}", "refuted",
                              f"{len(positive)} minima at dn > 0; " + note))
    else:
        rank = 0 if first else 1
        nearest = int((positive["dn_min"] + n_a - claimed).abs().idxmin())
        if nearest != rank:
            note += f"; the minimum nearest {claimed} is number {nearest + 1} at dn > 0"
        m = positive.iloc[rank]
        low, high = n_a + m["dn_low"], n_a + m["dn_high"]
        half = 0.5 * 10.0 ** -CLAIMED_DECIMALS[n_a]
        if not m["resolved"]:
            verdict = "not measured"
        else:
            verdict = "reproduced" if low <= claimed + half and claimed - half <= high else "differs"
        distance = "" if verdict != "differs" else \
            f"; {abs(n_a + m['dn_min'] - claimed):.4f} from the claim"
        rows.append(claim_row("C7.6", f"n_b of {where}", n_a + m["dn_min"], low, high,
                              f"{claimed:.{CLAIMED_DECIMALS[n_a]}f} (to its stated decimals: "
                              f"{claimed - half:g} .. {claimed + half:g})", verdict,
                              f"minimum {rank + 1} of {len(positive)} at dn > 0; " + note + distance))
    negative = here[here["dn_min"] < 0]
    if scanned["dn"].min() >= 0:
        rows.append(not_measured("C7.6", sides, "no dimers at dn < 0 scanned"))
    else:
        rows.append(claim_row("C7.6", sides, len(negative), math.nan, math.nan, ">= 1",
                              "reproduced" if len(negative) else "refuted", note))
    return rows


def summarize(table: pd.DataFrame) -> str:
    lines = ["leading-pulse decay gamma per bead against dn = n_b - n_a (coarse points):"]
    coarse = table[table["stage"] == "coarse"] if "stage" in table else table
    shown = coarse[[c for c in ("n_a", "dn", "gamma", "gamma_err", "fit_ok", "status")
                    if c in coarse]]
    lines.append(shown.to_string(index=False, float_format=lambda x: f"{x:.4g}"))
    if "stage" in table:
        lines.append(f"{int((table['stage'] == 'refined').sum())} refined points around the minima")
    found = minima(table)
    if found.empty:
        lines.append("no local minimum of gamma(dn) stands out from the fits' errors")
    for r in found.itertuples():
        gamma = (f"gamma = {r.gamma_min:.3g} +- {r.gamma_err:.2g}" if r.gamma_min > 0 else
                 f"gamma consistent with 0 (< {r.gamma_upper:.2g})")
        lines.append(f"n_a = {r.n_a:g}: minimum at dn = {r.dn_min:+.4f} in [{r.dn_low:+.4f}, "
                     f"{r.dn_high:+.4f}] (n_b = {r.n_a + r.dn_min:.4f}), {gamma} per bead"
                     + ("" if r.resolved else f"; not resolved to +-{RESOLUTION:g}"))
    ran = table[table["status"] == "success"]
    bad = ran[~ran["fit_ok"].astype(bool)] if "fit_ok" in ran else ran.iloc[0:0]
    if len(bad):
        lines.append(f"{len(bad)} point(s) with a fit cut short, left out: "
                     + ", ".join(f"dn = {r.dn:+.3f} (n_a {r.n_a:g})" for r in bad.itertuples()))
    failed = table[table["status"] != "success"]
    if not failed.empty:
        lines.append(f"{len(failed)} point(s) did not succeed")
    return "\n".join(lines)


#: The study's contract (:class:`studies.study.Study`).
STUDY = Study("dimer", run_point, COLUMNS, CONVENTION, default_grid, summarize, claims, scans=scans)
#: The study's table: one row per point (:meth:`studies.study.Study.run`).
run = STUDY.run
