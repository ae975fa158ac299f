"""Observed convergence orders of the fixed-step schemes, smooth and real.

Each scheme runs a case at three steps ``dt = T / k`` (k doubling); the error is the largest
final bead velocity error against a DOP853 reference at rtol 1e-13, in units of the fastest
initial speed, and the observed order is the slope of log(error) against log(k).

- ``smooth``: a precompressed 6-bead chain whose contacts never open, so the right-hand side
  is smooth: every scheme shows its nominal order (2 for velocity Verlet, 4 for PEFRL and
  Blanes-Moan);
- ``two-body``: a bead striking a bead at rest (Hertz, n = 5/2), run through the collision
  and beyond, so the contact closes at the start and opens once in mid-step;
- ``striker``: a 20-bead Hertz chain struck at one end, with the active window on: the wave
  forms, beads are thrown off the struck end, contacts open all along.

Contact onset is not smooth (the force ~ overlap**(n-1) has a singular derivative at zero
overlap for n < 3), so on the striker scene the fourth-order schemes fall towards second
order (measured: Verlet 2.0, PEFRL 2.9, Blanes-Moan 1.6); velocity Verlet stays at 2. The
isolated collision is symmetric in time, and the symmetric schemes can gain from it (Verlet
4.0, PEFRL 4.9, Blanes-Moan 2.7 measured): it is expected only to converge at least at
second order. Run ``qp convergence``.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd

import sim
from studies.sweep import map_points

CASES = ("smooth", "two-body", "striker")
#: The order each case must show, (low, high), per scheme's nominal order p.
EXPECTED = {"smooth": lambda p: (p - 0.25, p + 0.25),
            "two-body": lambda p: (1.8, 6.0),
            "striker": lambda p: (1.4, 3.2)}
#: Steps per run: the full grid and the quick one.
STEPS = {"smooth": (100, 200, 400), "two-body": (400, 800, 1600), "striker": (1000, 2000, 4000)}
QUICK_STEPS = {"smooth": (100, 200, 400), "two-body": (200, 400, 800),
               "striker": (500, 1000, 2000)}
COLUMNS = ("case", "method", "nominal", "observed", "low", "high", "within", "steps", "errors")


@dataclasses.dataclass(frozen=True)
class Case:
    name: str
    chain: sim.Chain
    state: sim.State
    t_end: float


def build_case(name: str) -> Case:
    """The chain, initial state and duration of case ``name`` (one of :data:`CASES`)."""
    if name == "smooth":
        chain = sim.Chain.uniform(6, 2.5).precompressed(1.0)
        state = sim.State(np.zeros(6), 0.05 * np.random.default_rng(1).standard_normal(6))
        return Case(name, chain, state, 10.0)
    if name == "two-body":
        chain = sim.Chain.uniform(2, 2.5)
        return Case(name, chain, sim.striker(chain, 1.0), 8.0)
    if name == "striker":
        chain = sim.Chain.uniform(20, 2.5)
        return Case(name, chain, sim.striker(chain, 1.0), 20.0)
    raise ValueError(f"case must be one of {CASES}; got {name!r}")


def run_point(*, case, method, quick=False) -> dict:
    """One scheme on one case: the errors at three steps and the fitted order; one row."""
    if method not in sim.FIXED_STEP_METHODS:
        raise ValueError(f"method must be one of {sorted(sim.FIXED_STEP_METHODS)}; got {method!r}")
    c = build_case(case)
    ref = sim.simulate(c.chain, c.state, c.t_end, method="DOP853", rtol=1e-13, atol=1e-16,
                       keep="none")
    v0 = float(np.max(np.abs(c.state.v)))
    steps = (QUICK_STEPS if quick else STEPS)[case]
    errors = []
    for k in steps:
        run = sim.simulate(c.chain, c.state, c.t_end, method=method, dt=c.t_end / k,
                           keep="none", energy_tol=1.0)
        errors.append(float(np.max(np.abs(run.final_state.v - ref.final_state.v)) / v0))
    observed = float(-np.polyfit(np.log(steps), np.log(errors), 1)[0])
    nominal = sim.FIXED_STEP_METHODS[method].order
    low, high = EXPECTED[case](nominal)
    return {"case": case, "method": method, "nominal": nominal, "observed": observed,
            "low": low, "high": high, "within": bool(low < observed < high),
            "steps": list(steps), "errors": errors}


def run(grid=None, *, quick=False, executor=None, cache_dir=None) -> pd.DataFrame:
    """Every scheme on every case (or the points of ``grid``); one row each."""
    del cache_dir   # every point is cheap; nothing to cache
    points = grid if grid is not None else [{"case": c, "method": m} for c in CASES
                                            for m in sim.FIXED_STEP_METHODS]
    points = [{**p, "quick": quick} for p in points]
    rows = map_points(run_point, points, "convergence", executor)
    return pd.DataFrame(rows, columns=list(COLUMNS))


def format_table(table: pd.DataFrame) -> str:
    lines = [f"{'case':<9} {'method':<12} {'nominal':>7} {'observed':>8}  expected     errors"]
    for _, r in table.iterrows():
        errors = " ".join(f"{e:.1e}" for e in r["errors"])
        mark = "" if r["within"] else "  OUTSIDE"
        lines.append(f"{r['case']:<9} {r['method']:<12} {r['nominal']:>7} {r['observed']:>8.2f}  "
                     f"({r['low']:.2f}, {r['high']:.2f})  {errors}{mark}")
    return "\n".join(lines)
