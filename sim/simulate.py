"""The driver: run a chain from an initial state until a stop rule, feeding observers."""

from __future__ import annotations

import dataclasses
import numbers
import time
import warnings

import numpy as np

from sim import guards
from sim._validate import as_float
from sim.chain import Chain
from sim.dense import Step, StepRecord
from sim.integrators import ADAPTIVE_METHODS
from sim.model import ChainODE
from sim.observers import Saving, as_observer
from sim.run import AccuracyWarning, BudgetWarning, Run, SimulationError, Stats, Status, StepSizeWarning
from sim.state import State
from sim.stop import as_stop_rule
from sim.symplectic import FIXED_STEP_METHODS
from sim.units import Scales
from sim.window import BLEW_UP, NON_FINITE

KEEP = ("dense", "none")
WINDOW = ("auto", True, False)
#: A relative energy error beyond this means the scheme blew up: the run stops, UNSTABLE.
BLOW_UP = 1.0
#: Largest adaptive step (scaled time units, where a pulse crosses a bead in a few) of a run
#: that only a stop rule ends.
UNBOUNDED_MAX_STEP = 1e4
#: Steps per call of the compiled loop when nothing needs each step (keeps Ctrl-C responsive).
CHUNK = 4096
#: Every scheme by name: the adaptive ones (``rtol``/``atol``) and the fixed-step ones (``dt``).
METHODS = {**ADAPTIVE_METHODS, **FIXED_STEP_METHODS}


