"""``qp study NAME``: run one study of the programme, write its table, print its summary.

Every study module has ``run(grid=None, *, quick, executor, cache_dir, workers, scheduler)``
returning a tidy table, ``summarize(table) -> str``, ``claims(table)`` (the claims it
answers, :mod:`studies.claims`) and ``CONVENTION`` (its unit convention). The table and its
claims table (``NAME_claims``) are written side by side. The points are cached under
``--out``/cache, so an interrupted study started again resumes where it stopped; points
measured by other code are measured again, and failed ones retried unless ``--keep-failed``.
``qp cache`` (:func:`cache_main`) shows and prunes that cache.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import time
from pathlib import Path

from studies.claims import summarize_claims
from studies.sweep import Cache, LocalPool, cache_info, clear_cache, code_revision
from studies.tables import write_table

#: Study name -> module.
STUDIES = {"interface": "studies.interface", "impurity": "studies.impurity",
           "monodisperse": "studies.monodisperse", "dimer": "studies.dimer",
           "disorder": "studies.disorder", "amplitude": "studies.amplitude",
           "combined": "studies.combined", "perturbation": "studies.perturbation",
           "mass": "studies.mass", "lammps_check": "studies.lammps_check"}


def _seconds(text):
    value = float(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be a positive number of seconds; got {text}")
    return value


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="qp study", description=__doc__.splitlines()[0])
    parser.add_argument("name", choices=sorted(STUDIES))
    parser.add_argument("--quick", action="store_true", help="the small grid (under a minute)")
    parser.add_argument("--out", default="studies_out", help="folder for the table and cache")
    parser.add_argument("--workers", type=int, default=None,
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
        if args.timeout is None:
            where = {"workers": args.workers, "scheduler": args.scheduler}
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
    return 0


def cache_main(argv=None) -> int:
    """qp cache info|clear: what the point cache of qp study holds, and pruning it."""
    parser = argparse.ArgumentParser(prog="qp cache", description=cache_main.__doc__.split(": ")[1])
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
