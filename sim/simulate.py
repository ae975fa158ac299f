"""The driver: run a chain from an initial state until a stop rule, feeding observers."""

from __future__ import annotations

import dataclasses
import numbers
import time
import warnings

import numpy as np

from sim import guards
from sim._validate import as_float
from sim.auto import simulate_auto
from sim.chain import Chain
from sim.choice import Adaptive, Auto, FixedStep, Setting, integrator_choice
from sim.dense import Step, StepRecord
from sim.integrators import StepStatus
from sim.model import ChainODE
from sim.observers import Saving, as_observer
from sim.run import AccuracyWarning, Run, SimulationError, Stats, Status
from sim.state import State
from sim.stop import StopReason, as_stop_rule
from sim.units import Scales, as_scales
from sim.window import BLEW_UP, NON_FINITE

KEEP = ("dense", "none")
#: A relative energy error beyond this means the scheme blew up: the run stops, UNSTABLE.
BLOW_UP = 1.0
#: Steps per call of the compiled loop when nothing needs each step (keeps Ctrl-C responsive).
CHUNK = 4096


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
    method : str, sim.Adaptive, sim.FixedStep or sim.Auto
        How to integrate (:mod:`sim.choice`), as a value, or as the name of a scheme with the
        keywords below: one of ``sim.METHODS``, the adaptive "RK45", "DOP853", "LSODA",
        "Radau", "BDF", "VODE" (with ``rtol, atol, first_step, max_step``:
        :class:`sim.Adaptive`) or the fixed-step symplectic "verlet", "pefrl", "blanes_moan"
        (with ``dt, contact_substeps, window, pace``: :class:`sim.FixedStep`); or "auto",
        which picks the scheme and step that meet ``energy_tol`` on this scene
        (:class:`sim.Auto`, :mod:`sim.auto`) and says so in ``run.stats.picked``.
    rtol, atol, first_step, max_step
        With an adaptive scheme's name: its tolerances and step bounds (:class:`sim.Adaptive`).
    dt, contact_substeps, window, pace
        With a fixed-step scheme's name: its step, its refinement at contacts, the active
        window and the paced step (:class:`sim.FixedStep`); ``window`` also with "auto".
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
    choice = method if isinstance(method, (Adaptive, FixedStep, Auto)) else integrator_choice(
        method, rtol=rtol, atol=atol, first_step=first_step, max_step=max_step, dt=dt,
        contact_substeps=contact_substeps, window=window, pace=pace, energy_tol=energy_tol)
    if isinstance(choice, Auto):
        if choice.energy_tol is None and energy_tol is not None:
            choice = dataclasses.replace(choice, energy_tol=energy_tol)
        return simulate_auto(simulate, chain, state, t_end, observers=observers, stop=stop,
                             keep=keep, max_steps=max_steps, energy_tol=choice.energy_tol,
                             raise_on_failure=raise_on_failure, scales=scales,
                             window=choice.window)
    # the default accuracy target follows the tolerance: an adaptive scheme's, or rtol's
    tolerance = choice.rtol if isinstance(choice, Adaptive) else as_float("rtol", rtol,
                                                                          positive=True)
    energy_tol = min(1e-2, max(1e-6, 1000 * tolerance)) if energy_tol is None else as_float(
        "energy_tol", energy_tol, positive=True)
    scene, stop_rule, observers = _scene(chain, state, t_end, observers=observers, stop=stop,
                                         keep=keep, max_steps=max_steps, scales=scales,
                                         memory_limit=memory_limit)
    return _integrate(scene, choice, choice.build(scene), stop_rule, observers, energy_tol,
                      raise_on_failure)


def _scene(chain, state, t_end, *, observers, stop, keep, max_steps, scales, memory_limit):
    """The checked run set-up: ``(Setting, stop rule or None, observers)``."""
    memory_limit = as_float("memory_limit", memory_limit, positive=True)
    if keep not in KEEP:
        raise ValueError(f"keep must be one of {KEEP}; got {keep!r}")
    if isinstance(max_steps, bool) or not isinstance(max_steps, numbers.Integral) or max_steps < 1:
        raise ValueError(f"max_steps must be a positive integer; got {max_steps!r}")
    stop_rule = as_stop_rule(stop)
    if t_end is None and stop_rule is None:
        raise ValueError("give t_end (a stop time) or stop (e.g. sim.SteadyState()) or both")
    if t_end is not None:
        t_end = as_float("t_end", t_end, positive=True)
    scales = as_scales(scales, chain, state)
    guards.check_energy_scale(scales)
    if callable(observers) or hasattr(observers, "update"):
        raise ValueError("observers must be a sequence, e.g. observers=[detector]")
    observers = [as_observer(obs, f"observers[{k}]") for k, obs in enumerate(observers)]
    system = ChainODE(scales.scale_chain(chain))
    z0 = system.pack(state.u / scales.length, state.v / scales.velocity)
    t_bound = np.inf if t_end is None else guards.scaled_time("t_end", t_end, scales)
    if t_end is not None:
        guards.check_reach(t_end, scales)
    scene = Setting(chain, state, scales, system, z0, t_end, t_bound, keep, int(max_steps),
                  memory_limit)
    return scene, stop_rule, observers