def simulate(chain: Chain, state: State, t_end=None, *, method="DOP853", rtol=1e-9, atol=None,
             observers=(), stop=None, keep="dense", max_steps=1_000_000, energy_tol=None,
             raise_on_failure=True, scales="scene", first_step=None, max_step=None,
             dt=None, contact_substeps=1, window="auto", pace=False,
             memory_limit=guards.MEMORY_LIMIT) -> Run:
    """Integrate the chain's equations of motion and return a :class:`sim.run.Run`.

    Parameters
    ----------
    chain : Chain
        What is simulated (any consistent units; the engine rescales, :mod:`sim.units`).
    state : State
        Initial displacements and velocities (same units).
    t_end : float, optional
        Stop time (chain's time units). Required unless ``stop`` is given.
    method : str
        One of ``sim.METHODS``: the adaptive "RK45", "DOP853", "LSODA", "Radau", "BDF",
        "VODE", or the fixed-step symplectic "verlet", "pefrl", "blanes_moan" (which take
        ``dt`` instead of tolerances); or "auto", which picks the scheme and step that meet
        ``energy_tol`` on this scene (:func:`_simulate_auto`) and says so in
        ``run.stats.picked``.
    rtol : float
        Relative tolerance (adaptive schemes), at least ``sim.guards.RTOL_MIN`` (2.2e-14).
    atol : float, optional
        Absolute tolerance in scaled units, where the striker speed and the wave's overlaps
        are of order one; > 0, default ``rtol / 1000``.
    observers : sequence
        Objects with ``update(step)`` (and optionally ``prepare(chain, state)`` and
        ``conclude()``), or callables ``f(step)``, called after each accepted step with a
        read-only :class:`sim.dense.Step` (:mod:`sim.observers`). An observer may instead
        declare the beads and times it needs (:class:`sim.observers.Saving`, as
        :class:`sim.Probe` does). A fixed-step run whose observers all do, with
        ``keep="none"`` and no ``stop``, never leaves its compiled loop (the fast path).
    stop : StopRule or callable, optional
        ``sim.SteadyState()``, ``sim.PulseReaches(bead)``, or ``f(step) -> bool``.
    keep : {"dense", "none"}
        "dense" keeps the dense output (four arrays of N numbers per step, O(steps * N));
        "none" keeps only the final state and the summaries (O(N) memory).
    max_steps : int
        Accepted steps before the run stops with ``Status.MAX_STEPS``. A fixed step that
        needs more to reach ``t_end`` is refused before the start; an adaptive run predicted
        (every ``sim.guards.CHECK_EVERY`` steps) to need more issues a
        :class:`sim.run.BudgetWarning`, and one predicted to need ten times more, once it
        has taken 0.5% of them, stops early (``Status.MAX_STEPS``, with the predicted count).
    energy_tol : float, optional
        Largest acceptable relative energy error; beyond it the status is
        ``Status.INACCURATE`` and an :class:`AccuracyWarning` is issued. Default
        ``1000 rtol`` kept within [1e-6, 1e-2].
    raise_on_failure : bool
        Raise :class:`SimulationError` (holding the partial run as ``.run``) when the run
        fails; otherwise return the run with its failed status.
    scales : "scene", "none" or Scales
        Internal units: derived from the scene (default), the caller's units ("none"), or
        given explicitly.
    first_step, max_step : float, optional
        Initial and largest step sizes (chain's time units), adaptive schemes.
    dt : float, optional
        The step of a fixed-step scheme (chain's time units); required for those.
    contact_substeps : int
        Fixed-step schemes: where a contact opens or closes in a step at more than
        ``sim.compiled.HARD_CROSSING`` of the striker's speed, retake the step in this many
        sub-steps (1: never), over the beads between the nearest force-free beads on either
        side (:func:`sim.compiled.crossing_segments`): the force law is not smooth there, and
        the rest of the chain is not touched by it. On a steel Hertz chain of 200 beads
        (Blanes-Moan, 20 steps per bead transit) 4 sub-steps cut the worst energy error from
        3.7e-6 to 1.1e-7 for 3.5% more force evaluations. In the 1000-bead disordered chain
        of the work-precision study, whose trail opens and closes contacts on 42% of the
        steps, 4 sub-steps at 20 steps per bead transit cost 0.77 s against the plain
        scheme's 0.62 s (1.35 s when the whole window was retaken), for an energy error of
        about 1e-6 against 5e-6. A ``dt`` longer than
        ``1 / sim.guards.STEPS_PER_PERIOD[method]`` of the fastest contact's period
        (:func:`sim.guards.contact_periods`) issues a :class:`sim.run.StepSizeWarning`.
    window : "auto", True or False
        The event-driven active window of the fixed-step schemes (:mod:`sim.window`):
        integrate only the beads where something happens, let the others coast exactly.
        "auto" (default) uses it wherever it applies: a fixed-step scheme on a chain without
        external forces (under which no bead coasts).
    pace : bool
        Fixed-step schemes: let the step follow the stiffest contact being integrated, so
        that a medium of another time scale (the far side of an interface, a softer or
        stiffer section) is stepped at its own pace. ``dt`` is then the step of the scene's
        first collision, and each step is ``dt`` times the shortest period, over the first
        collision's, among the contacts that carry force or are about to (each contact's
        period at the scene's largest force, :func:`sim.guards.contact_periods`), rounded
        down to a power of 2**(1/4) (:func:`sim.window._pace`). The step shrinks at once and
        grows only once the stiffer contact has been gone for ``sim.window.PACE_BLOCK``
        steps. Needs exponents of at least 2 (below, a contact's stiffness diverges at touch).
    memory_limit : float
        Bytes of dense output a ``keep="dense"`` run may hold (default 2 GiB,
        ``sim.guards.MEMORY_LIMIT``). A fixed-step run estimated to need more is refused
        before the start; an adaptive one forecast (:func:`sim.guards.dense_forecast`) to
        need more is warned about, and one forecast to need ten times more stops early; any
        run that reaches it stops with ``Status.MAX_MEMORY``. A
        ``MemoryError`` on the way carries the partial run as ``error.run``.

    Returns
    -------
    Run
    """
    if not isinstance(chain, Chain):
        raise ValueError(f"chain must be a sim.Chain; got {type(chain).__name__}")
    if not isinstance(state, State):
        raise ValueError(f"state must be a sim.State (e.g. sim.striker(chain, v)); "
                         f"got {type(state).__name__}")
    state.check(chain)
    if method == "auto":
        if dt is not None or contact_substeps != 1 or pace is not False:
            raise ValueError("method='auto' picks the scheme and its step: give energy_tol "
                             "(the accuracy target), not dt, contact_substeps or pace")
        return _simulate_auto(chain, state, t_end, observers=observers, stop=stop, keep=keep,
                              max_steps=max_steps, energy_tol=energy_tol,
                              raise_on_failure=raise_on_failure, scales=scales, window=window)
    if method not in METHODS:
        raise ValueError(f"method must be one of {sorted(METHODS)} or 'auto'; got {method!r}")
    rtol = as_float("rtol", rtol, positive=True)
    if rtol >= 1:
        raise ValueError(f"rtol must be < 1; got {rtol}")
    # atol > 0: beads ahead of a pulse sit at exactly zero, where a pure rtol asks the
    # impossible; rtol / 1000 keeps the energy error of a striker run within ~50 rtol
    rtol, atol = guards.check_tolerances(
        rtol, None if atol is None else as_float("atol", atol, positive=True))
    memory_limit = as_float("memory_limit", memory_limit, positive=True)
    if keep not in KEEP:
        raise ValueError(f"keep must be one of {KEEP}; got {keep!r}")
    if isinstance(max_steps, bool) or not isinstance(max_steps, numbers.Integral) or max_steps < 1:
        raise ValueError(f"max_steps must be a positive integer; got {max_steps!r}")
    energy_tol = min(1e-2, max(1e-6, 1000 * rtol)) if energy_tol is None else as_float(
        "energy_tol", energy_tol, positive=True)
    stop_rule = as_stop_rule(stop)
    if t_end is None and stop_rule is None:
        raise ValueError("give t_end (a stop time) or stop (e.g. sim.SteadyState()) or both")
    if t_end is not None:
        t_end = as_float("t_end", t_end, positive=True)
    if scales == "scene":
        scales = Scales.for_scene(chain, state)
    elif scales == "none":
        scales = Scales.identity(chain)
    elif not isinstance(scales, Scales):
        raise ValueError(f"scales must be 'scene', 'none' or a sim.Scales; got {scales!r}")
    for name in ("mass", "length", "time"):
        as_float(f"scales.{name}", getattr(scales, name), positive=True)
    guards.check_energy_scale(scales)
    if callable(observers) or hasattr(observers, "update"):
        raise ValueError("observers must be a sequence, e.g. observers=[detector]")
    observers = [as_observer(obs, f"observers[{k}]") for k, obs in enumerate(observers)]

    system = ChainODE(scales.scale_chain(chain))
    z0 = system.pack(state.u / scales.length, state.v / scales.velocity)
    t_bound = np.inf if t_end is None else guards.scaled_time("t_end", t_end, scales)
    if t_end is not None:
        guards.check_reach(t_end, scales)
    if window not in WINDOW:
        raise ValueError(f"window must be 'auto', True or False; got {window!r}")
    if method in FIXED_STEP_METHODS:
        if window is True and system.has_external:
            raise ValueError("window=True needs a chain without external forces (no bead "
                             "coasts under them); pass window=False or 'auto'")
        window = window is True or (window == "auto" and not system.has_external)
        if dt is None:
            raise ValueError(f"method {method!r} has a fixed step: give dt (chain's time units)")
        if first_step is not None or max_step is not None:
            raise ValueError(f"first_step and max_step are for adaptive schemes; {method!r} "
                             f"takes dt")
        dt = as_float("dt", dt, positive=True)
        guards.scaled_time("dt", dt, scales)
        if t_end is not None:
            steps = guards.check_step_count(t_end, dt, max_steps)
            if keep == "dense":
                guards.check_dense_memory(chain.n_beads, steps, memory_limit)
        guards.warn_step_size(method, dt, chain, state)
        integrator = FIXED_STEP_METHODS[method](system, 0.0, z0, t_bound, dt=dt / scales.time,
                                                contact_substeps=contact_substeps,
                                                window=window,
                                                pace=_pace_periods(pace, chain, state))
    else:
        if window is True:
            raise ValueError(f"the active window is for the fixed-step schemes "
                             f"{sorted(FIXED_STEP_METHODS)}; {method!r} integrates the whole "
                             f"chain (pass window='auto' or False)")
        if dt is not None or contact_substeps != 1 or pace is not False:
            raise ValueError(f"dt, contact_substeps and pace are for the fixed-step schemes "
                             f"{sorted(FIXED_STEP_METHODS)}; {method!r} adapts its step to "
                             f"rtol and atol")
        options = {}
        if first_step is not None:
            options["first_step"] = guards.scaled_time(
                "first_step", as_float("first_step", first_step, positive=True), scales)
        if max_step is not None:
            options["max_step"] = guards.scaled_time(
                "max_step", as_float("max_step", max_step, positive=True), scales)
        elif t_end is None:
            # only a stop rule ends this run: once every bead coasts, an adaptive step would
            # grow without bound and overflow; bounded, a rule that never fires ends in
            # Status.MAX_STEPS with its remedy instead of a non-finite state
            options["max_step"] = UNBOUNDED_MAX_STEP
        integrator = ADAPTIVE_METHODS[method](system, 0.0, z0, t_bound, rtol=rtol, atol=atol,
                                              **options)

    if stop_rule is not None:
        stop_rule.prepare(chain)
    for obs in observers:
        obs.prepare(chain, state)

    driver = _Driver(system, scales, integrator)
    progress = guards.Progress(t_bound, max_steps, memory_limit if keep == "dense" else np.inf,
                               scales.time, chain.n_beads)
    stepper = getattr(integrator, "stepper", None)
    fast = (stepper is not None and keep == "none" and stop_rule is None and t_end is not None
            and all(isinstance(obs, Saving) for obs in observers))
    started = time.perf_counter()
    interrupt = None
    try:
        if fast:
            status, message, reason = driver.run_compiled(t_end, observers, max_steps)
        else:
            status, message, reason = driver.run(t_end, stop_rule, observers, max_steps,
                                                 keep == "dense", progress)
    except KeyboardInterrupt as err:
        interrupt = err
        status, message, reason = (Status.INTERRUPTED,
                                   f"interrupted: {Status.INTERRUPTED.remedy}", "interrupted")
    except MemoryError as err:
        interrupt = err
        status, message, reason = (Status.MAX_MEMORY,
                                   f"out of memory after {integrator.n_steps} steps at t = "
                                   f"{driver.t_end:.6g}: {Status.MAX_MEMORY.remedy}", "failure")
    wall_time = time.perf_counter() - started
    if interrupt is None:
        for obs in observers:
            obs.conclude()
    if not status.failed and not driver.worst <= BLOW_UP:   # the last step counts too
        status, message, reason = driver.blew_up(driver.t_end)

    if status is Status.SUCCESS and abs(driver.worst) > energy_tol:
        status = Status.INACCURATE
        message = (f"energy error {driver.worst:.2e} exceeds energy_tol = {energy_tol:.1e}: "
                   f"{status.remedy}")
        warnings.warn(message, AccuracyWarning, stacklevel=2)
    run = Run(
        chain=chain, initial_state=state, scales=scales, system=system,
        records=driver.records, dense=keep == "dense", t_end=driver.t_end,
        final_record=driver.final, status=status, message=message, stop_reason=reason,
        stats=Stats(integrator.n_steps, integrator.n_rejected, system.n_fev, system.n_jev,
                    system.n_fev_output + (stepper.n_fev_output if fast else 0), wall_time,
                    window_mean=(stepper.bead_steps / max(integrator.n_steps, 1)
                                 if stepper is not None else None),
                    window_widest=stepper.widest if stepper is not None else None,
                    n_refined=getattr(integrator, "n_refined", None)),
        energy_error=driver.error, energy_error_max=driver.worst, method=method,
        rtol=None if dt is not None else rtol, atol=None if dt is not None else atol, dt=dt,
    )
    if interrupt is not None:
        # Ctrl-C (or running out of memory) still stops the caller; the steps so far stay
        # reachable as error.run
        interrupt.run = run
        raise interrupt
    if status.failed and raise_on_failure:
        raise SimulationError(message, run)
    return run


