"""Where a fixed-step run's time goes: the window, the steps, the power and the bookkeeping.

One windowed run of a work-precision scene (:mod:`studies.work_precision`, the dissertation's
SI convention) is taken apart:

- **the window** over the run: its width (beads integrated per step) sampled every
  :data:`CHUNK` steps, as mean, median, 90th percentile and widest;
- **the steps**: accepted steps, those retaken in ``contact_substeps`` sub-steps (a contact
  opened or closed fast in them), force evaluations, and the contact evaluations they make
  (force evaluations times the contacts of the window);
- **the generic power**: the time the contact evaluations spend in ``overlap**(n-1)`` for a
  chain whose exponents differ between contacts, from the per-contact cost of the compiled
  force pass with that power less its cost with the Hertz multiplications (both timed here,
  on a window of the run's mean width); what the C library's ``pow`` would cost in its
  place is printed beside it;
- **the kernel and the bookkeeping**: the time of the bare splitting steps on a window of the
  run's mean width (every step and sub-step), and the rest of the wall time per step, which
  is the engine's own work: the window's rules, the energy check, the refinement test;
- **the floor** of the windowed step: the window's contacts times the force evaluations of a
  step times the cost of one contact evaluation (:func:`studies.kernel_floor.contact_cost`,
  on a long chain of the scene's force law), and the step's time over it; and the same with
  the contact evaluation costed by a force pass over the window's own width, which includes
  each pass's fixed overhead (a 9-bead pass costs several times a long chain's per contact).

Run ``qp bench --cost`` (with the scaling of :mod:`studies.window_cost`).
"""

from __future__ import annotations

import functools
import math
import statistics
import time

import numba
import numpy as np

import sim
from sim.compiled import GENERIC, HALF_INTEGER, HERTZ, Kernel, contact_forces, drift_first, splitting_step
from sim.model import ChainODE
from sim.units import Scales
from studies import work_precision as wp
from studies.kernel_floor import contact_cost

#: The names of the force laws of :mod:`sim.compiled`, as :func:`pass_costs` keys them.
_LAW_NAMES = {HERTZ: "hertz", HALF_INTEGER: "half_integer", GENERIC: "generic"}
#: Steps between two samples of the window's width.
CHUNK = 200
#: The fixed-step setting taken apart, per scene: scheme, steps per bead transit, sub-steps.
SETTINGS = {"hertz": ("blanes_moan", 20, 4), "interface": ("blanes_moan", 20, 4),
            "disorder": ("blanes_moan", 20, 4)}


def pulse_time(scene: str, n_beads: int) -> float:
    """About when the pulse of ``scene`` reaches bead ``n_beads - 10``, s (from the pulse's
    time per bead in uniform chains of each exponent, :meth:`sim.Convention.transit`)."""
    conv = sim.DISSERTATION_SI
    if scene == "interface":
        return 50 * conv.transit(3.0) + (n_beads - 60) * conv.transit(2.5)
    return (n_beads - 10) * conv.transit(2.5)


def scene_run(scene: str, n_beads: int, t_end: float, dt: float, setting=None,
              observers=()) -> sim.Run:
    """One windowed run of ``scene`` (``n_beads`` beads) to ``t_end`` at step ``dt``, with the
    scheme and sub-steps of ``setting`` (``(method, per_bead, substeps)``, default
    :data:`SETTINGS`), keeping no dense output."""
    method, _, substeps = setting or SETTINGS[scene]
    setup = wp.build_scene(scene, n_beads)
    return sim.simulate(setup.chain, setup.state, t_end, method=method, dt=dt,
                        contact_substeps=substeps, keep="none", max_steps=wp.MAX_STEPS,
                        energy_tol=wp.ENERGY_TOL, observers=observers)


@functools.lru_cache(maxsize=32)
def arrival_time(scene: str, n_beads: int) -> float:
    """When the pulse of ``scene`` reaches bead ``n_beads - 10`` (that bead's speed rises to
    1e-3 of the striker's), s: a windowed run of the setting of :data:`SETTINGS` with a probe,
    to twice :func:`pulse_time` (a decaying pulse slows down)."""
    estimate = pulse_time(scene, n_beads)
    bead = n_beads - 10
    probe = sim.Probe(beads=[bead])
    scene_run(scene, n_beads, 2 * estimate, estimate / bead / SETTINGS[scene][1],
              observers=[probe])
    t = probe.crossing(bead, 1e-3 * wp.build_scene(scene, n_beads).v0)
    if not np.isfinite(t):
        raise RuntimeError(f"the pulse of {scene!r} never reached bead {bead} by "
                           f"{2 * estimate:.3g} s")
    return t


