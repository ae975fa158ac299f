"""``qp study NAME``: run one study of the programme, write its table, print its summary.

Every study module has ``run(grid=None, *, quick, executor, cache_dir, workers, scheduler)``
returning a tidy table, ``summarize(table) -> str``, ``claims(table)`` (the claims it
answers, :mod:`studies.claims`) and ``CONVENTION`` (its unit convention). The table and its
claims table (``NAME_claims``) are written side by side. The points are cached under
``--out``/cache, so an interrupted study started again resumes where it stopped; points
measured by other code are measured again, and failed ones retried unless ``--keep-failed``.
The command exits with status 1 when a point failed, and lists those points. ``qp cache``
(:func:`cache_main`) shows and prunes that cache.
"""

from __future__ import annotations

import argparse
import ast
import contextlib
import importlib
import importlib.util
import inspect
import math
import re
import sys
import textwrap
import time
from pathlib import Path

import sim
from studies.arguments import Parser, output_folder, positive_int
from studies.claims import summarize_claims
from studies.sweep import Cache, LocalPool, cache_info, clear_cache, code_revision, open_executor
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


def _seconds(text):
    value = float(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be a positive number of seconds; got {text}")
    return value


def _summary(module: str) -> str:
    """What a study does: the first paragraph of its module's docstring, without its references
    (read from the source, so the help imports no study)."""
    source = Path(importlib.util.find_spec(module).origin).read_text()
    first = ast.get_docstring(ast.parse(source)).split("\n\n")[0]
    return re.sub(r" \(docs/[^)]*\)", "", " ".join(first.split()))


def _study_list() -> str:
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


def main(argv=None) -> int:
    """Run one study; 0, or 1 when a point failed (they are listed on stderr)."""
    parser = Parser(prog="qp study", description=__doc__.splitlines()[0].replace("``", ""),
                    epilog=_study_list(),
                    formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("name", choices=sorted(STUDIES), metavar="NAME",
                        help="the study, one of those listed below")
    parser.add_argument("--quick", action="store_true", help="the small grid (under a minute)")
    parser.add_argument("--out", type=output_folder, default="studies_out",
                        help="folder for the table and cache")
    parser.add_argument("--workers", type=positive_int, default=None,
                        help="processes of the local pool (default: all cores)")
    parser.add_argument("--scheduler", default=None,
                        help="address of a Dask scheduler to run the points on")
    parser.add_argument("--timeout", type=_seconds, default=None, metavar="SECONDS",
                        help="stop a point after this long and record it as 'timeout' (the "
                             "local pool only; with --workers 1 the points then run in one "
                             "worker process)")
    cache = parser.add_mutually_exclusive_group()
    cache.add_argument("--keep-failed", action="store_true",
                       help="reuse the cached failures instead of running those points again")
    cache.add_argument("--no-cache", action="store_true",
                       help="run every point; read and write no cache")
    args = parser.parse_args(argv)
    if args.timeout is not None and args.scheduler is not None:
        parser.error("--timeout applies to the local pool only (Dask cannot stop a running "
                     "task): drop it or --scheduler")
    module = importlib.import_module(STUDIES[args.name])
    out = Path(args.out)
    cache_dir = None if args.no_cache else Cache(out / "cache", keep_failed=args.keep_failed)
    started = time.perf_counter()
    with contextlib.ExitStack() as stack:
        if args.scheduler is not None:   # connected first: an address that nobody answers is a bad argument
            try:
                where = {"executor": stack.enter_context(open_executor(scheduler=args.scheduler))}
            except ConnectionError as err:   # its message names the address and the fix
                parser.error(str(err))
        elif args.timeout is None:
            where = {"workers": args.workers}
        else:   # only a pool this opens knows the limit
            where = {"executor": stack.enter_context(LocalPool(args.workers, args.timeout))}
        table = module.run(quick=args.quick, cache_dir=cache_dir, **where)
    elapsed = time.perf_counter() - started
    name = f"{args.name}_quick" if args.quick else args.name
    paths = write_table(table, out, name, convention=module.CONVENTION,
                        parameters={"quick": args.quick, "workers": args.workers,
                                    "scheduler": args.scheduler, "timeout": args.timeout})
    print(module.summarize(table))
    claims = module.claims(table)
    claim_paths = write_table(claims, out, f"{name}_claims", convention=module.CONVENTION)
    print(summarize_claims(claims))
    counts = table.attrs.get("counts", {})
    failed, stale = counts.get("failed", 0), counts.get("stale", 0)
    how = f": {counts.get('crashed', 0)} crashed, {counts.get('timeout', 0)} timed out" if failed else ""
    again = f"; {stale} stale records measured again" if stale else ""
    print(f"{len(table)} points ({counts.get('run', 0)} run, {counts.get('cached', 0)} cached, "
          f"{failed} failed{how}{again}) in {elapsed:.1f} s; wrote {paths['parquet']}, "
          f"{paths['csv']} and {paths['meta']}, and the claims to {claim_paths['parquet']}")
    failed_rows = failed_points(table)
    if len(failed_rows):
        print(f"qp study {args.name}: {len(failed_rows)} of {len(table)} points failed "
              f"(parameters: status: error):",
              describe_failures(failed_rows, inspect.signature(module.run_point).parameters),
              sep="\n", file=sys.stderr)
        return 1
    return 0


def cache_main(argv=None) -> int:
    """qp cache info|clear: what the point cache of qp study holds, and pruning it."""
    parser = Parser(prog="qp cache", description=cache_main.__doc__.split(": ")[1])
    sub = parser.add_subparsers(dest="action", required=True)
    info = sub.add_parser("info", help="records per study: current, stale, failed, bytes")
    clear = sub.add_parser("clear", help="remove records (all, one study's, or the stale ones)")
    for command in (info, clear):
        command.add_argument("--out", default="studies_out",
                             help="the folder qp study writes to (its cache is OUT/cache)")
    clear.add_argument("--study", default=None, help="only this study's records")
    clear.add_argument("--stale", action="store_true",
                       help="only the records of other code (a sweep would measure them again)")
    args = parser.parse_args(argv)
    folder = Path(args.out) / "cache"
    if args.action == "info":
        table = cache_info(folder)
        print(f"point cache {folder}, code revision {code_revision()[:12]}")
        print(table.to_string(index=False) if len(table) else "no cached points")
    else:
        removed = clear_cache(folder, study=args.study, stale_only=args.stale)
        print(f"removed {removed} {'stale ' if args.stale else ''}records from {folder}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
