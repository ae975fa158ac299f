"""What the default detectors add to a run: the steel Hertz chain with and without them.

The chain of docs/model.md §2 (SI convention, a 0.11 m/s striker), run by DOP853 until the
pulse reaches bead ``N - 1 - N // 100``, alone and with a :class:`quasiparticle.Analysis`
(every default detector live), in turn, ``repeat`` times each in this process; the medians of
the wall times and their ratio. ``qp cost`` prints them.
"""

from __future__ import annotations

import statistics

import sim
from quasiparticle.analysis import Analysis


def measure(n_beads: int = 1000, rtol: float = 1e-10, repeat: int = 3) -> dict:
    """Median wall times of the run alone and with the default detectors.

    Parameters
    ----------
    n_beads : int
        Chain length.
    rtol : float
        DOP853's relative tolerance.
    repeat : int
        Runs of each kind.

    Returns
    -------
    dict
        ``alone_s`` and ``with_detectors_s`` (medians, s), ``ratio``, and the last run's
        ``steps`` and ``events``.
    """
    chain, state = sim.DISSERTATION_SI.scene("uniform", n_beads=n_beads, exponent=2.5)
    stop = sim.PulseReaches(n_beads - 1 - n_beads // 100)
    plain, detected = [], []
    for _ in range(repeat):
        plain.append(sim.simulate(chain, state, rtol=rtol, stop=stop,
                                  keep="none").stats.wall_time)
        analysis = Analysis()
        run = sim.simulate(chain, state, rtol=rtol, stop=stop, keep="none",
                           observers=[analysis])
        detected.append(run.stats.wall_time)
    alone, with_detectors = statistics.median(plain), statistics.median(detected)
    return {"alone_s": alone, "with_detectors_s": with_detectors,
            "ratio": with_detectors / alone, "steps": run.stats.n_steps,
            "events": len(analysis.timeline)}
