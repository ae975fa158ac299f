"""One study of the programme run, its table written, its summary made (``qp study NAME``).

Every study module declares its contract, ``STUDY`` (:class:`studies.study.Study`): its
points, its row, its summary, the claims it answers and its unit convention; ``STUDY.run``
makes its table. The table and its claims table (``NAME_claims``) are written side by side.
The points are cached under ``--out``/cache, so an interrupted study started again resumes
where it stopped; points measured by other code are measured again, and failed ones retried
unless ``--keep-failed``.
``qp study`` exits with status 1 when a point failed, and lists those points; ``qp cache``
shows and prunes that cache (:func:`studies.sweep.cache_info`, :func:`studies.sweep.clear_cache`).
"""

from __future__ import annotations

import ast
import contextlib
import dataclasses
import importlib
import importlib.util
import inspect
import math
import re
import textwrap
import time
from pathlib import Path

import pandas as pd

import sim
from studies.claims import summarize_claims
from studies.sweep import Cache, LocalPool, open_executor
from studies.tables import write_table

#: Study name -> module.
STUDIES = {"interface": "studies.interface", "impurity": "studies.impurity",
           "monodisperse": "studies.monodisperse", "dimer": "studies.dimer",
           "disorder": "studies.disorder", "amplitude": "studies.amplitude",
           "combined": "studies.combined", "perturbation": "studies.perturbation",
           "mass": "studies.mass", "lammps_check": "studies.lammps_check"}


#: The statuses of a point that measured what it should: a run that succeeded or ended
#: inaccurate (flagged in its row) and a check skipped by design (LAMMPS absent); any other
#: status (a failed run, a point that raised, crashed or timed out) is a failed point.
MEASURED = {status.value for status in sim.Status if not status.failed} | {"skipped"}
#: The failed points that ``qp study`` lists.
SHOWN_FAILURES = 10


def _summary(module: str) -> str:
    """What a study does: the first paragraph of its module's docstring, without its references
    (read from the source, so the help imports no study)."""
    source = Path(importlib.util.find_spec(module).origin).read_text()
    first = ast.get_docstring(ast.parse(source)).split("\n\n")[0]
    return re.sub(r" \(docs/[^)]*\)", "", " ".join(first.split()))


def study_list() -> str:
    lines = ["studies:"]
    for name in sorted(STUDIES):
        lines.append(textwrap.fill(_summary(STUDIES[name]), width=100, initial_indent=f"  {name:<14}",
                                   subsequent_indent=" " * 16))
    return "\n".join(lines)


def failed_points(table):
    """The rows of a study's ``table`` whose point failed: a status not in :data:`MEASURED`."""
    return table[~table["status"].isin(MEASURED)] if "status" in table else table.iloc[:0]


def describe_failures(failed, parameters) -> str:
    """Up to :data:`SHOWN_FAILURES` of the ``failed`` rows, one line each: the point's
    ``parameters`` (those the table has), its status and error; then how many more."""
    names = [p for p in parameters if p in failed]
    lines = []
    for row in failed.head(SHOWN_FAILURES).to_dict("records"):
        given = ", ".join(f"{p}={row[p]}" for p in names if _given(row[p]))
        error = row.get("error")
        lines.append(f"  {given}: {row['status']}"
                     + (f": {textwrap.shorten(str(error), 200)}" if _given(error) else ""))
    if len(failed) > SHOWN_FAILURES:
        lines.append(f"  ... and {len(failed) - SHOWN_FAILURES} more")
    return "\n".join(lines)


def _given(value) -> bool:
    return value is not None and not (isinstance(value, float) and math.isnan(value))


