"""``qp bench``: speed against accuracy of every method, or (``--cost``) where the time goes.

Without ``--cost``, the work-precision study (:mod:`studies.work_precision`). With it, for each
scene: the breakdown of one windowed run (:mod:`studies.run_cost`: the window over the run,
the steps and sub-steps, the share of the generic power, the bookkeeping, the step against its
floor), then the cost per traversed bead against the chain's length
(:mod:`studies.window_cost`).
"""

from __future__ import annotations

import sys

from studies import run_cost, window_cost
from studies import work_precision as wp


def cost_report(scenes, lengths=None, repeat=3, n_beads=None) -> int:
    """Print the breakdown and the scaling of every scene in ``scenes``."""
    for scene in scenes:
        print(run_cost.format_breakdown(run_cost.breakdown(scene, n_beads, repeat=repeat)))
        print()
    for scene in scenes:
        rows = window_cost.measure(lengths or window_cost.LENGTHS, repeat, scene)
        print(window_cost.format_rows(scene, rows, repeat))
        print()
    return 0


def main(argv=None) -> int:
    args = wp.build_parser().parse_args(argv)
    if args.cost:
        return cost_report(args.scenes, args.lengths, args.repeat, args.beads)
    return wp.report(args)


if __name__ == "__main__":
    sys.exit(main())
