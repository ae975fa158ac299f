"""``qp bench``, ``qp kernel``, ``qp window``, ``qp stability`` and ``qp convergence``: the
engine's speed against accuracy, its cost against its floor (and, ``qp kernel --cold``, its
first run's compiling), where its methods fail and their observed orders.

Each command parses, calls the study (:mod:`studies.work_precision`, :mod:`studies.run_cost`,
:mod:`studies.window_cost`, :mod:`studies.kernel_floor`, :mod:`studies.cold_start`,
:mod:`studies.stability`,
:mod:`studies.convergence`), prints its report and writes its table and charts (drawn by
:mod:`paper_figures`).
"""

from __future__ import annotations

import argparse
import concurrent.futures
import contextlib
import time
from pathlib import Path

import sim
from paper_figures.context import save_figure
from paper_figures.stability_map import plot_map
from paper_figures.work_precision import plot_scene
from qp_cli.arguments import (
    DeprecatedAlias,
    add_quick_and_out,
    output_folder,
    positive_float,
    positive_int,
)
from studies import cold_start, convergence, kernel_floor, run_cost, stability, window_cost
from studies import work_precision as wp
from studies.tables import write_table


def register(sub):
    """Add the commands of this module to the ``qp`` sub-command parsers ``sub``."""
    bench = sub.add_parser("bench", help="speed against accuracy of every method",
                           description="Speed against accuracy of every integrator on standard "
                                       "granular-chain scenes.")
    add_quick_and_out(bench, f"short chains {wp.QUICK_N_BEADS} and few tolerance points",
                      "figures_out", "directory for the PNGs and the CSV (default: "
                                           "%(default)s)")
    bench.add_argument("--scenes", nargs="+", choices=wp.SCENES, default=list(wp.SCENES),
                       help="a subset of the scenes")
    bench.add_argument("--methods", nargs="+", choices=sorted(sim.METHODS), default=None,
                       help="a subset of the methods (the baseline always runs)")
    bench.add_argument("--tables", type=output_folder, default="studies_out",
                       help="folder where the table is written for `qp figures` (default: "
                            "%(default)s)")
    bench.add_argument("--repeat", type=positive_int, default=1,
                       help="runs per point; wall times are their median")
    bench.add_argument("--cost", action="store_true",
                       help="instead: where a fixed-step run's time goes on each scene and how "
                            "it scales with N (studies.run_cost, studies.window_cost)")
    bench.add_argument("--lengths", type=positive_int, nargs="+", default=None,
                       help="--cost: the chain lengths of the scaling (default 1000 10000 "
                            "100000)")
    # a tiny configuration for smoke tests: one chain length for every scene
    bench.add_argument("--beads", type=positive_int, default=None, help=argparse.SUPPRESS)
    bench.set_defaults(func=cmd_bench)

    kernel = sub.add_parser("kernel", help="the compiled step against its floor",
                            description=kernel_floor.__doc__.splitlines()[0])
    kernel.add_argument("--beads", type=positive_int, default=100_000)
    kernel.add_argument("--exponent", type=positive_float, default=2.5)
    kernel.add_argument("--repeat", type=positive_int, default=7)
    kernel.add_argument("--cold", action="store_true",
                        help="instead: the first fixed-step run (blanes_moan, 200 beads of "
                             "exponent --exponent) on an empty numba cache, in a fresh process: "
                             "its time and the compiling of each kernel")
    kernel.set_defaults(func=cmd_kernel)

    window = sub.add_parser("window", help="the active window's cost per bead against the "
                                           "chain's length",
                            description=window_cost.__doc__.splitlines()[0])
    window.add_argument("--lengths", type=positive_int, nargs="+",
                        default=list(window_cost.LENGTHS))
    window.add_argument("--repeat", type=positive_int, default=5)
    window.add_argument("--scenes", nargs="+", choices=wp.SCENES, default=["hertz"])
    window.add_argument("--budget", type=positive_float, default=window_cost.BUDGET,
                        help="seconds one run may be forecast to take (default: %(default)s)")
    window.set_defaults(func=cmd_window)

    stable = sub.add_parser("stability", help="where every method fails, as a map",
                            description="Where each integrator fails: ok / inaccurate / failed "
                                        "over hard cases.")
    add_quick_and_out(stable, f"chains of {stability.QUICK_N_BEADS} beads and three settings "
                              f"per method",
                      "figures_out", "directory for the PNG and the CSV (default: "
                                           "%(default)s)")
    stable.add_argument("--cases", nargs="+", choices=stability.CASES,
                        default=list(stability.CASES), help="a subset of the cases")
    stable.add_argument("--methods", nargs="+", choices=list(sim.METHODS), default=None,
                        help="a subset of the methods")
    stable.add_argument("--energy-bound", type=positive_float, default=stability.ENERGY_BOUND,
                        help="energy error above which a run is inaccurate (default: "
                             "%(default)g)")
    stable.add_argument("--max-steps", type=positive_int, default=stability.MAX_STEPS,
                        help="step budget of each run (default: %(default)d)")
    stable.add_argument("--workers", type=positive_int, default=1,
                        help="worker processes (default: %(default)s; outcomes are unchanged, "
                             "wall times are not)")
    # the option's old name, kept working but unlisted (every other command says --workers)
    stable.add_argument("--jobs", type=positive_int, dest="workers", action=DeprecatedAlias,
                        help=argparse.SUPPRESS)
    stable.add_argument("--beads", type=positive_int, default=None,
                        help=f"chain length of every case (default {stability.N_BEADS}, "
                             f"{stability.QUICK_N_BEADS} with --quick)")
    stable.set_defaults(func=cmd_stability)

    orders = sub.add_parser("convergence", help="observed orders of the fixed-step schemes",
                            description=convergence.__doc__.splitlines()[0])
    orders.add_argument("--quick", action="store_true", help="cheaper steps (a few seconds)")
    orders.set_defaults(func=cmd_convergence)