def front(state: sim.State, v0: float) -> int:
    """The furthest bead moving faster than 1e-3 ``v0``: how far the pulse has come."""
    moving = np.flatnonzero(np.abs(state.v) > 1e-3 * v0)
    return int(moving[-1]) if moving.size else 0


# the timing loops run compiled, so a small window's passes are timed without the cost of a
# call from Python (about a microsecond, more than a 9-bead pass); not cached on disk, since
# they call the kernels of sim.compiled, whose changes numba's cache of them would not see
@numba.njit(_nrt=False, error_model="numpy")
def _force_passes(z, width, delta, nm1, na, law, wall, force, wall_force, calls):
    for _ in range(calls):
        contact_forces(z, 0, width, delta, nm1, na, law, wall, force, wall_force)


@numba.njit(_nrt=False)
def _library_power_passes(z, width, delta, nm1, na, force, calls):
    """The generic force pass with the C library's ``pow`` (the comparison of the lever)."""
    for _ in range(calls):
        for i in range(width - 1):
            d = delta[i] + z[2 * i + 2]
            force[i] = na[i] * math.pow(d, nm1[i]) if d > 0.0 else 0.0


@numba.njit(_nrt=False, error_model="numpy")
def _bare_steps(z, width, h, kinds, coefs, drift_first, delta, nm1, na, law, inv_m, w_ext, wall,
                force, wall_force, calls):
    have = width < 0   # False, a run-time value like the loop's
    for _ in range(calls):
        have, _ = splitting_step(z, 0, width, h, kinds, coefs, drift_first, delta, nm1, na, law,
                                 inv_m, w_ext, wall, force, wall_force, have)


def _timed(func, repeat):
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        func()
        times.append(time.perf_counter() - started)
    return statistics.median(times)


def _compressed_window(chain: sim.Chain, width: int):
    """The scaled kernel of the first ``width`` beads, every contact closed, and a state."""
    head = sim.Chain(masses=chain.masses[:width], exponents=chain.exponents[:width - 1],
                     prefactors=chain.prefactors[:width - 1])
    scales = Scales.for_scene(head, sim.striker(head, 1.0))
    system = ChainODE(scales.scale_chain(head))
    rng = np.random.default_rng(0)
    z = system.pack(-np.cumsum(rng.uniform(0.1, 1.0, width)), rng.normal(0, 0.1, width))
    return Kernel(system.chain), system, z


def pass_costs(chain: sim.Chain, width: int, repeat: int = 7, calls: int = 20_000) -> dict:
    """Per-contact cost (ns) of one force pass over ``width`` beads of ``chain``, every contact
    closed, by each law: the generic power, the Hertz multiplications, the half-integer
    products (:data:`sim.compiled.HALF_INTEGER`), and the C library's pow."""
    kernel, _, z = _compressed_window(chain, width)
    delta, nm1, na, _, _, _, wall = kernel.chain
    runs = {"generic": lambda: _force_passes(z, width, delta, nm1, na, GENERIC, wall, kernel.force,
                                             kernel.wall_force, calls),
            "hertz": lambda: _force_passes(z, width, delta, nm1, na, HERTZ, wall, kernel.force,
                                           kernel.wall_force, calls),
            "half_integer": lambda: _force_passes(z, width, delta, nm1, na, HALF_INTEGER, wall,
                                                  kernel.force, kernel.wall_force, calls),
            "library": lambda: _library_power_passes(z, width, delta, nm1, na, kernel.force, calls)}
    costs = {}
    for name, func in runs.items():
        func()   # compile and warm the cache
        costs[name] = 1e9 * _timed(func, repeat) / (calls * (width - 1))
    return costs


def bare_step_cost(chain: sim.Chain, width: int, method: str, repeat: int = 7,
                   calls: int = 5_000) -> float:
    """Seconds of one bare splitting step (no window rules, no energy check) over ``width``
    beads of ``chain``, every contact closed."""
    kernel, system, z0 = _compressed_window(chain, width)
    integrator = sim.FIXED_STEP_METHODS[method](system, 0.0, z0, 1.0, dt=1e-3)
    delta, nm1, na, law, inv_m, w_ext, wall = kernel.chain

    def run():
        _bare_steps(z0.copy(), width, 1e-4, integrator._kinds, integrator._coefs,
                    drift_first(integrator._kinds), delta, nm1, na, law, inv_m, w_ext, wall,
                    kernel.force, kernel.wall_force, calls)

    run()
    return _timed(run, repeat) / calls


