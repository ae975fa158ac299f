"""The dissertation's claims, and the table in which every study answers its own.

The study programme follows a 2016 Oxford MSc dissertation (A. Kekić, *Solitary wave
propagation across interfaces in 1D granular crystals*; chapter numbers are its own, ids
``C5.x`` to ``C7.x``) and the literature on mass effects (``M.x``); ``A.1`` and ``V.1`` are
this project's own checks (the amplitude dependence, an independent code).
:data:`CLAIMS` lists each claim in this project's words, with the study that answers it.
A study's ``claims(table)`` returns one row per claim it answers (:func:`claim_row`): the
quantity measured, its value and interval, what the claim expects, and a verdict:

- ``reproduced``: the measurement agrees with the claim (the claimed value lies in the
  measured interval, or the qualitative statement holds by the measured quantity);
- ``differs``: the effect is there, but the number is not the claimed one (the note says by
  how much);
- ``refuted``: the measurement contradicts the claim;
- ``not measured``: the study's table cannot decide it (the note says why: a quick grid, a
  failed fit, a missing table).

:func:`gather` collects the claims tables that ``qp study`` wrote (``NAME_claims``) into one
table with every claim of :data:`CLAIMS`, which ``qp claims`` prints.
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

VERDICTS = ("reproduced", "differs", "refuted", "not measured")
COLUMNS = ("claim", "study", "statement", "quantity", "value", "low", "high", "expected",
           "verdict", "note")

#: Claim id -> (the study that answers it, the claim in brief).
CLAIMS = {
    "C5.1": ("monodisperse", "n = 2.5: a wave of constant shape forms within ~10 beads; the first "
             "~5 beads rebound; rebound speeds decay exponentially with bead number"),
    "C5.2": ("monodisperse", "the wave's shape is close to the continuum's for small n (2.1) and "
             "departs from it for large n (5.0), where it spans under two bead diameters"),
    "C5.3": ("monodisperse", "the fitted wavelength agrees with the continuum's L_n for small n and "
             "is shorter for large n; the excited-bead count is below L_n for small n and above "
             "it for large n"),
    "C5.4": ("monodisperse", "the wave speed from the peak's travel and from the shape fit agree "
             "with the continuum prediction"),
    "C6.1": ("interface", "dn > 0 (3.0 -> 3.5): most energy is transmitted; a reflected pulse and a "
             "delayed secondary pulse, each about ten times weaker in peak velocity"),
    "C6.2": ("interface", "dn < 0 (3.0 -> 2.5): a significant reflection as one solitary wave; the "
             "transmitted energy forms a multipulse train"),
    "C6.3": ("interface", "the reflected energy over (n1, n2) collapses onto one curve of "
             "(n1 - p)/(n2 - p) with the pivot p near 1.65"),
    "C6.4": ("interface", "the reflection falls when n is raised on both sides at a fixed step"),
    "C6.5": ("impurity", "both signs of the impurity's dn reflect; for large negative dn the s + 1 "
             "impurity beads move as one and |v_out/v_in| approaches s/(s + 2), falling short of "
             "it for small n"),
    "C6.6": ("perturbation", "noise on the exponents: the dn > 0 phenomena survive up to "
             "sigma/|dn| ~ 1%, the dn < 0 reflection beyond 5%"),
    "C6.7": ("combined", "dn < 0 with lighter right-hand beads: a transition between reflection "
             "and none, where the right-hand quasi-particle's mass equals m1"),
    "C7.1": ("disorder", "in exponent disorder (eps 0.002 to 0.04, n_mean from 2.4) the leading "
             "pulse's energy decays exponentially"),
    "C7.2": ("disorder", "log gamma = alpha log eps + B n_mean + C with alpha = 2.0845 +- 0.0079, "
             "B = -3.5108, C = 10.9446"),
    "C7.3": ("disorder", "the largest decay is at n_mean = 2.4, eps = 0.04 with gamma ~ 0.02 (the "
             "energy halved every ~15 beads); the dissertation's own law gives 0.015 there"),
    "C7.4": ("disorder", "the energy passed from bead to bead depends on n_right - n_left"),
    "C7.5": ("dimer", "dimers: dn ~ 0 behaves as a uniform chain, large |dn| moves in pairs, and "
             "intermediate dn decays like disorder"),
    "C7.6": ("dimer", "gamma(dn) has local minima besides dn = 0: for n_a = 2.5 the first positive "
             "one at n_b = 2.635 and one at negative dn; for n_a = 4.0 one more at each end, the "
             "second at n_b = 5.0"),
    "M.1": ("mass", "mass interfaces of ratio 1/8 both ways: light -> heavy reflects and "
            "transmits; heavy -> light transmits a multipulse train"),
    "M.2": ("mass", "tapered chains (shrinking radii) raise the peak speed and lower the peak "
            "force"),
    "M.3": ("mass", "mass disorder: gamma grows as sigma^2 for small sigma"),
    "M.4": ("mass", "colliding solitary waves pass through each other, radiating small secondary "
            "waves"),
    "M.5": ("mass", "mass dimers (masses 1, eps): anti-resonances where a solitary wave travels "
            "without a radiated tail, and resonances of strongest attenuation between them"),
    "A.1": ("amplitude", "in the dissertation's SI convention (one prefactor for every exponent) "
            "the interface reflection and the impurity ratio depend on the striker speed"),
    "V.1": ("lammps_check", "an independent code (LAMMPS, granular Hertz contacts) gives the same "
            "steel chain: peak velocity ratio and wave speed"),
}


def claim_row(claim, quantity, value, low, high, expected, verdict, note="") -> dict:
    """One answered claim (module docstring); ``value``, ``low`` and ``high`` may be NaN."""
    if claim not in CLAIMS:
        raise ValueError(f"claim must be one of {sorted(CLAIMS)}; got {claim!r}")
    if verdict not in VERDICTS:
        raise ValueError(f"verdict must be one of {VERDICTS}; got {verdict!r}")
    value, low, high = (_number(v) for v in (value, low, high))
    if all(math.isfinite(v) for v in (value, low, high)) and not low <= value <= high:
        raise ValueError(f"{claim}: the value {value:g} lies outside its interval "
                         f"[{low:g}, {high:g}]")
    study, statement = CLAIMS[claim]
    return {"claim": claim, "study": study, "statement": statement, "quantity": quantity,
            "value": value, "low": low, "high": high,
            "expected": str(expected), "verdict": verdict, "note": note}


def not_measured(claim, quantity, why) -> dict:
    """The row of a claim the table cannot decide, saying why."""
    return claim_row(claim, quantity, math.nan, math.nan, math.nan, "", "not measured", why)


def successful(table: pd.DataFrame, columns) -> pd.DataFrame:
    """The rows of ``table`` that succeeded, with every one of the study's ``columns`` (NaN
    where the table lacks one: a table of failed points holds only their parameters and
    errors)."""
    table = table.reindex(columns=list(dict.fromkeys([*columns, "status", *table.columns])))
    return table[table["status"] == "success"]


def unsucceeded(table: pd.DataFrame, ok: pd.DataFrame) -> list[str]:
    """The line a summary ends with when some of ``table``'s points did not succeed (``ok``
    the rows that did), or none."""
    failed = len(table) - len(ok)
    return [f"{failed} point(s) did not succeed"] if failed else []


def claims_frame(rows) -> pd.DataFrame:
    """The claims table of a study: its rows in :data:`COLUMNS` order."""
    return pd.DataFrame(list(rows), columns=list(COLUMNS))


def _number(value) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def summarize_claims(claims: pd.DataFrame) -> str:
    """The claims table as text: one line per claim and its note."""
    lines = ["claims:"]
    for r in claims.itertuples():
        interval = "" if math.isnan(r.low) else f" [{r.low:.4g}, {r.high:.4g}]"
        value = "" if math.isnan(r.value) else f" = {r.value:.4g}{interval}"
        expected = f" (claimed: {r.expected})" if r.expected else ""
        lines.append(f"  {r.claim} {r.verdict}: {r.quantity}{value}{expected}")
        if r.note:
            lines.append(f"      {r.note}")
    return "\n".join(lines)


def gather(folder) -> pd.DataFrame:
    """Every claim of :data:`CLAIMS` with its answer from the claims tables in ``folder``.

    A study's full table is preferred to its quick one (whose rows are marked "quick grid"
    in their note); a claim whose study has no claims table there is "not measured".
    """
    from studies.tables import read_table

    folder = Path(folder)
    found, studied = {}, set()
    for study in sorted({s for s, _ in CLAIMS.values()}):
        for name, label in ((f"{study}_claims", ""), (f"{study}_quick_claims", "quick grid")):
            if (folder / f"{name}.parquet").exists():
                table, _ = read_table(folder, name)
                studied.add(study)
                for row in table.to_dict("records"):
                    if label:
                        row["note"] = f"{label}; {row['note']}" if row["note"] else label
                    found.setdefault(row["claim"], []).append(row)
                break
    rows = []
    for claim, (study, _) in CLAIMS.items():
        why = (f"the {study} study's claims table does not answer it" if study in studied else
               f"no claims table of the {study} study in {folder} (run: qp study {study})")
        rows.extend(found.get(claim) or [not_measured(claim, "", why)])
    return claims_frame(rows)
