"""The stability study's report: the outcome map and the findings, as text."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

import sim
from studies.stability.cases import CASES
from studies.stability.measure import ENERGY_BOUND, EXCEPTION, OUTCOMES

SHORT = {"ok": "ok", "inaccurate": "inacc", "failed": "FAIL"}


# --------------------------------------------------------------------------- reporting
def setting_label(row) -> str:
    """``rtol 1e-06`` or ``dt 0.3 t_c`` (or ``dt 0.05`` for a step given in time units)."""
    rtol = row["rtol"]
    if rtol is not None and not (isinstance(rtol, float) and math.isnan(rtol)):
        return f"rtol {float(rtol):.0e}"
    f = row["dt_over_tc"]
    if f is not None and not (isinstance(f, float) and math.isnan(f)):
        return f"dt {float(f):g} t_c"
    return f"dt {float(row['dt']):.3g}"


def _rows_and_cases(table: pd.DataFrame):
    """Row keys ``(method, setting label)`` in reading order, and the cases present."""
    order = {m: k for k, m in enumerate(sim.METHODS)}
    keyed = table.assign(
        _m=table["method"].map(order),
        # loosest tolerance first; finest step first
        _s=np.where(table["rtol"].notna(), -np.log10(table["rtol"].astype(float).fillna(1.0)),
                    table["dt_over_tc"].astype(float).fillna(table["dt"].astype(float))),
        _label=[setting_label(r) for _, r in table.iterrows()])
    keyed = keyed.sort_values(["_m", "_s"], kind="stable")
    rows = list(dict.fromkeys(zip(keyed["method"], keyed["_label"], strict=True)))
    cases = [c for c in CASES if c in set(table["case"])]
    return keyed, rows, cases


def outcome_matrix(table: pd.DataFrame):
    """The map as a matrix: outcome of every (method, setting) row and case column.

    Parameters
    ----------
    table : pandas.DataFrame
        The study's table (from :func:`run`).

    Returns
    -------
    rows : list of (str, str)
        ``(method, setting label)`` per row, adaptive schemes loosest first, fixed-step
        schemes finest step first.
    cases : list of str
        The cases, in :data:`CASES` order.
    cells : list of list of pandas.Series or None
        The table row of each cell (None where the grid has no such cell).
    """
    keyed, rows, cases = _rows_and_cases(table)
    index = {(r["method"], r["_label"], r["case"]): r for _, r in keyed.iterrows()}
    cells = [[index.get((m, s, c)) for c in cases] for m, s in rows]
    return rows, cases, cells


def format_map(table: pd.DataFrame) -> str:
    """The printed map: one line per method and setting, one column per case."""
    rows, cases, cells = outcome_matrix(table)
    bound = table.attrs.get("energy_bound", ENERGY_BOUND)
    width = max(7, *(len(c) for c in cases))
    mwidth = max(len(m) for m, _ in rows) if rows else 6
    swidth = max(len(s) for _, s in rows) if rows else 7
    lines = [f"{'method':<{mwidth}}  {'setting':<{swidth}}  "
             + " ".join(f"{c:>{width}}" for c in cases)]
    previous = None
    for (method, setting), line in zip(rows, cells, strict=True):
        name = method if method != previous else ""
        previous = method
        lines.append(f"{name:<{mwidth}}  {setting:<{swidth}}  " + " ".join(
            f"{(SHORT[cell['outcome']] if cell is not None else '-'):>{width}}" for cell in line))
    counts = table["outcome"].value_counts()
    lines.append(f"ok: energy error <= {bound:.0e}; inacc: finished, energy error above it; FAIL: "
                 f"blow-up, non-finite state, step failure, step budget or exception.  "
                 + ", ".join(f"{SHORT[o]} {int(counts.get(o, 0))}" for o in OUTCOMES))
    return "\n".join(lines)


def format_cases(table: pd.DataFrame) -> str:
    """One line per case: description, chain length, t_end, t_c and its reference."""
    lines = []
    for name, info in table.attrs.get("cases", {}).items():
        ref = info["reference"]
        lines.append(f"  {name:<9} {info['description']}; N = {info['N']}, t_end = "
                     f"{info['t_end']:g}, t_c = {info['t_c']:.3g}; reference {ref['method']} rtol "
                     f"{ref['rtol']:.0e}: energy error {ref['energy_error']:.1e}")
    return "\n".join(lines)


def inconsistent(table: pd.DataFrame) -> pd.DataFrame:
    """The cells whose status disagrees with their outcome; empty when the guarantee holds.

    Such a cell is a run that was silently wrong (status "success" with an out-of-bound or
    non-finite result), or a failure reported without a remedy. ``table`` is the study's
    (:func:`studies.stability.run`); the cells are its rows.
    """
    return table[~table["consistent"].astype(bool)]


def format_findings(table: pd.DataFrame) -> str:
    """The guarantee check and the worst final-state error of an ok run."""
    lines = []
    bad = inconsistent(table)
    if bad.empty:
        lines.append("every failed cell was reported by a failed status with a remedy or by an "
                     "exception, every inaccurate one by status 'inaccurate': no silent wrong "
                     "answers")
    else:
        lines.append(f"{len(bad)} cell(s) where the status disagrees with the evidence:")
        for _, r in bad.iterrows():
            lines.append(f"  {r['case']} {r['method']} {setting_label(r)}: status {r['status']}, "
                         f"outcome {r['outcome']}, energy error {r['energy_error']:.2e}, "
                         f"message {r['message']!r}")
    ok = table[table["outcome"] == "ok"]
    if not ok.empty and ok["velocity_error"].notna().any():
        worst = ok.loc[ok["velocity_error"].idxmax()]
        lines.append(f"largest final-velocity error of an ok cell, max|v - v_ref| / v0 = "
                     f"{worst['velocity_error']:.1e} ({worst['case']}, {worst['method']} "
                     f"{setting_label(worst)}, energy error {worst['energy_error']:.1e})")
    blown = table[table["status"] == sim.Status.UNSTABLE.value]
    if not blown.empty:
        lines.append(f"{len(blown)} cell(s) blew up (energy error above 1, i.e. more than the "
                     f"energy put in; the run stopped there with status 'unstable'): "
                     + ", ".join(f"{r['case']} {r['method']} {setting_label(r)}"
                                 for _, r in blown.iterrows()))
    exceptions = table[table["status"] == EXCEPTION]
    for _, r in exceptions.iterrows():
        lines.append(f"exception: {r['case']} {r['method']} {setting_label(r)}: {r['message']}")
    return "\n".join(lines)