def _integrate(scene: Setting, choice, integrator, stop_rule, observers, energy_tol,
               raise_on_failure) -> Run:
    """Run ``integrator`` on ``scene``, feeding the observers, and report the run."""
    chain, system, scales, keep = scene.chain, scene.system, scene.scales, scene.keep
    if stop_rule is not None:
        stop_rule.prepare(chain)
    for obs in observers:
        obs.prepare(chain, scene.state)
    driver = _Driver(system, scales, integrator)
    progress = guards.Progress(scene.t_bound, scene.max_steps,
                               scene.memory_limit if keep == "dense" else np.inf, scales.time,
                               chain.n_beads)
    stepper = getattr(integrator, "stepper", None)
    fast = (stepper is not None and keep == "none" and stop_rule is None
            and scene.t_end is not None and all(isinstance(obs, Saving) for obs in observers))
    started = time.perf_counter()
    interrupt = None
    try:
        if fast:
            status, message, reason = driver.run_compiled(scene.t_end, observers, scene.max_steps)
        else:
            status, message, reason = driver.run(scene.t_end, stop_rule, observers,
                                                 scene.max_steps, keep == "dense", progress)
    except KeyboardInterrupt as err:
        interrupt = err
        status, message, reason = (Status.INTERRUPTED,
                                   f"interrupted: {Status.INTERRUPTED.remedy}", StopReason.INTERRUPTED)
    except MemoryError as err:
        interrupt = err
        status, message, reason = (Status.MAX_MEMORY,
                                   f"out of memory after {integrator.n_steps} steps at t = "
                                   f"{driver.t_end:.6g}: {Status.MAX_MEMORY.remedy}", StopReason.FAILURE)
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
        warnings.warn(message, AccuracyWarning, stacklevel=3)
    adaptive = isinstance(choice, Adaptive)
    run = Run(
        chain=chain, initial_state=scene.state, scales=scales, system=system,
        records=driver.records, dense=keep == "dense", t_end=driver.t_end,
        final_record=driver.final, status=status, message=message, stop_reason=reason,
        stats=Stats(integrator.n_steps, integrator.n_rejected, system.n_fev, system.n_jev,
                    system.n_fev_output + (stepper.n_fev_output if fast else 0), wall_time,
                    window_mean=(stepper.bead_steps / max(integrator.n_steps, 1)
                                 if stepper is not None else None),
                    window_widest=stepper.widest if stepper is not None else None,
                    n_refined=getattr(integrator, "n_refined", None)),
        energy_error=driver.error, energy_error_max=driver.worst, method=choice.name,
        rtol=choice.rtol if adaptive else None, atol=choice.atol if adaptive else None,
        dt=None if adaptive else choice.dt,
    )
    if interrupt is not None:
        # Ctrl-C (or running out of memory) still stops the caller; the steps so far stay
        # reachable as error.run
        interrupt.run = run
        raise interrupt
    if status.failed and raise_on_failure:
        raise SimulationError(message, run)
    return run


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
                        StopReason.FAILURE)
            if integ.status is StepStatus.FAILED:
                return (Status.STEP_FAILED,
                        f"{str(integ.message).rstrip('.')} at t = "
                        f"{integ.t * self.scales.time:.6g}: {Status.STEP_FAILED.remedy}", StopReason.FAILURE)
            if not np.all(np.isfinite(integ.z)):
                return (Status.NON_FINITE,
                        f"the state became NaN or infinite after t = "
                        f"{integ.t_old * self.scales.time:.6g}: {Status.NON_FINITE.remedy}",
                        StopReason.FAILURE)
            record, energy = self._record(integ.t, integ.z)
            step = Step(integ.n_steps, previous, record, self.scales, self.system.delta)
            t_stop, reason, message = None, None, None
            if t_end is not None and (step.t >= t_end or integ.status is StepStatus.FINISHED):
                t_stop, reason, message = t_end, StopReason.T_END, "reached t_end"
            if stop_rule is not None:
                t_rule = stop_rule.check(step)
                if t_rule is not None and (t_stop is None or t_rule < t_stop):
                    t_stop, (reason, message) = t_rule, stop_rule.ending()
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
                return Status.SUCCESS, message, reason
            self._account(integ.z, energy)
            if self.worst > BLOW_UP:
                return self.blew_up(step.t)
            if integ.n_steps >= max_steps:
                return (Status.MAX_STEPS,
                        f"stopped after max_steps = {max_steps} steps at t = "
                        f"{step.t:.6g}: {Status.MAX_STEPS.remedy}", StopReason.FAILURE)
            outcome = progress.check(integ.n_steps, integ.t, self.nbytes, record.nbytes)
            if outcome is not None:
                return outcome

    def blew_up(self, t):
        return (Status.UNSTABLE, f"energy error {self.worst:.2e} at t = {t:.6g}: "
                                 f"{Status.UNSTABLE.remedy}", StopReason.FAILURE)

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
        outcome = Status.SUCCESS, "reached t_end", StopReason.T_END
        try:
            for target in targets:
                while integ.t < target / scales.time and integ.status is StepStatus.RUNNING:
                    budget = min(CHUNK if beads.size else 16 * CHUNK, max_steps - integ.n_steps)
                    if budget <= 0:
                        outcome = (Status.MAX_STEPS,
                                   f"stopped after max_steps = {max_steps} steps at t = "
                                   f"{integ.t * scales.time:.6g}: {Status.MAX_STEPS.remedy}",
                                   StopReason.FAILURE)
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
                                   StopReason.FAILURE)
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
