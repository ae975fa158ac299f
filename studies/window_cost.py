"""The active window's cost per traversed bead against the chain's length.

A pulse crossing a chain of N beads at rest costs, with the event-driven window of
:mod:`sim.window`, the same per bead it crosses however long the chain is: only the few beads
of the pulse are integrated, the rest wait at rest. This benchmark measures that: the steel
Hertz chain (:data:`sim.DISSERTATION_SI`, a 0.11 m/s striker), Blanes-Moan at ``tau / 20``
(``tau`` the pulse's time per bead), run until the pulse has crossed ``N - 10`` beads, for
N = 10^3, 10^4 and 10^5. The wall time includes everything the engine does for the run (its
O(N) set-up too). The lengths are timed in turn, round after round, and the ratio to the
shortest chain is the median of the ratios within a round.

Run ``qp window`` (``python -m studies.window_cost``).
"""

from __future__ import annotations

import statistics

import sim
from quasiparticle.cli import Parser, positive_int
from studies.interface import transit

#: Chain lengths timed, shortest first (the ratios are to the shortest).
LENGTHS = (1_000, 10_000, 100_000)
#: Steps per bead transit.
PER_BEAD = 20
#: The acceptance bound of the longest chain's cost per bead over the shortest's.
TARGET_RATIO = 1.5


def _run(n_beads: int, dt: float, tau: float) -> sim.Run:
    conv = sim.DISSERTATION_SI
    chain, state = conv.scene("uniform", exponent=2.5, n_beads=n_beads)
    return sim.simulate(chain, state, (n_beads - 10) * tau, method="blanes_moan", dt=dt,
                        keep="none", max_steps=100 * PER_BEAD * n_beads)


def measure(lengths=LENGTHS, repeat=5) -> list[dict]:
    """Cost per traversed bead for each chain length.

    Parameters
    ----------
    lengths : sequence of int
        Chain lengths (each > 10), shortest first.
    repeat : int
        Rounds; every length is run once per round.

    Returns
    -------
    list of dict
        Per length: ``n_beads``, ``us_per_bead`` (median wall time over ``n_beads - 10``, µs),
        ``ratio`` (the median within-round ratio to the first length), ``window_mean`` (beads),
        ``steps``, ``energy_error`` (worst relative) and ``status``.
    """
    lengths = [int(n) for n in lengths]
    if not lengths or min(lengths) <= 10:
        raise ValueError(f"lengths must be chain lengths above 10 beads; got {lengths}")
    if isinstance(repeat, bool) or not isinstance(repeat, int) or repeat < 1:
        raise ValueError(f"repeat must be a positive integer; got {repeat!r}")
    tau = transit(sim.DISSERTATION_SI, 2.5)
    dt = tau / PER_BEAD
    _run(40, dt, tau)   # load the compiled kernels
    rounds, runs = [], {}
    for _ in range(repeat):
        per_bead = {}
        for n in lengths:
            runs[n] = _run(n, dt, tau)
            per_bead[n] = runs[n].stats.wall_time / (n - 10)
        rounds.append(per_bead)
    first = lengths[0]
    return [{"n_beads": n,
             "us_per_bead": 1e6 * statistics.median(r[n] for r in rounds),
             "ratio": statistics.median(r[n] / r[first] for r in rounds),
             "window_mean": runs[n].stats.window_mean, "steps": runs[n].stats.n_steps,
             "energy_error": runs[n].energy_error_max, "status": runs[n].status.value}
            for n in lengths]


def main(argv=None) -> int:
    parser = Parser(prog="qp window", description=__doc__.splitlines()[0])
    parser.add_argument("--lengths", type=positive_int, nargs="+", default=list(LENGTHS))
    parser.add_argument("--repeat", type=positive_int, default=5)
    args = parser.parse_args(argv)
    try:
        rows = measure(args.lengths, args.repeat)
    except ValueError as err:
        parser.error(str(err))
    print(f"steel Hertz chain, blanes_moan dt = tau/{PER_BEAD}, windowed, until the pulse has "
          f"crossed N - 10 beads (medians of {args.repeat} rounds)")
    print(f"  {'N':>8} {'us/bead':>8} {'ratio':>6} {'window':>7} {'steps':>9} {'energy err':>10}"
          f"  status")
    for r in rows:
        print(f"  {r['n_beads']:>8} {r['us_per_bead']:>8.2f} {r['ratio']:>6.2f} "
              f"{r['window_mean']:>7.1f} {r['steps']:>9} {r['energy_error']:>10.1e}  {r['status']}")
    last = rows[-1]
    verdict = "met" if last["ratio"] <= TARGET_RATIO else "NOT met"
    print(f"cost per traversed bead, N = {last['n_beads']} over N = {rows[0]['n_beads']}: "
          f"{last['ratio']:.2f}x (target <= {TARGET_RATIO}x: {verdict})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