def window_widths(setup, t_end, method, dt, substeps) -> tuple[np.ndarray, float]:
    """The window's width every :data:`CHUNK` steps of the run (compiled loop, in chunks), and
    the bead-steps its retaken parts took in sub-steps."""
    scales = Scales.for_scene(setup.chain, setup.state)
    system = ChainODE(scales.scale_chain(setup.chain))
    z0 = system.pack(setup.state.u / scales.length, setup.state.v / scales.velocity)
    t_bound = t_end / scales.time
    integrator = sim.FIXED_STEP_METHODS[method](system, 0.0, z0, t_bound, dt=dt / scales.time,
                                                contact_substeps=substeps, window=True)
    widths = []
    while integrator.t < t_bound:
        done, _ = integrator.advance(t_bound, CHUNK)
        if done == 0:
            break
        lo, hi = integrator.stepper.bounds
        widths.append(hi - lo)
    return np.array(widths), integrator.stepper.refined_bead_steps


def breakdown(scene: str, n_beads: int | None = None, *, method=None, per_bead=None,
              substeps=None, repeat: int = 3) -> dict:
    """Take one windowed run of ``scene`` apart (module docstring).

    Parameters
    ----------
    scene : str
        One of :data:`studies.work_precision.SCENES`.
    n_beads : int, optional
        Chain length (default the study's, :data:`studies.work_precision.N_BEADS`).
    method, per_bead, substeps : optional
        The fixed-step setting (default :data:`SETTINGS`): ``dt = tau / per_bead`` with
        ``tau`` the pulse's time per bead of :func:`pulse_time`.
    repeat : int
        Timed runs (and timing rounds of each kernel); medians are reported.

    Returns
    -------
    dict
        ``scene, n_beads, method, per_bead, substeps, wall_time`` (s), ``steps, refined,
        fev, contact_evaluations``, the window's ``window_mean, window_median, window_p90,
        window_widest``, the per-contact pass costs ``ns_generic, ns_hertz, ns_library``,
        ``power_time`` (the kernel time a Hertz chain of the same masses would not take)
        and ``power_share`` (of the wall time; 0 for a Hertz chain),
        ``library_power_time`` (the same evaluations with the C library's pow),
        ``kernel_time``, ``bookkeeping_ns_per_step``, ``floor_ns_per_step``,
        ``step_ns`` and ``ratio_to_floor``; ``width_floor_ns_per_step`` and
        ``ratio_to_width_floor``, the floor with the force pass costed at the window's width.
    """
    default = SETTINGS[scene]
    method = method or default[0]
    per_bead = per_bead or default[1]
    substeps = substeps or default[2]
    setup = wp.build_scene(scene, n_beads)
    n = setup.chain.n_beads
    t_end = arrival_time(scene, n)
    dt = t_end / (n - 10) / per_bead
    # the first run loads the compiled kernels; the rest are timed
    runs = [scene_run(scene, n, t_end, dt, (method, per_bead, substeps))
            for _ in range(repeat + 1)][1:]
    wall = statistics.median(r.stats.wall_time for r in runs)
    stats = runs[-1].stats
    widths, refined_bead_steps = window_widths(setup, t_end, method, dt, substeps)
    width = max(round(stats.window_mean), 2)
    per_step = sim.FIXED_STEP_METHODS[method].evaluations_per_step()
    contacts = per_step * ((stats.window_mean - 1.0) * stats.n_steps + refined_bead_steps)
    law = Kernel(setup.chain).law
    generic = law == GENERIC
    costs = pass_costs(setup.chain, width, repeat=max(repeat, 3))
    library = contacts * (costs["library"] - costs["hertz"]) * 1e-9 if generic else 0.0
    step = bare_step_cost(setup.chain, width, method, repeat=max(repeat, 3))
    # a sub-step of a part of p beads costs about p / width of a window step
    window_steps = stats.n_steps + refined_bead_steps / width
    kernel_time = step * window_steps
    # the power's share of the kernel: the same bare step on the same masses with Hertz
    # contacts, which take no power (a difference of whole steps, as the kernel takes them:
    # the pass costs alone miss how a force pass of a few contacts vectorises)
    power = 0.0
    if generic:
        hertz = sim.Chain(masses=setup.chain.masses, exponents=2.5,
                          prefactors=setup.chain.prefactors)
        hertz_step = bare_step_cost(hertz, width, method, repeat=max(repeat, 3))
        power = max(step - hertz_step, 0.0) * window_steps
    contacts_per_step = contacts / stats.n_steps
    # a long chain of the same law: Hertz, half-integer (n = 3) or generic (n = 2.7)
    floor = contacts_per_step * contact_cost({HERTZ: 2.5, HALF_INTEGER: 3.0}.get(law, 2.7),
                                             repeat=max(repeat, 3))
    step_ns = 1e9 * wall / stats.n_steps
    # the same floor with a contact evaluation costed at the window's own width, where each
    # force pass also pays its fixed overhead (loop set-up, the edges, the walls)
    own_width = contacts_per_step * costs[_LAW_NAMES[law]]
    return {"scene": scene, "n_beads": n, "method": method, "per_bead": per_bead,
            "substeps": substeps, "wall_time": wall, "energy_error": runs[-1].energy_error_max,
            "steps": stats.n_steps, "refined": stats.n_refined, "fev": stats.n_fev,
            "refined_bead_steps": refined_bead_steps,
            "contact_evaluations": contacts, "window_mean": stats.window_mean,
            "window_median": float(np.median(widths)), "window_p90": float(np.percentile(widths, 90)),
            "window_widest": stats.window_widest, "ns_generic": costs["generic"],
            "ns_hertz": costs["hertz"], "ns_half_integer": costs["half_integer"],
            "ns_library": costs["library"], "law": _LAW_NAMES[law], "power_time": power,
            "power_share": power / wall, "library_power_time": library,
            "kernel_time": kernel_time,
            "bookkeeping_ns_per_step": 1e9 * (wall - kernel_time) / stats.n_steps,
            "floor_ns_per_step": floor, "step_ns": step_ns, "ratio_to_floor": step_ns / floor,
            "width_floor_ns_per_step": own_width, "ratio_to_width_floor": step_ns / own_width}


