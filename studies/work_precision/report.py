"""The work-precision study's report: the runs in order, the fastest one no worse than the
baseline on every error, and the table of each scene as text."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

import sim
from studies.work_precision.measure import BASELINE, BASELINE_SAMPLES, CHECK, ERRORS, LEAD, RESOLVED

BASELINE_LABEL = (f"the dissertation's solver, scipy.integrate.ode VODE-Adams rtol "
                  f"{BASELINE['rtol']:.0e}, {BASELINE_SAMPLES} samples")
#: The speedup the fastest run at the baseline's energy error must reach, per scene.
TARGET_SPEEDUP = {"hertz": 300.0, "interface": 50.0, "disorder": 50.0}


# --------------------------------------------------------------------------- reporting
def setting(row) -> str:
    """``rtol 1e-08``, ``dt tau/20 = 1.75e-07 s`` or ``dt tau/20 = 1.75e-07 s x4 at contacts``."""
    if isinstance(row["rtol"], float) and not math.isnan(row["rtol"]):
        return f"rtol {row['rtol']:.0e}"
    refined = _substeps(row)
    paced = bool(row.get("pace", False)) and not pd.isna(row.get("pace", False))
    return f"dt tau/{row['per_bead']:g} = {row['dt']:.3g} s" + (
        f" x{refined} at contacts" if refined > 1 else "") + (", paced" if paced else "")


def _substeps(row) -> int:
    """The row's contact sub-steps (1 for adaptive rows and tables written without them)."""
    value = row.get("contact_substeps", 1)
    return 1 if value is None or pd.isna(value) else int(value)


def _substeps_column(rows: pd.DataFrame) -> pd.Series:
    """:func:`_substeps` of every row."""
    if "contact_substeps" not in rows:
        return pd.Series(1, index=rows.index)
    return pd.to_numeric(rows["contact_substeps"]).fillna(1).astype(int)


def _pace_column(rows: pd.DataFrame) -> pd.Series:
    """Whether each row was paced (False for rows and tables without the column)."""
    if "pace" not in rows:
        return pd.Series(False, index=rows.index)
    return rows["pace"].fillna(False).astype(bool)


def series(rows: pd.DataFrame):
    """The lines of a work-precision chart: ``(label, method, refined, rows)`` per method,
    contact sub-steps and pacing, in :data:`sim.METHODS` order, each ordered loosest setting
    first."""
    rows = ordered_rows(rows)
    refined, paced = _substeps_column(rows), _pace_column(rows)
    for method in sim.METHODS:
        mine = rows["method"] == method
        for k in sorted(set(refined[mine])):
            for pace in sorted(set(paced[mine & (refined == k)])):
                label = method + (f" x{k} at contacts" if k > 1 else "") + (", paced" if pace
                                                                            else "")
                yield label, method, k > 1, rows[mine & (refined == k) & (paced == pace)]


def ordered_rows(rows: pd.DataFrame) -> pd.DataFrame:
    """Rows grouped by method (in :data:`sim.METHODS` order), contact sub-steps and pacing,
    loosest setting first."""
    order = {BASELINE["method"]: -1, **{m: k for k, m in enumerate(sim.METHODS)}}
    loose = np.where(rows["rtol"].notna(), -rows["rtol"].fillna(0.0), rows["per_bead"].fillna(0.0))
    keys = {"_m": rows["method"].map(order), "_s": _substeps_column(rows), "_p": _pace_column(rows),
            "_l": loose}
    return rows.assign(**keys).sort_values(list(keys), kind="stable").drop(columns=list(keys))


def best_against_baseline(rows: pd.DataFrame, errors=ERRORS):
    """The fastest successful row whose every error in ``errors`` is no worse than the
    baseline's.

    Parameters
    ----------
    rows : pandas.DataFrame
        The rows of one scene, the baseline's among them (``baseline`` True).
    errors : sequence of str
        The error columns held to the baseline's (default :data:`ERRORS`, all three: the
        criterion of the headline speedup).

    Returns
    -------
    pandas.Series or None
        None when the scene has no baseline row; the baseline's own row when no other run
        qualifies.
    """
    base = rows[rows["baseline"]]
    if base.empty:
        return None
    ok = rows["status"] == "success"
    for column in errors:
        ok &= rows[column] <= float(base[column].iloc[0])
    ok = rows[ok]
    return ok.loc[ok["wall_time"].idxmin()] if not ok.empty else base.iloc[0]


