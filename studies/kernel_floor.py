"""The compiled kernel against its floor: is a full-chain step as cheap as its forces?

The floor of one step of a fixed-step scheme is (force evaluations per step) x (contacts) x
(the cost of one contact evaluation), on a long, fully compressed chain. A force evaluation
is what the engine counts as one (``Stats.n_fev``): the accelerations of every bead, i.e.
each contact's force and its difference over the masses, the work of one right-hand side of
any integrator; its cost per contact is the floor's unit. A stricter floor is printed too:
the force pass alone (one ``n a overlap**(n-1)`` per contact), which leaves out the kicks
and drifts every scheme must also make, so no scheme can reach it (velocity Verlet, with
one evaluation a step, must still make a half kick and a kick-and-drift pass).

The step is timed by calling the compiled splitting step directly, without the engine's
bookkeeping. The floor and the steps are timed in turn, round after round, in this process,
each over as many passes as the timed steps make (the same cache state); the ratios are
medians of the ratios within a round. Run ``qp kernel``.
"""

from __future__ import annotations

import time
from statistics import median

import numpy as np

import sim
from sim.compiled import Kernel
from sim.model import ChainODE


def _timed(func):
    start = time.perf_counter()
    func()
    return time.perf_counter() - start


def _compressed(n_beads, exponent):
    """A precompressed uniform chain, its kernel and a state with a small random motion."""
    chain = sim.Chain.uniform(n_beads, exponent).precompressed(1.0)
    system = ChainODE(chain)
    kernel = Kernel(chain)
    rng = np.random.default_rng(0)
    z0 = system.pack(np.zeros(n_beads), 1e-3 * rng.standard_normal(n_beads))
    return chain, kernel, z0


def contact_cost(exponent=2.5, n_beads=100_000, evaluations=20, repeat=7) -> float:
    """Nanoseconds one contact costs in one force evaluation (every bead's acceleration), on a
    long, fully compressed uniform chain: the floor's unit (Hertz for ``exponent`` 2.5, the
    generic power for any other)."""
    _, kernel, z0 = _compressed(n_beads, exponent)
    acc = np.empty(n_beads)
    kernel.accelerations(z0, acc)
    times = []
    for _ in range(repeat):
        times.append(_timed(lambda: [kernel.accelerations(z0, acc) for _ in range(evaluations)]))
    return 1e9 * median(times) / (evaluations * (n_beads - 1))


def measure(n_beads=100_000, exponent=2.5, steps=20, repeat=7) -> list[dict]:
    """Per scheme: ns per bead-step, the floor, and their ratio.

    Every contact is compressed (a precompressed chain with a small random motion), so each
    force evaluation does the full work of every contact. The floor and the schemes are timed
    in turn, ``repeat`` rounds of each, and every ratio is the median of the ratios within a
    round: a machine whose speed drifts (other processes, clock changes) then shifts the
    times of a round together and leaves their ratio alone.
    """
    for name, value, least in (("n_beads", n_beads, 3), ("steps", steps, 1), ("repeat", repeat, 1)):
        if isinstance(value, bool) or not isinstance(value, int) or value < least:
            raise ValueError(f"{name} must be an integer >= {least}; got {value!r}")
    chain, kernel, z0 = _compressed(n_beads, exponent)
    acc = np.empty(n_beads)

    def forces():
        for _ in range(steps):
            kernel.forces(z0)

    def accelerations():
        for _ in range(steps):
            kernel.accelerations(z0, acc)

    def scheme_run(kinds, coefs):
        def run():
            z = z0.copy()
            have = False
            evaluations = 0
            for _ in range(steps):
                have, n = kernel.step(z, 1e-3, kinds, coefs, have)
                evaluations += n
            return evaluations
        return run

    runs = {}
    for name, scheme in sim.FIXED_STEP_METHODS.items():
        integrator = scheme(ChainODE(chain), 0.0, z0, 1.0, dt=1e-3)
        runs[name] = scheme_run(integrator._kinds, integrator._coefs)
    timed = {"forces": forces, "accelerations": accelerations, **runs}
    evaluations = {name: run() / steps for name, run in runs.items()}   # also compiles
    forces()
    accelerations()
    rounds = [{name: _timed(func) / steps for name, func in timed.items()}
              for _ in range(repeat)]
    per_contact = median([r["forces"] for r in rounds]) / (n_beads - 1)
    per_acceleration = median([r["accelerations"] for r in rounds]) / (n_beads - 1)
    rows = []
    for name in runs:
        contacts = evaluations[name] * (n_beads - 1)
        step_time = median([r[name] for r in rounds])
        rows.append({"method": name, "force_evaluations_per_step": evaluations[name],
                     "ns_per_bead_step": 1e9 * step_time / n_beads,
                     "floor_ns_per_bead_step": 1e9 * contacts * per_acceleration / n_beads,
                     "ratio_to_floor": median([r[name] / (evaluations[name] * r["accelerations"])
                                               for r in rounds]),
                     "ratio_to_force_pass_floor": median([r[name] / (evaluations[name] * r["forces"])
                                                          for r in rounds]),
                     "ns_per_contact_evaluation": 1e9 * per_acceleration,
                     "ns_per_force_pass": 1e9 * per_contact})
    return rows


def format_rows(rows: list[dict], n_beads: int, exponent: float, repeat: int) -> str:
    """The rows of :func:`measure` as a text table, with the per-contact costs above it."""
    lines = [f"compiled full-chain step, N = {n_beads}, n = {exponent:g}, every contact closed; "
             f"per contact: force evaluation {rows[0]['ns_per_contact_evaluation']:.2f} ns, "
             f"force pass alone {rows[0]['ns_per_force_pass']:.2f} ns (medians of {repeat})",
             f"  {'method':<12} {'evals/step':>10} {'ns/bead-step':>13} {'floor':>8} "
             f"{'ratio':>6} {'ratio to force-pass floor':>26}"]
    for r in rows:
        lines.append(f"  {r['method']:<12} {r['force_evaluations_per_step']:>10.0f} "
                     f"{r['ns_per_bead_step']:>13.2f} {r['floor_ns_per_bead_step']:>8.2f} "
                     f"{r['ratio_to_floor']:>6.2f} {r['ratio_to_force_pass_floor']:>26.2f}")
    return "\n".join(lines)