def _pace_periods(pace, chain: Chain, state: State):
    """``(periods, reference)`` of :func:`sim.guards.pace_periods` for a paced run; None
    unpaced."""
    if pace is False:
        return None
    if pace is not True:
        raise ValueError(f"pace must be True or False; got {pace!r}")
    exponents = [chain.exponents] + [np.array([w.exponent]) for w in (chain.left_wall,
                                                                        chain.right_wall) if w]
    if np.min(np.concatenate(exponents)) < 2.0:
        raise ValueError("pace needs every exponent >= 2: below, a contact's stiffness diverges "
                         "as it touches and no step follows it; use a constant dt (pace=False)")
    periods, reference = guards.pace_periods(chain, state)
    if not np.isfinite(reference):
        raise ValueError("pace needs a scene with a force (a moving bead or a precompression) "
                         "to set the step's scale; use a constant dt (pace=False)")
    return periods, reference


class _Driver:
    """The step loop: records, accuracy guard, stop rule and observers."""

    def __init__(self, system: ChainODE, scales: Scales, integrator):
        self.system = system
        self.scales = scales
        self.integrator = integrator
        self.dense = True   # set by run(); the first record is always kept whole
        first, self.e0 = self._record(0.0, integrator.z)
        self.records = [first]
        self.final = first
        self.t_end = 0.0  # caller's time units
        self.nbytes = first.nbytes   # the dense output kept
        rest = system.total_energy(system.pack(np.zeros(system.n_beads), np.zeros(system.n_beads)))
        # the energy error is relative to the energy in motion: the larger of the energy put
        # in (above the chain at rest) and the largest kinetic energy reached, so that a
        # precompression released counts, and one held statically does not dilute the error
        self.e_in = abs(self.e0 - rest)
        # the kinetic energy can exceed the energy put in only where energy is stored at rest
        # (a precompression), external forces work, or none was put in: only there is its
        # peak worth a sum a step
        self.track_kinetic = self.e_in == 0.0 or rest != 0.0 or system.has_external
        self.kinetic_peak = 0.0
        self.deviation = 0.0
        self.deviation_max = 0.0

    def _record(self, t, z):
        """The dense-output record at ``z`` and the total energy there.

        Without dense output the record is pending: only the energy is evaluated now.
        """
        if not self.dense:
            self.system.n_fev_output += 1
            z = z.copy()
            return StepRecord.pending(t, z, self.system), self.system.total_energy(z)
        n = self.system.n_beads
        acc, jerk, energy = self.system.step_end(z)
        q = np.concatenate((z[0:2 * n:2], z[-1:]))
        return StepRecord(t, q, z[1:2 * n:2].copy(), acc, jerk), energy

    def _account(self, z, energy):
        """Track the energy deviation at ``z`` (whose total energy is ``energy``)."""
        if self.track_kinetic:
            self.kinetic_peak = max(self.kinetic_peak,
                                    float(np.sum(self.system.kinetic_energy(z))))
        self.deviation = energy - self.e0
        # a NaN energy must not hide behind max(): it counts as an infinite deviation
        size = abs(self.deviation) if np.isfinite(self.deviation) else np.inf
        self.deviation_max = max(self.deviation_max, size)

    @property
    def energy_scale(self):
        if self.e_in > 0.0:
            return max(self.e_in, self.kinetic_peak)
        return max(self.kinetic_peak, abs(self.e0)) or 1.0   # a scene started at rest

    @property
    def error(self):
        """Relative energy error at the last state."""
        return self.deviation / self.energy_scale

    @property
    def worst(self):
        """Largest relative energy error over all recorded states."""
        return self.deviation_max / self.energy_scale

    def run(self, t_end, stop_rule, observers, max_steps, dense, progress):
        self.dense = dense
        integ = self.integrator
        previous = self.final
        while True:
            try:
                integ.step()
            except (RuntimeError, ArithmeticError, np.linalg.LinAlgError) as err:
                # a solver's own numerics gave up (an implicit scheme's singular matrix): a
                # failed step, and the steps before it are kept
                return (Status.STEP_FAILED,
                        f"the solver's step raised {type(err).__name__} ({err}) after t = "
                        f"{integ.t * self.scales.time:.6g}: {Status.STEP_FAILED.remedy}",
                        "failure")
            if integ.status == "failed":
                return (Status.STEP_FAILED,
                        f"{str(integ.message).rstrip('.')} at t = "
                        f"{integ.t * self.scales.time:.6g}: {Status.STEP_FAILED.remedy}", "failure")
            if not np.all(np.isfinite(integ.z)):
                return (Status.NON_FINITE,
                        f"the state became NaN or infinite after t = "
                        f"{integ.t_old * self.scales.time:.6g}: {Status.NON_FINITE.remedy}",
                        "failure")
            record, energy = self._record(integ.t, integ.z)
            step = Step(integ.n_steps, previous, record, self.scales, self.system.delta)
            t_stop, reason = None, None
            if t_end is not None and (step.t >= t_end or integ.status == "finished"):
                t_stop, reason = t_end, "t_end"
            if stop_rule is not None:
                t_rule = stop_rule.check(step)
                if t_rule is not None and (t_stop is None or t_rule < t_stop):
                    t_stop, reason = t_rule, stop_rule.reason
            if t_stop is not None and t_stop < step.t:
                step = Step(integ.n_steps, previous, record, self.scales, self.system.delta,
                            t_end=t_stop)
            if dense:
                self.records.append(record)
                self.nbytes += record.nbytes
            for obs in observers:
                obs.update(step)
            previous = record
            self.final, self.t_end = record, step.t
            if t_stop is not None:
                self.t_end = t_stop
                if t_stop / self.scales.time < record.t:   # the run ends inside this step
                    z = step.state_vector(t_stop)
                    self.final, energy = self._record(t_stop / self.scales.time, z)
                    self._account(z, energy)
                else:
                    self._account(integ.z, energy)
                return Status.SUCCESS, "success", reason
            self._account(integ.z, energy)
            if self.worst > BLOW_UP:
                return self.blew_up(step.t)
            if integ.n_steps >= max_steps:
                return (Status.MAX_STEPS,
                        f"stopped after max_steps = {max_steps} steps at t = "
                        f"{step.t:.6g}: {Status.MAX_STEPS.remedy}", "failure")
            outcome = progress.check(integ.n_steps, integ.t, self.nbytes, record.nbytes)
            if outcome is not None:
                return outcome

    def blew_up(self, t):
        return (Status.UNSTABLE, f"energy error {self.worst:.2e} at t = {t:.6g}: "
                                 f"{Status.UNSTABLE.remedy}", "failure")

    def run_compiled(self, t_end, savers, max_steps):
        """The fast path: the compiled loop of a fixed-step scheme, left only for the
        observers' save requests (:class:`sim.observers.Saving`).

        Energy is checked after every step inside the loop; the observers get their samples
        in batches and their snapshots at steps that land on the requested times.
        """
        integ, stepper, scales = self.integrator, self.integrator.stepper, self.scales
        stepper.set_energy_reference(self.e0, self.e_in, BLOW_UP)
        requests = [obs.save_request for obs in savers]
        beads = np.unique(np.concatenate([r.beads for r in requests])) if requests else \
            np.empty(0, dtype=np.int64)
        columns = [np.searchsorted(beads, r.beads) for r in requests]
        a_scale = scales.velocity / scales.time
        first = self.records[0]
        for saver, cols in zip(savers, columns, strict=True):
            saver.record(0.0, first.v[beads][cols] * scales.velocity,
                         first.a[beads][cols] * a_scale,
                         first.jerk[beads][cols] * a_scale / scales.time)
        rows = np.empty((CHUNK if beads.size else 1, 1 + 3 * beads.size))
        targets = sorted({t for r in requests for t in r.times if t < t_end} | {t_end})
        outcome = Status.SUCCESS, "success", "t_end"
        try:
            for target in targets:
                while integ.t < target / scales.time and integ.status == "running":
                    budget = min(CHUNK if beads.size else 16 * CHUNK, max_steps - integ.n_steps)
                    if budget <= 0:
                        outcome = (Status.MAX_STEPS,
                                   f"stopped after max_steps = {max_steps} steps at t = "
                                   f"{integ.t * scales.time:.6g}: {Status.MAX_STEPS.remedy}",
                                   "failure")
                        break
                    done, flag = integ.advance(target / scales.time, budget, beads, rows)
                    k = beads.size
                    for saver, cols in zip(savers, columns, strict=True):
                        if k and done:
                            saver.record(rows[:done, 0] * scales.time,
                                         rows[:done, 1:1 + k][:, cols] * scales.velocity,
                                         rows[:done, 1 + k:1 + 2 * k][:, cols] * a_scale,
                                         rows[:done, 1 + 2 * k:][:, cols] * a_scale
                                         / scales.time)
                    if flag == NON_FINITE:
                        outcome = (Status.NON_FINITE,
                                   f"the state became NaN or infinite before t = "
                                   f"{integ.t * scales.time:.6g}: {Status.NON_FINITE.remedy}",
                                   "failure")
                    elif flag == BLEW_UP:
                        self._sync(stepper)
                        outcome = self.blew_up(integ.t * scales.time)
                    if flag in (NON_FINITE, BLEW_UP):
                        break
                if outcome[0] is not Status.SUCCESS:
                    break
                wanted = [obs for obs, r in zip(savers, requests, strict=True) if target in r.times]
                if wanted:
                    stepper.materialize()
                    u = self.system.displacements(integ.z) * scales.length
                    v = self.system.velocities(integ.z) * scales.velocity
                    for saver in wanted:
                        saver.snapshot(target, u, v)
        finally:
            # also on Ctrl-C: the run keeps the state and the energy error reached so far
            stepper.materialize()
            self._sync(stepper)
            self.final = StepRecord.pending(integ.t, integ.z.copy(), self.system)
            self.t_end = integ.t * scales.time if integ.t < t_end / scales.time else t_end
        return outcome

    def _sync(self, stepper):
        """The energy bookkeeping of the compiled loop, in this driver's terms."""
        self.deviation = stepper.last_deviation
        self.deviation_max = max(self.deviation_max, stepper.worst_deviation)
        self.kinetic_peak = max(self.kinetic_peak, stepper.kinetic_peak)