def _verdict(best, scene, criterion) -> str:
    """One line: the fastest run under ``criterion`` and its speedup against the target."""
    if best["baseline"]:
        return (f"fastest run with {criterion} no worse than the baseline: none (the baseline "
                f"itself)")
    target = TARGET_SPEEDUP.get(scene)
    verdict = "" if target is None else (
        f"; target {target:.0f}x: {'met' if best['speedup'] >= target else 'NOT met'}")
    return (f"fastest run with {criterion} no worse than the baseline: {best['method']} "
            f"({setting(best)}), speedup {best['speedup']:.1f}{verdict}")


def format_scene(table: pd.DataFrame, scene: str) -> str:
    """The printed report of one scene: header, the table and the best run."""
    rows = ordered_rows(table[table["scene"] == scene])
    ref = table.attrs.get("references", {}).get(scene)
    lines = []
    if ref is not None:
        lines.append(f"{scene}: {ref['description']}, N = {ref['n_beads']}, until the pulse reaches "
                     f"bead {ref['stop_bead']}; units: {sim.DISSERTATION_SI.name}")
        lines.append(f"  reference {ref['method']} rtol {ref['rtol']:.0e}: arrival t_ref = "
                     f"{ref['t_ref'] * 1e3:.6f} ms, energy error {ref['energy_error']:.1e}, "
                     f"{ref['steps']} steps, {ref['wall_time']:.2f} s; "
                     f"tau = t_ref / {ref['stop_bead']} = {ref['tau']:.3g} s")
    repeats = int(rows["repeats"].max()) if len(rows) else 1
    shown = pd.DataFrame({
        "method": rows["method"] + np.where(rows["baseline"], " *", ""),
        "rtol/dt": [setting(r) for _, r in rows.iterrows()],
        "wall_s": rows["wall_time"].map("{:.3f}".format),
        "steps": rows["steps"], "fev": rows["fev"],
        "energy_err": rows["energy_error"].map("{:.1e}".format),
        "arrival_err": rows["arrival_error"].map("{:.1e}".format),
        "velocity_err": rows["velocity_error"].map("{:.1e}".format),
        "trail_err": rows["trail_velocity_error"].map("{:.1e}".format),
        "speedup": rows["speedup"].map("{:.2f}".format),
        "window": rows["window"].map(lambda w: "-" if pd.isna(w) else f"{w:.0f}"),
        "status": rows["status"],
    })
    lines.append(shown.to_string(index=False))
    lines.append(f"  * baseline: {BASELINE_LABEL}; wall time "
                 f"{'median of ' + str(repeats) + ' runs' if repeats > 1 else 'one run'} per point; "
                 f"errors: energy = worst relative, arrival = |t_a - t_a,ref| / t_a,ref, velocity = "
                 f"max |v - v_ref| / v0 at t_ref over the leading pulse (the {LEAD} beads behind "
                 f"the stop bead and those ahead), trail = the same behind them (chaotic in a "
                 f"disordered chain; not held to the baseline's)")
    held = tuple(ref["held"]) if ref is not None else ERRORS
    if ref is not None:
        unresolved = [e for e in ERRORS if e not in held]
        lines.append(f"  the reference's floor ({CHECK['method']} rtol {CHECK['rtol']:.0e} against "
                     f"it): arrival {ref['floor']['arrival_error']:.1e}, velocity "
                     f"{ref['floor']['velocity_error']:.1e}" + (
                         f"; not resolved (the baseline's within {RESOLVED:g}x the floor), so not "
                         f"held to the baseline's: {', '.join(unresolved)}" if unresolved else ""))
    best = best_against_baseline(rows, held)
    if best is not None:
        names = {"energy_error": "energy", "arrival_error": "arrival",
                 "velocity_error": "velocity"}
        words = [names[e] for e in held]
        criterion = (", ".join(words[:-1]) + " and " + words[-1] + " errors" if len(words) > 1
                     else words[0] + " error")
        lines.append(_verdict(best, scene, criterion))
        lines.append("  (by energy error alone: " + _verdict(
            best_against_baseline(rows, ("energy_error",)), scene, "energy error") + ")")
    return "\n".join(lines)
