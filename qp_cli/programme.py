"""``qp study``, ``qp cache``, ``qp claims`` and ``qp figures``: the study programme, its point
cache, the dissertation's claims with their verdicts, and the figures."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from paper_figures import FIGURES
from paper_figures.build import build, write_index
from paper_figures.context import FigureContext
from qp_cli.arguments import add_quick_and_out, output_folder, positive_int
from studies import claims as claim_tables
from studies import programme
from studies.sweep import cache_info, clear_cache, code_revision
from studies.tables import write_table


def _seconds(text):
    value = float(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be a positive number of seconds; got {text}")
    return value


def register(sub):
    """Add the commands of this module to the ``qp`` sub-command parsers ``sub``."""
    study = sub.add_parser("study", help="one study of the programme: table and summary",
                           description="Run one study of the programme, write its table and "
                                       "its claims table, print its summary.",
                           epilog=programme.study_list(),
                           formatter_class=argparse.RawDescriptionHelpFormatter)
    study.add_argument("name", choices=sorted(programme.STUDIES), metavar="NAME",
                       help="the study, one of those listed below")
    add_quick_and_out(study, "the small grid (under a minute)", "studies_out",
                      "folder for the table and cache")
    study.add_argument("--workers", type=positive_int, default=None,
                       help="processes of the local pool (default: all cores)")
    study.add_argument("--scheduler", default=None,
                       help="address of a Dask scheduler to run the points on")
    study.add_argument("--timeout", type=_seconds, default=None, metavar="SECONDS",
                       help="stop a point after this long and record it as 'timeout' (the "
                            "local pool only; with --workers 1 the points then run in one "
                            "worker process)")
    cached = study.add_mutually_exclusive_group()
    cached.add_argument("--keep-failed", action="store_true",
                        help="reuse the cached failures instead of running those points again")
    cached.add_argument("--no-cache", action="store_true",
                        help="run every point; read and write no cache")
    study.set_defaults(func=cmd_study)

    cache = sub.add_parser("cache", help="the point cache of qp study: info, or clear all, one "
                                         "study's or the stale records",
                           description="What the point cache of qp study holds, and pruning it.")
    actions = cache.add_subparsers(dest="action", required=True, parser_class=type(cache))
    info = actions.add_parser("info", help="records per study: current, stale, failed, bytes")
    clear = actions.add_parser("clear", help="remove records (all, one study's, or the stale "
                                             "ones)")
    for command in (info, clear):
        command.add_argument("--out", default="studies_out",
                             help="the folder qp study writes to (its cache is OUT/cache)")
    clear.add_argument("--study", default=None, help="only this study's records")
    clear.add_argument("--stale", action="store_true",
                       help="only the records of other code (a sweep would measure them again)")
    cache.set_defaults(func=cmd_cache)

    claims = sub.add_parser("claims", help="every claim of the dissertation with its verdict, "
                                           "from the study tables",
                            description="Every claim with its verdict, from the tables that "
                                        "qp study wrote.")
    claims.add_argument("--tables", type=output_folder, default="studies_out",
                        help="folder of the study tables (where qp study writes them)")
    claims.set_defaults(func=cmd_claims)

    figures = sub.add_parser("figures", help="regenerate every figure and its index",
                             description="Regenerate every figure and write index.html beside "
                                         "them.")
    add_quick_and_out(figures, "quick study grids and short runs (minutes instead of an hour)",
                      "figures_out", "folder of the PNGs (default: %(default)s)")
    figures.add_argument("--tables", type=output_folder, default="studies_out",
                         help="folder of the study tables (read if present, else computed)")
    figures.add_argument("--workers", type=positive_int, default=None,
                         help="processes for the studies computed here (default: all cores)")
    figures.add_argument("--only", nargs="+", choices=FIGURES, metavar="NAME",
                         help=f"draw only these figures (of: {', '.join(FIGURES)})")
    figures.set_defaults(func=cmd_figures)


def cmd_study(args) -> int:
    """Run one study; 0, or 1 when a point failed (they are listed on stderr)."""
    try:
        outcome = programme.run_study(args.name, quick=args.quick, out=args.out,
                                      workers=args.workers, scheduler=args.scheduler,
                                      timeout=args.timeout, keep_failed=args.keep_failed,
                                      cache=not args.no_cache)
    except ConnectionError as err:   # its message names the address and the fix
        raise ValueError(str(err)) from err
    print(programme.format_outcome(outcome))
    if len(outcome.failed):
        print(f"qp study {args.name}: {len(outcome.failed)} of {len(outcome.table)} points "
              f"failed (parameters: status: error):", outcome.failures, sep="\n",
              file=sys.stderr)
        return 1
    return 0


def cmd_cache(args) -> int:
    folder = Path(args.out) / "cache"
    if args.action == "info":
        table = cache_info(folder)
        print(f"point cache {folder}, code revision {code_revision()[:12]}")
        print(table.to_string(index=False) if len(table) else "no cached points")
    else:
        removed = clear_cache(folder, study=args.study, stale_only=args.stale)
        print(f"removed {removed} {'stale ' if args.stale else ''}records from {folder}")
    return 0


def cmd_claims(args) -> int:
    claims = claim_tables.gather(args.tables)
    print(claim_tables.summarize_claims(claims))
    counts = claims["verdict"].value_counts()
    print(", ".join(f"{counts.get(v, 0)} {v}" for v in claim_tables.VERDICTS))
    paths = write_table(claims, args.tables, "claims",
                        convention="per study (see each study's table)")
    print(f"wrote {paths['parquet']} and {paths['csv']}")
    return 0


def cmd_figures(args) -> int:
    """Draw the figures and their index; 1 when a figure failed (the others are drawn)."""
    ctx = FigureContext(Path(args.out), quick=args.quick, tables=Path(args.tables),
                        workers=args.workers)
    started = time.perf_counter()
    records = build(ctx, args.only or FIGURES)
    index = write_index(records, ctx)
    for r in records:
        print(f"{r['name']:24s} {r['seconds']:6.1f} s  {r['key']}")
        for problem in r["look"]:
            print(f"{'':24s} look: {problem}")
    failed = [r["name"] for r in records if not r["ok"]]
    flawed = [r["name"] for r in records if r["look"]]
    print(f"{len(records) - len(failed)} figures in {time.perf_counter() - started:.0f} s; "
          f"wrote {index}" + (f"; failed: {', '.join(failed)}" if failed else "")
          + (f"; the look found problems in: {', '.join(flawed)}" if flawed else ""))
    return 1 if failed else 0
