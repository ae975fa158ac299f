"""Integrators behind one step protocol.

A template method, after scipy's ``OdeSolver``: the public :meth:`Integrator.step` owns the
status and the counters; a scheme writes only ``_step_impl``. After each accepted step the
integrator exposes ``t_old``, ``t`` and ``z``; the driver turns them into the dense-output
records of :mod:`sim.dense`.

Schemes (``ADAPTIVE_METHODS``): scipy's RK45, DOP853, LSODA, Radau and BDF driven step by step (the
implicit ones with the tridiagonal Jacobian of :class:`sim.model.ChainODE`), and VODE through
``scipy.integrate.ode`` in its one-step mode, the dissertation's baseline, kept for comparison.
"""

from __future__ import annotations

import enum
import typing

import numpy as np
import scipy.integrate

from sim.model import ChainODE


class StepStatus(enum.Enum):
    """Where an integrator is: stepping, at ``t_bound``, or stopped by a failed step."""

    RUNNING = "running"
    FINISHED = "finished"
    FAILED = "failed"


class Integrator:
    """Base class: advances ``z`` one accepted step at a time.

    Parameters
    ----------
    system : ChainODE
        Right-hand side and Jacobians (in scaled units).
    t0 : float
        Start time.
    z0 : ndarray, shape (2N+1,)
        Initial state.
    t_bound : float
        Time the integration must not pass (``inf`` for none); VODE may step past it.
    rtol, atol : float
        Relative and absolute tolerances (scaled units).
    first_step, max_step : float, optional
        Initial step size and step size limit.

    Attributes
    ----------
    status : StepStatus
        ``RUNNING``, ``FINISHED`` (reached ``t_bound``) or ``FAILED``.
    message : str or None
        The solver's reason for a failure.
    n_steps : int
        Accepted steps.
    n_rejected : int or None
        Rejected step attempts where the scheme exposes them, else None.
    """

    name = "?"

    def __init__(self, system: ChainODE, t0, z0, t_bound, *, rtol, atol, first_step=None,
                 max_step=np.inf):
        self.system = system
        self.t_old = None
        self.t = float(t0)
        self.z = np.array(z0, dtype=float)
        self.t_bound = float(t_bound)
        self.status = StepStatus.RUNNING
        self.message = None
        self.n_steps = 0
        self.n_rejected = 0

    def step(self) -> None:
        """Take one accepted step, updating ``t_old``, ``t``, ``z``, the status and counters."""
        if self.status is not StepStatus.RUNNING:
            raise RuntimeError(f"cannot step an integrator whose status is {self.status.value!r}")
        t_old = self.t
        ok, message = self._step_impl()
        if not ok:
            self.status = StepStatus.FAILED
            self.message = message
            return
        self.t_old = t_old
        self.n_steps += 1
        if self.t >= self.t_bound:
            self.status = StepStatus.FINISHED

    def _step_impl(self):
        """Advance ``self.t`` and ``self.z``; return ``(ok, message)``."""
        raise NotImplementedError


class ScipyIntegrator(Integrator):
    """One of scipy's ``OdeSolver`` classes, driven step by step."""

    solver_class = None

    def __init__(self, system, t0, z0, t_bound, *, rtol, atol, first_step=None, max_step=np.inf):
        super().__init__(system, t0, z0, t_bound, rtol=rtol, atol=atol, first_step=first_step,
                         max_step=max_step)
        self._solver = self.solver_class(system.rhs, t0, self.z, t_bound, rtol=rtol, atol=atol,
                                         first_step=first_step, max_step=max_step,
                                         **self._jacobian_options())

    def _jacobian_options(self):
        return {}

    def _step_impl(self):
        solver = self._solver
        message = solver.step()
        if solver.status == "failed":
            return False, message
        self.t = solver.t
        self.z = solver.y
        return True, None


class _ExplicitRK(ScipyIntegrator):
    """Explicit Runge-Kutta: rejected attempts follow from the evaluation count."""

    def _step_impl(self):
        before = self.system.n_fev
        ok, message = super()._step_impl()
        # every attempt of scipy's rk_step costs exactly n_stages evaluations
        attempts = (self.system.n_fev - before) // self._solver.n_stages
        self.n_rejected += max(attempts - 1, 0) if ok else attempts
        return ok, message


class RK45(_ExplicitRK):
    name = "RK45"
    solver_class = scipy.integrate.RK45


class DOP853(_ExplicitRK):
    name = "DOP853"
    solver_class = scipy.integrate.DOP853


class _HiddenRejections(ScipyIntegrator):
    """Schemes whose rejected attempts scipy does not expose: ``n_rejected`` is None."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.n_rejected = None


class LSODA(_HiddenRejections):
    """LSODA switches between Adams and BDF; it takes the banded Jacobian."""

    name = "LSODA"
    solver_class = scipy.integrate.LSODA

    def _jacobian_options(self):
        return {"jac": self.system.jac_banded, "lband": 1, "uband": 1}


class Radau(_HiddenRejections):
    name = "Radau"
    solver_class = scipy.integrate.Radau

    def _jacobian_options(self):
        return {"jac": self.system.jac_sparse}


class BDF(_HiddenRejections):
    name = "BDF"
    solver_class = scipy.integrate.BDF

    def _jacobian_options(self):
        return {"jac": self.system.jac_sparse}


class VODE(Integrator):
    """VODE (BDF, banded Jacobian) through ``scipy.integrate.ode``, one internal step a call.

    The dissertation's baseline. ``ode`` offers no way to stop exactly at ``t_bound``, so its
    last step may pass it; the driver cuts the run there on the dense output.
    Rejected attempts are VODE's error-test plus convergence failures.
    """

    name = "VODE"
    _RETURN_CODES: typing.ClassVar[dict[int, str]] = {
        -1: "excess work done on this call (internal step limit)",
        -2: "excess accuracy requested (tolerances too small)",
        -3: "illegal input detected",
        -4: "repeated error test failures (check all input)",
        -5: "repeated convergence failures (perhaps bad Jacobian or tolerances)",
        -6: "error weight became zero during the problem",
    }

    def __init__(self, system, t0, z0, t_bound, *, rtol, atol, first_step=None, max_step=np.inf):
        super().__init__(system, t0, z0, t_bound, rtol=rtol, atol=atol, first_step=first_step,
                         max_step=max_step)
        ode = scipy.integrate.ode(system.rhs, system.jac_banded)
        ode.set_integrator("vode", method="bdf", rtol=rtol, atol=atol, lband=1, uband=1,
                           with_jacobian=True, first_step=first_step or 0.0,
                           max_step=0.0 if not np.isfinite(max_step) else max_step)
        ode.set_initial_value(self.z, t0)
        self._ode = ode

    def _step_impl(self):
        ode = self._ode
        # VODE sizes its first step from the distance to the target; without a bound, aim a
        # thousand scaled time units (contact durations are of order one) ahead
        t_target = self.t_bound if np.isfinite(self.t_bound) else self.t + 1e3
        z = ode.integrate(t_target, step=True)
        iwork = ode._integrator.iwork
        self.n_rejected = int(iwork[20] + iwork[21])  # convergence + error-test failures
        if not ode.successful():
            code = ode.get_return_code()
            return False, f"VODE failed: {self._RETURN_CODES.get(code, f'return code {code}')}"
        self.t = float(ode.t)
        self.z = np.array(z)
        return True, None


#: The adaptive schemes, by name.
ADAPTIVE_METHODS = {cls.name: cls for cls in (RK45, DOP853, LSODA, Radau, BDF, VODE)}