def cmd_bench(args) -> int:
    """The work-precision study: a table per scene, one chart per scene into ``--out``, the
    CSV, and for the whole grid the table ``qp figures`` reads; with ``--cost``, where a
    windowed run's time goes and how it scales with N."""
    if args.cost:
        return _cost_report(args.scenes, args.lengths, args.repeat, args.beads)
    started = time.perf_counter()
    grid = wp.default_grid(quick=args.quick, scenes=args.scenes, methods=args.methods,
                           n_beads=args.beads)
    table = wp.run(grid, quick=args.quick, repeat=args.repeat)
    out = Path(args.out)
    for scene in args.scenes:
        print(wp.format_scene(table, scene))
        path = save_figure(plot_scene(table, scene), out / f"work_precision_{scene}.png")
        print(f"wrote {path}\n")
    csv = out / "work_precision.csv"
    table.to_csv(csv, index=False)
    if args.scenes == list(wp.SCENES) and args.methods is None and args.beads is None:
        # the whole grid: the table the work-precision figure reads
        name = "work_precision_quick" if args.quick else "work_precision"
        paths = write_table(table, args.tables, name, convention=wp.CONVENTION,
                            parameters={"quick": args.quick, "repeat": args.repeat})
        print(f"wrote {paths['parquet']}")
    print(f"wrote {csv} ({len(table)} runs); study took {time.perf_counter() - started:.1f} s")
    return 0


def _cost_report(scenes, lengths, repeat, n_beads) -> int:
    """Print the breakdown of one windowed run, then the scaling, of every scene."""
    for scene in scenes:
        print(run_cost.format_breakdown(run_cost.breakdown(scene, n_beads, repeat=repeat)))
        print()
    for scene in scenes:
        rows = window_cost.measure(lengths or window_cost.LENGTHS, repeat, scene)
        print(window_cost.format_rows(scene, rows, repeat))
        print()
    return 0


def cmd_kernel(args) -> int:
    if args.cold:
        first = cold_start.first_run(args.exponent)
        kernels = first["kernels"]
        print(f"the first blanes_moan run of a 200-bead chain, n = {args.exponent:g}, on an "
              f"empty numba cache: {first['wall']:.1f} s ({first['cpu']:.1f} s of processor "
              f"time), {first['compile']:.1f} s of it compiling {len(kernels)} functions for "
              f"{', '.join(first['laws'])}; each function's own compiling (its callees' left "
              f"out):")
        print(kernels.to_string(index=False, float_format=lambda x: f"{x:.2f}"))
        return 0
    rows = kernel_floor.measure(args.beads, args.exponent, repeat=args.repeat)
    print(kernel_floor.format_rows(rows, args.beads, args.exponent, args.repeat))
    return 0


def cmd_window(args) -> int:
    for scene in args.scenes:
        rows = window_cost.measure(args.lengths, args.repeat, scene, args.budget)
        print(window_cost.format_rows(scene, rows, args.repeat))
    return 0


def cmd_stability(args) -> int:
    """Run the map, print it as a text table and write ``stability_map.png`` and
    ``stability.csv``."""
    started = time.perf_counter()
    grid = stability.default_grid(quick=args.quick, cases=args.cases, methods=args.methods,
                                  n_beads=args.beads)
    kwargs = {"quick": args.quick, "energy_bound": args.energy_bound,
              "max_steps": args.max_steps}
    with contextlib.ExitStack() as stack:
        if args.workers > 1:
            kwargs["executor"] = stack.enter_context(
                concurrent.futures.ProcessPoolExecutor(max_workers=args.workers))
        table = stability.run(grid, **kwargs)
    out = Path(args.out)
    print("cases:")
    print(stability.format_cases(table))
    print()
    print(stability.format_map(table))
    print()
    print(stability.format_findings(table))
    path = save_figure(plot_map(table), out / "stability_map.png")
    csv = out / "stability.csv"
    table.to_csv(csv, index=False)
    print(f"wrote {path}")
    print(f"wrote {csv} ({len(table)} runs, {table['wall_time'].sum():.1f} s in the runs); "
          f"study took {time.perf_counter() - started:.1f} s")
    return 0


def cmd_convergence(args) -> int:
    table = convergence.run(quick=args.quick)
    print(convergence.format_table(table))
    return 0 if table["within"].all() else 1
