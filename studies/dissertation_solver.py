"""The dissertation's own solver, as it was written: the baseline of the speed comparisons.

The dissertation integrates its chains with ``scipy.integrate.ode`` and VODE at its defaults
(the Adams method, no Jacobian), ``rtol = 1e-10`` and a tiny ``atol`` in units where the
striker's speed, bead 0's mass and contact 0's prefactor are one, with a vectorised NumPy
right-hand side in absolute displacements, and samples its output by calling
``integrate(t + dt)`` on a fixed grid of times. :func:`solve` does exactly that, on its own:
it shares nothing with the engine's step loop, so its cost is what a user of that code pays.

Only the chains of the comparisons are taken (free ends, no external forces); a wall or an
external force is a ``ValueError``.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np
import scipy.integrate

import sim
from sim.units import Scales

#: The dissertation's tolerances (``atol`` in its O(1) units).
RTOL = 1e-10
ATOL = 1e-20
#: Internal steps allowed per output interval (VODE's ``nsteps``), far above what any is given.
NSTEPS = 10_000_000


@dataclasses.dataclass(frozen=True)
class SampledRun:
    """The output of :func:`solve`, in the chain's units.

    Attributes
    ----------
    t : ndarray, shape (K,)
        The sample times, s.
    u, v, a : ndarray, shape (K, N)
        Displacements (m), velocities (m/s) and accelerations (m/s²) at those times.
    energy : ndarray, shape (K,)
        Total energy at those times, J.
    wall_time : float
        Seconds spent in the solver loop (the ``integrate`` calls and the storing of their
        output, nothing after).
    n_fev : int
        Right-hand side evaluations.
    success : bool
        Whether VODE reached the last sample time.
    message : str
        VODE's return code, in words, when it did not.
    """

    t: np.ndarray
    u: np.ndarray
    v: np.ndarray
    a: np.ndarray
    energy: np.ndarray
    wall_time: float
    n_fev: int
    success: bool
    message: str

    @property
    def energy_error(self) -> float:
        """Largest relative deviation of the sampled total energy from its start."""
        e0 = self.energy[0]
        return float(np.max(np.abs(self.energy - e0)) / abs(e0))


def _forces(u, n, na, delta):
    """Contact forces ``n a overlap**(n-1)`` of every contact, shape (N-1,) or (K, N-1)."""
    overlap = np.maximum(delta + u[..., :-1] - u[..., 1:], 0.0)
    return na * overlap ** (n - 1.0)


def _accelerations(force, inv_m):
    a = np.zeros((*force.shape[:-1], force.shape[-1] + 1))
    a[..., :-1] -= force
    a[..., 1:] += force
    return a * inv_m


def solve(chain: sim.Chain, state: sim.State, times, *, rtol=RTOL, atol=ATOL) -> SampledRun:
    """Integrate ``chain`` from ``state`` and sample it at ``times``, the dissertation's way.

    Parameters
    ----------
    chain : sim.Chain
        A chain with free ends and no external forces.
    state : sim.State
        Initial state at time 0.
    times : array_like, shape (K,)
        Increasing sample times, s, from 0 (the dissertation's grid is uniform; any grid is
        taken). ``first_step`` is the first interval, as in the dissertation.
    rtol, atol : float
        VODE's tolerances; ``atol`` in the scaled units (striker speed, bead 0's mass and
        contact 0's prefactor one).

    Returns
    -------
    SampledRun
        The samples reached; a run that VODE could not finish keeps what it computed, with
        ``success`` False and VODE's message.
    """
    if chain.left_wall is not None or chain.right_wall is not None or np.any(chain.external_force):
        raise ValueError("chain must have free ends and no external forces: the dissertation's "
                         "solver is reproduced for the comparison scenes only")
    times = np.asarray(times, dtype=float)
    if times.ndim != 1 or times.size < 2 or times[0] != 0.0 or np.any(np.diff(times) <= 0):
        raise ValueError(f"times must be an increasing 1-D grid starting at 0 with at least two "
                         f"samples; got shape {times.shape}")
    scales = Scales.for_scene(chain, state)
    scaled, start = scales.scale_chain(chain), scales.scale_state(state)
    n_beads = chain.n_beads
    n, na, delta = scaled.exponents, scaled.exponents * scaled.prefactors, scaled.precompression
    inv_m = 1.0 / scaled.masses
    grid = times / scales.time

    calls = [0]

    def rhs(t, y):
        calls[0] += 1
        u, v = y[:n_beads], y[n_beads:]
        return np.concatenate((v, _accelerations(_forces(u, n, na, delta), inv_m)))

    out = np.empty((grid.size, 2 * n_beads))
    out[0] = np.concatenate((start.u, start.v))
    solver = scipy.integrate.ode(rhs).set_integrator("vode", rtol=rtol, atol=atol,
                                                     first_step=grid[1] - grid[0], nsteps=NSTEPS)
    solver.set_initial_value(out[0], 0.0)
    reached = 1
    started = time.perf_counter()
    for k in range(1, grid.size):
        out[k] = solver.integrate(grid[k])
        if not solver.successful():
            break
        reached = k + 1
    wall_time = time.perf_counter() - started
    success = reached == grid.size
    message = "" if success else f"VODE stopped at t = {solver.t * scales.time:.6g} s " \
                                 f"(return code {solver.get_return_code()})"
    u, v = out[:reached, :n_beads], out[:reached, n_beads:]
    force = _forces(u, n, na, delta)
    a = _accelerations(force, inv_m)
    overlap = np.maximum(delta + u[:, :-1] - u[:, 1:], 0.0)
    energy = 0.5 * np.sum(scaled.masses * v**2, axis=1) + np.sum(overlap * force / n, axis=1)
    energy_unit = scales.mass * scales.velocity**2
    return SampledRun(times[:reached], u * scales.length, v * scales.velocity,
                      a * scales.velocity / scales.time, energy * energy_unit, wall_time,
                      calls[0], success, message)