def _part_width(row: dict) -> float:
    """The mean width of a retaken part, beads (0 when none was)."""
    retakes = row["refined"] * row["substeps"]
    return row["refined_bead_steps"] / retakes if retakes else 0.0


def format_breakdown(row: dict) -> str:
    """The printed report of :func:`breakdown`."""
    r = row
    lines = [
        f"{r['scene']}, N = {r['n_beads']}: {r['method']} dt = tau/{r['per_bead']:g}, "
        f"x{r['substeps']} at contacts: {r['wall_time']:.3f} s (median), energy error "
        f"{r['energy_error']:.1e}",
        f"  window: mean {r['window_mean']:.1f} beads, median {r['window_median']:.0f}, 90% "
        f"{r['window_p90']:.0f}, widest {r['window_widest']}",
        f"  steps {r['steps']}, {r['refined']} retaken in part in sub-steps "
        f"({100 * r['refined'] / r['steps']:.1f}%; the parts average "
        f"{_part_width(r):.1f} beads), {r['fev']} force evaluations, "
        f"{r['contact_evaluations']:.3g} contact evaluations",
    ]
    if r["power_time"] > 0:
        lines.append(
            f"  generic power: {r['power_time']:.3f} s = {100 * r['power_share']:.0f}% of the "
            f"run (force pass {r['ns_generic']:.2f} ns per contact, {r['ns_hertz']:.2f} with "
            f"Hertz multiplications; the C library's pow would take {r['library_power_time']:.3f}"
            f" s at {r['ns_library']:.2f} ns)")
    else:
        how = {"hertz": "every contact is Hertz",
               "half_integer": "every exponent is a multiple of 1/2"}[r["law"]]
        lines.append(f"  no generic power: {how} (force pass {r['ns_' + r['law']]:.2f} ns per "
                     f"contact)")
    lines.append(
        f"  bare splitting steps {r['kernel_time']:.3f} s "
        f"({100 * r['kernel_time'] / r['wall_time']:.0f}%); bookkeeping "
        f"{r['bookkeeping_ns_per_step']:.0f} ns per step")
    lines.append(
        f"  step {r['step_ns']:.0f} ns against its floor {r['floor_ns_per_step']:.0f} ns "
        f"(window contacts x evaluations per step x one contact evaluation on a long chain): "
        f"{r['ratio_to_floor']:.2f}x; against the force passes at the window's own width "
        f"({r['width_floor_ns_per_step']:.0f} ns): {r['ratio_to_width_floor']:.2f}x")
    return "\n".join(lines)