@dataclasses.dataclass
class StudyOutcome:
    """What :func:`run_study` measured and wrote."""

    name: str                  #: the table's name: the study's, ``_quick`` for the small grid
    table: pd.DataFrame        #: one row per point
    claims: pd.DataFrame       #: the claims it answers (:mod:`studies.claims`)
    summary: str               #: the study's own summary of its table
    paths: dict                #: the table's files (parquet, csv, meta)
    claim_paths: dict          #: the claims table's files
    seconds: float             #: wall time of the sweep
    failed: pd.DataFrame       #: the rows whose point failed (:func:`failed_points`)
    failures: str              #: those rows described (:func:`describe_failures`), or ""


def run_study(name, *, quick=False, out="studies_out", workers=None, scheduler=None,
              timeout=None, keep_failed=False, cache=True) -> StudyOutcome:
    """Run the study ``name`` of :data:`STUDIES` and write its table and claims table to ``out``.

    Parameters
    ----------
    name : str
        A key of :data:`STUDIES`.
    quick : bool
        The small grid (tables named ``NAME_quick``).
    out : str or Path
        Folder of the tables; the point cache is ``out/cache`` (a study started again resumes).
    workers : int, optional
        Processes of the local pool (default: all cores).
    scheduler : str, optional
        Address of a Dask scheduler to run the points on instead.
    timeout : float, optional
        Seconds after which a point is stopped and recorded as "timeout" (the local pool only).
    keep_failed : bool
        Reuse cached failures instead of running those points again.
    cache : bool
        Read and write the point cache.

    Raises
    ------
    ValueError
        For an unknown study, or a timeout together with a scheduler.
    ConnectionError
        When nobody answers at ``scheduler``.
    """
    if name not in STUDIES:
        raise ValueError(f"name must be one of {sorted(STUDIES)}; got {name!r}")
    if timeout is not None and scheduler is not None:
        raise ValueError("timeout applies to the local pool only (Dask cannot stop a running "
                         "task): drop the timeout or the scheduler")
    study = importlib.import_module(STUDIES[name]).STUDY
    out = Path(out)
    cache_dir = Cache(out / "cache", keep_failed=keep_failed) if cache else None
    started = time.perf_counter()
    with contextlib.ExitStack() as stack:
        if scheduler is not None:
            where = {"executor": stack.enter_context(open_executor(scheduler=scheduler))}
        elif timeout is None:
            where = {"workers": workers}
        else:   # only a pool this opens knows the limit
            where = {"executor": stack.enter_context(LocalPool(workers, timeout))}
        table = study.run(quick=quick, cache_dir=cache_dir, **where)
    seconds = time.perf_counter() - started
    table_name = f"{name}_quick" if quick else name
    paths = write_table(table, out, table_name, convention=study.convention,
                        parameters={"quick": quick, "workers": workers, "scheduler": scheduler,
                                    "timeout": timeout})
    claims = study.claims(table)
    claim_paths = write_table(claims, out, f"{table_name}_claims", convention=study.convention)
    failed = failed_points(table)
    failures = (describe_failures(failed, inspect.signature(study.run_point).parameters)
                if len(failed) else "")
    return StudyOutcome(table_name, table, claims, study.summarize(table), paths, claim_paths,
                        seconds, failed, failures)


def format_outcome(outcome: StudyOutcome) -> str:
    """The summary, the claims and what was run and written, as :program:`qp study` prints it."""
    counts = outcome.table.attrs.get("counts", {})
    failed, stale = counts.get("failed", 0), counts.get("stale", 0)
    how = (f": {counts.get('crashed', 0)} crashed, {counts.get('timeout', 0)} timed out"
           if failed else "")
    again = f"; {stale} stale records measured again" if stale else ""
    return "\n".join([
        outcome.summary, summarize_claims(outcome.claims),
        f"{len(outcome.table)} points ({counts.get('run', 0)} run, {counts.get('cached', 0)} "
        f"cached, {failed} failed{how}{again}) in {outcome.seconds:.1f} s; wrote "
        f"{outcome.paths['parquet']}, {outcome.paths['csv']} and {outcome.paths['meta']}, and "
        f"the claims to {outcome.claim_paths['parquet']}"])