#: ``method="auto"``: the first step tried (scaled units, where a pulse crosses a bead in a few
#: time units), the trial runs before falling back to DOP853, and that fallback's rtol.
AUTO_FIRST_DT = 0.1
AUTO_TRIALS = 4
AUTO_FALLBACK_RTOL = 1e-2
#: ``method="auto"``: sub-steps of a step in which a contact opens or closes fast. The energy
#: error of a fixed step comes from those steps (the work-precision study: at the same error,
#: refined Blanes-Moan runs take larger steps and less time on every standard scene).
AUTO_SUBSTEPS = 4


def _simulate_auto(chain, state, t_end, *, observers, stop, keep, max_steps, energy_tol,
                   raise_on_failure, scales, window) -> Run:
    """``method="auto"``: the fastest scheme meeting ``energy_tol`` on this scene.

    The compiled Blanes-Moan scheme with the active window, refined at contacts
    (``contact_substeps = AUTO_SUBSTEPS``), is the fastest where a fixed step can meet the
    target (the work-precision study, :mod:`studies.work_precision`). Its step is found by
    trial runs without observers: start at ``AUTO_FIRST_DT`` scaled time units and, while the
    energy error exceeds the target, shrink the step by the error ratio to the power 1/2 (the
    order the energy error shows on scenes where contacts open, the lowest measured) with a
    safety factor. If no trial meets it, DOP853 at ``rtol = energy_tol *
    AUTO_FALLBACK_RTOL`` runs instead. The trials' wall time is counted in the run's.
    """
    energy_tol = 1e-6 if energy_tol is None else as_float("energy_tol", energy_tol, positive=True)
    if scales == "scene":
        scales = Scales.for_scene(chain, state)
    elif scales == "none":
        scales = Scales.identity(chain)
    common = {"stop": stop, "max_steps": max_steps, "energy_tol": energy_tol, "scales": scales}
    started = time.perf_counter()
    dt = AUTO_FIRST_DT * scales.time
    trial = None
    with warnings.catch_warnings():
        # the trials are the search for a step: their warnings are not the user's run's
        for quiet in (AccuracyWarning, StepSizeWarning, BudgetWarning):
            warnings.simplefilter("ignore", quiet)
        for trials in range(1, AUTO_TRIALS + 1):  # noqa: B007 (quoted in picked)
            trial = simulate(chain, state, t_end, method="blanes_moan", dt=dt, keep="none",
                             raise_on_failure=False, window=window,
                             contact_substeps=AUTO_SUBSTEPS, **common)
            error = abs(trial.energy_error_max)
            if trial.status is Status.SUCCESS:
                break
            factor = (energy_tol / error) ** 0.5 if np.isfinite(error) and error > 0 else 0.1
            dt *= max(min(0.8 * factor, 0.5), 0.05)
    if trial.status is Status.SUCCESS:
        method, options = "blanes_moan", {"dt": trial.dt, "window": window,
                                          "contact_substeps": AUTO_SUBSTEPS}
        picked = (f"blanes_moan, dt = {trial.dt:.3g} ({trial.dt / scales.time:.3g} scaled), "
                  f"{AUTO_SUBSTEPS} sub-steps where a contact opens or closes fast: "
                  f"energy error {abs(trial.energy_error_max):.1e} <= energy_tol "
                  f"{energy_tol:.0e} after {trials} trial run(s)")
    else:
        rtol = energy_tol * AUTO_FALLBACK_RTOL
        method, options = "DOP853", {"rtol": rtol}
        picked = (f"DOP853, rtol = {rtol:.0e}: no step of blanes_moan met energy_tol "
                  f"{energy_tol:.0e} in {AUTO_TRIALS} trial runs (last: {trial.status.value}, "
                  f"energy error {abs(trial.energy_error_max):.1e})")
    reuse = (method == "blanes_moan" and keep == "none" and not list(observers))
    run = trial if reuse else simulate(chain, state, t_end, method=method, observers=observers,
                                       keep=keep, raise_on_failure=raise_on_failure, **options,
                                       **common)
    run.stats = dataclasses.replace(run.stats, wall_time=time.perf_counter() - started,
                                    picked=picked)
    return run
